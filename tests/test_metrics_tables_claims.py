"""Counting, table layout and claim scoring, as pure functions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from maddpgx.analysis.claims import CLAIMS, Comparison, dominance, score, score_all, uncertainty, wins
from maddpgx.analysis.metrics import (
    counts_per_seed,
    escaped_per_seed,
    headline_metrics,
    mode_counts,
    outcome_shares,
    run_modes,
    tidy_counts,
    wilson_interval,
)
from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables
from maddpgx.config import load_params
from maddpgx.pages.claims import render_markdown as render_claims
from maddpgx.pages.outcomes import outcome_markdown
from maddpgx.pages.tables import render_markdown
from maddpgx.summary import episode_table, read_episodes

ROOT = Path(__file__).resolve().parents[1]
AGENTS = [("adversary_0", "predator"), ("adversary_1", "predator"), ("adversary_2", "predator"), ("agent_0", "prey")]


def _log(episodes: list[tuple[float, float]], seed: int = 0) -> pd.DataFrame:
    """The episode summary of a log whose episode k has prey reward episodes[k][0] and every
    predator episodes[k][1]."""
    rows = []
    for k, (prey, pred) in enumerate(episodes):
        for name, team in AGENTS:
            rows.append((seed, k, name, team, prey if team == "prey" else pred, 0, 1.0))
    columns = ["seed", "episode", "agent", "team", "reward", "touches", "policy_entropy"]
    return episode_table(pd.DataFrame(rows, columns=columns))


def test_counts():
    # prey > 0: episodes 0, 1, 3; prey > 3 * pred: episodes 0 (5 > -3), 2 (-1 > -6), 3 (0.5 > 0.3)
    log = _log([(5.0, -1.0), (2.0, 1.0), (-1.0, -2.0), (0.5, 0.1), (0.0, 0.0)])
    c = counts_per_seed(log)
    assert c.loc[0, "prey_above_zero"] == 3
    assert c.loc[0, "prey_above_predator_sum"] == 3
    assert c.loc[0].dtype.kind == "i"


def test_headline_metrics_layout():
    """What `dvc metrics show` lists per configuration: a few numbers, not one per seed (counts.csv has those)."""
    logs = {
        "a": pd.concat([_log([(1.0, -1.0)] * 3, seed=0), _log([(-1.0, 1.0)] * 3, seed=4),
                        _log([(1.0, 2.0)] * 3, seed=5)]),
        "b": _log([(-1.0, 1.0)] * 3, seed=0),
    }  # fmt: skip
    m = headline_metrics(tidy_counts(logs))
    assert m == {
        "a": {
            "runs": 3,
            "above_zero": {"median": 3.0, "mean": 2.0},
            "above_predators": {"median": 0.0, "mean": 1.0},
            "escaped_share": 0.667,
        },
        "b": {
            "runs": 1,
            "above_zero": {"median": 0.0, "mean": 0.0},
            "above_predators": {"median": 0.0, "mean": 0.0},
            "escaped_share": 0.0,
        },
    }
    assert list(m) == ["a", "b"]  # params.yaml's order


def test_modes_are_the_papers_count_cuts_at_any_run_length():
    # At 25,000 episodes: low below 100, high above 1,000; at 250, the same rates (below 1, above 10).
    assert run_modes([0, 99, 100, 436, 1000, 1001, 20_575]).tolist() == [
        "low",
        "low",
        "mid",
        "mid",
        "mid",
        "high",
        "high",
    ]
    assert run_modes([0, 1, 10, 11], episodes=250).tolist() == ["low", "mid", "mid", "high"]
    assert mode_counts([20, 21, 49, 70, 436, 1646, 2314, 20575]) == (4, 1, 3)  # the paper's `normal`


def test_outcome_mode_is_the_high_mode_of_the_run():
    # 100 episodes: high above 4 (4 %), whenever they came.
    early = _log([(1.0, 0.0)] * 80 + [(-1.0, 0.0)] * 20, seed=0)  # 80: high, early luck or not
    mid = _log([(-1.0, 0.0)] * 96 + [(1.0, 0.0)] * 4, seed=1)  # 4: between the modes
    never = _log([(-1.0, 0.0)] * 100, seed=2)
    escaped = escaped_per_seed(pd.concat([early, mid, never]))
    assert escaped.to_dict() == {0: 1, 1: 0, 2: 0}
    tidy = tidy_counts({"a": pd.concat([early, mid, never]), "b": early})
    shares = outcome_shares(tidy)
    assert shares[["config", "runs", "escaped"]].values.tolist() == [["a", 3, 1], ["b", 1, 1]]
    a = shares.iloc[0]
    assert a.low == pytest.approx(0.0615, abs=1e-3) and a.high == pytest.approx(0.7923, abs=1e-3)  # Wilson, 1 of 3
    assert "| `a` | 1 / 3 | 33% | 6%–79% |" in outcome_markdown(shares)


def test_wilson_interval_of_a_share_of_runs():
    """The pattern table's intervals: 4 of 8 is 22-78 %, 0 of 2 reaches 66 %, 8 of 8 starts at 68 %."""
    assert [round(100 * v) for v in wilson_interval(4, 8)] == [22, 78]
    assert [round(100 * v) for v in wilson_interval(0, 2)] == [0, 66]
    assert [round(100 * v) for v in wilson_interval(8, 8)] == [68, 100]
    for k, n in ((3, 2), (-1, 8), (0, 0)):
        with pytest.raises(ValueError, match="no share"):
            wilson_interval(k, n)


