"""Issue #62's reading (data/paper_plan.md) of a values table (maddpgx.analysis.paper_values): the MADDPG
paper's figures beside ours, the paired comparisons, each game's direction verdict, the screens and the runs'
end-of-training entropy. Pure functions of tables."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd
from scipy import stats

from maddpgx.analysis.games import extension_needed
from maddpgx.analysis.power import HOLDS, REVERSED, read
from maddpgx.paper_params import SETUP, PaperComparison, PaperPlan
from maddpgx.rl.chance import RELEASED

PRIMARY_WINDOW = "stochastic"
IDENTICAL = "none: identical runs"
# Each measure's side, and whether more is better for it.
BETTER = {
    "target_reached": ("good", 1),
    "distance": ("good", -1),
    "collisions": ("good", -1),
    "touches": ("adversary", 1),
    "good_success": ("good", 1),
    "adversary_success": ("adversary", 1),
    "bob_over_eve": ("good", 1),
}
COLLAPSED_BELOW = 0.1  # nats of mean action entropy: a collapsed side, as the grids' pages say it
RUN_COLUMNS = ["run", "side", "entropy", "runs", "collapsed"]
ALL_AT_ONCE = "all at once (#51's recipe)"
UNREAD = ("not run", "no spread")  # screens that say nothing of a gap yet
GAP_COLUMNS = ["game", "measure", "config", "paper", "ours", "gap", "read", "planned", "moves", "largest",
               "largest_bound", "together_bound", "share", "all_at_once"]  # fmt: skip


def curve_columns(episodes: pd.DataFrame, game: str) -> pd.DataFrame:
    """A run's episodes with each plan measure of ``game`` that the episodes file has no column for added as
    one, per episode, for its learning curve: covert communication's ``bob_over_eve`` (Bob's success − Eve's,
    as maddpgx.analysis.paper_values reads it per seed)."""
    if game != "simple_crypto":
        return episodes
    bob, eve = episodes.good_success.astype(float), episodes.adversary_success.astype(float)
    return episodes.assign(bob_over_eve=bob - eve)


def _of(values: pd.DataFrame, game: str, config: str, measure: str, window: str, setup: str = SETUP) -> pd.Series:
    rows = values[(values.game == game) & (values.setup == setup) & (values.config == config)
                  & (values.measure == measure) & (values.window == window)]  # fmt: skip
    return rows.set_index("seed").value.sort_index()


def figures(values: pd.DataFrame, plan: PaperPlan, window: str = PRIMARY_WINDOW) -> pd.DataFrame:
    """Each of the paper's figures beside ours: the mean over the configuration's seeds, its two-sided 95 %
    t interval, and where the paper's number lies: ``inside``, ``above`` or ``below`` it (``gap_in_delta``:
    how far outside, in units of the measure's δ; 0 inside). A configuration with under 2 runs: ``not run``."""
    rows = []
    for f in plan.figures:
        ours = _of(values, f.game, f.config, f.measure, window).to_numpy()
        row = {"game": f.game, "measure": f.measure, "config": f.config, "paper": f.value, "n": len(ours)}
        if len(ours) < 2:
            rows.append({**row, "mean": np.nan, "low": np.nan, "high": np.nan, "where": "not run",
                         "gap_in_delta": np.nan})  # fmt: skip
            continue
        mean, low, high = _interval(ours, plan.alpha)
        where = "inside" if low <= f.value <= high else ("above" if f.value > high else "below")
        gap = 0.0 if where == "inside" else min(abs(f.value - low), abs(f.value - high)) / plan.delta[f.measure]
        rows.append({**row, "mean": mean, "low": low, "high": high, "where": where, "gap_in_delta": gap})
    return pd.DataFrame(rows)


def sign(c: PaperComparison) -> int:
    """+1 where more of the measure is better for the side that changed, else -1."""
    side, more_is_better = BETTER[c.measure]
    return more_is_better if side == c.side else -more_is_better


