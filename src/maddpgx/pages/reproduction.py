"""reports/REPRODUCTION.md: the grid against the paper, as pure functions of the pipeline's outputs.

Beside the tables and claims (their own stages), it compares *distributions*: the paper's per-seed
counts are bimodal (a run's prey stays near zero or escapes in thousands of episodes), so each
configuration gets the share of runs in each mode, ours and the paper's, and which side's policy
collapsed in each of our runs. The findings (why, with evidence) are hand-written in
data/grid/findings.md and included as they are.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

from maddpgx.analysis.metrics import HIGH_MODE_ABOVE, LOW_MODE_BELOW, METRICS, mode_counts
from maddpgx.config import Params
from maddpgx.pages.common import nested

COLLAPSED_BELOW = 0.1  # nats of mean action entropy (uniform over 5 actions: 1.61)
FINAL_EPISODES = 500  # "final": a run's last 500 episodes
SIDES = ("predator", "prey")


def final_entropy(episodes: pd.DataFrame, last: int = FINAL_EPISODES) -> pd.DataFrame:
    """Index: seed; columns: each side's mean action entropy over the run's last ``last`` episodes."""
    n = int(episodes["episode"].max()) + 1
    tail = episodes[episodes["episode"] >= n - min(last, n)]
    return tail.groupby("seed")[[f"{side}_entropy" for side in SIDES]].mean().astype(float)


def collapse_table(episodes: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Per configuration: runs, and per side the runs whose final entropy is below COLLAPSED_BELOW."""
    rows = []
    for config, ep in episodes.items():
        final = final_entropy(ep)
        collapsed = {side: final[f"{side}_entropy"] < COLLAPSED_BELOW for side in SIDES}
        rows.append(
            {
                "config": config,
                "runs": len(final),
                "predator_collapsed": int(collapsed["predator"].sum()),
                "prey_collapsed": int(collapsed["prey"].sum()),
                "both_collapsed": int((collapsed["predator"] & collapsed["prey"]).sum()),
                "predator_entropy": float(final["predator_entropy"].mean()),
                "prey_entropy": float(final["prey_entropy"].mean()),
            }
        )
    return pd.DataFrame(rows)


def paper_runs(paper: pd.DataFrame, config: str, metric: str) -> list[int]:
    """The paper's per-run counts of ``config`` for ``metric``, from the first printed table that has
    them (a configuration appears in several; Tables 5-6 misprint some of Table 1-2's cells)."""
    rows = paper[(paper["column"] == config) & (paper["metric"] == metric)].dropna(subset=["value"])
    if rows.empty:
        return []
    first = rows[rows["table"] == rows["table"].min()]
    return sorted(int(v) for v in first["value"])


def mode_table(counts: pd.DataFrame, paper: pd.DataFrame, configs: Sequence[str]) -> pd.DataFrame:
    """Per configuration and metric: ours and the paper's runs in the low mode (< LOW_MODE_BELOW),
    between, and the high mode (> HIGH_MODE_ABOVE), with the sorted per-run counts."""
    rows = []
    for config in configs:
        for metric in METRICS:
            ours = sorted(counts[(counts["config"] == config) & (counts["metric"] == metric)]["value"].astype(int))
            theirs = paper_runs(paper, config, metric)
            row: dict[str, object] = {"config": config, "metric": metric}
            for who, values in (("ours", ours), ("paper", theirs)):
                low, mid, high = mode_counts(values)
                row |= {f"{who}_runs": len(values), f"{who}_low": low, f"{who}_mid": mid, f"{who}_high": high,
                        f"{who}_counts": values}  # fmt: skip
            rows.append(row)
    return pd.DataFrame(rows)


def claims_summary(claims: Sequence[Mapping[str, object]]) -> pd.DataFrame:
    """Per claim: on how many of its tables the paper's own numbers, and ours, support it."""
    rows = []
    for key in dict.fromkeys(str(c["claim"]) for c in claims):
        mine = [c for c in claims if c["claim"] == key]
        rows.append(
            {
                "claim": key,
                "tables": ", ".join(str(c["table"]) for c in mine),
                "paper_supports": sum(c["paper_verdict"] == "supports the claim" for c in mine),
                "ours_supports": sum(c["ours_verdict"] == "supports the claim" for c in mine),
                "of": len(mine),
            }
        )
    return pd.DataFrame(rows)


