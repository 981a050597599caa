"""Each stage in dvc.yaml lists its script and exactly the library modules the script imports."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from sync_stage_deps import (  # noqa: E402
    imported_module_files,
    imported_module_files_at_run_time,
    stage_imports,
    stage_scripts,
)

STAGES = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]


@pytest.mark.parametrize("stage", sorted(STAGES))
def test_stage_deps_match_imports(stage):
    body = STAGES[stage].get("do", STAGES[stage])
    deps = [d if isinstance(d, str) else next(iter(d)) for d in body["deps"]]
    for script in stage_scripts(body):
        assert script in deps, f"{stage}: its script {script} is not in deps"
    listed = {d for d in deps if d.startswith("src/")}
    imported = set(stage_imports(body))
    hint = f"{stage} (run scripts/sync_stage_deps.py): missing {sorted(imported - listed)}"
    assert listed == imported, f"{hint}, extra {sorted(listed - imported)}"


@pytest.mark.parametrize("stage", ["train", "plots"])  # the most modules; another stage's set
def test_the_import_statements_name_what_importing_the_script_loads(stage):
    """The deps check reads import statements (no Python start-up per stage); a new process that imports
    the script loads the same maddpgx modules."""
    script = ROOT / "stages" / f"{stage}.py"
    assert imported_module_files(script) == imported_module_files_at_run_time(script)


def test_train_params_are_all_result_shaping_keys():
    """train@ tracks every train key except checkpoint_every (which does not change results)."""
    from maddpgx.config import TrainParams

    listed = {p for p in STAGES["train"]["do"]["params"] if p.startswith("train.")}
    assert listed == {f"train.{k}" for k in TrainParams.model_fields if k != "checkpoint_every"}


def test_make_repro_uses_the_cores_memory_allows():
    """Without JOBS, `make repro` runs one train@ stage per core, capped by memory at 4 GB a job."""
    import os
    import subprocess

    venv = Path(sys.executable).parent.parent
    dry = subprocess.run(["make", "-n", "repro", f"VENV={venv}"], cwd=ROOT, capture_output=True, text=True, check=True)
    memory_jobs = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // (4 * 2**30)
    jobs = max(1, min(os.cpu_count() or 1, memory_jobs))
    lines = dry.stdout.splitlines()
    assert f"scripts/train_jobs.sh {jobs}" in lines
    # then DVC itself runs the rest (make -n may add "Entering directory" lines when run under make)
    last_repro = max(i for i, line in enumerate(lines) if line.endswith("/bin/dvc repro"))
    assert lines.index(f"scripts/train_jobs.sh {jobs}") < last_repro
    one = subprocess.run(["make", "-n", "repro", f"VENV={venv}", "JOBS=1"], cwd=ROOT, capture_output=True, text=True)
    assert "scripts/train_jobs.sh 1" in one.stdout.splitlines()
    assert 'xargs -P "$jobs"' in (ROOT / "scripts/train_jobs.sh").read_text()


def test_the_wall_time_benchmark_knows_every_train_stage():
    """benchmarks/grid_wall_time.py groups each train stage by its name's prefix; a new kind of train stage
    it does not know stopped it with a KeyError (train_paper_extension@, #62's pilot)."""
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from grid_wall_time import GROUPS

    train_stages = {name for name in STAGES if name.startswith("train")}
    assert train_stages <= set(GROUPS), f"not in GROUPS: {sorted(train_stages - set(GROUPS))}"