def pairs(values: pd.DataFrame, c: PaperComparison, plan: PaperPlan, window: str) -> np.ndarray:
    """The paired differences (treated - baseline) a comparison is read at: its first ``plan.runs`` seeds, or
    up to ``plan.max_runs`` where the internal pilot extends it (the spread of the first N only) and both
    configurations have those runs."""
    treated = _of(values, c.game, c.treated, c.measure, window)
    baseline = _of(values, c.game, c.baseline, c.measure, window)
    common = treated.index.intersection(baseline.index)
    d = (treated[common] - baseline[common]).to_numpy()
    first = d[: plan.runs]
    primary = _of(values, c.game, c.treated, c.measure, PRIMARY_WINDOW).index
    if len(first) == plan.runs and len(d) > plan.runs and len(primary) > plan.runs:
        pilot = pairs(values, c, plan, PRIMARY_WINDOW) if window != PRIMARY_WINDOW else first
        if extension_needed(pilot[: plan.runs], plan.delta[c.measure], plan):  # type: ignore[arg-type]
            return d[: plan.max_runs]
    return first


def pilot(values: pd.DataFrame, c: PaperComparison, plan: PaperPlan) -> str:
    """The internal pilot's word on a comparison: ``extend`` (its first N primary pairs ask for up to
    ``plan.max_runs`` and they are not all trained: the verdict at N is provisional), ``extended`` (read at
    more than N), or ``""`` (N is enough, or under N pairs yet)."""
    d = pairs(values, c, plan, PRIMARY_WINDOW)
    if len(d) > plan.runs:
        return "extended"
    if len(d) == plan.runs and np.ptp(d) > 0 and extension_needed(d, plan.delta[c.measure], plan):  # type: ignore[arg-type]
        return "extend"
    return ""


def comparisons(values: pd.DataFrame, plan: PaperPlan, window: str = PRIMARY_WINDOW) -> pd.DataFrame:
    """Each planned comparison read by the plan (maddpgx.analysis.power.read; where an interval off zero lies
    inside ±δ, *no effect larger than δ* wins): N, the mean paired difference signed as measured, its 95 %
    interval, p, the verdict and the pilot's word (:func:`pilot`); ``not run`` where under 2 pairs exist."""
    rows = []
    for c in plan.comparisons:
        row = {"game": c.game, "treated": c.treated, "baseline": c.baseline, "side": c.side, "measure": c.measure,
               "primary": c.primary, "direction": c.direction, "pilot": pilot(values, c, plan)}  # fmt: skip
        d = pairs(values, c, plan, window)
        if len(d) < 2 or np.ptp(d) == 0:
            rows.append({**row, "n": len(d), "mean": np.nan, "low": np.nan, "high": np.nan, "p": np.nan,
                         "verdict": "not run"})  # fmt: skip
            continue
        r = read(d, sign(c), plan.delta[c.measure], plan.alpha, equivalence_first=True)
        rows.append({**row, "n": r.n, "mean": r.mean, "low": r.low, "high": r.high, "p": r.p, "verdict": r.verdict})
    return pd.DataFrame(rows)


def direction(readings: pd.DataFrame) -> dict[str, str]:
    """Per game, the plan's direction verdict on its ``direction`` comparisons: ``agrees`` (all hold),
    ``agrees in part`` (one holds, none reversed), ``disagrees`` (one reversed), ``does not show it``, or
    ``not run`` (one is not read yet); ``, provisional`` after it where the internal pilot asks one of
    them for more pairs than are trained (``pilot``: ``extend``)."""
    verdicts = {}
    for game, rows in readings[readings.direction].groupby("game", sort=False):
        v = list(rows.verdict)
        if "not run" in v:
            verdicts[game] = "not run"
            continue
        if REVERSED in v:
            verdict = "disagrees"
        elif all(x == HOLDS for x in v):
            verdict = "agrees"
        elif HOLDS in v:
            verdict = "agrees in part"
        else:  # no effect larger than δ, or undecided
            verdict = "does not show it"
        waiting = "pilot" in rows and (rows.pilot == "extend").any()
        verdicts[game] = verdict + (", provisional" if waiting else "")
    return verdicts


