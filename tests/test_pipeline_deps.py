"""Each stage in dvc.yaml lists its script and exactly the library modules the script imports."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
STAGES = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]


def _imported_modules(script: str) -> set[str]:
    code = (
        "import importlib.util, sys\n"
        f"spec = importlib.util.spec_from_file_location('stage', {script!r})\n"
        "spec.loader.exec_module(importlib.util.module_from_spec(spec))\n"
        "print('\\n'.join(sorted(m for m in sys.modules if m == 'maddpgx' or m.startswith('maddpgx.'))))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=120)
    return set(out.stdout.split())


def _module_path(name: str) -> str:
    return "src/maddpgx/__init__.py" if name == "maddpgx" else f"src/{name.replace('.', '/')}.py"


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_stage_deps_match_imports(stage):
    body = STAGES[stage].get("do", STAGES[stage])
    deps = [d if isinstance(d, str) else next(iter(d)) for d in body["deps"]]
    script = body["cmd"].split()[1]
    assert script in deps, f"{stage}: its script {script} is not in deps"
    listed = {d for d in deps if d.startswith("src/")}
    imported = {_module_path(m) for m in _imported_modules(str(ROOT / script))}
    assert listed == imported, f"{stage}: missing {sorted(imported - listed)}, extra {sorted(listed - imported)}"


def test_train_params_are_all_result_shaping_keys():
    """train@ tracks every train key except checkpoint_every (which does not change results)."""
    from maddpgx.config import TrainParams

    listed = {p for p in STAGES["train"]["do"]["params"] if p.startswith("train.")}
    assert listed == {f"train.{k}" for k in TrainParams.model_fields if k != "checkpoint_every"}
