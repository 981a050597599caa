"""reports/outcomes.md (and reports/maddpg/outcomes.md): per configuration, the runs whose prey escaped
(maddpgx.analysis.metrics counts them)."""

from __future__ import annotations

import pandas as pd

from maddpgx.analysis.metrics import HIGH_MODE_ABOVE, PAPER_EPISODES


def outcome_markdown(shares: pd.DataFrame) -> str:
    lines = [
        "## Outcome modes: runs whose prey escaped",
        "",
        f"A run's prey escaped when the run is in the paper's high mode: prey reward > 0 in more than "
        f"{HIGH_MODE_ABOVE:,} of {PAPER_EPISODES:,} episodes ({HIGH_MODE_ABOVE / PAPER_EPISODES:.0%} of a run's "
        "episodes; the rule of every table here). Interval: Wilson 95 %.",
        "",
        "| configuration | escaped / runs | share | 95 % interval |",
        "|---|---|---|---|",
    ]
    for r in shares.itertuples():
        lines.append(f"| `{r.config}` | {r.escaped} / {r.runs} | {r.share:.0%} | {r.low:.0%}–{r.high:.0%} |")
    return "\n".join(lines) + "\n"
