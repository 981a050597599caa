"""reports/crossplay.md and reports/grids_crossplay.md: the cross-play matrices, the two rankings and,
across the grids, the grid-against-grid table (maddpgx.analysis.crossplay plays and ranks)."""

from __future__ import annotations

import pandas as pd

from maddpgx.analysis.crossplay import matrix, ranking


def render_grid_blocks(blocks: pd.DataFrame) -> list[str]:
    """The grid-against-grid table, as markdown lines (reports/grids_crossplay.md and GRIDS.md)."""
    lines = [
        "| predators | prey | predator teams | touches per episode (95 % interval) | "
        "minus the other grid's predators (95 % interval) | prey reward > 0 |",
        "|---|---|---|---|---|---|",
    ]
    for r in blocks.itertuples():
        vs = f"{r.vs_other:+.2f} ({r.vs_other_low:+.2f} to {r.vs_other_high:+.2f})" if "vs_other" in blocks else "–"
        touches = f"{r.touches:.2f} ({r.touches_low:.2f}–{r.touches_high:.2f})"
        row = f"`{r.predator_grid}` | `{r.prey_grid}` | {r.predator_teams} | {touches} | {vs} | {r.prey_above_zero:.0%}"
        lines.append(f"| {row} |")
    return lines


CAPTION = {
    "touches": "predator-prey touches per episode",
    "prey_above_zero": "share of episodes with prey reward > 0",
    "prey_above_predator_sum": "share of episodes with prey reward > the predators' sum",
}


def render_markdown(results: pd.DataFrame, resamples: int, rng_seed: int, blocks: pd.DataFrame | None = None) -> str:
    """The matrices and the two rankings: reports/crossplay.md; with ``blocks`` (grid_blocks), cross-play
    over several grids, the grid-against-grid table first: reports/grids_crossplay.md."""
    n_pred = results.groupby("predator_config")["predator_seed"].nunique().iloc[0]
    episodes = int(results["episodes"].iloc[0])
    setup = f"all seed pairs, {episodes} greedy episodes each, from evaluation resets no training episode used."
    if blocks is None:
        lines = [
            "# Cross-play: trained predators against trained prey",
            "",
            f"Every configuration's final predator team (each of its {n_pred} seeds) against every configuration's "
            f"final prey (each seed): {setup} Rows: the predators' configuration; columns: the prey's. A cell is the "
            "mean over its seed pairs; the diagonal's same-seed pairs are each run's greedy self-play.",
            "",
        ]
    else:
        lines = [
            "# Cross-play across the grids: every predator team of both against every prey of both",
            "",
            f"Every configuration's final predator team of each grid (each of its {n_pred} seeds) against every "
            f"configuration's final prey of each grid (each seed): {setup} Teams are named `grid/configuration`.",
            "",
            "## Grid against grid",
            "",
            "A predator team's score is its mean over every prey team of that grid; intervals are "
            "percentile-bootstrap 95 % over predator teams. The difference compares the two grids' predators "
            "against the same prey.",
            "",
            *render_grid_blocks(blocks),
            "",
        ]
    return "\n".join(lines + _matrices_and_rankings(results, resamples, rng_seed))


def _matrices_and_rankings(results: pd.DataFrame, resamples: int, rng_seed: int) -> list[str]:
    lines: list[str] = []
    for metric in ("touches", "prey_above_zero"):
        m = matrix(results, metric)
        header = " | ".join(f"`{c}`" for c in m.columns)
        lines += [f"## {CAPTION[metric].capitalize()}", "", f"| predators \\ prey | {header} |",
                  "|---|" + "---|" * len(m.columns)]  # fmt: skip
        fmt = "{:.2f}" if metric == "touches" else "{:.0%}"
        for name, row in m.iterrows():
            lines.append(f"| `{name}` | " + " | ".join(fmt.format(v) for v in row) + " |")
        lines.append("")
    for side, metric, better in (("predator", "touches", "more touches"), ("prey", "touches", "fewer touches")):
        table = ranking(results, side, metric, resamples, rng_seed)
        lines += [
            f"## {side.capitalize()} configurations ranked ({better} is better)",
            "",
            f"Mean over every opponent of {CAPTION[metric]}; "
            f"95 % percentile-bootstrap interval over the {side}'s seeds.",
            "",
            "| rank | configuration | mean | 95 % interval |",
            "|---|---|---|---|",
        ]
        for k, r in enumerate(table.itertuples(), 1):
            lines.append(f"| {k} | `{r.config}` | {r.mean:.2f} | {r.low:.2f}–{r.high:.2f} |")
        lines.append("")
    return lines
