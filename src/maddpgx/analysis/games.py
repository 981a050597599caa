"""Issue #51's plan (data/games_plan.md) read on the games grid's runs: pure functions of episodes tables.

* :func:`run_measures`: per run, each of its game's measures over the last ``window`` episodes, at each
  of the game's thresholds;
* :func:`readings`: per planned comparison, measure and threshold, the paired reading on the seeds both
  configurations have (``maddpgx.analysis.power.read``, equivalence first), with the plan's internal-pilot
  extension and Holm's adjustment over the primary readings;
* :func:`paper_agreement`, :func:`favoured_side`: the MADDPG paper's direction per game and side, and
  which side MADDPG's critic helps more.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from maddpgx.analysis.power import HOLDS, REVERSED, holm, read, tost_runs
from maddpgx.errors import ParamsError
from maddpgx.games_params import GamesPlan, PlannedComparison

INCOMPLETE, EXTEND, NO_SPREAD = "incomplete", "extend", "no spread"
READING_COLUMNS = ["game", "family", "treated", "baseline", "side", "measure", "threshold", "primary", "read", "better",
                   "pairs", "runs", "mean", "low", "high", "low_90", "high_90", "p", "verdict", "p_holm"]  # fmt: skip


@dataclass(frozen=True)
class Measure:
    name: str
    label: str
    better_for: str  # the side a higher value helps: adversary | good
    kind: str  # share | reward | touches: which plan.delta applies
    thresholded: bool  # read at each of the game's thresholds
    read: bool  # a planned reading (False: shown, not read)


def _share(name: str, label: str, better_for: str, thresholded: bool = False, read: bool = True) -> Measure:
    return Measure(name, label, better_for, "share", thresholded, read)


COUNTS = (_share("good_above_zero", "good > 0", "good"), _share("good_above_adversaries", "good > adversaries", "good"))
MEASURES: dict[str, tuple[Measure, ...]] = {
    "simple_adversary": (
        _share("good_success", "good agent at the goal", "good", thresholded=True),
        _share("adversary_success", "adversary at the goal", "adversary", thresholded=True),
        *COUNTS,
    ),
    "simple_push": (
        Measure("good_reward", "good reward / episode", "good", "reward", False, True),
        Measure("adversary_reward", "adversary reward / episode", "adversary", "reward", False, True),
        _share("good_success", "good agent at its goal", "good", thresholded=True),
        _share("adversary_holds", "adversary holds the goal, good agent kept off", "adversary", thresholded=True),
        _share("adversary_success", "adversary at the goal (proxy)", "adversary", thresholded=True, read=False),
        COUNTS[1],
        _share("good_above_zero", "good > 0 (cannot happen)", "good", read=False),
    ),
    "simple_crypto": (
        _share("good_success", "Bob right", "good"),
        _share("adversary_success", "Eve right", "adversary"),
        *COUNTS,
    ),
    "simple_tag": (Measure("touches", "touches / episode", "adversary", "touches", False, True), *COUNTS),
    # Issue #61's twin, in no plan yet: its outcomes at the episode's end (VectorWorldComm.outcome).
    "simple_world_comm": (
        _share("good_success", "a good agent on food", "good"),
        _share("adversary_success", "an adversary touching a good agent", "adversary"),
        *COUNTS,
    ),
}
# The primary measure of a comparison: the changed side's own (data/games_plan.md, "Primary measure").
PRIMARY = {
    "simple_adversary": {"good": "good_success", "adversary": "adversary_success"},
    "simple_push": {"good": "good_reward", "adversary": "adversary_reward"},
    "simple_crypto": {"good": "good_success", "adversary": "adversary_success"},
    "simple_tag": {"good": "touches", "adversary": "touches"},
    "simple_world_comm": {"good": "good_success", "adversary": "adversary_success"},
}
# simple_tag's episodes file names the good team the prey (maddpgx.summary.EPISODES_SCHEMA).
TAG_COLUMNS = {"prey_above_zero": "good_above_zero", "prey_above_predator_sum": "good_above_adversaries"}


def measure(game: str, name: str) -> Measure:
    return next(m for m in MEASURES[game] if m.name == name)


def check_plan(plan: GamesPlan, source: str, episodes: Mapping[tuple[str, str], int] | None = None) -> None:
    """The plan's keys that its games and runs cannot honour, as one ParamsError naming the key: thresholds
    for a game none of whose measures is read at a threshold, and a window longer than a run (``episodes``:
    (game, configuration) -> its episodes)."""
    for game in plan.thresholds:
        if not any(m.thresholded for m in MEASURES[game]):
            with_thresholds = ", ".join(g for g, ms in MEASURES.items() if any(m.thresholded for m in ms))
            raise ParamsError(f"{source}: plan.thresholds.{game}: {game} has no measure read at a threshold "
                              f"(only {with_thresholds} have); remove it")  # fmt: skip
    for (game, config), n in (episodes or {}).items():
        if plan.window > n:
            raise ParamsError(f"{source}: plan.window ({plan.window:,} episodes) is longer than {game} {config}'s "
                              f"runs ({n:,} episodes)")  # fmt: skip


def run_measures(episodes: pd.DataFrame, game: str, window: int, thresholds: list[float]) -> pd.DataFrame:
    """Long table seed, measure, threshold, value: each measure of ``game`` per seed over its last
    ``window`` episodes (shares of episodes, or means per episode). A thresholded measure is read at
    every threshold; at the first (the game's stated one) from the trainer's exact outcomes, at the others
    from the float16 end distances. Other measures have threshold NaN."""
    last = episodes[episodes.episode >= episodes.episode.max() + 1 - window].rename(columns=TAG_COLUMNS)
    rows = []
    for seed, ep in last.groupby("seed"):
        values: dict[tuple[str, float], float] = {}
        if game == "simple_tag":
            values[("touches", np.nan)] = float(ep.touches.mean())
        else:
            values[("good_reward", np.nan)] = float(ep.good.astype(float).mean())
            values[("adversary_reward", np.nan)] = float(ep.adversary_sum.astype(float).mean())
        for name in ("good_above_zero", "good_above_adversaries"):
            values[(name, np.nan)] = float(ep[name].mean())
        if game != "simple_tag":
            for i, t in enumerate(thresholds or [np.nan]):
                if i == 0:  # the stated threshold (or simple_crypto's exact outcome): the trainer's own booleans
                    good, adversary = ep.good_success.to_numpy(), ep.adversary_success.to_numpy()
                else:
                    good = ep.good_distance.to_numpy(dtype=float) < t
                    adversary = ep.adversary_distance.to_numpy(dtype=float) < t
                values[("good_success", t)] = float(good.mean())
                values[("adversary_success", t)] = float(adversary.mean())
                values[("adversary_holds", t)] = float((adversary & ~good).mean())
        known = {m.name for m in MEASURES[game]}
        rows += [{"seed": int(seed), "measure": m, "threshold": t, "value": v} for (m, t), v in values.items()
                 if m in known]  # fmt: skip
    return pd.DataFrame(rows, columns=["seed", "measure", "threshold", "value"])


def all_measures(
    runs: Mapping[tuple[str, str], pd.DataFrame], plan: GamesPlan, window: int | None = None
) -> pd.DataFrame:
    """:func:`run_measures` of every run: ``runs`` maps (game, configuration) to its episodes table; the
    result adds columns game and config."""
    frames = []
    for (game, config), episodes in runs.items():
        table = run_measures(episodes, game, window or plan.window, list(plan.thresholds.get(game, [])))
        frames.append(table.assign(game=game, config=config))
    columns = ["game", "config", "seed", "measure", "threshold", "value"]
    return pd.concat(frames, ignore_index=True)[columns] if frames else pd.DataFrame(columns=columns)


def headline_metrics(measures: pd.DataFrame, plan: GamesPlan) -> dict[tuple[str, str], dict[str, float]]:
    """Per (game, configuration), what ``dvc metrics`` shows of it: its runs, and for each side (``good``,
    ``adversary``) the mean over seeds of that side's primary measure (PRIMARY: data/games_plan.md's) over
    the plan's window, at the game's stated threshold. Two columns for every game keep the table a screen
    wide; docs/games.md says which measure each game's columns are."""
    out: dict[tuple[str, str], dict[str, float]] = {}
    for (game, config), rows in measures.groupby(["game", "config"], sort=True):
        values: dict[str, float] = {"runs": int(rows.seed.nunique())}
        for side, name in PRIMARY[str(game)].items():
            stated = _stated(plan, str(game), name)
            picked = rows[(rows.measure == name) & (rows.threshold.isna() if np.isnan(stated)
                                                    else np.isclose(rows.threshold, stated))]  # fmt: skip
            values[side] = round(float(picked.value.mean()), 4)
        out[(str(game), str(config))] = values
    return out


