"""reports/history.md and its figure: issue #43's plan read on its runs (pure functions of their tables).

* :func:`run_measures`: per run, the prey's two counts and touches per episode;
* :func:`readings`: per planned comparison and measure, the paired reading on the seeds both have
  (``maddpgx.analysis.power.read``), marked incomplete, with no verdict, until both have the plan's N runs;
* :func:`cpu_check`: the plan's check before pooling runs from two kinds of CPU (#35's);
* :func:`probe_table`: the history probe's gain per window, and its gain over the one-step window,
  with percentile-bootstrap 95 % intervals over seeds;
* :func:`render`, :func:`plot_curves`: the page and its learning curves.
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
from maddpgx.analysis.metrics import METRICS
from maddpgx.analysis.power import holm, read
from maddpgx.extra_runs import Plan
from maddpgx.pages.common import interval, nested, reading_cells, signed
from maddpgx.pages.extra_runs import GRID_SOURCE, machine_check

MEASURES = (*METRICS, "touches")
MEASURE_NAMES = {
    "prey_above_zero": "prey > 0",
    "prey_above_predator_sum": "prey > predators",
    "touches": "touches / episode",
}
INCOMPLETE = "incomplete"
NO_SPREAD = "no spread"  # every pair differs by the same amount: no interval to read


def run_measures(episodes: Mapping[str, Sequence[pd.DataFrame]]) -> pd.DataFrame:
    """Long table config, seed, measure, value: per run, its episodes counted by the prey's two counts
    and its mean touches per episode. ``episodes``: each configuration's episode summaries (the grid's,
    its blocks')."""
    rows = []
    for config, frames in episodes.items():
        for frame in frames:
            per_seed = frame.groupby("seed").agg(
                prey_above_zero=("prey_above_zero", "sum"),
                prey_above_predator_sum=("prey_above_predator_sum", "sum"),
                touches=("touches", "mean"),
            )
            for seed, row in per_seed.iterrows():
                rows += [{"config": config, "seed": int(seed), "measure": m, "value": float(row[m])} for m in MEASURES]
    table = pd.DataFrame(rows, columns=["config", "seed", "measure", "value"])
    twice = table[table.duplicated(["config", "seed", "measure"], keep=False)]
    if not twice.empty:
        first = twice.iloc[0]
        raise ValueError(f"{first.config} seed {first.seed} has more than one run")
    return table


def readings(measures: pd.DataFrame, plan: Plan) -> pd.DataFrame:
    """One row per comparison and measure: runs paired, mean difference (treated minus baseline), its
    95 % and 90 % t intervals, p, the verdict (``incomplete`` until both configurations have seeds
    0..N-1), and Holm's adjusted p over the complete readings. The claim's direction: the prey's counts
    as ``better`` says, touches the other way; δ: ``plan.delta`` for counts, ``plan.touches_delta``."""
    wide = measures.pivot_table(index=["measure", "seed"], columns="config", values="value")
    rows = []
    for c in plan.comparisons:
        for measure in MEASURES:
            if measure == "touches" and plan.touches_delta is None:
                continue
            sign, delta = (-c.sign, plan.touches_delta) if measure == "touches" else (c.sign, plan.delta)
            row: dict[str, object] = {"comparison": c.name, "treated": c.treated, "baseline": c.baseline,
                                      "measure": measure, "better": c.better if measure != "touches" else
                                      ("lower" if c.better == "higher" else "higher")}  # fmt: skip
            pairs = pd.DataFrame()
            if {c.treated, c.baseline} <= set(wide.columns) and measure in wide.index.get_level_values(0):
                pairs = wide.loc[measure][[c.treated, c.baseline]].dropna()
            complete = all(
                sorted(measures[(measures.config == name) & (measures.measure == measure)].seed)
                == list(range(plan.runs))
                for name in (c.treated, c.baseline)
            )
            d = (pairs[c.treated] - pairs[c.baseline]).to_numpy() if len(pairs) else np.array([])
            row["pairs"] = len(d)
            if len(d) >= 2 and np.ptp(d) > 0:
                r = read(d, sign, float(delta), plan.alpha)  # type: ignore[arg-type]
                row |= {"mean": r.mean, "low": r.low, "high": r.high, "low_90": r.low_90, "high_90": r.high_90,
                        "p": r.p, "verdict": r.verdict if complete else INCOMPLETE}  # fmt: skip
            else:  # fewer than two pairs, or differences that do not vary: no t interval
                verdict = NO_SPREAD if complete and len(d) >= 2 else INCOMPLETE
                row |= {"mean": float(d.mean()) if len(d) else np.nan, "low": np.nan, "high": np.nan,
                        "low_90": np.nan, "high_90": np.nan, "p": np.nan, "verdict": verdict}  # fmt: skip
            rows.append(row)
    table = pd.DataFrame(rows)
    table["p_holm"] = np.nan
    done = table.p.notna() & (table.verdict != INCOMPLETE)
    if done.any():
        table.loc[done, "p_holm"] = holm(table.loc[done, "p"].to_numpy(dtype=float))
    return table


