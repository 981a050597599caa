"""reports/GAMES.md and its figures: issue #51's plan read on the games grid (maddpgx.analysis.games's
tables in, markdown and matplotlib figures out; no file is read here)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from scipy import stats

from maddpgx.analysis.games import CURVES, DEFAULT_CURVES, EXTEND, INCOMPLETE, MEASURES, PRIMARY, measure
from maddpgx.analysis.power import EQUIVALENT
from maddpgx.games_params import GamesParams
from maddpgx.pages.common import interval, nested, reading_cells, signed

GAME_TITLES = {
    "simple_adversary": "Physical deception (simple_adversary)",
    "simple_push": "Keep-away (simple_push)",
    "simple_crypto": "Covert communication (simple_crypto)",
    "simple_tag": "Predator-prey (simple_tag)",
}
# What the MADDPG paper reports of each game (Lowe et al. 2017, arXiv 1706.02275): its direction; the
# figures themselves are not transcribed here (no copy of the paper is stored with the project).
PAPER = {
    "simple_adversary": "§5, Fig. 3 and its physical-deception table: MADDPG beats DDPG on either side",
    "simple_push": "§5, Fig. 3 (normalised team scores): MADDPG beats DDPG on either side",
    "simple_crypto": "§5, its covert-communication table: MADDPG's Bob and Alice against DDPG's Eve, and the reverse",
    "simple_tag": "§5, Fig. 3 and its predator-prey table (touches per episode): MADDPG beats DDPG on either side",
}


EQUIVALENT_TEXT = "no effect larger than δ"


def _digits(game: str, name: str) -> int:
    return 2 if measure(game, name).kind in ("reward", "touches") else 3


def _threshold(t: float) -> str:
    return "" if pd.isna(t) else f" (t = {t:g})"


def _verdict(r: object) -> str:
    v = r.verdict  # type: ignore[attr-defined]
    if v == INCOMPLETE:
        return f"{INCOMPLETE} ({r.pairs} of {r.runs})"  # type: ignore[attr-defined]
    if v == EXTEND:
        return f"extend to {r.runs} runs ({r.pairs} so far)"  # type: ignore[attr-defined]
    if v == EQUIVALENT and not pd.isna(r.low) and (r.low > 0 or r.high < 0):  # type: ignore[attr-defined]
        better = (r.low > 0) == (r.better == "higher")  # type: ignore[attr-defined]
        return f"**{EQUIVALENT_TEXT}** (below δ, {'better' if better else 'worse'})"
    return v if v == "–" else f"**{EQUIVALENT_TEXT if v == EQUIVALENT else v}**"


def readings_markdown(table: pd.DataFrame, game: str) -> list[str]:
    """The planned readings of ``game`` at its stated threshold (the rows with a verdict), primary first."""
    rows = table[(table.game == game) & (table.verdict != "–")] if not table.empty else table
    if rows.empty:
        return ["No planned comparison of this game has both its configurations trained yet."]
    lines = ["| comparison | side | measure | better | pairs | mean difference [95 %] | 90 % | p | Holm p | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|"]  # fmt: skip
    for r in rows.itertuples():
        d = _digits(game, r.measure)
        label = measure(game, r.measure).label + _threshold(r.threshold) + (" ★" if r.primary else "")
        lines.append(f"| {r.family}: `{r.treated}` vs `{r.baseline}` | {r.side} | {label} | {r.better} | {r.pairs} | "
                     f"{reading_cells(r, d)} | {_verdict(r)} |")  # fmt: skip
    return lines


def thresholds_markdown(table: pd.DataFrame, game: str, thresholds: Sequence[float]) -> list[str]:
    """Each thresholded measure's paired difference at every threshold of ``game`` (the stated first),
    with its 95 % interval: how a reading moves with the threshold (no verdicts off the stated one)."""
    rows = table[(table.game == game) & table.threshold.notna()] if not table.empty else table
    if rows.empty:
        return []
    head = " | ".join(f"t = {t:g}" + (" (stated)" if i == 0 else "") for i, t in enumerate(thresholds))
    lines = [f"| comparison | measure | better | {head} |", "|---|---|---|" + "---|" * len(thresholds)]
    for (treated, baseline, name), g in rows.groupby(["treated", "baseline", "measure"], sort=False):
        at = {round(r.threshold, 6): r for r in g.itertuples()}
        cells = [(lambda r: interval(r.mean, r.low, r.high, 3) if r is not None else "–")(at.get(round(t, 6)))
                 for t in thresholds]  # fmt: skip
        better = g.better.iloc[0]
        lines.append(
            f"| `{treated}` vs `{baseline}` | {measure(game, name).label} | {better} | " + " | ".join(cells) + " |"
        )
    return lines


def outcomes_markdown(measures: pd.DataFrame, game: str, configs: Sequence[str]) -> list[str]:
    """Per configuration, each measure's mean over its runs with a 95 % t interval over seeds."""
    rows = measures[measures.game == game]
    if rows.empty:
        return ["Nothing of this game has trained yet."]
    shown = [m for m in MEASURES[game] if m.name in set(rows.measure)]
    columns = []
    for m in shown:  # a thresholded measure at the stated threshold, the first of run_measures' rows
        ts = list(dict.fromkeys(rows[rows.measure == m.name].threshold.dropna())) or [np.nan]
        columns.append((m, ts[0]))
    header = " | ".join(f"{m.label}{_threshold(t)}" for m, t in columns)
    lines = [f"| configuration | runs | {header} |", "|---|---|" + "---|" * len(columns)]
    for config in configs:
        c = rows[rows.config == config]
        if c.empty:
            continue
        cells = []
        for m, t in columns:
            v = c[(c.measure == m.name) & (c.threshold.isna() if pd.isna(t) else np.isclose(c.threshold, t))].value
            cells.append(_meaninterval(v.to_numpy(dtype=float), _digits(game, m.name)))
        lines.append(f"| `{config}` | {c.seed.nunique()} | " + " | ".join(cells) + " |")
    return lines


