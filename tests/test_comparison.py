"""Both grids beside the paper (maddpgx.comparison), on hand-made numbers."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from maddpgx.comparison import claims_by_source, late_touches, runs_needed, supported


def test_runs_needed_is_where_the_t_interval_first_excludes_zero():
    d = np.array([3.0, -1.0, 4.0, 1.0, 5.0, -2.0, 6.0, 0.0])  # mean 2, sd 2.93
    n = runs_needed(d)
    m, s = d.mean(), d.std(ddof=1)
    assert stats.t.ppf(0.975, n - 1) * s / np.sqrt(n) < m <= stats.t.ppf(0.975, n - 2) * s / np.sqrt(n - 1)
    assert n == 11
    # Eight runs are enough when the observed interval already excludes zero.
    clear = np.array([10.0, 11.0, 9.0, 10.5, 9.5, 10.0, 11.0, 9.0])
    assert runs_needed(clear) == 2
    assert runs_needed(-d) == n  # the sign does not matter
    assert runs_needed(np.zeros(8)) is None and runs_needed(np.array([1.0, -1.0] * 4)) is None
    assert runs_needed(np.array([5.0])) is None
    assert runs_needed(np.full(8, 3.0)) == 2


def _table(pred: list[float], normal: list[float], prey: list[float]) -> pd.DataFrame:
    return pd.DataFrame(
        {"pred": pred, "normal": normal, "prey": prey}, index=pd.RangeIndex(1, len(pred) + 1, name="No.")
    )


def test_claims_by_source_scores_every_source_alike():
    # C1 on Table 1 only: pred vs normal (predator side: lower is better), prey vs normal (higher is better).
    paper = _table([10, 20, 30, 40], [50, 60, 70, 80], [90, 10, 95, 99])
    grid = _table([90, 80, 70, 60], [50, 60, 70, 80], [50, 60, 70, 80])
    rows = claims_by_source({"paper": {1: paper}, "maddpg": {1: grid}}, resamples=200, seed=0)
    c1 = rows[(rows.claim == "C1") & (rows.table == 1)]
    assert list(c1.source) == ["paper", "maddpg", "paper", "maddpg"]
    pred_paper = c1[(c1.comparison == "pred vs normal") & (c1.source == "paper")].iloc[0]
    assert pred_paper["mean"] == 40 and pred_paper.runs_needed == 2 and pred_paper.excludes_zero
    assert pred_paper.rule == "3 / 1 / 0" and pred_paper.verdict == "supports the claim"
    prey_grid = c1[(c1.comparison == "prey vs normal") & (c1.source == "maddpg")].iloc[0]
    assert prey_grid["mean"] == 0 and pd.isna(prey_grid.runs_needed) and not prey_grid.excludes_zero
    pred_grid = c1[(c1.comparison == "pred vs normal") & (c1.source == "maddpg")].iloc[0]
    assert pred_grid["mean"] == pytest.approx(-10) and pred_grid.p_better == pytest.approx(4.5 / 16)  # ties half
    summary = supported(rows)
    one = summary[(summary.claim == "C1") & (summary.source == "paper")].iloc[0]
    assert (one.tables, one.supports, one.comparisons, one.decided) == (1, 1, 2, 1)


def test_late_touches_reads_the_last_episodes_of_each_run():
    ep = pd.DataFrame({"seed": [0] * 4 + [1] * 4, "episode": [0, 1, 2, 3] * 2, "touches": [9, 9, 1, 3, 9, 9, 5, 7]})
    t = late_touches({"normal": ep}, last=2).iloc[0]
    assert (t.touches, t.lowest, t.highest) == (4.0, 2.0, 6.0)