def cpu_check(measures: pd.DataFrame, runs: pd.DataFrame) -> pd.DataFrame:
    """Per configuration whose runs come from two kinds of CPU, #35's check before pooling them: a two-sided
    Mann-Whitney U test of the grid's runs' first count against its blocks' (``extra_report.machine_check``;
    its columns). ``runs``: config, seed, source (``extra_report.GRID_SOURCE`` or a block's name) and
    vector_capability of every run in ``measures``."""
    two = [config for config, group in runs.groupby("config", sort=False) if group.vector_capability.nunique() > 1]
    counts = measures.rename(columns={"measure": "metric"}).merge(runs, on=["config", "seed"])
    return machine_check(counts, two)


def cpu_check_markdown(check: pd.DataFrame, runs: pd.DataFrame, alpha: float) -> list[str]:
    """The check's table, each side's CPU named, and which configurations it finds differing at ``alpha``."""
    if check.empty:
        return ["Every configuration read here was trained on one kind of CPU: there is nothing to check."]

    def capability(config: str, grid: bool) -> str:
        rows = runs[(runs.config == config) & ((runs.source == GRID_SOURCE) == grid)]
        return ", ".join(sorted(set(rows.vector_capability)))

    lines = ["| configuration | the grid's runs | the blocks' runs | median prey > 0 (grid / blocks) | p |",
             "|---|---|---|---|---|"]  # fmt: skip
    for r in check.itertuples():
        grid, blocks = f"{r.grid_runs} ({capability(r.config, True)})", f"{r.new_runs} ({capability(r.config, False)})"
        lines.append(f"| `{r.config}` | {grid} | {blocks} | {r.grid_median:,.0f} / {r.new_median:,.0f} | {r.p:.2f} |")
    differ = ", ".join(f"`{c}`" for c in check[check.p < alpha].config)
    if differ:
        verdict = f"At α = {alpha} the two CPUs' runs differ for {differ}: a reading that pools them says so."
    else:
        verdict = f"No configuration's two CPUs differ at α = {alpha}: their runs are pooled, as the plan says."
    return [*lines, "", verdict]


def probe_table(probe: pd.DataFrame, resamples: int, seed: int) -> pd.DataFrame:
    """Per mode, side and window: the mean over seeds of the log-likelihood gain over frequencies, and of
    the gain over the one-step window (paired by seed), each with its bootstrap interval; accuracy."""
    per_seed = probe.groupby(["mode", "side", "history", "seed"], sort=False).mean(numeric_only=True).reset_index()
    rows = []
    for (mode, side), group in per_seed.groupby(["mode", "side"], sort=False):
        one = group[group.history == 1].set_index("seed")
        for k, g in group.groupby("history"):
            g = g.set_index("seed")
            gain = g.gain.to_numpy()
            rng = np.random.default_rng(seed)
            low, high = bootstrap_interval((gain,), np.mean, resamples, rng)
            row = {"mode": mode, "side": side, "history": int(k), "seeds": len(g), "gain": gain.mean(),
                   "gain_low": low, "gain_high": high, "accuracy": g.accuracy.mean(),
                   "accuracy_freq": g.accuracy_freq.mean()}  # fmt: skip
            if len(one):
                over = (g.gain - one.gain.loc[g.index]).to_numpy()
                low, high = bootstrap_interval((over,), np.mean, resamples, np.random.default_rng(seed))
                row |= {"over_one": over.mean(), "over_one_low": low, "over_one_high": high}
            rows.append(row)
    return pd.DataFrame(rows)


