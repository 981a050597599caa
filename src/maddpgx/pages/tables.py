"""reports/tables/table<N>.md: each of the paper's six tables, ours beside the paper's, cell by cell
(maddpgx.analysis.tables builds both)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from maddpgx.analysis.tables import CAPTIONS
from maddpgx.config import TableSpec


def _cell(ours: float, paper: float) -> str:
    o = "" if np.isnan(ours) else f"{int(ours)}"
    p = "—" if np.isnan(paper) else f"{int(paper)}"
    return f"{o} ({p})" if o else f"({p})"


def render_markdown(ours: pd.DataFrame, paper: pd.DataFrame, spec: TableSpec, seeds: Sequence[int]) -> str:
    index = ours.index.union(paper.index)
    o, p = ours.reindex(index), paper.reindex(index)
    lines = [
        f"### Table {spec.number}",
        "",
        f"{CAPTIONS[spec.metric]} Each cell: **ours (paper)**; a row is one seed of ours "
        f"(No. k = seed {', '.join(f'{k + 1}→{s}' for k, s in enumerate(seeds))}) and one printed row of the paper.",
        "",
        "| No. | " + " | ".join(spec.columns) + " |",
        "|---|" + "---|" * len(spec.columns),
    ]
    for no in index:
        cells = [_cell(float(o.at[no, c]), float(p.at[no, c])) for c in spec.columns]
        lines.append(f"| {no} | " + " | ".join(cells) + " |")
    means = [f"{o[c].mean():.0f} ({p[c].mean():.0f})" for c in spec.columns]
    lines.append("| mean | " + " | ".join(means) + " |")
    return "\n".join(lines) + "\n"
