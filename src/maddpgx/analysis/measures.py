"""Each game's measures as pure functions of a trainer's reward log or a train stage's episodes file
(docs/games.md).

The paper's two counts carry over to every two-team game as the episodes in which the good team's summed
reward is above zero, and above the adversaries' summed reward; on simple_tag (good: the prey,
adversaries: the predators) they are the paper's own counts (``maddpgx.analysis.metrics``). A one-team
(cooperative) game has no adversaries, so the counts do not apply: its measures are its team's reward,
its outcome at the episode's end (the listener at its goal; every landmark covered), its distance from it
then (the listener's to its goal; the landmarks' to their nearest agents, summed) and the agent-agent
contacts of the episode (simple_spread's).
"""

from __future__ import annotations

import pandas as pd

TEAMS = {  # (good team, adversary team) in the reward log's ``team`` column
    "simple_tag": ("prey", "predator"),
    "simple_adversary": ("good", "adversary"),
    "simple_push": ("good", "adversary"),
    "simple_crypto": ("good", "adversary"),
    "simple_world_comm": ("good", "adversary"),
}
COUNTS = ("good_above_zero", "good_above_adversaries")
# A one-team game's measures per episode, in its episodes file's columns (maddpgx.summary.TEAM_EPISODES_SCHEMA).
TEAM_MEASURES = ("good", "good_success", "good_distance", "good_distance_mean", "collisions")


def team_counts(log: pd.DataFrame, game: str) -> pd.DataFrame:
    """Index: seed; columns :data:`COUNTS` (int). ``log``: one row per seed, episode and agent, with
    ``team`` and ``reward`` (maddpgx.logs' layout)."""
    if game not in TEAMS:
        raise ValueError(f"unknown game {game!r}; known: {', '.join(TEAMS)}")
    good, adversary = TEAMS[game]
    teams = set(log.team)
    if teams != {good, adversary}:
        raise ValueError(f"{game}'s log has teams {sorted(teams)}, not {good} and {adversary}")
    sums = log.pivot_table(index=["seed", "episode"], columns="team", values="reward", aggfunc="sum")
    counted = pd.DataFrame({
        "good_above_zero": sums[good] > 0,
        "good_above_adversaries": sums[good] > sums[adversary],
    })  # fmt: skip
    return counted.groupby("seed")[list(COUNTS)].sum().astype(int)


def episode_measures(episodes: pd.DataFrame) -> pd.DataFrame:
    """Per seed, from a train stage's episodes file (maddpgx.summary) of any game: the two counts
    (:data:`COUNTS`) and the game's own outcome, as the share of the episodes given (simple_tag:
    touches per episode; another game: ``good_success`` and ``adversary_success``, each team's outcome
    at the episode's end, docs/games.md); a one-team game's :data:`TEAM_MEASURES`, each its mean per episode.
    Pass the episodes to read (the last 1,000, say)."""
    if "collisions" in episodes:  # a one-team game's (TEAM_EPISODES_SCHEMA): no counts
        per_seed = episodes.groupby("seed")
        out = per_seed[list(TEAM_MEASURES)].mean().astype(float)
        out.insert(0, "episodes", per_seed.size())
        return out
    if "good" in episodes:  # another game's file (GAME_EPISODES_SCHEMA)
        columns = {"good_above_zero": "good_above_zero", "good_above_adversaries": "good_above_adversaries"}
        rates = ["good_success", "adversary_success"]
    else:  # simple_tag's: the prey is the good team, the predators the adversaries
        columns = {"prey_above_zero": "good_above_zero", "prey_above_predator_sum": "good_above_adversaries"}
        rates = ["touches"]
    per_seed = episodes.groupby("seed")
    out = per_seed[list(columns)].sum().astype(int).rename(columns=columns)
    for rate in rates:
        out[rate] = per_seed[rate].mean().astype(float)
    out.insert(0, "episodes", per_seed.size())
    return out
