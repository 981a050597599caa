"""Both grids beside the paper (maddpgx.pages.grids), on hand-made numbers."""

from __future__ import annotations

import pandas as pd
import pytest

from maddpgx.pages.grids import claims_by_source, late_touches, runs_needed, supported


def test_runs_needed_shrinks_the_observed_interval_as_one_over_root_n():
    # mean 2 in [-1, 5] over 8 runs: at N runs the interval reaches 3 * sqrt(8 / N) below 2; N > 18.
    assert runs_needed(2.0, -1.0, 5.0, 8) == 19
    assert runs_needed(-2.0, -5.0, 1.0, 8) == 19  # a negative mean: the upper bound is on zero's side
    # An interval that already excludes zero needs at most the runs it has: 8 * (1.5 / 2)^2 = 4.5.
    assert runs_needed(2.0, 0.5, 3.5, 8) == 5
    assert runs_needed(2.0, 1.9, 2.1, 8) == 2  # at least two
    assert runs_needed(0.0, -1.0, 1.0, 8) is None  # a tie stays a tie
    assert runs_needed(2.0, float("nan"), float("nan"), 8) == 2  # every paired difference equal
    assert runs_needed(1.0, -1000.0, 1001.0, 8) is None  # beyond the cap
    assert runs_needed(2.0, -1.0, 5.0, 1) is None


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
    assert pred_paper["mean"] == 40 and pred_paper.runs_needed <= 4 and pred_paper.excludes_zero
    assert pred_paper.rule == "3 / 1 / 0" and pred_paper.verdict == "supports the claim"
    prey_grid = c1[(c1.comparison == "prey vs normal") & (c1.source == "maddpg")].iloc[0]
    assert prey_grid["mean"] == 0 and pd.isna(prey_grid.runs_needed) and not prey_grid.excludes_zero
    pred_grid = c1[(c1.comparison == "pred vs normal") & (c1.source == "maddpg")].iloc[0]
    assert pred_grid["mean"] == pytest.approx(-10) and pred_grid.p_better == pytest.approx(4.5 / 16)  # ties half
    summary = supported(rows)
    one = summary[(summary.claim == "C1") & (summary.source == "paper")].iloc[0]
    assert (one.tables, one.supports, one.comparisons, one.decided) == (1, 1, 2, 1)


def test_a_claim_whose_configurations_a_table_lacks_is_left_out():
    """C1 compares `prey` too: without it no row (it was a KeyError), and no claim at all still renders."""
    only_predators = _table([10, 20, 30, 40], [50, 60, 70, 80], [90, 10, 95, 99])[["pred", "normal"]]
    rows = claims_by_source({"paper": {1: only_predators}}, resamples=200, seed=0)
    assert rows.empty and "runs_needed" in rows.columns
    assert supported(rows).empty


def test_late_touches_reads_the_last_episodes_of_each_run():
    ep = pd.DataFrame({"seed": [0] * 4 + [1] * 4, "episode": [0, 1, 2, 3] * 2, "touches": [9, 9, 1, 3, 9, 9, 5, 7]})
    t = late_touches({"normal": ep}, last=2).iloc[0]
    assert (t.touches, t.lowest, t.highest) == (4.0, 2.0, 6.0)


def test_the_page_renders_every_section_for_two_grids():
    """On the committed grid's numbers, standing in for both grids (the layout, not the findings)."""
    from maddpgx.analysis import crossplay
    from maddpgx.analysis.metrics import read_counts
    from maddpgx.analysis.tables import our_table, paper_table, read_paper_tables
    from maddpgx.config import load_params
    from maddpgx.pages import reproduction
    from maddpgx.pages.grids import render_markdown
    from maddpgx.summary import read_episodes

    from .conftest import ROOT

    params = load_params(ROOT / "params.yaml")
    paper = read_paper_tables(ROOT / "data/paper/tables.csv")
    counts = read_counts(ROOT / "reports/counts.csv")
    episodes = {c: read_episodes(ROOT / "data/summary/episodes" / f"{c}.parquet") for c in params.configs}
    ours = {t.number: our_table(counts, t, params.train.seeds) for t in params.report.tables}
    tables = {"paper": {t.number: paper_table(paper, t) for t in params.report.tables}, "a": ours, "b": ours}
    claims = claims_by_source(tables, resamples=200, seed=0)
    modes = reproduction.mode_table(counts, paper, list(params.configs))
    collapse, touches = reproduction.collapse_table(episodes), late_touches(episodes)
    played = crossplay.read_results(ROOT / "reports/crossplay.csv")
    both = pd.concat([played.assign(predator_config=f"{pg}/" + played.predator_config,
                                    prey_config=f"{qg}/" + played.prey_config)
                      for pg in "ab" for qg in "ab"])  # fmt: skip
    blocks = crossplay.grid_blocks(both, resamples=200, rng_seed=0)
    page = render_markdown({"a": params, "b": params}, claims, {"a": modes, "b": modes},
                           {"a": collapse, "b": collapse}, {"a": touches, "b": touches}, 0.45, blocks,
                           "**Headline.** Written by hand.\n")  # fmt: skip
    # The hand-written findings come as they are, after the recipes and before the generated sections.
    assert "## Findings\n\n**Headline.** Written by hand.\n\n## The claims, per source" in page
    for heading in ("## The claims, per source", "## Every comparison", "## How many runs each comparison needs",
                    "## Per configuration: modes, collapse, touches", "## Cross-play across the grids"):  # fmt: skip
        assert heading in page
    # The same teams in either grid: 80 predator teams a block, no difference between the grids' predators.
    cross = [line for line in page.splitlines() if line.startswith("| `a` | `b` | 80 | ")]
    assert len(cross) == 1 and "| +0.00 (-0." in cross[0], cross
    rows = [line for line in page.splitlines() if line.startswith("| `normal` |")]
    assert len(rows) == 2 and rows[0].count("|") == 1 + 1 + 1 + 3 * 2  # config, paper modes, 3 cells per grid
    # The paper's modes, then per grid: modes, collapsed sides, touches against random play's.
    assert rows[0].startswith("| `normal` | 4 / 1 / 3 | 0 / 2 / 6 | 8 / 7 of 8 | 0.41 (0.24–0.80), ×0.9 random |")
    table_rows = [line for line in page.splitlines() if line.startswith("| 1 | pred vs normal |")]
    assert len(table_rows) == 2 and all(line.count("|") == 6 for line in table_rows)
