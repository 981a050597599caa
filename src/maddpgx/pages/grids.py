"""Both grids beside the paper (issue #20), as pure functions of each grid's counts and summaries.

Per claim and table, the paper's rows and each grid's seeds are scored alike (``maddpgx.analysis.claims``:
the paper's rule, the mean improvement with its bootstrap interval, P(better)); beside that, how
many runs per configuration a comparison needs before its interval excludes zero.

Runs needed: a comparison's improvement is a mean over paired rows (seed k of the variant against
seed k of the baseline: the same env resets), with the percentile-bootstrap 95 % interval of the
claims. An interval's width shrinks as 1/√N with the runs N (the mean's standard error); so at N
runs the interval reaches (mean − low) · √(n/N) below the mean (above it, for a negative mean),
and the runs needed are the smallest N at which that no longer reaches zero: N > n · ((mean − low)
/ mean)². A comparison whose interval already excludes zero at the n runs it has needs at most n.
It assumes the spread stays as observed over 8 runs (the paper's 8 rows give the paper's).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from maddpgx.analysis.claims import CLAIMS, compares_within, score, uncertainty, verdict
from maddpgx.analysis.metrics import HIGH_MODE_ABOVE, LOW_MODE_BELOW
from maddpgx.config import Params
from maddpgx.pages.crossplay import render_grid_blocks
from maddpgx.pages.reproduction import COLLAPSED_BELOW, FINAL_EPISODES

RUNS_NEEDED_CAP = 10_000  # beyond this, "> 10,000": the comparison is a tie for any practical grid


def runs_needed(mean: float, low: float, high: float, n: int) -> int | None:
    """The runs per configuration at which a comparison's 95 % interval (observed over ``n`` paired
    runs: ``mean`` in [``low``, ``high``]) would exclude zero, its width shrinking as 1/√N (module
    docstring); at least 2. None: never (a mean of zero, no interval, or beyond RUNS_NEEDED_CAP)."""
    if n < 2 or mean == 0 or np.isnan(mean):
        return None
    if np.isnan(low) or low == high:  # every paired difference equal and nonzero
        return 2
    reach = (mean - low) if mean > 0 else (high - mean)  # from the mean to the bound on zero's side
    needed = max(2, int(np.floor(n * (reach / abs(mean)) ** 2)) + 1)
    return needed if needed <= RUNS_NEEDED_CAP else None


def claims_by_source(tables: Mapping[str, Mapping[int, pd.DataFrame]], resamples: int, seed: int) -> pd.DataFrame:
    """Per claim, table, comparison and source (the paper, then each grid, in ``tables``' order): the
    rule's score and verdict on the table, the mean improvement, its interval, P(better) and the runs
    needed. ``tables``: source -> {table number: rows x configurations}."""
    rows = []
    for claim in CLAIMS:
        for number in claim.tables:
            for c in claim.comparisons:
                for source, by_number in tables.items():
                    if number not in by_number:
                        continue
                    table = by_number[number]
                    if not compares_within(claim, table):
                        continue
                    u = uncertainty(table, c, resamples, seed)
                    rows.append(
                        {
                            "claim": claim.key,
                            "table": number,
                            "comparison": c.label(),
                            "side": c.side,
                            "source": source,
                            "rule": score(claim, table),
                            "verdict": verdict(claim, table),
                            "n": u.n,
                            "mean": u.mean,
                            "low": u.low,
                            "high": u.high,
                            "p_better": u.p_improve,
                            "excludes_zero": bool(u.low > 0 or u.high < 0),
                            "runs_needed": runs_needed(u.mean, u.low, u.high, u.n),
                            "text": u.text(),
                        }
                    )
    columns = ["claim", "table", "comparison", "side", "source", "rule", "verdict", "n", "mean", "low", "high",
               "p_better", "excludes_zero", "runs_needed", "text"]  # fmt: skip
    out = pd.DataFrame(rows, columns=columns)  # no rows where no table holds a claim's configurations
    out["runs_needed"] = out["runs_needed"].astype("Int64")  # <NA>: never, at the observed spread
    return out


def late_touches(episodes: Mapping[str, pd.DataFrame], last: int = 500) -> pd.DataFrame:
    """Per configuration: touches per episode over each run's last ``last`` episodes, mean over the
    runs with the lowest and highest run."""
    rows = []
    for config, ep in episodes.items():
        n = int(ep["episode"].max()) + 1
        per_run = ep[ep["episode"] >= n - min(last, n)].groupby("seed")["touches"].mean()
        rows.append({"config": config, "touches": float(per_run.mean()), "lowest": float(per_run.min()),
                     "highest": float(per_run.max())})  # fmt: skip
    return pd.DataFrame(rows, columns=["config", "touches", "lowest", "highest"])


def supported(claims: pd.DataFrame) -> pd.DataFrame:
    """Per claim and source: on how many of its tables the rule supports it, and how many of its
    comparisons have an interval that excludes zero."""
    verdicts = claims.drop_duplicates(["claim", "table", "source"])
    out = verdicts.groupby(["claim", "source"], sort=False).agg(
        tables=("table", "size"), supports=("verdict", lambda v: int((v == "supports the claim").sum()))
    )
    decided = claims.groupby(["claim", "source"], sort=False).agg(
        comparisons=("excludes_zero", "size"), decided=("excludes_zero", "sum")
    )
    return out.join(decided).reset_index()


def _needed(n: object) -> str:
    return "never" if pd.isna(n) else f"{int(n):,}"  # type: ignore[call-overload]


def _counts_text(values: Sequence[int]) -> str:
    return ", ".join(f"{v:,}" for v in values) if values else "—"


def _header(*columns: str) -> list[str]:
    return ["| " + " | ".join(columns) + " |", "|---" * len(columns) + "|"]


def _per_comparison(claims: pd.DataFrame, sources: Sequence[str], cell) -> list[str]:  # type: ignore[no-untyped-def]
    """One row per (table, comparison): ``cell(row)`` for each source that has it."""
    lines = []
    for (number, comparison), group in claims.groupby(["table", "comparison"], sort=False):
        by = group.drop_duplicates("source").set_index("source")
        cells = [cell(by.loc[s]) if s in by.index else "—" for s in sources]
        lines.append(f"| {number} | {comparison} | " + " | ".join(cells) + " |")
    return lines


def render_markdown(
    grids: Mapping[str, Params],
    claims: pd.DataFrame,
    modes: Mapping[str, pd.DataFrame],
    collapse: Mapping[str, pd.DataFrame],
    touches: Mapping[str, pd.DataFrame],
    random_touches: float,
    crossplay_blocks: pd.DataFrame,
    findings_md: str,
    more_runs: Sequence[str] = (),
) -> str:
    """reports/GRIDS.md. ``grids``: name -> params, in the report's order; ``claims``: claims_by_source
    with sources "paper" and each grid; ``modes``, ``collapse``, ``touches``: per grid, the tables of
    maddpgx.pages.reproduction.mode_table, collapse_table and late_touches; ``crossplay_blocks``:
    maddpgx.analysis.crossplay.grid_blocks over both grids' teams; ``findings_md``: the hand-written findings
    (data/grids/findings.md), included as they are; ``more_runs``: the lines of a section after the claims
    table (maddpgx.pages.extra_runs.render_claims_at_n), none by default."""
    names = list(grids)
    sources = ["paper", *names]
    first = grids[names[0]]
    lines = [
        "# The paper's claims on both grids: a MADDPG that collapses and one that learns",
        "",
        f"Two grids of the same {len(first.configs)} configurations × {len(first.train.seeds)} seeds × "
        f"{first.train.episodes:,} episodes (`src/maddpgx/grids.py`), differing in the recipe only:",
        "",
        *_header("grid", "warm-up", "explore", "logit penalty", "grad clip"),
    ]
    for name, p in grids.items():
        t = p.train
        lines.append(f"| `{name}` | {t.warmup_steps:,} | `{t.explore}` | {t.logits_l2} | {t.grad_clip} |")
    lines += [
        "",
        "Everything below except the Findings is generated by `dvc repro` (stage `grids`). Scoring as in "
        "`claims.md`: the paper's rule per table; per comparison the mean improvement over paired rows (positive: "
        "the variant is better for its side), its percentile-bootstrap 95 % interval and P(better); the paper's "
        "printed rows are treated as its seeds. *Runs needed*: the runs per configuration at which the "
        "comparison's interval would exclude zero, its width shrinking as 1/√N from what the 8 runs gave "
        "(`maddpgx.pages.grids`); at most 8 where it already does.",
        "",
        "## Findings",
        "",
        findings_md.strip(),
        "",
        "## The claims, per source",
        "",
        "On how many of its tables the paper's rule supports the claim; and how many of its comparisons have "
        "a 95 % interval that excludes zero.",
        "",
        *_header("claim", *(f"{s}: supported; decided" for s in sources)),
    ]
    summary = supported(claims).set_index(["claim", "source"])
    for claim in CLAIMS:
        cells = []
        for s in sources:
            r = summary.loc[(claim.key, s)] if (claim.key, s) in summary.index else None
            cells.append("—" if r is None else f"{r.supports} of {r.tables} tables; {r.decided} of {r.comparisons}")
        if any(c != "—" for c in cells):
            lines.append(f"| {claim.key}. {claim.statement} | " + " | ".join(cells) + " |")
    lines += ["", *more_runs, "## Every comparison", ""]
    for claim in CLAIMS:
        mine = claims[claims.claim == claim.key]
        if mine.empty:
            continue
        lines += [f"### {claim.key}. {claim.statement}", ""]
        lines += _header(
            "table", "comparison", *(f"{s}: improvement [95 % CI]; P(better) (runs needed)" for s in sources)
        )
        lines += _per_comparison(mine, sources, lambda r: f"{r.text} ({_needed(r.runs_needed)})")
        lines += ["", *_header("table", *(f"{s}: rule (verdict)" for s in sources))]
        for number, group in mine.groupby("table", sort=False):
            by = group.drop_duplicates("source").set_index("source")
            cells = [f"{by.loc[s, 'rule']} ({by.loc[s, 'verdict']})" if s in by.index else "—" for s in sources]
            lines.append(f"| {number} | " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        "## How many runs each comparison needs",
        "",
        "Per comparison (each table's count), the runs per configuration at which its 95 % interval would "
        'exclude zero, from each source\'s own spread; "never": its mean improvement is zero, or it would '
        f"take more than {RUNS_NEEDED_CAP:,}. Each source ran 8.",
        "",
        *_header("table", "comparison", *sources),
        *_per_comparison(claims, sources, lambda r: _needed(r.runs_needed)),
        "",
        "## Per configuration: modes, collapse, touches",
        "",
        f"Modes of the count of episodes with prey reward > 0 (`maddpgx.analysis.metrics.run_modes`: *low* < "
        f"{LOW_MODE_BELOW}, *high* > {HIGH_MODE_ABOVE:,} of 25,000). A side has *collapsed* when its mean action "
        f"entropy over a run's last {FINAL_EPISODES} episodes is below {COLLAPSED_BELOW} nats (uniform: 1.61). "
        f"Touches: predator-prey contacts per episode over the last {FINAL_EPISODES} episodes, mean over runs "
        f"(lowest–highest run); random play on both sides: {random_touches:.2f}.",
        "",
        *_header(
            "configuration",
            "paper: low / mid / high",
            *(f"{n}: {what}" for n in names for what in ("low / mid / high", "collapsed pred / prey", "touches")),
        ),
    ]
    prey_modes = {n: m[m.metric == "prey_above_zero"].set_index("config") for n, m in modes.items()}
    for config in first.configs:
        paper = prey_modes[names[0]].loc[config]
        cells = [f"{paper.paper_low} / {paper.paper_mid} / {paper.paper_high}" if paper.paper_runs else "—"]
        for n in names:
            m, c = prey_modes[n].loc[config], collapse[n].set_index("config").loc[config]
            t = touches[n].set_index("config").loc[config]
            cells += [
                f"{m.ours_low} / {m.ours_mid} / {m.ours_high}",
                f"{int(c.predator_collapsed)} / {int(c.prey_collapsed)} of {int(c.runs)}",
                f"{t.touches:.2f} ({t.lowest:.2f}–{t.highest:.2f}), ×{t.touches / random_touches:.1f} random",
            ]
        lines.append(f"| `{config}` | " + " | ".join(cells) + " |")
    lines += ["", "Per-run counts of episodes with prey reward > 0, sorted:", "", *_header("configuration", *sources)]
    for config in first.configs:
        row = [_counts_text(prey_modes[names[0]].loc[config].paper_counts)]
        row += [_counts_text(prey_modes[n].loc[config].ours_counts) for n in names]
        lines.append(f"| `{config}` | " + " | ".join(row) + " |")
    lines += [
        "",
        "## Cross-play across the grids",
        "",
        "Every predator team of both grids against every prey of both, greedy (stage `crossplay_grids`; the "
        "matrices and rankings per configuration are in `grids_crossplay.md`). A predator team scores its mean "
        "touches per episode over every prey team of a grid; intervals are percentile-bootstrap 95 % over "
        "predator teams; the difference is against the other grid's predators meeting the same prey.",
        "",
        *render_grid_blocks(crossplay_blocks),
        "",
    ]
    return "\n".join(lines)