def _meaninterval(values: np.ndarray, digits: int) -> str:
    if len(values) < 2 or np.ptp(values) == 0:
        return f"{values.mean():.{digits}f}" if len(values) else "–"
    ci = stats.ttest_1samp(values, 0.0).confidence_interval(0.95)
    return f"{values.mean():.{digits}f} [{ci.low:.{digits}f}, {ci.high:.{digits}f}]"


def agreement_markdown(agreement: pd.DataFrame, game: str) -> list[str]:
    rows = agreement[agreement.game == game]
    lines = [f"The MADDPG paper: {PAPER[game]}.", ""]
    if rows.empty:
        return [*lines, "This grid: not read yet (family A's configurations have not all trained)."]
    lines += ["| side | family A's two primary verdicts | this grid |", "|---|---|---|"]
    lines += [f"| {r.side} | {r.verdicts} | **{r.agreement}** |" for r in rows.itertuples()]
    return lines


def favoured_markdown(favoured: pd.DataFrame, game: str) -> list[str]:
    rows = favoured[favoured.game == game]
    if rows.empty:
        return ["Not read yet: `ddpg`, `good_maddpg` and `adversary_maddpg` have not all trained."]
    r = next(rows.itertuples())
    d = _digits(game, r.measure)
    return [f"On {measure(game, r.measure).label}, against a DDPG opponent ({r.pairs} pairs): the good side gains "
            f"{signed(r.good_gain, d)} from MADDPG, the adversary {signed(r.adversary_gain, d)} (signed so that "
            f"positive helps the side); their difference {interval(r.difference, r.low, r.high, d)}: MADDPG's "
            f"critic favours **{r.favours}**."]  # fmt: skip


CROSSPLAY_MEASURE = {"simple_adversary": ("good_success", "good agent at the goal"),
                     "simple_push": ("good_reward", "the good agent's reward per episode"),
                     "simple_crypto": ("good_success", "Bob right"),
                     "simple_tag": ("touches", "touches per episode")}  # fmt: skip


