"""Results that outlive a machine (docs/durable-results.md).

git keeps each configuration's summary (data/summary) and the reports; the logs and models live in
the DVC cache and data/store, the repository's own DVC remote (git-ignored), which `make keep`
fills. A clone with the store restores them and trains nothing; a clone without it trains nothing
either and rebuilds the reports from git alone; editing one configuration retrains that one.
On the mini profile (tests/conftest.py): two configurations show each of these as ten would.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
import yaml

from .conftest import GIT, ROOT, built_once, copy_repo, edit_params, make, pipeline_copy, sh, stages_run


def _trained(out: str) -> list[str]:
    """The train stages that ran, of both grids (train@<config>, train_maddpg@<config>), sorted."""
    return sorted(re.findall(r"Running stage '(train(?:_\w+)?@\w+)'", out))


@pytest.fixture(scope="module")
def origin(tmp_path_factory, mini_pipeline) -> tuple[Path, dict[Path, bytes]]:
    """A repository whose whole grid was trained (`make repro`), kept in data/store and committed as
    the project commits it: dvc.lock, data/summary and reports; with the committed reports' bytes.
    Built once for the run (tests clone it)."""

    def build(folder: Path) -> None:
        origin = copy_repo(mini_pipeline.pristine, folder / "origin")
        configs = list(yaml.safe_load((origin / "params.yaml").read_text())["configs"])
        trained = _trained(mini_pipeline.repro_output)
        assert trained == sorted(f"train{g}@{c}" for g in ("", "_maddpg") for c in configs)
        out = make("keep", origin, f"CONFIGS={' '.join(configs)}")
        assert "kept" in out and any((origin / "data/store/runs").rglob("*"))
        sh(["git", "add", "data/summary", "data/maddpg/summary", "reports"], cwd=origin)
        sh([*GIT, "commit", "-qm", "the grid, kept"], cwd=origin)
        assert not sh(["git", "status", "--porcelain"], cwd=origin).stdout.strip()

    origin = built_once(tmp_path_factory, "durable_origin", build) / "origin"
    reports = {p.relative_to(origin): p.read_bytes() for p in (origin / "reports").rglob("*") if p.is_file()}
    assert Path("reports/metrics.json") in reports
    return origin, reports


def _clone(origin: Path, dest: Path) -> Path:
    sh(["git", "clone", "-q", str(origin), str(dest)], cwd=dest.parent)
    return dest


def test_a_clone_with_the_store_restores_the_runs_and_trains_nothing(origin, tmp_path):
    origin, reports = origin
    clone = _clone(origin, tmp_path / "clone")
    shutil.copytree(origin / "data/store", clone / "data/store")  # the store is this machine's, not git's
    out = make("repro", clone)
    assert _trained(out) == [] and not stages_run(out)  # restored: every stage after it is up to date too
    assert {p: (clone / p).read_bytes() for p in reports} == reports
    assert (clone / "data/runs/normal.parquet").is_file() and (clone / "data/maddpg/models/pred.pt").is_file()
    assert "up to date" in sh(["dvc", "status"], cwd=clone).stdout


def test_a_clone_without_the_store_rebuilds_the_reports_from_git_alone(origin, tmp_path):
    origin, reports = origin
    clone = _clone(origin, tmp_path / "clone")
    shutil.rmtree(clone / "reports")  # rebuilt, not taken from git
    assert _trained(make("repro", clone)) == []
    assert {p: (clone / p).read_bytes() for p in reports} == reports
    assert not any((clone / "data/runs").glob("*.parquet"))
    status = sh(["dvc", "status"], cwd=clone).stdout  # what docs/durable-results.md says to expect
    assert "not in cache:       data/runs/normal.parquet" in status and "summary@normal" in status


def test_editing_one_configuration_in_a_clone_without_the_store_retrains_it_alone(origin, tmp_path):
    """That configuration trains again (both grids), its summary and the reports follow, the others'
    missing logs stay missing, and `dvc params diff` / `dvc metrics diff` (what CI writes into its
    job summary) name that configuration only."""
    origin, _ = origin
    clone = _clone(origin, tmp_path / "clone")
    # An edit that changes the counts at the mini profile's 4 episodes (a smaller one may not; then
    # tables and claims rightly would not rerun, and the diffs below would check nothing).
    edit_params(clone / "params.yaml", lambda d: d["configs"]["pred"]["prey"].update(algo="random"))
    downstream = {"summary@pred", "counts", "tables", "claims", "plots", "crossplay", "report", "reproduction",
                  "crossplay_grids", "grid_params", "summary_maddpg@pred", "counts_maddpg", "grids", "approximator",
                  "extra_params", "extra_runs"}  # fmt: skip
    dry = stages_run(sh(["dvc", "repro", "--dry", "--allow-missing"], cwd=clone).stdout)
    # --dry cannot know that counts.csv will change, so it may leave out tables and claims, nor see
    # through grid_params to the maddpg grid's stage: that one shows in what ran.
    assert {s for s in dry if s.startswith("train")} == {"train@pred"} and dry - {"train@pred"} <= downstream
    assert {"counts", "grid_params"} <= dry
    counts_before = (clone / "reports/counts.csv").read_bytes()
    out = make("repro", clone)
    assert _trained(out) == ["train@pred", "train_maddpg@pred"]
    assert not (clone / "data/runs/normal.parquet").exists()  # the others are not restored nor retrained
    assert stages_run(out) == {"train@pred", "train_maddpg@pred"} | downstream
    assert (clone / "reports/counts.csv").read_bytes() != counts_before, "the edit should change the counts"
    changed = sh(["git", "status", "--porcelain"], cwd=clone).stdout
    assert "data/summary/episodes/pred.parquet" in changed and "data/summary/episodes/normal" not in changed
    assert "reports/counts.csv" in changed and "reports/tables/table1.csv" in changed
    assert "reports/metrics.json" in changed

    params_diff = sh(["dvc", "params", "diff", "--md"], cwd=clone).stdout
    assert "configs.pred.prey.algo" in params_diff
    diff = sh(["dvc", "metrics", "diff", "--md"], cwd=clone).stdout
    changed_metrics = [line for line in diff.splitlines() if line.startswith("| reports/")]
    assert changed_metrics and all("| pred." in line for line in changed_metrics), diff


def test_keep_refuses_a_stage_that_is_not_up_to_date(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    proc = sh(["bash", "-c", "scripts/keep.sh normal; echo rc=$?"], cwd=origin)
    assert "rc=2" in proc.stdout and proc.stderr.strip() == (
        "error: train@normal, train_maddpg@normal are not up to date (train first: dvc repro -s train@normal); "
        "nothing kept"
    )
    assert not (origin / "data/store").exists()
    proc = sh(["bash", "-c", "scripts/keep.sh nope; echo rc=$?"], cwd=origin)
    assert "rc=2" in proc.stdout and "'nope'" in proc.stderr and "Traceback" not in proc.stderr


def test_the_store_is_the_default_remote_and_stays_out_of_git():
    config = (ROOT / ".dvc/config").read_text()
    assert "remote = results" in config and "url = ../data/store" in config
    assert "/data/store/" in (ROOT / ".gitignore").read_text().splitlines()