def sign_agreement(table: pd.DataFrame, greedy: pd.DataFrame) -> pd.DataFrame:
    """Where greedy play's reading (``greedy``, the secondary window) has the sign of the training window's
    (``table``), among the readings with a verdict (each game's read measures at its stated threshold):
    one row per game, kind (primary, secondary) and the training window's verdict, with the readings
    compared and how many of them flip sign. A mean within 1e-9 of zero has no sign."""
    key = ["game", "family", "treated", "baseline", "side", "measure", "threshold"]
    both = table.merge(greedy, on=key, suffixes=("", "_greedy"))
    both = both[(both.verdict != "–") & both["mean"].notna() & both.mean_greedy.notna()]

    def sign(x: pd.Series) -> np.ndarray:
        return np.where(np.abs(x) < 1e-9, 0, np.sign(x))

    both = both.assign(flips=sign(both["mean"]) * sign(both.mean_greedy) < 0,
                       kind=np.where(both.primary, "primary", "secondary"))  # fmt: skip
    counted = both.groupby(["game", "kind", "verdict"], sort=False).flips.agg(readings="size", flips="sum")
    return counted.reset_index().astype({"flips": int})


# Each game's learning curves (stage games): the episodes file's columns, or derived ones (curve_columns), with
# their labels: the team rewards and the plan's primary measures, keep-away's adversary holding the goal
# (its primary outcome of the adversary), not the bare "adversary at the goal" proxy the plan does not read.
CURVES: dict[str, tuple[tuple[str, str], ...]] = {
    "simple_tag": (("prey", "prey reward"), ("touches", "touches / episode")),
    "simple_push": (("good", "good team's reward"), ("adversary_sum", "adversary's reward"),
                    ("good_success", "good agent at its goal"),
                    ("adversary_holds", "adversary holds the goal, good agent kept off")),
}  # fmt: skip
DEFAULT_CURVES = (("good", "good team's reward"), ("good_success", "good team's success"),
                  ("adversary_success", "adversary's success"))  # fmt: skip