def effect(d: np.ndarray, delta: float, alpha: float) -> dict[str, object]:
    """A screen's effect on a measure (paired differences ``d``, screen - setup): N, the mean and its 95 %
    interval, and whether it ``moves`` the measure (the interval off zero, and no equivalence within ±δ
    first), has ``no effect larger than δ``, or is ``undecided``; ``none: identical runs`` where every pair is
    equal (a departure the configuration never reads: DDPG's critics and the target-update order), ``no
    spread`` where the differences are one nonzero value, ``not run`` under 2 pairs."""
    if len(d) >= 2 and not d.any():
        return {"n": len(d), "mean": 0.0, "low": 0.0, "high": 0.0, "verdict": IDENTICAL}
    if len(d) < 2 or np.ptp(d) == 0:
        return {"n": len(d), "mean": np.nan, "low": np.nan, "high": np.nan,
                "verdict": "not run" if len(d) < 2 else "no spread"}  # fmt: skip
    r = read(d, 1, delta, alpha, equivalence_first=True)
    verdict = "moves it" if r.verdict in (HOLDS, REVERSED) else r.verdict
    return {"n": r.n, "mean": r.mean, "low": r.low, "high": r.high, "verdict": verdict}


def screens(values: pd.DataFrame, plan: PaperPlan, game: str, screen_names: list[str], configs: list[str],
            measure: str) -> pd.DataFrame:  # fmt: skip
    """data/paper_plan.md's screens on ``game``: per screen and configuration, the paired effect (screen - the
    plan's setup, same seeds) on ``measure`` in the evaluation window; the two window screens (the training
    window, greedy play, against the evaluation episodes of the same runs); and ``all at once`` where
    ``values`` holds setup ``recipe_51`` on ``game`` (#51's recipe, read on its last training episodes)."""
    rows = []
    setup = _of_all(values, game, measure)
    recipe = any(key[0] == "recipe_51" for key in setup)  # #51 trained simple_tag and simple_crypto, not every game
    for config in configs:
        base = setup.get((SETUP, config, PRIMARY_WINDOW))
        changes = [(s, (s, config, PRIMARY_WINDOW)) for s in screen_names]
        changes += [("training window", (SETUP, config, "training")), ("greedy play", (SETUP, config, "greedy"))]
        changes += [(ALL_AT_ONCE, ("recipe_51", config, "training"))] * recipe
        for name, key in changes:
            other = setup.get(key)
            if base is None or other is None:
                d = np.array([])
            else:
                common = base.index.intersection(other.index)[: plan.runs]
                d = (other[common] - base[common]).to_numpy()
            ours = float(other.iloc[: plan.runs].mean()) if other is not None else np.nan
            rows.append({"game": game, "config": config, "screen": name, "measure": measure, "value": ours,
                         **effect(d, plan.delta[measure], plan.alpha)})  # fmt: skip
    return pd.DataFrame(rows)


def mark_cpus(screens: pd.DataFrame, machines: Mapping[str, str]) -> pd.DataFrame:
    """:func:`screens`' rows with ``cpus``: where a screen's run (stage key ``<game>-<screen>-<config>``) was
    trained on another CPU than the setup's run it is paired with, both (``"<screen's> against <setup's>"``),
    else ``""``. Runs part across vector widths within a few hundred episodes (docs/determinism.md): such a pair
    shares its seeds, not its trajectories. The window screens read the setup's own runs."""
    def cpus(r: pd.Series) -> str:
        screen, base = machines.get(f"{r.game}-{r.screen}-{r.config}"), machines.get(f"{r.game}-{SETUP}-{r.config}")
        return f"{screen} against {base}" if screen and base and screen != base else ""

    return screens.assign(cpus=screens.apply(cpus, axis=1) if len(screens) else pd.Series(dtype=str))


