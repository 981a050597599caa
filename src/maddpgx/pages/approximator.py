"""reports/approximator.md and its figure: the probe's two links (maddpgx.analysis.probe), per grid and configuration.

Pure functions of the probe's tables. Intervals are percentile-bootstrap 95 % over seeds, as in the
other reports: for prediction quality, of the mean over seeds of each seed's gain over a baseline; for
the input replacements, of the mean paired difference (replaced minus unchanged, seed by seed).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from maddpgx.analysis.crossplay import bootstrap_interval
from maddpgx.analysis.probe import REPLACEMENTS, TAG_OUTCOMES, maddpgx_side
from maddpgx.config import Params
from maddpgx.pages.common import nested

OUTCOMES = TAG_OUTCOMES  # simple_tag's, which this page reads


def _interval(d: np.ndarray, resamples: int, seed: int) -> tuple[float, float]:
    """Percentile-bootstrap 95 % interval of the mean of ``d`` (as cross-play's)."""
    return bootstrap_interval((np.asarray(d, dtype=float),), np.mean, resamples, np.random.default_rng(seed))


def variant(params: Params, config: str) -> str:
    """How the configuration's MADDPGX side learns its approximator: "prey: replay, enemies", ..."""
    side = maddpgx_side(params, config)
    run = getattr(params.config(config), side)  # type: ignore[arg-type]
    extras = f", dropout {run.dropout}" if run.dropout != "none" else ""
    extras += f", history {run.approximator.history}" if run.approximator.history > 1 else ""
    track = "enemies" if run.approximator.track == "enemies" else "all"
    return f"{side}: {run.approximator.update}, {track}{extras}"


def quality_table(quality: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per grid, configuration, mode and relation (enemy, ally): the means over seeds of the
    approximator's log-likelihood and accuracy and their baselines', with the gain over the
    frequency baseline (log-likelihood, nats per step) and its interval. Each seed's value is its
    mean over the side's agents and their tracked agents of that relation."""
    keys = ["grid", "config", "mode", "relation"]
    per_seed = quality.groupby([*keys, "seed"], sort=False).mean(numeric_only=True).reset_index()
    rows = []
    for key, group in per_seed.groupby(keys, sort=False):
        gain = (group.loglik - group.loglik_freq).to_numpy()
        low, high = _interval(gain, resamples, seed)
        rows.append(
            dict(zip(keys, key, strict=True))
            | {
                "seeds": len(group),
                "loglik": group.loglik.mean(),
                "loglik_freq": group.loglik_freq.mean(),
                "loglik_uniform": group.loglik_uniform.mean(),
                "gain": gain.mean(),
                "gain_low": low,
                "gain_high": high,
                "accuracy": group.accuracy.mean(),
                "accuracy_freq": group.accuracy_freq.mean(),
                "accuracy_uniform": group.accuracy_uniform.mean(),
                "confidence": group.confidence.mean(),
            }
        )
    return pd.DataFrame(rows)


def use_table(use: pd.DataFrame, resamples: int, seed: int, outcomes: Sequence[str] = OUTCOMES) -> pd.DataFrame:
    """Per grid, configuration (with ``side``, its MADDPGX side) and replacement: the share of the side's
    actions it changes (mean over seeds), and per outcome (a column of ``use``) the mean paired
    difference from the unchanged team with its interval."""
    rows = []
    for (grid, config), group in use.groupby(["grid", "config"], sort=False):
        base = group[group.condition == "unchanged"].set_index("seed")
        for condition in REPLACEMENTS:
            replaced = group[group.condition == condition].set_index("seed").loc[base.index]
            row = {
                "grid": grid,
                "config": config,
                "side": base.side.iloc[0],  # the MADDPGX side
                "condition": condition,
                "seeds": len(base),
                "actions_changed": replaced.actions_changed.mean(),
            }
            for outcome in outcomes:
                d = (replaced[outcome] - base[outcome]).to_numpy(dtype=float)
                low, high = _interval(d, resamples, seed)
                row |= {
                    f"{outcome}_unchanged": base[outcome].mean(),
                    f"{outcome}_diff": d.mean(),
                    f"{outcome}_low": low,
                    f"{outcome}_high": high,
                }
            rows.append(row)
    return pd.DataFrame(rows)


def _grid_table(grid: str, header: str) -> list[str]:
    """A grid's subsection and its table's head: ``header`` is the columns' row."""
    return ["", f"### Grid `{grid}`", "", header, "|" + "---|" * (header.count(" | ") + 1)]


def _signed(x: float, digits: int = 2) -> str:
    return f"{x:+.{digits}f}".replace("-", "−")


def _ci(mean: float, low: float, high: float, digits: int = 2) -> str:
    return f"{_signed(mean, digits)} [{_signed(low, digits)}, {_signed(high, digits)}]"


def render(
    quality: pd.DataFrame,
    use: pd.DataFrame,
    variants: Mapping[tuple[str, str], str],
    episodes: int,
    findings: str,
    figure: str,
) -> str:
    """The page: how it was measured, link 1's table, link 2's two tables, the figure and the findings."""
    lines = [
        "# The opponent approximator: does it predict, and does the actor use it? (issue #36)",
        "",
        "*Generated by `stages/approximator.py` (DVC stage `approximator`) from both grids' final policies "
        "(data/summary/policies, data/maddpg/summary/policies); the method is `src/maddpgx/analysis/probe.py`'s "
        "docstring. Findings at the end, written by hand.*",
        "",
        f"Every configuration with a MADDPGX side, per grid; each seed's final teams, {episodes} episodes per "
        "seed and condition from cross-play's same-seed resets (the unchanged greedy episodes are the runs' "
        "cross-play self-play). Intervals: percentile-bootstrap 95 % over the 8 seeds.",
        "",
        f"![both links]({figure})",
        "",
        "## Link 1: does the approximator predict?",
        "",
        "Mean log-likelihood (nats per step) of the action each tracked agent took, and the accuracy of the "
        "most likely predicted action, against two baselines: uniform over the 5 actions (−1.61 nats, 0.20), "
        "and the tracked agent's own action frequencies over the same episodes (the best state-blind "
        "prediction). *gain*: log-likelihood minus the frequency baseline's; above 0, the approximator knows "
        "something about the state that frequencies do not. *greedy*: both sides play their greedy policies; "
        "*explore*: both act as in training (`train.explore`), where the approximator learned. *top "
        "probability*: the mean largest predicted probability (how soft the input the actor reads is).",
    ]
    for grid, table in quality.groupby("grid", sort=False):
        lines += _grid_table(
            grid,
            "| configuration | MADDPGX side | play | tracked | log-lik | frequencies | gain [95 %] | accuracy | "
            "frequencies' | top probability |",
        )
        for r in table.itertuples():
            lines.append(
                f"| `{r.config}` | {variants[(grid, r.config)]} | {r.mode} | {r.relation} | "
                f"{r.loglik:.2f} | {r.loglik_freq:.2f} | {_ci(r.gain, r.gain_low, r.gain_high)} | "
                f"{r.accuracy:.2f} | {r.accuracy_freq:.2f} | {r.confidence:.2f} |"
            )
    lines += [
        "",
        "## Link 2: does the actor use the predictions?",
        "",
        "Greedy play with the MADDPGX side's approximator input replaced: *oracle*, the enemies' true actions "
        "at that step (an upper bound on what perfect opponent prediction could give this actor); *neutral*, "
        "uniform over actions; *shuffled*, the predictions made at the same step of another episode.",
        "",
        "**How much the actor leans on the input:** the share of the side's greedy actions that the "
        "replacement changes, on the unchanged episodes' own states (no outcome noise).",
    ]
    for grid, table in use.groupby("grid", sort=False):
        changed = " | ".join(f"actions changed, {c}" for c in REPLACEMENTS)
        lines += _grid_table(grid, f"| configuration | MADDPGX side | {changed} |")
        for config, rows in table.groupby("config", sort=False):
            shares = rows.set_index("condition").actions_changed
            lines.append(
                f"| `{config}` | {variants[(grid, config)]} | "
                + " | ".join(f"{shares[c]:.2f}" for c in REPLACEMENTS)
                + " |"
            )
    lines += [
        "",
        "**What it changes:** replaced minus unchanged, paired by seed; touches per episode, and the "
        "shares of episodes with prey reward > 0 and > the predators' sum. The unchanged team's value "
        "is beside each.",
    ]
    for grid, table in use.groupby("grid", sort=False):
        lines += _grid_table(
            grid,
            "| configuration | replaced by | touches (unchanged) | Δ touches [95 %] | prey > 0 (unchanged) | "
            "Δ [95 %] | prey > predators' (unchanged) | Δ [95 %] |",
        )
        for r in table.itertuples():
            cells = [
                f"{getattr(r, f'{o}_unchanged'):.2f} | "
                + _ci(getattr(r, f"{o}_diff"), getattr(r, f"{o}_low"), getattr(r, f"{o}_high"))
                for o in OUTCOMES
            ]
            lines.append(f"| `{r.config}` | {r.condition} | " + " | ".join(cells) + " |")
    lines += _mechanisms(quality, use)
    lines += ["", nested(findings.rstrip("\n"))]
    return "\n".join(lines) + "\n"


# The paper's claims about the approximator's variants, as pairs (base, variant) of configurations.
MECHANISMS = (
    ("C4", "replay-trained against online-trained (V)", (("pred", "pred_online"), ("prey", "prey_online"))),
    ("C5", "enemies only against allies too (All)", (("pred_online", "pred_online_all"),)),
)


def _mechanisms(quality: pd.DataFrame, use: pd.DataFrame) -> list[str]:
    """C4's and C5's mechanism side by side: each pair's prediction gain (greedy, enemies) and how much
    its actor leans on the input (actions changed by the neutral input)."""
    lines = [
        "",
        "## The variants' mechanisms: C4 and C5",
        "",
        "Each pair of configurations side by side, per grid: the approximator's gain over the frequency "
        "baseline (greedy play, enemies) and the share of actions the neutral input changes.",
    ]
    gains = quality[(quality["mode"] == "greedy") & (quality.relation == "enemy")].set_index(["grid", "config"])
    leans = use[use.condition == "neutral"].set_index(["grid", "config"]).actions_changed
    lines += [
        "",
        "| claim | grid | base | gain [95 %] | actions changed | variant | gain [95 %] | actions changed |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for claim, what, pairs in MECHANISMS:
        for grid in dict.fromkeys(quality.grid):
            for base, other in pairs:
                if (grid, base) not in gains.index or (grid, other) not in gains.index:
                    continue
                cells = [
                    f"`{c}` | {_ci(*gains.loc[(grid, c), ['gain', 'gain_low', 'gain_high']])} | {leans[(grid, c)]:.2f}"
                    for c in (base, other)
                ]
                lines.append(f"| {claim}: {what} | `{grid}` | " + " | ".join(cells) + " |")
    return lines


def plot_links(quality: pd.DataFrame, use: pd.DataFrame) -> Figure:
    """Both links at a glance, a row per grid: the approximator's gain over the frequency baseline per
    configuration (greedy and exploring play, enemies), the share of actions each replacement changes,
    and what each replacement does to touches per episode."""
    grids = list(dict.fromkeys(quality.grid))
    fig, axes = plt.subplots(len(grids), 3, figsize=(15, 3.6 * len(grids)), squeeze=False, sharey="row")
    colours = {"oracle": "tab:green", "neutral": "tab:grey", "shuffled": "tab:orange"}
    for row, grid in zip(axes, grids, strict=True):
        q = quality[(quality.grid == grid) & (quality.relation == "enemy")]
        u = use[use.grid == grid]
        configs = list(dict.fromkeys(q.config))
        y = np.arange(len(configs))
        for offset, mode, marker, colour in ((-0.15, "greedy", "o", "tab:blue"), (0.15, "explore", "s", "tab:purple")):
            m = q[q["mode"] == mode].set_index("config").loc[configs]
            xerr = [m.gain - m.gain_low, m.gain_high - m.gain]
            row[0].errorbar(m.gain, y + offset, xerr=xerr, fmt=marker, color=colour, label=mode, capsize=2)
        row[0].axvline(0, color="black", lw=0.8)
        row[0].set_title(f"{grid}: does it predict? gain over frequencies (nats/step)", fontsize=9)
        for k, condition in enumerate(REPLACEMENTS):
            v = u[u.condition == condition].set_index("config").loc[configs]
            row[1].barh(y + (k - 1) * 0.27, v.actions_changed, height=0.27, color=colours[condition], label=condition)
            # For the MADDPGX side: more touches are better for predators, fewer for prey.
            sign = np.where(v.side == "predator", 1.0, -1.0)
            diff, ends = sign * v.touches_diff, np.sort([sign * v.touches_low, sign * v.touches_high], axis=0)
            row[2].errorbar(
                diff,
                y + (k - 1) * 0.27,
                xerr=[diff - ends[0], ends[1] - diff],
                fmt="o",
                color=colours[condition],
                capsize=2,
                label=condition,
            )
        row[1].set_title(f"{grid}: does the actor use it? share of actions changed", fontsize=9)
        row[2].axvline(0, color="black", lw=0.8)
        row[2].set_title(f"{grid}: Δ touches per episode, replaced − unchanged, for the side (→ better)", fontsize=9)
        row[0].set_yticks(y, [f"{c}" for c in configs])
        row[0].invert_yaxis()  # the rows share it: params order, top down
        for ax in row:
            ax.grid(axis="x", alpha=0.3)
        row[0].legend(fontsize=8, loc="lower right")
        row[1].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def probed_configs(params: Params) -> Sequence[str]:
    """The configurations with a MADDPGX side, in params order."""
    return [c for c in params.configs if maddpgx_side(params, c) is not None]
