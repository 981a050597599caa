"""reports/calibration.md (issue #12): the calibration pilots beside the paper's ``normal`` runs.

The pilots (scripts/pilot.py) keep their summaries in reports/calibration/; scripts/calibration_report.py
renders this page from them and writes it with its figures and per-seed table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from scipy import stats

from maddpgx.analysis.calibration import (
    compare_with_paper,
    counts_from_summary,
    log_count_distance,
    mode_shares,
    paper_normal,
    projected_counts,
    starting_low,
)
from maddpgx.analysis.metrics import HIGH_MODE_ABOVE, LOW_MODE_BELOW, mode_counts, read_checked_csv, wilson_interval
from maddpgx.errors import LogError
from maddpgx.pages import plots
from maddpgx.pages.reproduction import paper_runs

SUMMARY_COLUMNS = ["seed", "bin_start", "episodes", "prey_above_zero", "prey_above_predator_sum", "prey_reward",
                   "touches", "predator_entropy", "prey_entropy"]  # fmt: skip
GREEDY_COLUMNS = ["seed", "greedy_prey_reward", "greedy_touches", "greedy_prey_outside"]
# The pattern compares every screen over the same first episodes: the shortest screen's length.
STARTING_EPISODES = 500


def _read(folder: Path, order: list[str]) -> dict[str, tuple[pd.DataFrame, pd.DataFrame | None]]:
    """Pilot name -> (summary, greedy stats), in the spec's order."""
    found = {}
    for name in order:
        path = folder / f"{name}.summary.csv"
        if path.exists():
            greedy = folder / f"{name}.greedy.csv"
            found[name] = (
                read_checked_csv(path, SUMMARY_COLUMNS, "pilot summary"),
                read_checked_csv(greedy, GREEDY_COLUMNS, "greedy stats") if greedy.exists() else None,
            )
    return found


def _ints(values: list[int]) -> str:
    return ", ".join(f"{v:,}" for v in values)


def _full_table(rows: dict[str, dict], paper: pd.DataFrame) -> str:
    low, high = mode_shares(paper["prey_above_zero"].to_numpy())
    lines = [
        "| run | prey > 0, per seed (sorted) | prey > predators' sum, per seed (sorted) "
        "| runs < 100 | 100–1,000 | > 1,000 | d(prey > 0) | d(> sum) | prey > 0 in the first 2,500 "
        "| touches / ep. at the end | entropy at the end (pred / prey) | greedy prey outside |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
        f"| **paper** `normal` | {_ints(sorted(paper['prey_above_zero']))} "
        f"| {_ints(sorted(paper['prey_above_predator_sum']))} | {low:.0%} | {1 - low - high:.0%} | {high:.0%} "
        "| 0 | 0 | — | — | — | — |",
    ]
    for name, r in rows.items():
        lines.append(
            f"| `{name}` | {_ints(r['above_zero'])} | {_ints(r['above_sum'])} | {r['low_share']:.0%} "
            f"| {1 - r['low_share'] - r['high_share']:.0%} | {r['high_share']:.0%} "
            f"| {r.get('distance_above_zero', float('nan')):.2f} "
            f"| {r.get('distance_above_sum', float('nan')):.2f} | {r['early_above_zero_share']:.0%} "
            f"| {r['final_touches']:.2f} | {_entropy(r)} | {r['greedy_outside']} |"
        )
    return "\n".join(lines)


def _code(name: str) -> str:
    """`name`, or `name` (note) for a row that is part of a pilot."""
    pilot, _, note = name.partition(" ")
    return f"`{pilot}` {note}".strip()


