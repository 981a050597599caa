"""Each game's measures as pure functions of a trainer's reward log (docs/games.md).

The paper's two counts carry over to every game as the episodes in which the good team's summed
reward is above zero, and above the adversaries' summed reward; on simple_tag (good: the prey,
adversaries: the predators) they are the paper's own counts (``maddpgx.metrics``).
"""

from __future__ import annotations

import pandas as pd

TEAMS = {  # (good team, adversary team) in the reward log's ``team`` column
    "simple_tag": ("prey", "predator"),
    "simple_adversary": ("good", "adversary"),
    "simple_push": ("good", "adversary"),
    "simple_crypto": ("good", "adversary"),
}
COUNTS = ("good_above_zero", "good_above_adversaries")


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
