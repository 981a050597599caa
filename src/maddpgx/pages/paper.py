"""reports/PAPER.md (issue #62): the MADDPG paper's figures beside ours on its own setup, as
maddpgx.analysis.paper reads them; this module only renders."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from maddpgx.analysis.paper import COLLAPSED_BELOW, SAVE_RATE
from maddpgx.pages.common import interval, signed
from maddpgx.pages.games import curve_band

GAMES = {
    "simple_speaker_listener": "Cooperative communication (simple_speaker_listener)",
    "simple_spread": "Cooperative navigation (simple_spread, N = 3)",
    "simple_tag": "Predator-prey (simple_tag)",
    "simple_adversary": "Physical deception (simple_adversary)",
    "simple_crypto": "Covert communication (simple_crypto)",
}
LABELS = {
    "target_reached": "target reached (share)",
    "distance": "distance (mean over the steps)",
    "collisions": "collisions (pairs a step)",
    "touches": "touches per episode",
    "good_success": "good agents' success (share)",
    "adversary_success": "adversary's success (share)",
    "bob_over_eve": "Bob's success − Eve's (share)",
}
# The training log's columns a measure's learning curve reads (the episodes file's names), and their scale.
CURVES = {
    "target_reached": ("good_success", 1.0),
    "distance": ("good_distance_mean", 1.0),
    "collisions": ("collisions", 1 / 50),  # mpe2's count over 25 steps, a pair twice: pairs a step
    "touches": ("touches", 1.0),
    "good_success": ("good_success", 1.0),
    "adversary_success": ("adversary_success", 1.0),
    "bob_over_eve": ("bob_over_eve", 1.0),  # maddpgx.analysis.paper.curve_columns
}


def _digits(measure: str) -> int:
    return 2 if measure == "touches" else 3


def number(x: float, digits: int) -> str:
    """A measured value, unsigned but for its minus sign (a difference is ``signed``'s)."""
    return f"{x:.{digits}f}".replace("-", "−")


def level(mean: float, low: float, high: float, digits: int) -> str:
    """A measured level with its interval, unsigned (a difference is ``interval``'s, signed)."""
    return f"{number(mean, digits)} [{number(low, digits)}, {number(high, digits)}]"


def figures_markdown(figures: pd.DataFrame, game: str) -> list[str]:
    rows = figures[figures.game == game]
    lines = ["| measure | configuration | the paper | ours: mean [95 % interval] (runs) | the paper's figure |",
             "|---|---|---|---|---|"]  # fmt: skip
    for r in rows.itertuples():
        digits = _digits(r.measure)
        ours = "not trained yet" if r.where == "not run" else f"{level(r.mean, r.low, r.high, digits)} ({r.n})"
        outside = f"{r.where} it ({r.gap_in_delta:.1f} δ)"
        where = {"inside": "inside our interval", "not run": "–"}.get(r.where, outside)
        lines.append(f"| {LABELS[r.measure]} | `{r.config}` | {r.paper:g} | {ours} | {where} |")
    return lines


PILOT = {"extend": " (provisional: the pilot extends it to plan.max_runs pairs; those seeds are not trained yet)",
         "extended": " (the pilot extended it)", "": ""}


def readings_markdown(readings: pd.DataFrame, game: str) -> list[str]:
    rows = readings[readings.game == game]
    lines = ["| treated vs baseline | side | measure | pairs | mean difference [95 % interval] | p | verdict |",
             "|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows.itertuples():
        kind = "" if r.primary else " (secondary)"
        p = "–" if pd.isna(r.p) else f"{r.p:.3f}"
        diff = "–" if pd.isna(r.mean) else interval(r.mean, r.low, r.high, _digits(r.measure))
        verdict = f"{r.verdict}{PILOT[r.pilot] if r.verdict != 'not run' else ''}"
        lines.append(f"| `{r.treated}` vs `{r.baseline}` | {r.side} | {LABELS[r.measure]}{kind} | {r.n} | {diff} | "
                     f"{p} | {verdict} |")  # fmt: skip
    return lines


def screens_markdown(screens: pd.DataFrame, game: str) -> list[str]:
    """maddpgx.analysis.paper.mark_cpus's rows of ``game``: a screen paired across CPUs is marked †."""
    rows = screens[screens.game == game]
    if rows.empty:
        return []
    lines = ["| measure | configuration | screen: the one departure | ours | effect on it [95 % interval] | verdict |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows.itertuples():
        digits = _digits(r.measure)
        ours = "–" if pd.isna(r.value) else f"{r.value:.{digits}f}"
        diff = "–" if pd.isna(r.mean) else interval(r.mean, r.low, r.high, digits)
        mark = " †" if r.cpus else ""
        lines.append(f"| {LABELS[r.measure]} | `{r.config}` | {r.screen}{mark} | {ours} | {diff} | {r.verdict} |")
    crossed = sorted(set(rows.cpus[rows.cpus != ""]))
    if crossed:
        lines += ["", f"† trained on another CPU than the setup's run it is paired with ({'; '.join(crossed)}): the "
                  "pair shares its seeds, not its trajectories (runs part across vector widths within a few hundred "
                  "episodes), so its spread is that of two independent samples."]  # fmt: skip
    return lines


def gaps_markdown(gaps: pd.DataFrame, game: str) -> list[str]:
    """maddpgx.analysis.paper.gap_bounds's rows of ``game``, a line each: how far the paper's figure lies from
    ours, which screens move ours, and how much of the gap the screens could close at most."""
    lines = []
    for r in gaps[gaps.game == game].itertuples():
        d = _digits(r.measure)
        moved = "; ".join(f"{name} {signed(mean, d)}" for name, mean in r.moves) or "none"
        read = f"{r.read} of {r.planned} screens read" + ("" if r.read == r.planned else ": provisional")
        if r.read == 0:
            lines.append(f"- {LABELS[r.measure]}, `{r.config}`: the paper's {r.paper:g} lies {signed(r.gap, d)} from "
                         f"ours ({r.ours:.{d}f}); no screen read yet.")  # fmt: skip
            continue
        so_far = "" if r.read == r.planned else "so far "
        verdict = ("**the screens could close it**" if r.share >= 1 else
                   f"**bounded: {so_far}the screened choices close at most {r.share * 100:.1f} % of it**; the rest "
                   "lies in choices not screened")  # fmt: skip
        toward = np.sign(r.gap)
        together = (f"the most any one moves ours toward the paper's is {signed(r.largest_bound * toward, d)} "
                    f"({r.largest}); all of them together, were their effects to add, "
                    f"{signed(r.together_bound * toward, d)}")  # fmt: skip
        if not pd.isna(r.all_at_once):
            together += f"; #51's recipe, all of them at once, {signed(r.all_at_once * toward, d)}"
        lines.append(f"- {LABELS[r.measure]}, `{r.config}`: the paper's {r.paper:g} lies {signed(r.gap, d)} from "
                     f"ours ({r.ours:.{d}f}); {read}; moving it: {moved}; {together}: {verdict}.")  # fmt: skip
    return lines


WHO = {"trained": "the run's", "chance": "chance", "still": "standing still", "chaser": "the scripted chaser"}


WORLDS = {"released": "released (3 / 4)", "accel 20/25": "commented out (20 / 25)"}


def chance_markdown(chance: pd.DataFrame, chaser: pd.DataFrame) -> list[str]:
    """maddpgx.analysis.paper.chance_play's table and beside_chaser's line a figure and world: predator-prey's
    trained sides against opponents that do not learn."""
    if chance.empty:
        return []
    lines = ["### Against opponents that do not learn (stage paper_chance: a diagnostic beside the plan)", "",
             "Not one of the plan's readings (added after predator-prey's first runs, to tell a learner that "
             "cannot chase from an environment that does not allow the paper's count): each run's own side "
             "against chance (uniform soft samples), a prey standing still or a scripted chaser "
             "(maddpgx.rl.chance: a fixed pursuit law, a reference, not an optimum), sampled as in the "
             "evaluation; the last rows play no run's policies, the very last at the accelerations (predators / "
             "prey) that openai's simple_tag.py leaves commented out beside the released ones.", "",
             "| run | predators | prey | accelerations | touches per episode [95 % interval] (runs) |",
             "|---|---|---|---|---|"]  # fmt: skip
    for r in chance.itertuples():
        run = r.run if r.run.startswith("(") else f"`{r.run}`"
        touches = level(r.mean, r.low, r.high, 2)
        lines.append(f"| {run} | {WHO[r.predators]} | {WHO[r.prey]} | {WORLDS[r.world]} | {touches} ({r.n}) |")
    lines.append("")
    where = {"above": "above", "below": "below", "inside": "within"}
    for config, rows in chaser.groupby("config", sort=False):
        cells = "; ".join(f"{where[r.where]} the {r.chaser:.2f} [{r.chaser_low:.2f}, {r.chaser_high:.2f}] it "
                          f"reaches at the {WORLDS[r.world]} accelerations" for r in rows.itertuples())  # fmt: skip
        first = rows.iloc[0]
        ours = ("its run is not trained yet" if pd.isna(first.ours_still) else
                f"our trained predators reach {first.ours_still:.2f} against that prey (released)")  # fmt: skip
        lines.append(f"- `{config}`: the paper's {first.paper:g} touches lie, against what the scripted chaser "
                     f"reaches on a prey that never moves, {cells}; {ours}.")  # fmt: skip
    return [*lines, ""]


def reports_markdown(reports: pd.DataFrame, game: str) -> list[str]:
    """maddpgx.analysis.paper.against_reports' rows of a game: our runs beside what openai/maddpg's own code gave
    its users, in the units its train.py prints."""
    rows = reports[reports.game == game]
    if rows.empty:
        return []
    lines = ["### Against openai/maddpg's own code, as its users report it (not one of the plan's readings)", "",
             f"openai/maddpg's experiments/train.py prints the mean over the last {SAVE_RATE:,} training episodes "
             "of the episode's reward summed over every agent; ours below is the same quantity from our training "
             "episodes, every seed (a user's report is one run: no spread).", ""]  # fmt: skip
    for r in rows.itertuples():
        ours = level(r.mean, r.low, r.high, 1)
        lines.append(f"- `{r.config}`: ours {ours} over {r.runs} seeds (lowest {number(r.lowest, 1)}, highest "
                     f"{number(r.highest, 1)}; {r.at_or_below} of {r.runs} at or below the report); {r.source}: "
                     f"{number(r.reported, 1)}; {r.paper_source}: {number(r.paper, 1)}.")  # fmt: skip
    return [*lines, ""]


def plot_curves(episodes: Mapping[str, pd.DataFrame], measures: list[str], game: str, window: int) -> Figure:
    """Each measure's learning curve per configuration: the rolling mean over ``window`` training episodes,
    the mean over runs with a 95 % band, so that convergence by the last episode can be seen."""
    curves = {measure: CURVES[measure] for measure in measures}  # a measure without a curve is a KeyError
    fig, axes = plt.subplots(1, max(1, len(curves)), figsize=(4.6 * max(1, len(curves)), 3.6), squeeze=False)
    for i, (config, ep) in enumerate(episodes.items()):
        for ax, (measure, (column, scale)) in zip(axes[0], curves.items(), strict=False):
            band = curve_band(ep, column, window)
            label = f"{config} ({ep.seed.nunique()})"
            ax.plot(band.episode, band["mean"] * scale, lw=1, color=f"C{i % 10}", label=label)
            ax.fill_between(band.episode, band.low * scale, band.high * scale, color=f"C{i % 10}", alpha=0.2, lw=0)
            ax.set_title(f"{LABELS[measure]} (rolling {window})", fontsize=8)
            ax.set_xlabel("episode")
            ax.grid(alpha=0.3)
    if episodes:
        axes[0, 0].legend(fontsize=6)
    title = "training, mean over runs with a 95 % band" if episodes else "no run trained yet"
    fig.suptitle(f"{GAMES[game]}: {title}", fontsize=9)
    fig.tight_layout()
    return fig


def headline(figures: pd.DataFrame, direction: Mapping[str, str], game: str, gaps: pd.DataFrame) -> str:
    """One line for the README: the paper's figures beside ours, the direction verdict, and the most of a gap
    the screens read so far could close (maddpgx.analysis.paper.gap_bounds)."""
    parts = []
    for r in figures[figures.game == game].itertuples():
        ours = "not trained yet" if r.where == "not run" else f"{r.mean:.{_digits(r.measure)}f}"
        parts.append(f"{r.measure} `{r.config}` {r.paper:g} vs {ours}")
    line = f"{GAMES[game]}: {'; '.join(parts)}; direction: {direction.get(game, 'not run')}"
    read = gaps[(gaps.game == game) & (gaps.read > 0)]
    if not read.empty:
        provisional = "" if (read.read == read.planned).all() else ", so far"
        line += f"; the screens close at most {read.share.max() * 100:.0f} % of a gap{provisional}"
    return line


@dataclass
class PaperReading:
    """What maddpgx.analysis.paper read, for the page: ``figures`` (the evaluation window's; ``secondary``, the
    same read on greedy play and the training window), the comparisons' ``readings`` and each game's
    ``direction``, the ``screens`` and their ``gaps`` (gap_bounds), predator-prey's ``chance`` play and the
    figures ``beside_chaser``, each run's end-of-training ``entropies``, and our runs ``against_reports`` of
    openai/maddpg's own code."""

    figures: pd.DataFrame
    secondary: Mapping[str, pd.DataFrame]
    readings: pd.DataFrame
    direction: Mapping[str, str]
    screens: pd.DataFrame
    gaps: pd.DataFrame
    chance: pd.DataFrame
    chaser: pd.DataFrame
    entropies: pd.DataFrame
    reports: pd.DataFrame


def render(r: PaperReading, machines: Mapping[str, str], trained: int, planned: int, curves: Mapping[str, str],
           sizes: Mapping[str, float], last_episodes: int) -> str:  # fmt: skip
    """The page. ``machines``: each trained run's CPU; ``curves``: each game's figure file, relative to the page;
    ``sizes``: each run's bytes in git a seed; ``last_episodes``: the window ``r.entropies`` was read over."""
    figures, readings, direction, screens, entropies = r.figures, r.readings, r.direction, r.screens, r.entropies
    out = ["# The MADDPG paper's own table, on its own setup (issue #62)", "",
           "*Generated by stages/paper.py from data/paper_plan.md's reading (params.paper.yaml), the runs in "
           "data/paper/summary and their evaluation (stage paper_eval: data/paper/eval). Primary window: "
           "4,000 episodes a run after training, each agent sampling its policy as in training.*", "",
           f"{trained} of the plan's {planned} runs (the grid's and the screens') are trained and committed.",
           ""]  # fmt: skip
    for game in GAMES:
        verdict = direction.get(game, "not run")
        out += [f"## {GAMES[game]}", "", f"**Direction (the plan's verdict): {verdict}.**", ""]
        out += [*figures_markdown(figures, game), ""]
        for window, table in r.secondary.items():
            rows = table[(table.game == game) & (table["where"] != "not run")]
            if not rows.empty:
                cells = "; ".join(f"{LABELS[f.measure]} `{f.config}` {f.mean:.{_digits(f.measure)}f}"
                                  f" ({f.where})" for f in rows.itertuples())  # fmt: skip
                out += [f"- {window}: {cells}"]
        out += ["", *readings_markdown(readings, game), ""]
        screen_lines = screens_markdown(screens, game)
        if screen_lines:
            out += ["### Why ours differs: the screens", "", *screen_lines, ""]
            gap_lines = gaps_markdown(r.gaps, game)
            if gap_lines:
                out += ["What the screens say of each gap (a screen's bound: the most its 95 % interval lets it "
                        "move ours toward the paper's figure):", "", *gap_lines, ""]  # fmt: skip
        if game == "simple_tag":
            out += chance_markdown(r.chance, r.chaser)
        out += reports_markdown(r.reports, game)
        if game in curves:
            out += [f"![{GAMES[game]}: learning curves]({curves[game]})", ""]
    if machines:
        out += ["## The runs", "",
                f"Each run's CPU, what git keeps of it (episodes and policies, per seed; the plan: at most 0.5 MB) "
                f"and each side's action entropy over its last {last_episodes:,} training episodes, the mean over "
                f"seeds with the seeds below {COLLAPSED_BELOW} nats (collapsed onto one action).", "",
                "| run | CPU | MB in git a seed | action entropy, nats (seeds collapsed) |",
                "|---|---|---|---|"]  # fmt: skip
        for key, cpu in sorted(machines.items()):
            sides = entropies[entropies.run == key]
            cell = "; ".join(f"{e.side} {e.entropy:.2f} ({e.collapsed} of {e.runs})" for e in sides.itertuples())
            out += [f"| `{key}` | {cpu} | {sizes[key] / 1e6:.2f} | {cell or '–'} |"]
        out += [""]
    out += ["## For the README", "", *[f"- {headline(figures, direction, game, r.gaps)}" for game in GAMES], ""]
    return "\n".join(out)


