"""Results that outlive a session: finished train@ stages kept in the repository's own DVC remote.

`make keep` pushes a finished stage's outputs and run-cache entry into data/store (a local DVC
remote, git-ignored); a clone that has the store restores them with `make repro` and trains nothing.
"""

from __future__ import annotations

import re
import shutil
import sys
from pathlib import Path

import yaml

from .conftest import GIT, ROOT, edit_params, pipeline_copy, sh

VENV = Path(sys.executable).parent.parent


def _make(target: str, cwd: Path, *args: str) -> str:
    # The test's own environment: -o keeps make from reinstalling it into the clone.
    return sh(["make", target, f"VENV={VENV}", "-o", f"{VENV}/.installed", *args], cwd=cwd, timeout=900).stdout


def _trained(out: str) -> list[str]:
    return re.findall(r"Running stage 'train@(\w+)'", out)


def test_a_fresh_clone_restores_kept_runs_and_retrains_only_what_changed(tmp_path, tiny_params_file):
    origin = pipeline_copy(tmp_path / "origin", tiny_params_file)
    configs = list(yaml.safe_load((origin / "params.yaml").read_text())["configs"])
    assert sorted(_trained(_make("repro", origin))) == sorted(configs)
    out = _make("keep", origin, f"CONFIGS={' '.join(configs)}")
    assert "kept" in out and any((origin / "data/store/runs").rglob("*"))
    sh(["git", "add", "reports"], cwd=origin)  # the reports, as the repository commits them
    sh([*GIT, "commit", "-qm", "the grid, kept"], cwd=origin)
    reports = {p.relative_to(origin): p.read_bytes() for p in (origin / "reports").rglob("*") if p.is_file()}
    assert Path("reports/metrics.json") in reports

    clone = tmp_path / "clone"
    sh(["git", "clone", "-q", str(origin), str(clone)], cwd=tmp_path)
    shutil.copytree(origin / "data/store", clone / "data/store")  # the store is this machine's, not git's
    for path in reports:  # rebuilt from the restored logs and models, not taken from git
        (clone / path).unlink()
    out = _make("repro", clone)
    assert _trained(out) == []
    assert {p: (clone / p).read_bytes() for p in reports} == reports
    assert "up to date" in sh(["dvc", "status"], cwd=clone).stdout

    # One configuration's params change: that one trains again, the rest is restored.
    edit_params(clone / "params.yaml", lambda d: d["configs"]["pred"]["predator"].update(approximator={"track": "all"}))
    assert _trained(_make("repro", clone)) == ["pred"]
    assert "up to date" in sh(["dvc", "status"], cwd=clone).stdout


def test_keep_refuses_a_stage_that_is_not_up_to_date(tmp_path, tiny_params_file):
    origin = pipeline_copy(tmp_path / "origin", tiny_params_file)
    proc = sh(["bash", "-c", "scripts/keep.sh normal; echo rc=$?"], cwd=origin)
    assert "rc=2" in proc.stdout and "train@normal is not up to date" in proc.stderr
    assert not (origin / "data/store").exists()
    proc = sh(["bash", "-c", "scripts/keep.sh nope; echo rc=$?"], cwd=origin)
    assert "rc=2" in proc.stdout and "'nope'" in proc.stderr and "Traceback" not in proc.stderr


def test_the_store_is_the_default_remote_and_stays_out_of_git():
    config = (ROOT / ".dvc/config").read_text()
    assert "remote = results" in config and "url = ../data/store" in config
    assert "/data/store/" in (ROOT / ".gitignore").read_text().splitlines()
