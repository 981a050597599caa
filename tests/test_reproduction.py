"""reports/REPRODUCTION.md's parts: modes beside the paper's, collapsed sides, the claims in brief."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from maddpgx.analysis.tables import read_paper_tables
from maddpgx.pages.reproduction import claims_summary, collapse_table, final_entropy, mode_table, paper_runs

from .conftest import ROOT, run_stage

PAPER = read_paper_tables(ROOT / "data/paper/tables.csv")


def _episodes(seed_entropy: dict[int, tuple[float, float]], n: int = 1000) -> pd.DataFrame:
    """Per seed: entropy 1.6 for the first half of the run, then the given (predator, prey) pair."""
    rows = []
    for seed, (pred, prey) in seed_entropy.items():
        for e in range(n):
            late = e >= n // 2
            rows.append((seed, e, pred if late else 1.6, prey if late else 1.6))
    return pd.DataFrame(rows, columns=["seed", "episode", "predator_entropy", "prey_entropy"])


def test_collapse_reads_the_last_500_episodes_of_each_side():
    ep = _episodes({0: (0.01, 0.5), 1: (0.05, 0.02), 2: (1.2, 1.0)})
    final = final_entropy(ep)
    assert np.allclose(final.loc[1].tolist(), [0.05, 0.02])
    row = collapse_table({"x": ep}).iloc[0]
    assert (row.runs, row.predator_collapsed, row.prey_collapsed, row.both_collapsed) == (3, 2, 1, 1)
    assert np.isclose(row.predator_entropy, (0.01 + 0.05 + 1.2) / 3)


def test_the_papers_runs_come_from_the_first_table_that_prints_them():
    assert paper_runs(PAPER, "normal", "prey_above_zero") == [20, 21, 49, 70, 436, 1646, 2314, 20575]
    # `pred` is in Tables 1, 3 and 5; Table 5 misprints it, Table 1 is the one read.
    table1 = PAPER[(PAPER.table == 1) & (PAPER.column == "pred")]["value"]
    assert paper_runs(PAPER, "pred", "prey_above_zero") == sorted(table1.astype(int))
    assert paper_runs(PAPER, "nope", "prey_above_zero") == []


def test_mode_table_counts_low_mid_and_high_runs_on_both_sides():
    values = [5, 99, 100, 1000, 1001, 20000]
    counts = pd.DataFrame({"config": "normal", "seed": range(6), "metric": "prey_above_zero", "value": values})
    row = mode_table(counts, PAPER, ["normal"]).iloc[0]
    assert (row.ours_low, row.ours_mid, row.ours_high) == (2, 2, 2)
    assert (row.paper_runs, row.paper_low, row.paper_mid, row.paper_high) == (8, 4, 1, 3)
    assert row.ours_counts == values


def test_claims_summary_counts_supporting_tables():
    claims = [
        {"claim": "C1", "table": 1, "paper_verdict": "supports the claim", "ours_verdict": "contradicts the claim"},
        {"claim": "C1", "table": 2, "paper_verdict": "supports the claim", "ours_verdict": "supports the claim"},
        {"claim": "C2", "table": 3, "paper_verdict": "contradicts the claim", "ours_verdict": "no data"},
    ]
    summary = claims_summary(claims)
    assert summary.values.tolist() == [["C1", "1, 2", 2, 1, 2], ["C2", "3", 0, 0, 1]]


def test_the_stage_names_a_missing_or_broken_input(tmp_path: Path):
    raw = yaml.safe_load((ROOT / "params.smoke.yaml").read_text())
    raw["report"]["paper_tables"] = str(ROOT / "data/paper/tables.csv")
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    proc = run_stage("reproduction", tmp_path)
    assert proc.returncode == 2 and "reports/counts.csv" in proc.stderr and "Traceback" not in proc.stderr
    (tmp_path / "reports").mkdir()
    counts = pd.DataFrame({"config": "normal", "seed": [0], "metric": "prey_above_zero", "value": [3]})
    counts.to_csv(tmp_path / "reports/counts.csv", index=False)
    (tmp_path / "reports/claims.json").write_text("[{")
    proc = run_stage("reproduction", tmp_path)
    assert proc.returncode == 2 and "claims.json: not valid JSON" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "reports/REPRODUCTION.md").exists()