def curve_columns(episodes: pd.DataFrame, game: str) -> pd.DataFrame:
    """``episodes`` (an episodes file) with the derived columns its game's curves read (CURVES)."""
    if game == "simple_push":
        return episodes.assign(adversary_holds=episodes.adversary_success & ~episodes.good_success)
    return episodes


def _delta(plan: GamesPlan, m: Measure) -> float:
    return float(getattr(plan.delta, m.kind))


def _seeds(measures: pd.DataFrame, game: str, config: str) -> list[int]:
    rows = measures[(measures.game == game) & (measures.config == config)]
    return sorted(set(rows.seed))


def _pairs(measures: pd.DataFrame, game: str, c: PlannedComparison, name: str, threshold: float) -> pd.DataFrame:
    rows = measures[(measures.game == game) & (measures.measure == name)]
    rows = rows[rows.threshold.isna()] if np.isnan(threshold) else rows[np.isclose(rows.threshold, threshold)]
    wide = rows.pivot_table(index="seed", columns="config", values="value")
    if not {c.treated, c.baseline} <= set(wide.columns):
        return pd.DataFrame(columns=[c.treated, c.baseline])
    return wide[[c.treated, c.baseline]].dropna()


def extension_needed(d: np.ndarray, delta: float, plan: GamesPlan) -> bool:
    """The plan's internal pilot: whether 80 % TOST power at ``delta`` (true effect 0) needs more than
    ``plan.runs`` pairs, from the spread of the first N paired differences only (not their mean)."""
    needed = tost_runs(float(np.std(d, ddof=1)), delta, np.random.default_rng(51), plan.alpha, cap=plan.max_runs)
    return needed is None or needed > plan.runs