def test_outcome_rule_agrees_with_the_count_modes_on_every_committed_run():
    # Issue #20: the seven committed runs at 221-340 (prey collapsed beyond the edge) did not escape.
    params = load_params(ROOT / "params.yaml")
    escaped, mids = 0, []
    for name in params.configs:
        episodes = read_episodes(ROOT / "data/summary/episodes" / f"{name}.parquet")
        counts = counts_per_seed(episodes)["prey_above_zero"]
        modes = run_modes(counts.to_numpy())
        assert escaped_per_seed(episodes).tolist() == (modes == "high").astype(int).tolist()
        escaped += int((modes == "high").sum())
        mids += counts[modes == "mid"].tolist()
    assert escaped == 73 and len(mids) == 7 and 221 <= min(mids) and max(mids) <= 340


@pytest.fixture(scope="module")
def paper_tables():
    params = load_params(ROOT / "params.yaml")
    paper = read_paper_tables(ROOT / "data/paper/tables.csv")
    return {t.number: paper_table(paper, t) for t in params.report.tables}, params


def test_paper_table_layout(paper_tables):
    tables, _ = paper_tables
    t1 = tables[1]
    assert list(t1.columns) == ["pred_dropout_actor", "pred", "normal", "prey", "prey_dropout_actor"]
    assert list(t1.index) == list(range(1, 9))
    assert t1.loc[3, "pred"] == 21685
    assert len(tables[5]) == 3 and np.isnan(tables[5].loc[3, "pred_online_all"])


def test_our_table_rows_follow_seed_order(paper_tables):
    _, params = paper_tables
    spec = params.report.tables[0]
    tidy = pd.DataFrame(
        [
            (c, s, m, s * 10 + k)
            for k, c in enumerate(spec.columns)
            for s in (7, 3)
            for m in ("prey_above_zero", "prey_above_predator_sum")
        ],
        columns=["config", "seed", "metric", "value"],
    )
    ours = our_table(tidy, spec, seeds=[7, 3])
    assert list(ours.index) == [1, 2] and list(ours.columns) == spec.columns
    assert ours.loc[1, "pred"] == 71 and ours.loc[2, "pred"] == 31
    md = render_markdown(ours, paper_table(read_paper_tables(ROOT / "data/paper/tables.csv"), spec), spec, [7, 3])
    assert "| 1 | 70 (31) | 71 (43) |" in md  # ours (paper)
    assert "| 8 | (28) |" in md  # rows the paper has and we do not


def test_claim_scorer_reproduces_the_paper(paper_tables):
    tables, _ = paper_tables
    claims = {c.key: c for c in CLAIMS}
    assert dominance(tables[1], claims["C1"].comparisons) == (3, 4, 1)
    assert score(claims["C2"], tables[1]) == "14/16"
    assert score(claims["C2"], tables[2]) == "12/16"  # the paper says 13/16
    assert score(claims["C3"], tables[3]) == "7/16"
    assert score(claims["C4"], tables[5]) == "4/6"
    assert wins(tables[5], claims["C5"].comparisons) == (0, 2)  # row 3 is blank


def test_tie_counts_as_a_win():
    t = pd.DataFrame({"a": [5.0, 5.0], "b": [5.0, 4.0]})
    assert wins(t, (Comparison("predator", "a", "b"),)) == (1, 2)
    assert wins(t, (Comparison("prey", "a", "b"),)) == (2, 2)


def test_uncertainty():
    t = pd.DataFrame({"treated": [1.0, 2.0, 3.0, 4.0], "baseline": [11.0, 12.0, 13.0, 14.0]})
    u = uncertainty(t, Comparison("predator", "treated", "baseline"), 2000, 0)
    assert u.mean == 10.0 and u.low == u.high == 10.0 and u.p_improve == 1.0
    u = uncertainty(t, Comparison("prey", "treated", "baseline"), 2000, 0)
    assert u.mean == -10.0 and u.p_improve == 0.0
    noisy = pd.DataFrame({"treated": [1.0, 9.0, 3.0, 7.0, 2.0], "baseline": [4.0, 4.0, 4.0, 4.0, 4.0]})
    u = uncertainty(noisy, Comparison("prey", "treated", "baseline"), 5000, 0)
    assert u.low < u.mean < u.high and u.low < 0 < u.high
    assert u.p_improve == pytest.approx(2 / 5)


def test_claims_need_every_configuration_they_compare(paper_tables):
    """A params.yaml with fewer configurations (the mini profile, a study of a few) scores the claims its
    tables hold and names the rest, where a missing column was a KeyError's traceback."""
    paper, _ = paper_tables
    ours = {n: t[["pred_online_all", "pred_online"]] for n, t in paper.items() if n in (5, 6)}
    rows = score_all(paper, ours, resamples=200, seed=0)
    assert {(r["claim"], r["table"]) for r in rows} == {("C5", 5), ("C5", 6)}
    md = render_claims(rows)
    assert "*Not scored: C1, C2, C3, C4 (no table holds every configuration they compare).*" in md
    assert "## C5." in md and "## C1." not in md
    assert "Not scored" not in render_claims(score_all(paper, paper, resamples=200, seed=0))