def crossplay_markdown(crossplay: pd.DataFrame, game: str) -> list[str]:
    """The game's cross-play matrix: each adversary configuration (rows) against each good one (columns),
    the good team's primary measure, mean over every seed pair (greedy)."""
    rows = crossplay[crossplay.game == game] if "game" in crossplay else crossplay.iloc[0:0]
    name, label = CROSSPLAY_MEASURE[game]
    if rows.empty or name not in rows:
        return ["Fewer than two trained configurations of this game play one observation at a time: no cross-play."]
    matrix = rows.pivot_table(index="adversary_config", columns="good_config", values=name, aggfunc="mean")
    order = list(dict.fromkeys(rows.adversary_config))
    matrix = matrix.reindex(index=order, columns=order)
    digits = 2 if name in ("good_reward", "touches") else 3
    lines = [f"{label.capitalize()}, greedy, mean over every seed pair ({rows.adversary_seed.nunique()} × "
             f"{rows.good_seed.nunique()}); the diagonal is each configuration's own pairs.", "",
             "| adversary \\ good | " + " | ".join(f"`{c}`" for c in order) + " |",
             "|---|" + "---|" * len(order)]  # fmt: skip
    for a in order:
        cells = [f"**{matrix.loc[a, g]:.{digits}f}**" if a == g else f"{matrix.loc[a, g]:.{digits}f}" for g in order]
        lines.append(f"| `{a}` | " + " | ".join(cells) + " |")
    return lines


def probe_outcomes(game: str) -> list[str]:
    """The measures the probe's link 2 shows of a game: each side's primary measure, good's first."""
    return list(dict.fromkeys([PRIMARY[game]["good"], PRIMARY[game]["adversary"]]))


def probe_markdown(quality: pd.DataFrame, use: pd.DataFrame, game: str, episodes: int) -> list[str]:
    """#36's two links on the game's MADDPGX configurations, from maddpgx.pages.approximator's
    ``quality_table`` and ``use_table`` (with :func:`probe_outcomes`) of stage games_probe's tables."""
    if game == "simple_tag":
        return ["simple_tag's MADDPGX runs are the maddpg grid's (`pred`, `prey`): reports/approximator.md "
                "probes them."]  # fmt: skip
    if quality.empty or game not in set(quality.grid):
        return ["No trained configuration of this game has a MADDPGX side yet."]
    q = quality[(quality.grid == game) & (quality.relation == "enemy")]
    u = use[use.grid == game]
    outcomes = probe_outcomes(game)
    lines = [
        f"Each trained configuration with a MADDPGX side: its final teams, {episodes} episodes per seed and "
        "condition (maddpgx.analysis.probe, as reports/approximator.md reads simple_tag). Intervals: "
        "percentile-bootstrap 95 % over seeds.",
        "",
        "**Does the approximator predict?** The mean log-likelihood (nats per step) of the action each enemy "
        "took, against the enemy's own action frequencies over the same episodes (the best prediction that "
        "ignores the state); *gain* above 0: the approximator reads something of the state. *greedy*: both "
        "sides play their argmax actions; *explore*: both act as in training, where the approximator learned.",
        "",
        "| configuration | MADDPGX side | play | log-lik | frequencies | gain [95 %] | accuracy | frequencies' |",
        "|---|---|---|---|---|---|---|---|",
    ]
    sides = u.drop_duplicates("config").set_index("config").side
    for r in q.itertuples():
        gain = interval(r.gain, r.gain_low, r.gain_high, 2)
        loglik, freq = (f"{x:.2f}".replace("-", "−") for x in (r.loglik, r.loglik_freq))
        lines.append(f"| `{r.config}` | {sides.get(r.config, '–')} | {r.mode} | {loglik} | {freq} | {gain} | "
                     f"{r.accuracy:.2f} | {r.accuracy_freq:.2f} |")  # fmt: skip
    labels = [measure(game, o).label for o in outcomes]
    lines += [
        "",
        "**Does the actor use the predictions?** Greedy play with the side's approximator input replaced: "
        "*oracle*, the enemies' true actions at that step (what perfect prediction could give this actor); "
        "*neutral*, uniform over actions; *shuffled*, the predictions of the same step of another episode. "
        "*actions changed*: the share of the side's actions the replacement changes on the unchanged episodes' "
        "own states; then each side's primary measure, replaced minus unchanged, paired by seed.",
        "",
        "| configuration | replaced by | actions changed | "
        + "".join(f"{label} (unchanged) | Δ [95 %] | " for label in labels).rstrip(" "),
        "|---|---|---|" + "---|---|" * len(outcomes),
    ]
    for r in u.itertuples():
        cells = [f"{getattr(r, f'{o}_unchanged'):.{_digits(game, o)}f} | "
                 + interval(getattr(r, f"{o}_diff"), getattr(r, f"{o}_low"), getattr(r, f"{o}_high"), _digits(game, o))
                 for o in outcomes]  # fmt: skip
        lines.append(f"| `{r.config}` | {r.condition} | {r.actions_changed:.2f} | " + " | ".join(cells) + " |")
    return lines


