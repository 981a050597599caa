from __future__ import annotations

import copy
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NamedTuple

import pytest
import torch
from ruamel.yaml import YAML

from maddpgx.config import Params, parse_params

# As in stages/train.py: one intra-op thread (small networks; also keeps float sums deterministic).
torch.set_num_threads(1)

# A scaled-down schedule that still runs many update rounds in a few seconds.
TINY: dict[str, Any] = {
    "env": {},
    "train": {
        "episodes": 8,
        "seeds": [0, 1],
        "batch_size": 32,
        "warmup_steps": 64,
        "update_every": 10,
        "hidden": 16,
    },
    "configs": {
        "normal": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}},
        "pred": {"predator": {"algo": "maddpgx"}, "prey": {"algo": "maddpg"}},
        "pred_dropout_actor": {"predator": {"algo": "maddpgx", "dropout": "actor"}, "prey": {"algo": "maddpg"}},
        "prey_dropout_critic": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpgx", "dropout": "critic"}},
        "pred_online_all": {
            "predator": {"algo": "maddpgx", "approximator": {"update": "online", "track": "all"}},
            "prey": {"algo": "random"},
        },
    },
}


def tiny_raw(**train: Any) -> dict[str, Any]:
    raw = copy.deepcopy(TINY)
    raw["train"].update(train)
    return raw


def tiny_params(**train: Any) -> Params:
    return parse_params(tiny_raw(**train))


@pytest.fixture
def tiny() -> Params:
    return tiny_params()


ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
GIT = ["git", "-c", "user.email=t@localhost", "-c", "user.name=t"]
# The pipeline end-to-end tests' profile: all ten configurations, a few episodes each.
TINY_PIPELINE_TRAIN = {
    "episodes": 6, "seeds": [0, 1], "batch_size": 32, "warmup_steps": 64, "update_every": 10, "hidden": 16,
}  # fmt: skip


def sh(cmd: list[str], cwd: Path, timeout: int = 600) -> subprocess.CompletedProcess[str]:
    """Run a command with the venv's dvc first on PATH; fail the test with its output if it fails."""
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1"}
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc


def run_stage(stage: str, cwd: Path, *args: str, timeout: int = 300) -> subprocess.CompletedProcess[str]:
    """Run ``stages/<stage>.py`` as DVC would (its own process, in ``cwd``); never raises on failure."""
    cmd = [sys.executable, str(ROOT / "stages" / f"{stage}.py"), *args]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def edit_params(path: Path, edit: Callable[[Any], None]) -> None:
    yaml = YAML()
    data = yaml.load(path.read_text())
    edit(data)
    with path.open("w") as f:
        yaml.dump(data, f)


def pipeline_copy(dest: Path, params_file: Path) -> Path:
    sh(["bash", str(ROOT / "scripts/pipeline_copy.sh"), str(dest), str(params_file)], cwd=ROOT)
    return dest


@pytest.fixture(scope="session")
def tiny_params_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("params") / "params.tiny.yaml"
    path.write_text((ROOT / "params.smoke.yaml").read_text())
    edit_params(path, lambda d: d["train"].update(TINY_PIPELINE_TRAIN))
    return path


def make(target: str, cwd: Path, *args: str) -> str:
    """``make`` as a user runs it in a new shell: the venv not activated (the stages' ``python`` must
    still be the venv's), the test's own venv (-o keeps make from reinstalling it into the copy)."""
    venv = BIN.parent
    cmd = ["make", target, f"VENV={venv}", "-o", f"{venv}/.installed", *args]
    env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/local/bin:/usr/bin:/bin", "DVC_NO_ANALYTICS": "1"}
    proc = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=900, env=env)
    assert proc.returncode == 0, f"make {target} failed:\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


class SingleMachine(NamedTuple):
    repo: Path  # the tests of test_pipeline.py go on editing it
    metrics: str  # its reports/metrics.json as first written
    repro_output: str  # what `make repro` printed
    pristine: Path  # an untouched copy, taken right after `make repro`, for tests that build on it


@pytest.fixture(scope="session")
def single_machine(tiny_params_file, tmp_path_factory) -> SingleMachine:
    """The whole tiny pipeline (both grids) run once on one machine with `make repro`, as a user runs
    it; built once, because every end-to-end test needs a trained grid and each build takes minutes."""
    repo = pipeline_copy(tmp_path_factory.mktemp("single") / "repo", tiny_params_file)
    out = make("repro", repo)
    pristine = tmp_path_factory.mktemp("pristine") / "repo"
    shutil.copytree(repo, pristine, symlinks=True)
    return SingleMachine(repo, (repo / "reports/metrics.json").read_text(), out, pristine)