def gap_bounds(figures: pd.DataFrame, screens: pd.DataFrame) -> pd.DataFrame:
    """What the screens say of each gap between the paper's figure and ours (a figure outside our interval, on
    a screened measure and configuration): the gap (the paper's figure - our mean); the screens read of those
    planned; the ones that move the measure (``moves``: (screen, mean) pairs); each screen's *bound*, the most
    its 95 % interval lets it move ours toward the paper's figure (0 where it lies wholly the other way);
    the largest single bound and its screen; ``together_bound``: the one-at-a-time departures' bounds summed
    (what they could close were their effects to add; #51's all-at-once row, which is all of them together,
    is ``all_at_once``, its own bound, apart), and ``share``: the larger of the two over the gap's size, the
    most of the gap the screened choices could close by this reading."""
    rows = []
    outside = figures[figures["where"].isin(["above", "below"])]
    for f in outside.itertuples():
        these = screens[(screens.game == f.game) & (screens.measure == f.measure) & (screens.config == f.config)]
        if these.empty:
            continue
        gap = f.paper - f.mean
        toward = np.sign(gap)
        read_ = these[~these.verdict.isin(UNREAD)]
        bound = np.maximum(0.0, np.where(toward > 0, read_.high, -read_.low))
        bounds = pd.Series(bound, index=read_.screen.to_numpy())
        alone = bounds.drop(ALL_AT_ONCE, errors="ignore")
        together = float(alone.sum())
        moves = [(r.screen, float(r.mean)) for r in read_.itertuples() if r.verdict == "moves it"]
        rows.append({"game": f.game, "measure": f.measure, "config": f.config, "paper": f.paper, "ours": f.mean,
                     "gap": gap, "read": len(alone), "planned": int((these.screen != ALL_AT_ONCE).sum()),
                     "moves": moves, "largest": alone.idxmax() if len(alone) else "",
                     "largest_bound": float(alone.max()) if len(alone) else np.nan, "together_bound": together,
                     "share": max(together, float(bounds.get(ALL_AT_ONCE, 0.0))) / abs(gap),
                     "all_at_once": float(bounds.get(ALL_AT_ONCE, np.nan))})  # fmt: skip
    return pd.DataFrame(rows, columns=GAP_COLUMNS)


def _interval(x: np.ndarray, alpha: float) -> tuple[float, float, float]:
    """The mean and its two-sided 1 - alpha t interval (nan bounds under 2 values)."""
    mean = float(np.mean(x))
    if len(x) < 2:
        return mean, np.nan, np.nan
    half = float(stats.t.ppf(1 - alpha / 2, len(x) - 1)) * float(stats.sem(x))
    return mean, mean - half, mean + half


CHANCE_COLUMNS = ["run", "config", "predators", "prey", "world", "n", "mean", "low", "high"]


def chance_play(chance: pd.DataFrame, alpha: float) -> pd.DataFrame:
    """Stage paper_chance's rows (a seed's touches an episode per run and pairing) read per run and pairing: the
    seeds, the mean over them and its 95 % t interval; the rows no run's policies play in (the environment's
    references) last."""
    chance = chance.assign(_own=chance.predators.eq("trained") | chance.prey.eq("trained"))
    chance = chance.sort_values("_own", ascending=False, kind="stable")
    keys = ["run", "config", "predators", "prey", "world"]
    rows = [{**dict(zip(keys, key, strict=True)), "n": len(g),
             **dict(zip(("mean", "low", "high"), _interval(g.touches.to_numpy(), alpha), strict=True))}
            for key, g in chance.groupby(keys, sort=False)]  # fmt: skip
    return pd.DataFrame(rows, columns=CHANCE_COLUMNS)


CHASER_COLUMNS = ["config", "paper", "world", "chaser", "chaser_low", "chaser_high", "where", "ours_still"]


def beside_chaser(figures: pd.DataFrame, chance: pd.DataFrame) -> pd.DataFrame:
    """Each of predator-prey's figures against what the scripted chaser reaches on a prey that never moves
    (:func:`chance_play`'s chaser v still rows), in each world it played: where the paper's number lies from that
    interval (``above``, ``inside``, ``below``), and our predators' touches on the still prey (released world)."""
    refs = chance[(chance.predators == "chaser") & (chance.prey == "still")]
    tag = figures[(figures.game == "simple_tag") & (figures.measure == "touches")]
    rows = []
    for f in tag.itertuples():
        ours = chance[(chance.config == f.config) & (chance.predators == "trained") & (chance.prey == "still")
                      & (chance.world == RELEASED)]  # fmt: skip
        for ref in refs.itertuples():
            where = "above" if f.paper > ref.high else "below" if f.paper < ref.low else "inside"
            rows.append({"config": f.config, "paper": f.paper, "world": ref.world, "chaser": ref.mean,
                         "chaser_low": ref.low, "chaser_high": ref.high, "where": where,
                         "ours_still": float(ours["mean"].iloc[0]) if len(ours) else np.nan})  # fmt: skip
    return pd.DataFrame(rows, columns=CHASER_COLUMNS)


