"""Results that outlive a machine (README, "Results that outlive a machine").

git keeps each configuration's summary (data/summary) and the reports; the logs and models live in
the DVC cache and data/store, the repository's own DVC remote (git-ignored), which `make keep`
fills. A clone with the store restores them and trains nothing; a clone without it trains nothing
either and rebuilds the reports from git alone; editing one configuration retrains that one.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from .conftest import GIT, ROOT, edit_params, make, pipeline_copy, sh


def _trained(out: str) -> list[str]:
    """The train stages that ran, of both grids (train@<config>, train_maddpg@<config>), sorted."""
    return sorted(re.findall(r"Running stage '(train(?:_\w+)?@\w+)'", out))


@pytest.fixture(scope="module")
def origin(tmp_path_factory, single_machine) -> tuple[Path, dict[Path, bytes]]:
    """A repository whose whole grid was trained (`make repro`), kept in data/store and committed as
    the project commits it: dvc.lock, data/summary and reports; with the committed reports' bytes."""
    origin = tmp_path_factory.mktemp("durable") / "origin"
    shutil.copytree(single_machine.pristine, origin, symlinks=True)
    configs = list(yaml.safe_load((origin / "params.yaml").read_text())["configs"])
    assert _trained(single_machine.repro_output) == sorted(f"train{g}@{c}" for g in ("", "_maddpg") for c in configs)
    out = make("keep", origin, f"CONFIGS={' '.join(configs)}")
    assert "kept" in out and any((origin / "data/store/runs").rglob("*"))
    sh(["git", "add", "data/summary", "data/maddpg/summary", "reports"], cwd=origin)
    sh([*GIT, "commit", "-qm", "the grid, kept"], cwd=origin)
    assert not sh(["git", "status", "--porcelain"], cwd=origin).stdout.strip()
    reports = {p.relative_to(origin): p.read_bytes() for p in (origin / "reports").rglob("*") if p.is_file()}
    assert Path("reports/metrics.json") in reports
    return origin, reports


def _clone(origin: Path, dest: Path) -> Path:
    sh(["git", "clone", "-q", str(origin), str(dest)], cwd=dest.parent)
    shutil.rmtree(dest / "reports")  # rebuilt, not taken from git
    return dest


def test_a_clone_with_the_store_restores_the_runs_and_trains_nothing(origin, tmp_path):
    origin, reports = origin
    clone = _clone(origin, tmp_path / "clone")
    shutil.copytree(origin / "data/store", clone / "data/store")  # the store is this machine's, not git's
    assert _trained(make("repro", clone)) == []
    assert {p: (clone / p).read_bytes() for p in reports} == reports
    assert (clone / "data/runs/normal.parquet").is_file()
    assert "up to date" in sh(["dvc", "status"], cwd=clone).stdout


def test_a_clone_without_the_store_rebuilds_the_reports_from_git_alone(origin, tmp_path):
    origin, reports = origin
    clone = _clone(origin, tmp_path / "clone")
    assert _trained(make("repro", clone)) == []
    assert {p: (clone / p).read_bytes() for p in reports} == reports
    assert not any((clone / "data/runs").glob("*.parquet"))
    status = sh(["dvc", "status"], cwd=clone).stdout  # what the README says to expect
    assert "not in cache:       data/runs/normal.parquet" in status and "summary@normal" in status

    # One configuration's params change: that one trains again, its summary and the reports follow.
    edit_params(clone / "params.yaml", lambda d: d["configs"]["pred"]["predator"].update(approximator={"track": "all"}))
    out = make("repro", clone)
    assert _trained(out) == ["train@pred", "train_maddpg@pred"] and "Running stage 'summary@pred'" in out
    assert len(re.findall(r"Running stage 'summary@", out)) == 1
    changed = sh(["git", "status", "--porcelain"], cwd=clone).stdout
    assert "data/summary/episodes/pred.parquet" in changed and "data/summary/episodes/normal" not in changed
    assert "reports/counts.csv" in changed and "reports/tables/table1.csv" in changed
    assert "reports/claims.json" in changed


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
