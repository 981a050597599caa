"""Bad inputs to the downstream stages: a one-line message naming the file, exit 2, nothing written."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pandas as pd
import pytest
import torch
import yaml

from maddpgx.analysis.metrics import tidy_counts
from maddpgx.logs import SCHEMA, write_log
from maddpgx.summary import episode_table, write_episodes

from .conftest import edit_params, run_stage, tiny_raw

ROOT = Path(__file__).resolve().parents[1]
AGENTS = [("adversary_0", "predator"), ("adversary_1", "predator"), ("adversary_2", "predator"), ("agent_0", "prey")]


def _fake_log(seeds=(0, 1), episodes=5) -> pd.DataFrame:
    rows = [
        (s, e, a, t, float(e - 2) if t == "prey" else -1.0, 0, 1.0)
        for s in seeds
        for e in range(episodes)
        for a, t in AGENTS
    ]
    return pd.DataFrame(rows, columns=SCHEMA.names)


@pytest.fixture
def workdir(tmp_path) -> Path:
    raw = tiny_raw()
    raw["report"] = yaml.safe_load((ROOT / "params.yaml").read_text())["report"]
    raw["report"]["paper_tables"] = str(ROOT / "data/paper/tables.csv")
    raw["configs"] = yaml.safe_load((ROOT / "params.yaml").read_text())["configs"]
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    for name in raw["configs"]:
        write_episodes(episode_table(_fake_log()), tmp_path / "data/summary/episodes" / f"{name}.parquet")
    return tmp_path


def _stage(name: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return run_stage(name, cwd)


def _assert_user_error(proc: subprocess.CompletedProcess[str], *needles: str) -> None:
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), proc.stderr
    for needle in needles:
        assert needle in lines[0]


def test_counts_succeeds_on_good_summaries(workdir):
    proc = _stage("counts", workdir)
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in (workdir / "reports/metrics").iterdir()) == sorted(
        f"{name}.json" for name in yaml.safe_load((workdir / "params.yaml").read_text())["configs"]
    )


def test_a_downstream_stage_with_a_foreign_policies_file(workdir):
    """Policies are read as data only (torch.load weights_only): a file of another shape is one line."""
    edit_params(workdir / "params.yaml", lambda d: d.update(crossplay={"episodes": 2, "seed": 1000}))
    (workdir / "data/summary/policies").mkdir(parents=True)
    torch.save({"actor": {}}, workdir / "data/summary/policies/pred.pt")
    for name in yaml.safe_load((workdir / "params.yaml").read_text())["configs"]:
        if name != "pred":
            torch.save({"seeds": [0, 1], "agents": {}}, workdir / f"data/summary/policies/{name}.pt")
    _assert_user_error(_stage("crossplay", workdir), "data/summary/policies/pred.pt", "not a models file")
    assert not (workdir / "reports").exists()


def test_counts_with_a_missing_or_foreign_summary(workdir):
    (workdir / "data/summary/episodes/prey_online.parquet").unlink()
    _assert_user_error(_stage("counts", workdir), "data/summary/episodes/prey_online.parquet", "not found")
    write_log(_fake_log(), workdir / "data/summary/episodes/prey_online.parquet")  # a raw log is not a summary
    _assert_user_error(_stage("counts", workdir), "prey_online.parquet", "wrong schema for the episode summary")
    assert not (workdir / "reports").exists()


def test_failed_counts_keeps_previous_outputs(workdir):
    assert _stage("counts", workdir).returncode == 0
    before = (workdir / "reports/metrics/pred.json").read_bytes()
    (workdir / "data/summary/episodes/pred.parquet").write_bytes(b"PAR1 truncated")
    _assert_user_error(_stage("counts", workdir), "data/summary/episodes/pred.parquet", "Parquet")
    assert (workdir / "reports/metrics/pred.json").read_bytes() == before


def test_tables_and_claims_without_counts(workdir):
    for stage in ("tables", "claims"):
        _assert_user_error(_stage(stage, workdir), "reports/counts.csv", "not found")
    assert not (workdir / "reports").exists()


def test_tables_with_a_broken_counts_file(workdir):
    (workdir / "reports").mkdir()
    (workdir / "reports/counts.csv").write_text("config,seed\nx,1\n")
    _assert_user_error(_stage("tables", workdir), "reports/counts.csv", "expected")
    assert not (workdir / "reports/tables").exists()


def test_tables_with_counts_lacking_a_config(workdir):
    episodes = {"normal": episode_table(_fake_log())}
    (workdir / "reports").mkdir()
    tidy_counts(episodes).to_csv(workdir / "reports/counts.csv", index=False)
    _assert_user_error(_stage("tables", workdir), "table 1", "pred_dropout_actor")
    assert not (workdir / "reports/tables").exists()


def test_plots_with_a_missing_model(workdir):
    assert _stage("counts", workdir).returncode == 0
    _assert_user_error(_stage("plots", workdir), "data/summary/policies/", "not found")
    assert not (workdir / "reports/figures").exists()


def test_report_without_upstream(workdir):
    _assert_user_error(_stage("report", workdir), "reports/tables/table1.md", "missing")


def test_broken_paper_tables(workdir):
    assert _stage("counts", workdir).returncode == 0
    raw = yaml.safe_load((workdir / "params.yaml").read_text())
    raw["report"]["paper_tables"] = "paper.csv"
    (workdir / "params.yaml").write_text(yaml.safe_dump(raw))
    (workdir / "paper.csv").write_bytes(b"\xff\xfe\x00garbage")
    _assert_user_error(_stage("tables", workdir), "paper.csv")
    (workdir / "paper.csv").unlink()
    _assert_user_error(_stage("claims", workdir), "paper.csv", "not found")
    assert not (workdir / "reports/tables").exists() and not (workdir / "reports/claims.md").exists()