def plot_outcomes(measures: pd.DataFrame, game: str, configs: Sequence[str]) -> Figure:
    """Each read measure at the stated threshold: every run's value (dots) and the mean with its 95 % t
    interval, per configuration."""
    shown = [m for m in MEASURES[game] if m.read]
    fig, axes = plt.subplots(1, len(shown), figsize=(3.2 * len(shown), 3.6), squeeze=False)
    rows = measures[measures.game == game]
    present = [c for c in configs if c in set(rows.config)]
    for ax, m in zip(axes[0], shown, strict=True):
        values = rows[rows.measure == m.name]
        stated = list(dict.fromkeys(values.threshold.dropna()))[:1]  # run_measures gives the stated one first
        if stated:
            values = values[np.isclose(values.threshold, stated[0])]
        for x, config in enumerate(present):
            v = values[values.config == config].value.to_numpy(dtype=float)
            ax.scatter(np.full(len(v), x) + np.linspace(-0.15, 0.15, len(v)), v, s=10, alpha=0.6, color="tab:blue")
            if len(v) >= 2 and np.ptp(v) > 0:
                ci = stats.ttest_1samp(v, 0.0).confidence_interval(0.95)
                ax.errorbar(
                    x + 0.3, v.mean(), yerr=[[v.mean() - ci.low], [ci.high - v.mean()]], fmt="o", color="k", ms=4
                )
        ax.set_xticks(range(len(present)), present, rotation=60, ha="right", fontsize=7)
        ax.set_title(m.label + (f" (t = {stated[0]:g})" if stated else ""), fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{GAME_TITLES[game]}: the last episodes of training, per run", fontsize=9)
    fig.tight_layout()
    return fig


def plot_thresholds(table: pd.DataFrame, game: str) -> Figure:
    """The thresholded primary readings' mean differences with 95 % intervals at each threshold."""
    rows = table[(table.game == game) & table.threshold.notna() & table.read]
    fig, ax = plt.subplots(figsize=(7, 3.6))
    if rows.empty:
        ax.text(0.5, 0.5, "no thresholded reading yet", ha="center", va="center")
        ax.set_axis_off()
        return fig
    labels = []
    for i, ((treated, baseline, name), g) in enumerate(rows.groupby(["treated", "baseline", "measure"], sort=False)):
        g = g.sort_values("threshold")
        for j, r in enumerate(g.itertuples()):
            yerr = None if pd.isna(r.low) else [[r.mean - r.low], [r.high - r.mean]]
            label = f"t = {r.threshold:g}" if i == 0 else None
            ax.errorbar(i + (j - 1) * 0.2, r.mean, yerr=yerr, fmt="os^"[j % 3], color=f"C{j}", ms=4, label=label)
        labels.append(f"{treated} vs {baseline}\n{measure(game, name).label}")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(range(len(labels)), labels, rotation=60, ha="right", fontsize=6)
    ax.set_ylabel("mean difference (treated − baseline)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title(f"{GAME_TITLES[game]}: how the readings move with the threshold", fontsize=9)
    fig.tight_layout()
    return fig


def curve_band(episodes: pd.DataFrame, column: str, window: int) -> pd.DataFrame:
    """Per episode: the mean over seeds of each seed's rolling mean of ``column`` over ``window`` episodes,
    and its 95 % t band over seeds (the mean alone where one seed)."""
    series = episodes.pivot_table(index="episode", columns="seed", values=column).astype(float)
    w = max(1, min(window, len(series) // 5 or 1))
    rolled = series.rolling(w, min_periods=w).mean().dropna()
    n = rolled.shape[1]
    mean = rolled.mean(axis=1)
    half = stats.t.ppf(0.975, n - 1) * rolled.std(axis=1, ddof=1) / np.sqrt(n) if n > 1 else 0.0 * mean
    return pd.DataFrame({"episode": rolled.index, "mean": mean.to_numpy(), "low": (mean - half).to_numpy(),
                         "high": (mean + half).to_numpy()})  # fmt: skip


def plot_curves(episodes: Mapping[str, pd.DataFrame], game: str, window: int) -> Figure:
    """Learning curves per configuration: the game's CURVES (maddpgx.analysis.games: the team rewards and the
    plan's primary measures), rolling mean over ``window`` episodes, mean over seeds with a 95 % band.
    ``episodes``: with the derived columns (maddpgx.analysis.games.curve_columns)."""
    columns = CURVES.get(game, DEFAULT_CURVES)
    fig, axes = plt.subplots(1, len(columns), figsize=(4.6 * len(columns), 3.6), squeeze=False)
    for i, (config, ep) in enumerate(episodes.items()):
        for ax, (column, label) in zip(axes[0], columns, strict=True):
            band = curve_band(ep, column, window)
            ax.plot(band.episode, band["mean"], lw=1, color=f"C{i % 10}", label=f"{config} ({ep.seed.nunique()})")
            ax.fill_between(band.episode, band.low, band.high, color=f"C{i % 10}", alpha=0.2, lw=0)
            ax.set_title(f"{label} (rolling {window})", fontsize=8)
            ax.set_xlabel("episode")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=6)
    fig.suptitle(f"{GAME_TITLES[game]}: mean over runs, 95 % band", fontsize=9)
    fig.tight_layout()
    return fig


def signs_markdown(signs: pd.DataFrame | None, game: str | None = None) -> list[str]:
    """Where greedy play's readings keep the training window's sign: one game's line, or (``game`` None) the
    whole grid's."""
    if signs is None or signs.empty:
        return []
    rows = signs if game is None else signs[signs.game == game]
    if rows.empty:
        return []
    parts = []
    for kind in ("primary", "secondary"):
        part = rows[rows.kind == kind]
        if part.empty:
            continue
        flips, readings = int(part.flips.sum()), int(part.readings.sum())
        verdicts = part[part.flips > 0].groupby("verdict", sort=False).flips.sum()
        said = "; ".join(f"{n} of them *{v.replace('delta', 'δ')}*" for v, n in verdicts.items())
        parts.append(f"{kind} readings: {flips} of {readings} change sign" + (f" ({said} on training's window)"
                                                                             if flips else ""))  # fmt: skip
    where = "" if game is None else " here"
    return [f"Greedy play against the training window{where}, among the readings with a verdict: "
            + "; ".join(parts) + ".", ""]


def render(
    games: GamesParams,
    trained: Mapping[str, Sequence[str]],
    measures: pd.DataFrame,
    table: pd.DataFrame,
    greedy_table: pd.DataFrame,
    crossplay: pd.DataFrame,
    agreement: pd.DataFrame,
    favoured: pd.DataFrame,
    machines: Mapping[tuple[str, str], str],
    figures: Mapping[str, Sequence[str]],
    findings: str,
    probe: tuple[pd.DataFrame, pd.DataFrame] = (pd.DataFrame(), pd.DataFrame()),
    probe_episodes: int = 0,
    signs: pd.DataFrame | None = None,
) -> str:
    """The page. ``probe``: maddpgx.pages.approximator's quality and use tables of every game (``grid``: the
    game), from stage games_probe, played ``probe_episodes`` episodes per seed and condition. ``signs``:
    maddpgx.analysis.games.sign_agreement of the two windows' readings."""
    plan = games.plan
    assert plan is not None
    planned = sum(len(c) for c in games.grid_configs.values())
    done = sum(len(trained.get(g, [])) - len(plan.grid_runs.get(g, {})) for g in games.grid_configs)
    lines = [
        "# The games grid: MADDPG against DDPG, and MADDPGX, on every competitive MPE game (issue #51)",
        "",
        "*Generated by `stages/games.py` (DVC stage `games`) from params.games.yaml, the games grid's summaries "
        "(data/games/summary) and, for simple_tag's MADDPG runs, the maddpg grid's; read by the plan fixed before "
        "the grid's first run (data/games_plan.md). Findings at the end, written by hand.*",
        "",
        f"**Trained: {done} of the plan's {planned} configurations** × {plan.runs} runs × 25,000 episodes, on "
        "original MADDPG's recipe. Measures: the last "
        f"{plan.window:,} training episodes of each run (exploring play: MADDPG's policy as it acts). δ: "
        f"{plan.delta.share} for shares of episodes, {plan.delta.reward} for a team's reward per episode, "
        f"{plan.delta.touches} touches per episode; α = {plan.alpha}. A reading's verdict: *holds* / *reversed* "
        "(the 95 % interval off zero), *no effect larger than δ* (the 90 % interval inside ±δ; it wins over the "
        "other two, and its sign is given), *undecided*. ★: the comparison's primary measure (Holm p over the "
        "primary readings). Only the stated threshold gets a verdict; the others show how the reading moves.",
        "",
        *signs_markdown(signs),
    ]
    for game in games.grid_configs:
        configs = list(trained.get(game, []))
        lines += [f"## {GAME_TITLES[game]}", ""]
        if game in plan.thresholds:
            ts = plan.thresholds[game]
            lines += [f"Thresholds: stated {ts[0]:g}; also {', '.join(f'{t:g}' for t in ts[1:])}.", ""]
        lines += ["### Outcomes per configuration", "", *outcomes_markdown(measures, game, configs), ""]
        lines += [f"![{game} outcomes]({f})" for f in figures.get(game, [])[:1]] + [""]
        lines += ["### Readings", "", *readings_markdown(table, game), ""]
        if game in plan.thresholds:
            moved = thresholds_markdown(table, game, plan.thresholds[game])
            if moved:
                lines += ["### The thresholded measures at every threshold", "", *moved, ""]
        lines += [f"![{game} figure]({f})" for f in figures.get(game, [])[1:]] + [""]
        lines += ["### Greedy play of the final policies (the secondary window)", "",
                  f"{plan.greedy_episodes:,} episodes a run, each agent's argmax action, from resets no training "
                  "episode used; read by the same plan.", "", *readings_markdown(greedy_table, game), ""]  # fmt: skip
        lines += [*signs_markdown(signs, game)]
        lines += ["### Cross-play", "", *crossplay_markdown(crossplay, game), ""]
        lines += ["### The approximator's two links (#36)", "", *probe_markdown(*probe, game, probe_episodes), ""]
        lines += ["### Against the MADDPG paper", "", *agreement_markdown(agreement, game), ""]
        lines += ["### Which side MADDPG's centralised critic favours", "", *favoured_markdown(favoured, game), ""]
        cpus = sorted({f"`{c}`: {machines[(game, c)]}" for c in configs if (game, c) in machines})
        if cpus:
            lines += ["Trained on: " + "; ".join(cpus) + ".", ""]
    lines += ["## Findings", "", nested(findings), ""]
    return "\n".join(lines)


__all__ = ["PRIMARY", "render"]
