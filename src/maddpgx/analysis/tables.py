"""The paper's six tables, laid out from params (``report.tables``), ours beside the paper's.

Rows are seeds in ``train.seeds`` order ("No. 1..S"); the same seed number shares
its env reset sequence across configurations, so a row is a paired comparison.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from maddpgx.analysis.metrics import read_checked_csv
from maddpgx.config import TableSpec
from maddpgx.errors import LogError

CAPTIONS = {
    "prey_above_zero": "Episodes (of each run) in which the prey's reward was above zero.",
    "prey_above_predator_sum": "Episodes (of each run) in which the prey's reward was above the predators' sum.",
}
PAPER_COLUMNS = ["table", "metric", "row", "column", "value"]


def read_paper_tables(path: str | Path) -> pd.DataFrame:
    """The transcribed paper tables (data/paper/tables.csv), checked."""
    return read_checked_csv(path, PAPER_COLUMNS, "the paper's tables file")


def paper_table(paper: pd.DataFrame, spec: TableSpec) -> pd.DataFrame:
    """The paper's printed table ``spec.number``: index No. (1-based), columns as the spec; NaN = blank."""
    t = paper[paper.table == spec.number]
    wide = t.pivot(index="row", columns="column", values="value")
    wide = wide.reindex(columns=spec.columns)
    wide.index.name = "No."
    return wide


def our_table(tidy: pd.DataFrame, spec: TableSpec, seeds: Sequence[int]) -> pd.DataFrame:
    """Our counts for table ``spec``: index No. 1..S (seed order), columns the spec's configs."""
    t = tidy[tidy.metric == spec.metric]
    wide = t.pivot(index="seed", columns="config", values="value")
    missing = [c for c in spec.columns if c not in wide.columns]
    if missing:
        raise LogError(f"table {spec.number}: no counts for configuration(s) {missing}")
    wide = wide.reindex(index=list(seeds), columns=spec.columns)
    wide.index = pd.RangeIndex(1, len(seeds) + 1, name="No.")
    return wide


def side_by_side(ours: pd.DataFrame, paper: pd.DataFrame) -> pd.DataFrame:
    """Tidy: No., seed column order kept; one row per (No., config) with ours and the paper's."""
    index = ours.index.union(paper.index)
    o = ours.reindex(index).stack(future_stack=True).rename("ours")
    p = paper.reindex(index).stack(future_stack=True).rename("paper")
    out = pd.concat([o, p], axis=1).reset_index()
    out.columns = ["No.", "config", "ours", "paper"]
    return out