def _digits(measure: str) -> int:
    return 2 if measure == "touches" else 0


def readings_markdown(table: pd.DataFrame, runs: int) -> list[str]:
    lines = ["| comparison | measure | better | pairs | mean difference [95 %] | 90 % interval | p | Holm p | "
             "verdict |", "|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in table.itertuples():
        d = _digits(r.measure)
        verdict = f"{INCOMPLETE} ({r.pairs} of {runs})" if r.verdict == INCOMPLETE else f"**{r.verdict}**"
        verdict = NO_SPREAD if r.verdict == NO_SPREAD else verdict
        lines.append(f"| `{r.treated}` vs `{r.baseline}` | {MEASURE_NAMES[r.measure]} | {r.better} | {r.pairs} | "
                     f"{reading_cells(r, d)} | {verdict} |")  # fmt: skip
    return lines


def probe_markdown(table: pd.DataFrame) -> list[str]:
    if table.empty:
        return ["params.extra.yaml sets no `history_probe`: nothing was probed."]
    lines = ["| play | side predicting its enemies | window k | seeds | gain over frequencies [95 %] | "
             "gain over k = 1 [95 %] | accuracy | frequencies' |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in table.itertuples():
        over = "–" if r.history == 1 else interval(r.over_one, r.over_one_low, r.over_one_high, 3)
        gain = interval(r.gain, r.gain_low, r.gain_high, 3)
        lines.append(f"| {r.mode} | {r.side} | {r.history} | {r.seeds} | {gain} | "
                     f"{over} | {r.accuracy:.3f} | {r.accuracy_freq:.3f} |")  # fmt: skip
    return lines


def links_markdown(quality: pd.DataFrame, use: pd.DataFrame, configs: Sequence[str]) -> list[str]:
    """The approximator probe's two links (stage approximator's tables) for ``configs``: the trained
    history approximators and the one-step ones of the same side."""
    q = quality[quality.config.isin(configs) & (quality.relation == "enemy")]
    u = use[use.config.isin(configs)]
    if q.empty:
        return ["No trained configuration of these has a probe yet (stage approximator)."]
    lines = ["| configuration | seeds | play | gain over frequencies | accuracy | actions changed: oracle | "
             "neutral | shuffled |", "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for config in configs:
        qc, uc = q[q.config == config], u[u.config == config]
        if qc.empty:
            continue
        changed = uc.groupby("condition").actions_changed.mean()
        for mode, g in qc.groupby("mode", sort=False):
            per_seed = g.groupby("seed")[["loglik", "loglik_freq", "accuracy"]].mean()
            gain = (per_seed.loglik - per_seed.loglik_freq).mean()
            cells = " | ".join(f"{changed.get(c, np.nan):.3f}" for c in ("oracle", "neutral", "shuffled"))
            accuracy = per_seed.accuracy.mean()
            lines.append(f"| `{config}` | {len(per_seed)} | {mode} | {signed(gain, 2)} | {accuracy:.2f} | {cells} |")
    return lines


def plot_curves(episodes: Mapping[str, pd.DataFrame], sides: Mapping[str, Sequence[str]], window: int) -> Figure:
    """Touches per episode and the share of episodes with prey reward > 0, rolling mean over ``window``
    episodes, mean over each configuration's runs; one column per side's comparison set."""
    if not sides:  # no plan: the stage's figure says so
        fig, ax = plt.subplots(figsize=(6, 2))
        ax.text(0.5, 0.5, "no history_plan in params.extra.yaml: no runs to show", ha="center", va="center")
        ax.set_axis_off()
        return fig
    fig, axes = plt.subplots(2, len(sides), figsize=(6 * len(sides), 7), squeeze=False, sharex=True)
    for col, (side, configs) in enumerate(sides.items()):
        for config in configs:
            ep = episodes.get(config)
            if ep is None or ep.empty:
                continue
            runs = ep.seed.nunique()
            w = max(1, min(window, ep.episode.nunique() // 5 or 1))
            for row, column in enumerate(("touches", "prey_above_zero")):
                series = ep.pivot_table(index="episode", columns="seed", values=column).astype(float)
                rolled = series.rolling(w, min_periods=1).mean().mean(axis=1)
                axes[row, col].plot(rolled.index, rolled.to_numpy(), label=f"{config} ({runs} runs)", lw=1.2)
        axes[0, col].set_title(f"the {side}' variants" if side.endswith("s") else f"the {side}'s variants")
        axes[0, col].set_ylabel(f"touches per episode (rolling {window})")
        axes[1, col].set_ylabel(f"share of episodes with prey reward > 0 (rolling {window})")
        axes[1, col].set_xlabel("episode")
        axes[0, col].legend(fontsize=8)
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def render(
    plan: Plan | None,
    table: pd.DataFrame,
    probe: pd.DataFrame,
    links: Sequence[str],
    machines: Sequence[str],
    cpu_lines: Sequence[str],
    findings: str,
    figure: str,
) -> str:
    lines = [
        "# A history approximator and its memory-only control (issue #43)",
        "",
        "*Generated by `stages/history.py` (DVC stage `history`) from params.extra.yaml, the `maddpg` grid's "
        "summaries and the blocks' (data/extra/summary), stage history_probe's and stage approximator's tables, "
        "and the plan fixed before the runs trained (data/history_plan.md). Findings at the end, written by hand.*",
        "",
    ]
    if plan is None:
        return "\n".join([*lines, "params.extra.yaml holds no `history_plan`: nothing is read here.", ""])
    lines += [
        "## Before training: would a history predict the enemies better?",
        "",
        "Stage `history_probe` (`src/maddpgx/analysis/history_probe.py`): on the final teams of a configuration whose "
        "sides read one observation, fresh approximators of each side's enemies that read the side's first "
        "agent's last k observations, fit on the same episodes (70 %), stopped on others (10 %) and scored on "
        "the rest (20 %). *gain*: log-likelihood per step minus that of the enemies' action frequencies (nats); "
        "*gain over k = 1*: the same seed's gain minus the one-step window's. Intervals: percentile-bootstrap "
        "95 % over seeds.",
        "",
        *probe_markdown(probe),
        "",
        "## The readings",
        "",
        f"Plan: N = {plan.runs} runs of each configuration read, paired by seed; δ = {plan.delta:g} episodes "
        f"for the counts, {plan.touches_delta} touches per episode; two-sided α = {plan.alpha}. *better*: the "
        "direction of the claim for the variant's side. Until both configurations of a comparison have their N "
        "runs the row is *incomplete* and has no verdict; its interval is what the runs so far say.",
        "",
        *readings_markdown(table, plan.runs),
        "",
        f"![learning curves]({figure})",
        "",
        "## The trained approximators' two links",
        "",
        "Stage approximator's probe (reports/approximator.md's method) on the history configurations' final "
        "policies beside the one-step ones of the same side: the prediction gain over frequencies (enemies), "
        "and the share of the side's greedy actions that each replacement of the predictions changes.",
        "",
        *links,
        "",
        "## Which machine trained what",
        "",
        *machines,
        "",
        "Runs are exact per CPU vector capability (docs/determinism.md): a pair from two CPUs is a pair of two "
        "samples of each procedure. The plan's check before pooling them, #35's (reports/extra_runs.md): per "
        "configuration trained on two kinds of CPU, a two-sided Mann–Whitney U test of the grid's runs' first "
        "count (prey > 0) against its blocks'.",
        "",
        *cpu_lines,
        "",
        "## Findings",
        "",
        nested(findings),
        "",
    ]
    return "\n".join(lines)