def readings(
    measures: pd.DataFrame, plan: GamesPlan, games: Mapping[str, list[str]], pilot: pd.DataFrame | None = None
) -> pd.DataFrame:
    """One row per game, planned comparison, measure and threshold whose two configurations are in
    ``games`` (each game's configurations, its grid's runs included): the pairs, the mean difference
    (treated minus baseline), its 95 % and 90 % t intervals, p, the verdict and Holm p over the primary
    readings that have one. Only the stated threshold gets a verdict (the others: ``–``). The verdict is
    *incomplete* until both configurations have seeds 0..N-1, *extend* where the pilot asks for seeds up
    to ``max_runs`` and they have not trained yet, *no spread* where the differences do not vary.
    The pilot reads ``pilot`` (default ``measures``): the primary window's measures, so that a secondary
    window (greedy play) is read at the N the plan decided, not at one of its own."""
    rows = []
    for game, configs in games.items():
        for c in plan.comparisons:
            if not {c.treated, c.baseline} <= set(configs):
                continue
            primary = PRIMARY[game][c.side]
            decides = measures if pilot is None else pilot
            first = _pairs(decides, game, c, primary, _stated(plan, game, primary))
            d_pilot = (first[c.treated] - first[c.baseline]).to_numpy()[: plan.runs]
            have = min(len(_seeds(decides, game, c.treated)), len(_seeds(decides, game, c.baseline)))
            extend = (
                have >= plan.runs
                and np.ptp(d_pilot) > 0
                and extension_needed(d_pilot, _delta(plan, measure(game, primary)), plan)
            )
            n = plan.max_runs if extend else plan.runs
            complete = all(_seeds(measures, game, x)[:n] == list(range(n)) for x in (c.treated, c.baseline))
            for m in MEASURES[game]:
                for threshold in _thresholds(plan, game, m):
                    pairs = _pairs(measures, game, c, m.name, threshold)
                    pairs = pairs[pairs.index < n]  # seeds 0..N-1: the plan's N, however many more trained
                    d = (pairs[c.treated] - pairs[c.baseline]).to_numpy()
                    sign = 1 if m.better_for == c.side else -1
                    row = {"game": game, "family": c.family, "treated": c.treated, "baseline": c.baseline,
                           "side": c.side, "measure": m.name, "threshold": threshold, "primary": m.name == primary,
                           "read": m.read, "better": "higher" if sign > 0 else "lower", "pairs": len(d),
                           "runs": n}  # fmt: skip
                    stated = np.isnan(threshold) or threshold == _stated(plan, game, m.name)
                    if len(d) >= 2 and np.ptp(d) > 0:
                        r = read(d, sign, _delta(plan, m), plan.alpha, equivalence_first=True)
                        verdict = r.verdict
                        row |= {"mean": r.mean, "low": r.low, "high": r.high, "low_90": r.low_90,
                                "high_90": r.high_90, "p": r.p}  # fmt: skip
                    else:
                        verdict = NO_SPREAD
                        row |= {"mean": float(d.mean()) if len(d) else np.nan, "low": np.nan, "high": np.nan,
                                "low_90": np.nan, "high_90": np.nan, "p": np.nan}  # fmt: skip
                    if not complete:
                        verdict = EXTEND if extend and have >= plan.runs else INCOMPLETE
                    row["verdict"] = verdict if (m.read and stated) else "–"
                    rows.append(row)
    table = pd.DataFrame(rows, columns=READING_COLUMNS[:-1])
    table["p_holm"] = np.nan
    if table.empty:
        return table
    decided = table.primary & table.p.notna() & ~table.verdict.isin([INCOMPLETE, EXTEND, "–"])
    if decided.any():
        table.loc[decided, "p_holm"] = holm(table.loc[decided, "p"].to_numpy(dtype=float))
    return table