def _share(k: int, n: int) -> str:
    return f"{k}/{n}" if n else "—"


def _counts_text(values: Sequence[int]) -> str:
    return ", ".join(f"{v:,}" for v in values) if values else "—"


def render_markdown(
    params: Params,
    tables_md: Mapping[int, str],
    claims_md: str,
    claims: Sequence[Mapping[str, object]],
    modes: pd.DataFrame,
    collapse: pd.DataFrame,
    findings_md: str,
) -> str:
    tp = params.train
    lines = [
        "# Reproduction of MADDPGX on simple_tag: our grid beside the paper's",
        "",
        f"Our grid: {len(params.configs)} configurations × {len(tp.seeds)} seeds × {tp.episodes:,} episodes "
        f"(the paper: 10 × 8 × 25,000), on the recipe in `params.yaml` (lr {tp.lr}, batch {tp.batch_size}, "
        f"explore `{tp.explore}`, logit penalty {tp.logits_l2}, grad clip {tp.grad_clip}). Everything below "
        "except the Findings is generated by `dvc repro` (stage `reproduction`) from the pipeline's outputs.",
        "",
        "## Findings",
        "",
        findings_md.strip(),
        "",
        "## The five claims, on the paper's numbers and on ours",
        "",
        "On how many of the tables that test a claim the paper's rule finds it supported "
        "(intervals per comparison: the section after the tables).",
        "",
        "| claim | tables | paper's numbers support it | ours support it |",
        "|---|---|---|---|",
    ]
    for r in claims_summary(claims).itertuples():
        lines.append(f"| {r.claim} | {r.tables} | {r.paper_supports} of {r.of} | {r.ours_supports} of {r.of} |")
    lines += [
        "",
        "## Distributions: runs in each mode",
        "",
        f"A run is *low* with < {LOW_MODE_BELOW} episodes counted, *high* with > {HIGH_MODE_ABOVE:,}, *mid* "
        "between. The paper's runs are its printed rows, from the first table that prints the configuration.",
        "",
        "| configuration | count | ours: low / mid / high | paper: low / mid / high | ours, sorted | paper, sorted |",
        "|---|---|---|---|---|---|",
    ]
    for r in modes.itertuples():
        metric = "prey > 0" if r.metric == "prey_above_zero" else "prey > predators"
        ours = f"{r.ours_low} / {r.ours_mid} / {r.ours_high}"
        paper = f"{r.paper_low} / {r.paper_mid} / {r.paper_high}" if r.paper_runs else "—"
        lines.append(f"| `{r.config}` | {metric} | {ours} | {paper} | {_counts_text(r.ours_counts)} "
                     f"| {_counts_text(r.paper_counts)} |")  # fmt: skip
    lines += [
        "",
        "## Which side collapsed",
        "",
        f"A side's policy has *collapsed* in a run when its mean action entropy over the run's last "
        f"{FINAL_EPISODES} episodes is below {COLLAPSED_BELOW} nats (uniform over the 5 actions: 1.61). "
        "The paper reports no entropies.",
        "",
        "| configuration | runs | predators collapsed | prey collapsed | both | final entropy, predators / prey |",
        "|---|---|---|---|---|---|",
    ]
    for r in collapse.itertuples():
        lines.append(
            f"| `{r.config}` | {r.runs} | {_share(r.predator_collapsed, r.runs)} | {_share(r.prey_collapsed, r.runs)} "
            f"| {_share(r.both_collapsed, r.runs)} | {r.predator_entropy:.3f} / {r.prey_entropy:.3f} |"
        )
    lines += ["", "## The six tables, ours beside the paper's", ""]
    for number in sorted(tables_md):
        lines += [tables_md[number].strip(), f"![Table {number}](figures/table{number}.png)", ""]
    lines += ["## The claims with intervals", ""]
    body = [ln for ln in claims_md.splitlines() if not ln.startswith("# ")]  # its title: ours is above
    lines.append(nested("\n".join(body)))
    lines += ["", "## Learning curves", ""]
    lines += [f"![{name}](figures/curves_{name}.png)" for name in params.configs]
    lines.append("")
    return "\n".join(lines)
