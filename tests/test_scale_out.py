"""Training the grid on several machines through a DVC remote and the run cache.

Three clones of one repository stand in for machines, a local folder for the remote: clone A
trains half the configurations, clone B the other half, at the same time; clone C assembles the
report with `dvc repro --pull` and trains nothing, and its metrics equal one machine's. On the mini
profile (tests/conftest.py): one configuration a worker, of both grids.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import yaml

from .conftest import BIN, GIT, pipeline_copy, sh


def _origin(tmp_path: Path, params_file: Path) -> tuple[Path, Path]:
    origin = pipeline_copy(tmp_path / "origin", params_file)
    remote = tmp_path / "remote"
    sh(["dvc", "remote", "add", "-d", "shared", str(remote)], cwd=origin)
    sh([*GIT, "commit", "-qam", "a shared remote"], cwd=origin)
    return origin, remote


def _clone(origin: Path, dest: Path) -> Path:
    sh(["git", "clone", "-q", str(origin), str(dest)], cwd=origin.parent)
    return dest


def _worker(clone: Path, configs: list[str]) -> subprocess.Popen[str]:
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1"}
    return subprocess.Popen(
        ["bash", "scripts/worker.sh", *configs], cwd=clone, env=env,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip


def _assert_remote_consistent(remote: Path) -> None:
    """Every object's bytes hash to its name, no temporary files, no run entry without its outputs."""
    objects = remote / "files" / "md5"
    for path in objects.rglob("*"):
        if path.is_file():
            name = path.parent.name + path.name
            assert len(name) == 32, f"stray file in the remote: {path}"
            assert hashlib.md5(path.read_bytes()).hexdigest() == name, f"corrupt object {path}"
    for entry in (remote / "runs").rglob("*") if (remote / "runs").exists() else []:
        if entry.is_file():
            for out in yaml.safe_load(entry.read_text()).get("outs", []):
                md5 = out["md5"]
                assert (objects / md5[:2] / md5[2:]).is_file(), f"run entry {entry} points at missing {out['path']}"


def test_two_workers_and_an_assembler(tmp_path, mini_params_file, mini_pipeline):
    origin, remote = _origin(tmp_path, mini_params_file)
    configs = list(yaml.safe_load((origin / "params.yaml").read_text())["configs"])
    half = len(configs) // 2
    a, b = (
        _worker(_clone(origin, tmp_path / "A"), configs[:half]),
        _worker(_clone(origin, tmp_path / "B"), configs[half:]),
    )
    for proc in (a, b):  # both push into the same remote at once
        out, _ = proc.communicate(timeout=900)
        assert proc.returncode == 0, out
    _assert_remote_consistent(remote)

    c = _clone(origin, tmp_path / "C")
    out = sh(["dvc", "repro", "--pull"], cwd=c, timeout=900).stdout
    assert "Running stage 'train" not in out  # of neither grid
    assert out.count("is cached - skipping run") == 2 * len(configs)  # train@ and train_maddpg@ of each
    assert (c / "reports/metrics.json").read_text() == mini_pipeline.metrics
    assert (c / "reports/README.md").is_file()


def test_worker_killed_mid_push_leaves_the_remote_consistent(tmp_path, mini_params_file):
    """Kill the worker's push (outputs, then run-cache entries) at spread-out moments, each time
    into an empty remote: whatever it left must be whole objects and entries with their outputs."""
    origin, remote = _origin(tmp_path, mini_params_file)
    clone = _clone(origin, tmp_path / "A")
    stages = ["train@normal", "train@pred"]
    sh(["dvc", "repro", "-s", *stages], cwd=clone)  # as a worker's: a run cache of these stages only
    env = {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1"}
    push = f"dvc push {' '.join(stages)} && dvc push --run-cache {' '.join(stages)}"  # as scripts/worker.sh
    left_something = False
    for delay in (0.8, 1.2, 1.6, 2.0, 2.4, 2.8, 3.2):
        shutil.rmtree(remote, ignore_errors=True)
        proc = subprocess.Popen(["bash", "-c", push], cwd=clone, env=env, start_new_session=True,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
        time.sleep(delay)
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        left_something |= remote.exists() and any(remote.rglob("*"))
        _assert_remote_consistent(remote)
    assert left_something
    sh(["bash", "-c", push], cwd=clone)  # pushed again, it completes
    _assert_remote_consistent(remote)
    assert any((remote / "runs").rglob("*"))


def test_worker_rejects_unknown_configs(tmp_path, mini_params_file):
    origin, _ = _origin(tmp_path, mini_params_file)
    proc = _worker(origin, ["normal", "nope"])
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 2 and "'nope'" in out and "Traceback" not in out