def _of_all(values: pd.DataFrame, game: str, measure: str) -> dict[tuple[str, str, str], pd.Series]:
    rows = values[(values.game == game) & (values.measure == measure)]
    return {key: group.set_index("seed").value.sort_index()
            for key, group in rows.groupby(["setup", "config", "window"])}  # fmt: skip


def end_of_training(episodes: dict[str, pd.DataFrame], window: int) -> pd.DataFrame:
    """Per run (its stage key) and side: the mean over seeds of each seed's mean action entropy over its last
    ``window`` training episodes, the seeds, and the seeds below COLLAPSED_BELOW (the plan's "also reported")."""
    rows = []
    for key, ep in episodes.items():
        last = ep[ep.episode > ep.episode.max() - window]
        columns = [c for c in ep.columns if c.endswith("_entropy")]
        per_seed = last[columns].astype("float64").groupby(last.seed).mean()
        rows += [{"run": key, "side": c.removesuffix("_entropy"), "entropy": float(per_seed[c].mean()),
                  "runs": len(per_seed), "collapsed": int((per_seed[c] < COLLAPSED_BELOW).sum())}
                 for c in columns]  # fmt: skip
    return pd.DataFrame(rows, columns=RUN_COLUMNS)


@dataclass(frozen=True)
class PublicReport:
    """A figure openai/maddpg's own code gave one of its users, as the user reported it in a public thread (one
    report: no spread, no seeds), and the paper's figure on the same measure as that thread reads it."""

    game: str
    config: str
    reported: float
    source: str
    paper: float
    paper_source: str


# openai/maddpg's experiments/train.py prints, every save_rate (1,000) episodes, the mean over those episodes of
# the episode's reward summed over every agent (in a collaborative world each agent's reward is already the
# shared sum). The threads' figures are in those units.
SAVE_RATE = 1000
PUBLIC_REPORTS = (
    PublicReport("simple_speaker_listener", "maddpg", -60.0,
                 'openai/maddpg#23, 2019-06-07: "I am getting -60 rewards", the code run unaltered', -20.0,
                 'the paper\'s Fig. 4 as #23 reads it (2018-10-26: "the -20 avg-reward like the paper proposed")'),
)  # fmt: skip
REWARD_SUMS = ("good", "adversary_sum", "prey", "predator_sum")  # an episodes file's team rewards, summed over agents
REPORT_COLUMNS = ["game", "config", "reported", "source", "paper", "paper_source", "runs", "mean", "low", "high",
                  "lowest", "highest", "at_or_below"]  # fmt: skip


def printed_reward(episodes: pd.DataFrame, last: int = SAVE_RATE) -> pd.Series:
    """Per seed, what openai/maddpg's train.py prints at the end of training: the mean over the last ``last``
    training episodes of the episode's reward summed over every agent (its teams' columns summed)."""
    columns = [c for c in REWARD_SUMS if c in episodes]
    if not columns:
        raise ValueError(f"an episodes file with none of the team rewards {', '.join(REWARD_SUMS)}")
    tail = episodes[episodes.episode > episodes.episode.max() - last]
    return tail[columns].astype("float64").sum(axis=1).groupby(tail.seed).mean()


def against_reports(episodes: Mapping[str, Mapping[str, pd.DataFrame]], alpha: float,
                    reports: tuple[PublicReport, ...] = PUBLIC_REPORTS) -> pd.DataFrame:  # fmt: skip
    """Each public report beside our runs of its game and configuration on the setup (``episodes``: game ->
    configuration -> training episodes, every seed): printed_reward's mean over seeds with its 1 - alpha t
    interval, our lowest and highest seed, and how many of our seeds lie at or below the reported figure. A
    report whose run is not trained yet is left out."""
    rows = []
    for report in reports:
        ep = episodes.get(report.game, {}).get(report.config)
        if ep is None or ep.empty:
            continue
        per_seed = printed_reward(ep).to_numpy()
        mean, low, high = _interval(per_seed, alpha)
        rows.append({**asdict(report), "runs": len(per_seed), "mean": mean, "low": low, "high": high,
                     "lowest": float(per_seed.min()), "highest": float(per_seed.max()),
                     "at_or_below": int((per_seed <= report.reported).sum())})  # fmt: skip
    return pd.DataFrame(rows, columns=REPORT_COLUMNS)
