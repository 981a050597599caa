"""The extra runs read by the plan fixed before they trained (issue #35; data/plan.md).

Pure functions from episode summaries to tables and a page:

* :func:`pooled_counts`: every run's two counts, the grid's own seeds and each block's;
* :func:`machine_check`: per configuration, do the grid's runs and the blocks' (trained on other
  CPUs) differ more than chance would say? A two-sided Mann-Whitney U test of their first count;
* :func:`readings`: per target comparison and count, the paired reading (maddpgx.analysis.power.read) on the
  grid's seeds alone and, once every configuration has the plan's N runs, on all N, with
  Holm-adjusted p-values over the N-run readings and the power the plan expected beside what the
  N runs gave;
* :func:`plot_differences`: the per-seed differences behind each reading, with its intervals and δ;
* :func:`claims_at_n`: what the N-run readings change in the grid's claims (reports/GRIDS.md).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")  # files only; no display

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from scipy import stats

from maddpgx.analysis.metrics import METRICS, counts_per_seed
from maddpgx.analysis.power import HOLDS, REVERSED, Reading, holm, paired_power, read
from maddpgx.extra_runs import ExtraRuns, Plan
from maddpgx.pages.common import nested

GRID_SOURCE = "grid"  # the `source` of the grid's own runs in pooled_counts
NO_SPREAD = "no spread"


def pooled_counts(grid: Mapping[str, pd.DataFrame], blocks: Mapping[str, tuple[str, pd.DataFrame]]) -> pd.DataFrame:
    """Long table: config, seed, source (``grid`` or the block's name), metric, value. ``grid``: the
    grid's episode summaries by configuration; ``blocks``: (configuration, summary) by block name."""
    parts = [(config, GRID_SOURCE, ep) for config, ep in grid.items()]
    parts += [(config, name, ep) for name, (config, ep) in blocks.items()]
    rows = []
    for config, source, ep in parts:
        for seed, row in counts_per_seed(ep).iterrows():
            for metric in METRICS:
                rows.append({"config": config, "seed": int(seed), "source": source, "metric": metric,
                             "value": int(row[metric])})  # fmt: skip
    counts = pd.DataFrame(rows, columns=["config", "seed", "source", "metric", "value"])
    twice = counts[counts.duplicated(["config", "seed", "metric"], keep=False)]
    if not twice.empty:
        first = twice.iloc[0]
        raise ValueError(f"{first.config} seed {first.seed} is in more than one source: {sorted(set(twice.source))}")
    return counts


def machine_check(counts: pd.DataFrame, configs: Sequence[str], metric: str = METRICS[0]) -> pd.DataFrame:
    """Per configuration: the grid's runs against the blocks' runs on ``metric``, two-sided Mann-Whitney U
    (exact for small samples, as scipy chooses); p is NaN where either side has no runs."""
    rows = []
    for config in configs:
        values = counts[(counts.config == config) & (counts.metric == metric)]
        grid = values[values.source == GRID_SOURCE].value.to_numpy()
        new = values[values.source != GRID_SOURCE].value.to_numpy()
        u, p = (np.nan, np.nan)
        if len(grid) and len(new):
            test = stats.mannwhitneyu(grid, new, alternative="two-sided")
            u, p = float(test.statistic), float(test.pvalue)
        rows.append({"config": config, "grid_runs": len(grid), "new_runs": len(new),
                     "grid_median": float(np.median(grid)) if len(grid) else np.nan,
                     "new_median": float(np.median(new)) if len(new) else np.nan, "u": u, "p": p})  # fmt: skip
    return pd.DataFrame(rows)


def _differences(counts: pd.DataFrame, treated: str, baseline: str, metric: str, seeds: Sequence[int]) -> np.ndarray:
    wide = counts[counts.metric == metric].pivot(index="seed", columns="config", values="value")
    return (wide.loc[list(seeds), treated] - wide.loc[list(seeds), baseline]).to_numpy(dtype=float)


def _read(d: np.ndarray, sign: int, plan: Plan) -> Reading:
    """maddpgx.analysis.power.read, or a reading of NaNs with verdict "no spread" where the differences do not vary
    (a t interval does not exist; tiny schedules, not the plan's runs)."""
    try:
        return read(d, sign, plan.delta, plan.alpha)
    except ValueError:
        nan = float("nan")
        return Reading(len(d), float(np.mean(d)), nan, nan, nan, nan, nan, NO_SPREAD)


def _power(effect: float, sd: float, plan: Plan) -> float:
    return paired_power(effect, sd, plan.runs, plan.alpha) if sd > 0 else float("nan")


def seeds_in(counts: pd.DataFrame, config: str) -> list[int]:
    return sorted(set(counts[counts.config == config].seed))


def complete(counts: pd.DataFrame, plan: Plan) -> bool:
    """Whether every configuration the plan reads has its seeds 0 .. N-1, no more and no fewer."""
    return all(seeds_in(counts, c) == list(range(plan.runs)) for c in plan.configs())


def readings(counts: pd.DataFrame, plan: Plan, grid_seeds: Sequence[int]) -> pd.DataFrame:
    """Per comparison and count: the reading on the grid's seeds (``at8_*``) and, when the plan's N runs
    are all in, on all of them (``atN_*``, NaN and verdict "" until then); the power the plan expected
    (the grid's mean effect and spread at N runs) and that effect's power with the N runs' spread."""
    full = complete(counts, plan)
    check = machine_check(counts, plan.configs()).set_index("config").p
    new_seeds = [s for s in range(plan.runs) if s not in set(grid_seeds)]
    rows = []
    for c in plan.comparisons:
        for metric in METRICS:
            d8 = _differences(counts, c.treated, c.baseline, metric, grid_seeds)
            at8 = _read(d8, c.sign, plan)
            sd8 = float(np.std(d8, ddof=1))
            row = {"comparison": c.name, "metric": metric, "n8": at8.n, "at8_mean": at8.mean, "at8_low": at8.low,
                   "at8_high": at8.high, "at8_p": at8.p, "at8_verdict": at8.verdict, "sd8": sd8,
                   "power_planned": _power(at8.mean, sd8, plan)}  # fmt: skip
            if full:
                dn = _differences(counts, c.treated, c.baseline, metric, range(plan.runs))
                atn = _read(dn, c.sign, plan)
                sdn = float(np.std(dn, ddof=1))
                row |= {"n": atn.n, "atN_mean": atn.mean, "atN_low": atn.low, "atN_high": atn.high,
                        "atN_low90": atn.low_90, "atN_high90": atn.high_90, "atN_p": atn.p,
                        "atN_verdict": atn.verdict, "sdN": sdn,
                        "power_with_sdN": _power(at8.mean, sdn, plan)}  # fmt: skip
                # The plan: where a configuration's two machines' runs differ, the blocks' runs alone too.
                if (check[[c.treated, c.baseline]] < plan.alpha).any():
                    new = _read(_differences(counts, c.treated, c.baseline, metric, new_seeds), c.sign, plan)
                    row |= {"new_n": new.n, "new_mean": new.mean, "new_low": new.low, "new_high": new.high,
                            "new_verdict": new.verdict}  # fmt: skip
            rows.append(row)
    table = pd.DataFrame(rows)
    if full:
        readable = table["atN_p"].notna()  # Holm over the readings that have a p-value
        table["atN_p_holm"] = np.nan
        table.loc[readable, "atN_p_holm"] = holm(table.loc[readable, "atN_p"].to_list())
    return table


def readings_frame(extra: ExtraRuns, counts: pd.DataFrame, grid_seeds: Sequence[int]) -> pd.DataFrame:
    """reports/extra_readings.csv: :func:`readings` with the grid's name first; no rows without a plan."""
    if extra.plan is None:
        return pd.DataFrame(columns=["grid", "comparison", "metric"])
    table = readings(counts, extra.plan, grid_seeds)
    table.insert(0, "grid", extra.grid)
    return table


def plot_differences(counts: pd.DataFrame, plan: Plan | None, grid_seeds: Sequence[int]) -> Figure:
    """A panel per comparison and count: each seed's difference (treated − baseline), the grid's seeds
    and, once all N are in, every seed, coloured by who trained them; beside each sample its mean and
    95 % t interval, and the plan's ±δ band. With no plan, one panel that says so."""
    if plan is None:
        fig, ax = plt.subplots(figsize=(5, 1))
        ax.text(0.5, 0.5, "params.extra.yaml holds no plan: nothing is read", ha="center", va="center")
        ax.set_axis_off()
        return fig
    full = complete(counts, plan)
    metrics = list(METRICS)
    fig, axes = plt.subplots(len(plan.comparisons), len(metrics), figsize=(5.2 * len(metrics),
                             3.6 * len(plan.comparisons)), squeeze=False)  # fmt: skip
    grid_set = set(grid_seeds)
    for row, c in zip(axes, plan.comparisons, strict=True):
        for ax, metric in zip(row, metrics, strict=True):
            samples = [(f"{len(grid_seeds)} runs\n(the grid's)", list(grid_seeds))]
            if full:
                samples.append((f"{plan.runs} runs", list(range(plan.runs))))
            verdicts = []
            for x, (_, seeds) in enumerate(samples):
                d = _differences(counts, c.treated, c.baseline, metric, seeds)
                ours = np.array([s in grid_set for s in seeds])
                jitter = np.linspace(-0.15, 0.15, len(seeds))  # by seed, no RNG: the same picture every time
                ax.scatter(x + jitter[ours], d[ours], s=14, color="tab:blue", label="grid's seeds" if x == 0 else None)
                if (~ours).any():
                    ax.scatter(x + jitter[~ours], d[~ours], s=14, color="tab:orange", label="extra seeds")
                r = _read(d, c.sign, plan)
                if np.isfinite(r.low):
                    ax.errorbar(x + 0.3, r.mean, yerr=[[r.mean - r.low], [r.high - r.mean]], fmt="o", color="black",
                                capsize=3, label="mean, 95 % t" if x == 0 else None)  # fmt: skip
                verdicts.append(f"{len(seeds)} runs: {r.verdict}")
            ax.axhspan(-plan.delta, plan.delta, color="grey", alpha=0.15, label="±δ")
            ax.axhline(0, color="black", lw=0.8)
            ax.set_xticks(range(len(samples)), [name for name, _ in samples])
            ax.set_xlim(-0.5, 1.7)
            ax.set_title(f"{c.name}, {metric}\n" + " → ".join(verdicts), fontsize=9)
            ax.set_ylabel("treated − baseline (episodes)", fontsize=8)
            ax.grid(axis="y", alpha=0.3)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig


def claims_at_n(claims: pd.DataFrame, table: pd.DataFrame, metric_of_table: Mapping[int, str]) -> pd.DataFrame:
    """The grid's comparisons in ``claims`` (maddpgx.pages.grids.claims_by_source, one row per claim, table,
    comparison and source) that the plan read at N runs (``table``: :func:`readings_frame`), each with its
    8-run text and N-run reading; no rows until the N-run readings exist."""
    columns = ["claim", "table", "comparison", "metric", "text", "n", "atN_mean", "atN_low", "atN_high",
               "atN_verdict", "excludes_zero"]  # fmt: skip
    if table.empty or "atN_verdict" not in table:
        return pd.DataFrame(columns=columns)
    grid = claims[claims.source == table.grid.iloc[0]].copy()
    grid["metric"] = grid.table.map(metric_of_table)
    read_at_n = table[["comparison", "metric", "n", "atN_mean", "atN_low", "atN_high", "atN_verdict"]]
    merged = grid.drop(columns=["n", "excludes_zero"]).merge(read_at_n, on=["comparison", "metric"])
    merged["excludes_zero"] = merged.atN_verdict.isin([HOLDS, REVERSED])
    return merged[columns].reset_index(drop=True)


def render_claims_at_n(claims: pd.DataFrame, table: pd.DataFrame, metric_of_table: Mapping[int, str],
                       statements: Mapping[str, str]) -> list[str]:  # fmt: skip
    """GRIDS.md's section on the extra runs: the comparisons the plan read at N beside their 8-run
    reading, and what that does to each claim's count of decided comparisons. ``statements``: claim
    key -> its statement. No lines without a plan."""
    if table.empty:
        return []
    grid = table.grid.iloc[0]
    lines = ["## The prey's open comparisons with more runs (issue #35)", ""]
    at_n = claims_at_n(claims, table, metric_of_table)
    if at_n.empty:
        return [*lines, f"The plan's extra `{grid}` runs are not all in yet, so nothing above changes; "
                "reports/extra_runs.md gives the progress.", ""]  # fmt: skip
    runs = int(at_n.n.iloc[0])
    grid_claims = claims[claims.source == grid]
    runs8 = int(grid_claims.n.iloc[0])
    lines += [f"The `{grid}` grid's comparisons that the plan fixed before the extra runs trained (data/plan.md) "
              f"read again at {runs} runs per configuration: paired by seed, 95 % t intervals, the plan's "
              f"verdicts (reports/extra_runs.md). The sections above keep the {runs8}-run comparisons as they are.", "",
              f"| claim | table | comparison | {runs8} runs: improvement [95 % CI]; P(better) | "
              f"{runs} runs: mean [95 % t] | plan's verdict |", "|---|---|---|---|---|---|"]  # fmt: skip
    for r in at_n.itertuples():
        lines.append(f"| {r.claim} | {r.table} | {r.comparison} | {r.text} | {_fmt(r.atN_mean)} [{_fmt(r.atN_low)}, "
                     f"{_fmt(r.atN_high)}] | **{r.atN_verdict}** |")  # fmt: skip
    lines += ["", f"Comparisons with a 95 % interval that excludes zero, per claim, at {runs8} runs and with the "
              f"{runs}-run readings in place of the {runs8}-run ones:", "",
              f"| claim | {grid}, {runs8} runs: decided | with {runs} runs where read: decided |",
              "|---|---|---|"]  # fmt: skip
    for claim in dict.fromkeys(at_n.claim):
        mine = grid_claims[grid_claims.claim == claim]
        read_here = at_n[at_n.claim == claim]
        keys = set(zip(read_here.table, read_here.comparison, strict=True))
        others = mine[[(t, c) not in keys for t, c in zip(mine.table, mine.comparison, strict=True)]]
        decided = int(others.excludes_zero.sum() + read_here.excludes_zero.sum())
        lines.append(f"| {claim}. {statements[claim]} | {int(mine.excludes_zero.sum())} of {len(mine)} | "
                     f"{decided} of {len(mine)} |")  # fmt: skip
    return [*lines, ""]


def _fmt(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:+,.0f}".replace("-", "−")


def _num(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:,.0f}"


def _power_text(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:.2f}"


def _p(x: float) -> str:
    return "–" if np.isnan(x) else f"{x:.3f}" if x >= 0.001 else f"{x:.1e}"


HEADER = (
    "Generated by `stages/extra_runs.py` (DVC stage `extra_runs`) from params.extra.yaml, the grid's summaries "
    "and the blocks' (data/extra/summary)."
)


def _machines(extra: ExtraRuns, machines: Mapping[str, Mapping[str, str]], configs: Sequence[str],
              grid_seeds: Sequence[int]) -> list[str]:  # fmt: skip
    """The table of which machine trained which runs: the grid's, then each block's."""
    grid = extra.grid_machine
    cpu, capability = (grid.cpu, grid.vector_capability) if grid is not None else ("not recorded", "not recorded")
    lines = ["| runs | configuration | seeds | CPU | vector capability |", "|---|---|---|---|---|"]
    if grid_seeds:
        names = ", ".join(f"`{c}`" for c in configs)
        lines.append(f"| the grid's | {names} | {_ranges(grid_seeds)} | {cpu} | {capability} |")
    for name, block in extra.blocks.items():
        m = machines[name]
        lines.append(f"| block `{name}` | `{block.config}` | {_ranges(block.seeds)} | {m['cpu']} | "
                     f"{m['vector_capability']} |")  # fmt: skip
    return lines


def render(extra: ExtraRuns, counts: pd.DataFrame, table: pd.DataFrame, machines: Mapping[str, Mapping[str, str]],
           plan_text: str, findings: str, grid_seeds: Sequence[int]) -> str:  # fmt: skip
    """reports/extra_runs.md: progress, the machines and their check, the readings (``table``:
    :func:`readings_frame` of the same counts), the findings (by hand) and the plan itself; with no plan
    in params.extra.yaml, the blocks and their machines only."""
    plan = extra.plan
    if plan is None:
        configs = list(dict.fromkeys(b.config for b in extra.blocks.values()))
        lines = [f"# Extra runs on the `{extra.grid}` grid", "", f"*{HEADER}*", "",
                 "params.extra.yaml holds no plan, so nothing is read here: the blocks and their machines.", "",
                 *_machines(extra, machines, configs, [])]  # fmt: skip
        return "\n".join(lines) + "\n"
    configs = plan.configs()
    full = complete(counts, plan)
    lines = [f"# Extra runs on the `{extra.grid}` grid, read by the plan fixed before they trained (issue #35)", "",
             f"*{HEADER} The plan is at the end of this page, as committed before the first extra run trained.*", "",
             "## Runs in", "", "| configuration | runs | of the plan's | seeds |", "|---|---|---|---|"]  # fmt: skip
    for config in configs:
        seeds = seeds_in(counts, config)
        lines.append(f"| `{config}` | {len(seeds)} | {plan.runs} | {_ranges(seeds)} |")
    lines += ["", "## Which machine trained which runs", "",
              "Runs are exact per CPU vector capability, not across (docs/determinism.md), so the grid's seeds "
              "and the blocks' are one sample of one procedure only if the CPU does not shift the counts. "
              "The check: per configuration, a two-sided Mann–Whitney U test of the grid's runs' first count "
              f"(prey reward > 0) against the blocks' (α = {plan.alpha}; with three tests, one rejection is "
              "within chance at about 14 %).", "", *_machines(extra, machines, configs, grid_seeds)]  # fmt: skip
    lines += ["", "| configuration | grid's runs | median | blocks' runs | median | U | p | differ at α? |",
              "|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in machine_check(counts, configs).itertuples():
        differs = "–" if np.isnan(r.p) else "yes" if r.p < plan.alpha else "no"
        lines.append(f"| `{r.config}` | {r.grid_runs} | {_num(r.grid_median)} | {r.new_runs} | {_num(r.new_median)} | "
                     f"{_num(r.u)} | {_p(r.p)} | {differs} |")  # fmt: skip
    lines += ["", "## The target comparisons", "",
              "Paired by seed, treated − baseline, in episodes; 95 % t intervals. The verdicts are "
              f"the plan's: *holds*, *reversed*, *no effect larger than δ* (δ = {plan.delta:,.0f}, TOST at "
              f"α = {plan.alpha}: the 90 % interval inside [−δ, +δ]) or *undecided*."]  # fmt: skip
    if not full:
        lines += ["", f"**No verdict at N yet:** the plan reads all {plan.runs} runs of each configuration at once "
                  "and nothing before (no look at a partial sample decides anything). Below, the grid's own "
                  f"{len(grid_seeds)} runs, read the same way."]  # fmt: skip
    head = f"| comparison | count | {len(grid_seeds)} runs: mean [95 %] | p | verdict |"
    rule = "|---|---|---|---|---|"
    if full:
        head += f" {plan.runs} runs: mean [95 %] | 90 % | p | Holm p | verdict |"
        rule += "---|---|---|---|---|"
    lines += ["", head, rule]
    for r in table.itertuples():
        row = (f"| `{r.comparison}` | {r.metric} | {_fmt(r.at8_mean)} [{_fmt(r.at8_low)}, {_fmt(r.at8_high)}] | "
               f"{_p(r.at8_p)} | {r.at8_verdict} |")  # fmt: skip
        if full:
            row += (f" {_fmt(r.atN_mean)} [{_fmt(r.atN_low)}, {_fmt(r.atN_high)}] | [{_fmt(r.atN_low90)}, "
                    f"{_fmt(r.atN_high90)}] | {_p(r.atN_p)} | {_p(r.atN_p_holm)} | **{r.atN_verdict}** |")  # fmt: skip
        lines.append(row)
    if full and "new_n" in table:
        lines += ["", "The machine check rejected for a configuration these comparisons read, so, as the plan says, "
                  "the blocks' runs alone too:", "", "| comparison | count | blocks' runs | mean [95 %] | verdict |",
                  "|---|---|---|---|---|"]  # fmt: skip
        for r in table.dropna(subset=["new_n"]).itertuples():
            lines.append(f"| `{r.comparison}` | {r.metric} | {r.new_n:.0f} | {_fmt(r.new_mean)} [{_fmt(r.new_low)}, "
                         f"{_fmt(r.new_high)}] | {r.new_verdict} |")  # fmt: skip
    lines += ["", "Each seed's difference behind these readings (blue: the grid's seeds; orange: the extra seeds, "
              "once all are in), with each sample's mean and 95 % t interval and the band ±δ:", "",
              "![Per-seed differences of the target comparisons](extra_runs.png)"]  # fmt: skip
    lines += ["", "### Power: what the plan expected and what the runs gave", "",
              f"The plan's power is the paired t-test's at {plan.runs} runs for the grid's mean effect and its "
              "spread of differences (σ); beside it, the same effect's power with the spread the N runs show.", "",
              "| comparison | count | effect (grid's mean) | σ, grid's runs | power planned | σ, N runs | "
              "power with that σ |", "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in table.itertuples():
        given = f"{_num(r.sdN)} | {_power_text(r.power_with_sdN)}" if full else "– | –"
        lines.append(f"| `{r.comparison}` | {r.metric} | {_fmt(r.at8_mean)} | {_num(r.sd8)} | "
                     f"{_power_text(r.power_planned)} | {given} |")  # fmt: skip
    lines += ["", nested(findings.rstrip("\n")), "", "## The plan, as committed before the runs", "",
              nested(nested(plan_text.rstrip("\n")))]  # fmt: skip
    return "\n".join(lines) + "\n"


def _ranges(seeds: Sequence[int]) -> str:
    """``[0, 1, 2, 5]`` as "0–2, 5"."""
    spans: list[list[int]] = []
    for seed in sorted(seeds):
        if spans and seed == spans[-1][1] + 1:
            spans[-1][1] = seed
        else:
            spans.append([seed, seed])
    return ", ".join(f"{a}–{b}" if b > a else f"{a}" for a, b in spans) or "none"