def _stated(plan: GamesPlan, game: str, name: str) -> float:
    return float(plan.thresholds[game][0]) if measure(game, name).thresholded and game in plan.thresholds else np.nan


def _thresholds(plan: GamesPlan, game: str, m: Measure) -> list[float]:
    return [float(t) for t in plan.thresholds[game]] if m.thresholded and game in plan.thresholds else [np.nan]


AGREES, IN_PART, NOT_SHOWN, DISAGREES, NOT_READ = (
    "agrees",
    "agrees in part",
    "does not show it",
    "disagrees",
    "not read yet",
)


def paper_agreement(table: pd.DataFrame) -> pd.DataFrame:
    """Per game and side, from family A's two primary readings of that side (data/games_plan.md): agrees
    (both hold), agrees in part (one holds, the other not reversed), does not show it, disagrees (one
    reversed); *not read yet* until both have verdicts."""
    rows = []
    a = table[(table.family == "A") & table.primary & (table.verdict != "–")] if not table.empty else table
    for (game, side), group in a.groupby(["game", "side"], sort=False):
        verdicts = list(group.verdict)
        if len(verdicts) < 2 or any(v in (INCOMPLETE, EXTEND) for v in verdicts):
            agreement = NOT_READ
        elif REVERSED in verdicts:
            agreement = DISAGREES
        elif verdicts.count(HOLDS) == 2:
            agreement = AGREES
        elif HOLDS in verdicts:
            agreement = IN_PART
        else:
            agreement = NOT_SHOWN
        rows.append({"game": game, "side": side, "verdicts": ", ".join(verdicts), "agreement": agreement})
    return pd.DataFrame(rows, columns=["game", "side", "verdicts", "agreement"])


FAVOUR_MEASURE = {"simple_adversary": "good_success", "simple_push": "good_reward", "simple_crypto": "good_success",
                  "simple_tag": "touches"}  # fmt: skip


def favoured_side(measures: pd.DataFrame, plan: GamesPlan, games: Mapping[str, list[str]]) -> pd.DataFrame:
    """Per game with ddpg, good_maddpg and adversary_maddpg: each side's gain from MADDPG against a DDPG
    opponent on the good team's primary measure, signed so that positive helps that side (good:
    good_maddpg − ddpg; adversary: ddpg − adversary_maddpg, or the reverse where higher helps the
    adversary), per seed, and the paired 95 % t interval of good's gain minus the adversary's."""
    rows = []
    for game, configs in games.items():
        if not {"ddpg", "good_maddpg", "adversary_maddpg"} <= set(configs):
            continue
        name = FAVOUR_MEASURE[game]
        m = measure(game, name)
        threshold = _stated(plan, game, name)
        rows_m = measures[(measures.game == game) & (measures.measure == name)]
        rows_m = (
            rows_m[rows_m.threshold.isna()] if np.isnan(threshold) else rows_m[np.isclose(rows_m.threshold, threshold)]
        )
        wide = rows_m.pivot_table(index="seed", columns="config", values="value")[
            ["ddpg", "good_maddpg", "adversary_maddpg"]].dropna()  # fmt: skip
        good_sign = 1 if m.better_for == "good" else -1
        good_gain = good_sign * (wide.good_maddpg - wide.ddpg)
        adversary_gain = -good_sign * (wide.adversary_maddpg - wide.ddpg)
        row = {"game": game, "measure": name, "pairs": len(wide), "good_gain": good_gain.mean(),
               "adversary_gain": adversary_gain.mean()}  # fmt: skip
        diff = (good_gain - adversary_gain).to_numpy()
        if len(diff) >= 2 and np.ptp(diff) > 0:
            ci = stats.ttest_1samp(diff, 0.0).confidence_interval(1 - plan.alpha)
            row |= {"difference": diff.mean(), "low": float(ci.low), "high": float(ci.high)}
            row["favours"] = "good" if ci.low > 0 else "adversary" if ci.high < 0 else "neither"
        else:
            row |= {"difference": float(diff.mean()) if len(diff) else np.nan, "low": np.nan, "high": np.nan,
                    "favours": "–"}  # fmt: skip
        rows.append(row)
    return pd.DataFrame(rows)