def _screen_table(rows: dict[str, dict]) -> str:
    lines = [
        "| screen | episodes | prey > 0, per seed (sorted) | runs < 100 | prey > 0 in the first 2,500 "
        "| entropy at the end (pred / prey) | greedy prey outside |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, r in rows.items():
        lines.append(
            f"| {_code(name)} | {r['episodes']:,} | {_ints(r['above_zero'])} | {r['low_share']:.0%} "
            f"| {r['early_above_zero_share']:.0%} | {_entropy(r)} | {r['greedy_outside']} |"
        )
    return "\n".join(lines)


def _entropy(r: dict) -> str:
    """Final entropy per team; continuous actions have none (their log holds NaN)."""
    pred, prey = r["final_predator_entropy"], r["final_prey_entropy"]
    return "— (continuous)" if pd.isna(pred) and pd.isna(prey) else f"{pred:.2f} / {prey:.2f}"


def _every_step_table(found: dict[str, tuple[pd.DataFrame, pd.DataFrame | None]], paper: pd.DataFrame) -> str:
    """Screens on Algorithm 1's schedule: per seed (in seed order) the count so far, the rate over the
    last 500 episodes, and the count that rate projects at 25,000; runs projected low beside the paper's,
    and the projection's distance d from the paper's `normal` (the full-scale table's d, on a projection)."""
    paper_counts = paper["prey_above_zero"].to_numpy()
    paper_low, _, _ = mode_counts(paper_counts)
    lines = [
        "| screen | episodes | prey > 0 so far, per seed 0–7 | rate over the last 500 (%) | projected at 25,000"
        f" | runs projected < {LOW_MODE_BELOW} (paper: {paper_low} of {len(paper)}) | d(prey > 0), projected"
        " | entropy at the end (pred/prey) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, (summary, _) in found.items():
        p = projected_counts(summary)
        low, _, _ = mode_counts(p["projected"].to_numpy())
        rates = ", ".join(f"{100 * r:.1f}" for r in p["last_rate"])
        d = log_count_distance(p["projected"].to_numpy(), paper_counts)
        lines.append(
            f"| `{name}` | {int(p['episodes'].iloc[0]):,} | {_ints(p['count'].tolist())} | {rates} "
            f"| {_ints(p['projected'].tolist())} | {low} of {len(p)} | {d:.2f} "
            f"| {_entropy(compare_with_paper(summary, paper))} |"
        )
    return "\n".join(lines)


def _share(k: int, n: int) -> str:
    """k of n with its Wilson 95 % interval, in per cent."""
    if n == 0:
        return "—"
    low, high = wilson_interval(k, n)
    return f"{k} of {n} ({100 * low:.0f}–{100 * high:.0f} %)"


@dataclass(frozen=True)
class Pattern:
    """Issue #19's test of the pattern, per configuration: the paper's low runs (prey > 0 in < 100 of
    25,000), and per every-step screen the runs starting low (prey > 0 in < 10 % of its first 500
    episodes; None for a screen too short) and the runs projected low."""

    configs: list[str]
    paper: dict[str, tuple[int, int]]  # config -> (low, runs)
    starting: dict[str, dict[str, tuple[int, int] | None]]  # pilot -> config -> (low, runs)
    projected: dict[str, dict[str, tuple[int, int, int]]]  # pilot -> config -> (low, runs, episodes)
    below: list[int]  # first-500 counts of the runs that start low
    above: list[int]  # ... and of the others

    @property
    def any_screened(self) -> bool:
        return any(len(found) > 1 for found in self.projected.values())


def _pattern(folder: Path, pilots: list[str], configs: list[str], paper_tables: pd.DataFrame) -> Pattern:
    def path(pilot: str, config: str) -> Path:  # as scripts/pilot.py names them
        return folder / (f"{pilot}.summary.csv" if config == "normal" else f"{pilot}.{config}.summary.csv")

    paper = {}
    for config in configs:
        theirs = paper_runs(paper_tables, config, "prey_above_zero")
        paper[config] = (mode_counts(theirs)[0] if theirs else 0, len(theirs))
    starting: dict[str, dict[str, tuple[int, int] | None]] = {}
    projected: dict[str, dict[str, tuple[int, int, int]]] = {}
    below: list[int] = []
    above: list[int] = []
    for pilot in pilots:
        starting[pilot], projected[pilot] = {}, {}
        for config in configs:
            if not path(pilot, config).exists():
                continue
            summary = read_checked_csv(path(pilot, config), SUMMARY_COLUMNS, "pilot summary")
            episodes = int(counts_from_summary(summary)["episodes"].min())
            starting[pilot][config] = None  # too short to compare over the same first episodes
            if episodes >= STARTING_EPISODES:
                early = starting_low(summary, STARTING_EPISODES)
                first = counts_from_summary(summary, STARTING_EPISODES)["prey_above_zero"]
                below += first[early].tolist()
                above += first[~early].tolist()
                starting[pilot][config] = (int(early.sum()), len(early))
            runs = projected_counts(summary)["projected"].to_numpy()
            projected[pilot][config] = (mode_counts(runs)[0], len(runs), episodes)
    return Pattern(configs, paper, starting, projected, below, above)


def _pattern_table(pattern: Pattern) -> str:
    """The paper's share of low runs beside each every-step screen's runs starting low and projected
    low, Wilson intervals on all."""
    if not pattern.any_screened:
        return "None yet: `python scripts/pilot.py port_every_step --config CONFIG --episodes 500 --out pilots/x`."
    screened = [p for p, found in pattern.projected.items() if found]
    head = "| configuration | paper: runs < 100 |" + "".join(
        f" `{p}`: runs starting low | `{p}`: runs projected < 100 |" for p in screened
    )
    lines = [head, "|---|---|" + "---|---|" * len(screened)]
    for config in pattern.configs:
        cells = []
        for pilot in screened:
            if config not in pattern.projected[pilot]:
                cells += ["—", "—"]
                continue
            start = pattern.starting[pilot][config]
            cells.append("—" if start is None else _share(*start))
            low, runs, episodes = pattern.projected[pilot][config]
            cells.append(f"{_share(low, runs)}, {episodes:,} ep.")
        lines.append(f"| `{config}` | {_share(*pattern.paper[config])} | " + " | ".join(cells) + " |")

    def span(counts: list[int]) -> str:
        return f"{min(counts):,}–{max(counts):,}" if counts else "none"

    gap = (
        f"\n\nThe screened runs' episodes with prey reward > 0 in their first {STARTING_EPISODES:,}:\n"
        f"{span(pattern.below)} in the {len(pattern.below)} that start low, {span(pattern.above)} in the other "
        f"{len(pattern.above)}."
    )
    order = [line for line in (_order_agreement(pattern, pilot) for pilot in screened) if line]
    return "\n".join(lines) + gap + ("\n\n" + "\n".join(order) if order else "")


def _order_agreement(pattern: Pattern, pilot: str, fewest: int = 3) -> str:
    """Whether a screen orders the configurations as the paper does: Spearman's rank correlation
    between the paper's share of low runs and the screen's share starting low, over the
    configurations both have (none where fewer than ``fewest``); scipy's p is the t approximation,
    rough at so few configurations and with ties."""
    shares = {c: s for c, s in pattern.starting[pilot].items() if s is not None and pattern.paper[c][1] > 0}
    if len(shares) < fewest:
        return ""
    paper = [pattern.paper[c][0] / pattern.paper[c][1] for c in shares]
    ours = [low / runs for low, runs in shares.values()]
    if len(set(paper)) == 1 or len(set(ours)) == 1:  # one side gives every configuration one share: no order
        return f"The order across configurations, `{pilot}` against the paper: undefined (equal shares)."
    rho, p = stats.spearmanr(paper, ours)
    return (
        f"The order across configurations, `{pilot}` against the paper: Spearman's ρ {rho:.2f}"
        f" (two-sided p {p:.2f}) over the {len(shares)} configurations screened."
    )


def _plot_pattern(pattern: Pattern) -> Figure:
    """Per configuration, the paper's share of low runs beside each screen's share starting low, each
    with its Wilson 95 % interval: whether the order across configurations is the paper's. (Drawn
    here, not in maddpgx.pages.plots, which the committed grid's plot stages track.)"""
    series = {"paper: prey > 0 in < 100 of 25,000 episodes": pattern.paper}
    for pilot, found in pattern.starting.items():
        series[f"{pilot}: starting low, prey > 0 in < 10 % of the first 500"] = {
            c: v for c, v in found.items() if v is not None
        }
    fig, ax = plt.subplots(figsize=(8.0, 3.6))
    width = 0.5 / max(1, len(series) - 1)
    for k, (label, shares) in enumerate(series.items()):
        x, y, err = [], [], []
        for i, config in enumerate(pattern.configs):
            if config not in shares or shares[config][1] == 0:
                continue
            low, runs = shares[config]
            lo, hi = wilson_interval(low, runs)
            x.append(i - 0.25 + k * width)
            y.append(low / runs)
            err.append((low / runs - lo, hi - low / runs))
        ax.errorbar(x, y, yerr=np.array(err).T if err else None, fmt="x" if k == 0 else "o",
                    color="black" if k == 0 else f"C{k - 1}", capsize=3, lw=1, label=label)  # fmt: skip
    ax.set_xticks(range(len(pattern.configs)), pattern.configs, rotation=30, ha="right", fontsize=8)
    ax.set_ylim(-0.03, 1.03)
    ax.set_ylabel("share of runs low\n(Wilson 95 %)")
    # two columns: one row of five screens' labels is wider than the axes, and a wide png shrinks them
    ax.legend(fontsize=7, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=min(2, len(series)), frameon=False)
    return fig


def _early_sign(full: dict[str, tuple[pd.DataFrame, pd.DataFrame | None]], first: int, share: float = 0.04) -> str:
    """Does a run's share of episodes with prey reward > 0 over its first episodes already say which
    side of ``share`` it ends on? (4 % lies between the modes: the paper's low runs are below 0.3 %,
    its 436-episode run at 1.7 %, the rest above 6 %.)"""
    agree = total = 0
    missed = []
    for name, (summary, _) in full.items():
        early = counts_from_summary(summary, first_episodes=first)
        final = counts_from_summary(summary)
        early_low = early["prey_above_zero"] / early["episodes"] < share
        final_low = final["prey_above_zero"] / final["episodes"] < share
        agree += int((early_low == final_low).sum())
        total += len(final)
        missed += [f"`{name}` seed {seed}" for seed in final.index[early_low != final_low]]
    line = (
        f"The early sign: a run whose prey reward is > 0 in fewer than {share:.0%} of its first {first:,} "
        f"episodes ends below {share:.0%} of all its episodes, and one above stays above, in {agree} of the "
        f"{total} full-scale runs"
    )
    return line + (f"; not in {', '.join(missed)} (low early, escaped later)." if missed else ".")


@dataclass
class CalibrationPage:
    """reports/calibration.md's text, its per-seed table and its figures (named in ``folder``)."""

    text: str
    per_seed: pd.DataFrame
    figures: dict[str, Figure]


def render(folder: Path, spec: dict, findings: str, paper_tables: pd.DataFrame, configs: list[str]) -> CalibrationPage:
    """The page from the pilots' summaries in ``folder`` ({full,screens}/NAME.summary.csv and
    NAME.greedy.csv, written by scripts/pilot.py), their descriptions (``spec``: data/calibration/pilots.yaml),
    the findings written by hand, the paper's tables and params.yaml's configurations (the pattern's rows)."""
    figures: dict[str, Figure] = {}
    order = list(spec["pilots"])
    paper = paper_normal(paper_tables)
    full, screens = _read(folder / "full", order), _read(folder / "screens", order)
    # Screens on Algorithm 1's schedule (an update round at every env step) get a table of their own.
    every_step = {
        n: v for n, v in screens.items() if (spec["pilots"][n].get("set") or {}).get("train.update_every") == 1
    }
    screens = {n: v for n, v in screens.items() if n not in every_step}
    if not full:
        raise LogError(f"{folder}/full: no pilot summaries (run scripts/pilot.py first)")

    def rows(found: dict[str, tuple[pd.DataFrame, pd.DataFrame | None]]) -> dict[str, dict]:
        out = {}
        for name, (summary, greedy) in found.items():
            r = compare_with_paper(summary, paper)
            r["greedy_outside"] = (
                "—" if greedy is None else f"{(greedy['greedy_prey_outside'] > 0.5).sum()} of {len(greedy)}"
            )
            out[name] = r
        return out

    full_rows, screen_rows = rows(full), rows(screens)
    # The full-scale pilots' first episodes, beside the screens of the same length.
    screen_length = max((r["episodes"] for r in screen_rows.values()), default=0)
    if screen_length:
        note = f"(first {screen_length:,} of the full run)"
        head = {
            f"{name} {note}": (summary[summary["bin_start"] < screen_length], None)
            for name, (summary, _) in full.items()
        }
        screen_rows = {**rows(head), **screen_rows}
    per_seed = pd.concat(
        {name: counts_from_summary(s).join(g.set_index("seed")) if g is not None else counts_from_summary(s)
         for name, (s, g) in full.items()},
        names=["pilot"],
    )  # fmt: skip
    counts = {name: counts_from_summary(s) for name, (s, _) in full.items()}
    figures["counts.png"] = plots.plot_calibration_counts(counts, paper)
    figures["curves.png"] = plots.plot_calibration_curves({n: s for n, (s, _) in full.items()})
    if screens:
        figures["screens.png"] = plots.plot_calibration_curves({n: s for n, (s, _) in screens.items()})

    pattern = _pattern(folder / "screens", list(every_step), configs, paper_tables)
    if pattern.any_screened:
        figures["pattern.png"] = _plot_pattern(pattern)
    pattern_figure = (
        "![per configuration: the paper's share of low runs beside the screens' share starting low]"
        "(calibration/pattern.png)"
        if pattern.any_screened
        else ""
    )

    def changes(pilot: dict) -> str:
        return ", ".join(f"`{k}: {'null' if v is None else v}`" for k, v in (pilot.get("set") or {}).items()) or "—"

    about = "\n".join(
        f"| `{name}` | {p.get('about', '')} | {changes(p)} |"
        for name, p in spec["pilots"].items()
        if name in full or name in screens or name in every_step
    )
    page = f"""# Calibration: which of the paper's open choices reproduce its regime (`normal`)

Written by `scripts/calibration_report.py` from the pilots' summaries in `reports/calibration/`
(each pilot: `python scripts/pilot.py NAME`; settings in `data/calibration/pilots.yaml`).

{findings}
## The pilots

Each is today's settings before this calibration (`defaults` in `data/calibration/pilots.yaml`:
original MADDPG's recipe — Gumbel-softmax exploration, warm-up 25,600 transitions, logit penalty
1e-3, gradient clipping 0.5 — on mpe2's shaped reward) with the listed changes.

| pilot | what it is | changes |
|---|---|---|
{about}

## Full scale: 8 seeds × 25,000 episodes, beside the paper's `normal` runs

Modes as in the paper: a run is *low* with < {LOW_MODE_BELOW} episodes of prey reward > 0 and *high*
with > {HIGH_MODE_ABOVE:,}. d is the mean |log10(1 + ours) − log10(1 + paper)| over the sorted per-seed
counts (the 1-Wasserstein distance of the log-counts; 1.0 is a factor of ten per run). "Greedy prey
outside": runs whose final prey, played greedily for 20 episodes, spends more than half its steps
beyond the arena's edge (|x| or |y| > 1). Entropy at the end: over the last 500 episodes (ln 5 = 1.61
is uniform, ≈ 0 a policy collapsed onto one action).

{_full_table(full_rows, paper)}

![per-seed counts beside the paper's](calibration/counts.png)

![per seed: share of episodes with prey reward > 0, and action entropy, per 500 episodes](calibration/curves.png)

{_early_sign(full, 5000)}

One greedy episode of each full-scale pilot's final policies, of the seed whose greedy prey does worst (does
the prey stay inside the arena?):

{" ".join(f"![{name}](calibration/full/{name}.episode.png)" for name in full)}

## Screens: the first episodes only

{_screen_table(screen_rows) if screens else "None."}

{"![screens: share of episodes with prey reward > 0, and action entropy](calibration/screens.png)" if screens else ""}

## Screens on Algorithm 1's schedule: an update round at every env step

Algorithm 1 updates every agent inside the step loop, 100 times original MADDPG's schedule; a full run
is ≈ 19 h per configuration on the Xeon of `benchmarks/RESULTS.md` and days on an AVX2-only box, so these
are screens. A run that stays as it is ends near its count so
far plus its rate over the screen's last 500 episodes times the episodes left: that projection is what
the low-run column counts, and d is the full-scale table's distance from the paper's `normal` taken on
it (a 500-episode screen projects from its early rate, before the predators collapse, so its d
compares with screens of the same length, not with a full run's).

{_every_step_table(every_step, paper) if every_step else "None yet."}

### The pattern across configurations

The paper's share of low runs differs by configuration, from 0 of 2 (`pred_online_all`) to 8 of 8
(`prey_dropout_critic`): the same game on the same schedule should show the same order. Per
configuration, the paper's runs < 100 (its first printed table with the configuration) beside each
every-step screen's runs that start low and runs whose projection at 25,000 is < 100 (Wilson 95 %
intervals). A run *starts low* when its prey reward is > 0 in fewer than 10 % of its first 500
episodes: not a projection (`normal`'s screen shows that 2 of its 3 such runs escape by 1,500), but
the one share that 500-episode screens can compare while exploration still leaks:

{_pattern_table(pattern)}

{pattern_figure}

Per-seed counts and greedy statistics of every full-scale pilot: `reports/calibration/per_seed_counts.csv`;
per seed and 500 episodes: `reports/calibration/{{full,screens}}/NAME.summary.csv`; one greedy episode of
each pilot's final policies: `reports/calibration/{{full,screens}}/NAME.episode.png`.
"""
    return CalibrationPage(page, per_seed, figures)
