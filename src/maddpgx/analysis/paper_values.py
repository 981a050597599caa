"""Issue #62's values (data/paper_plan.md): each seed's plan measures in one window of a run, the table stage
paper_eval writes and maddpgx.analysis.paper reads. Apart from the reading, so that an edit to how the page
reads does not replay every run's evaluation episodes.

A *values* table is long: ``game, setup, config, window, seed, measure, value``, where ``setup`` is ``openai``
(the plan's) or a screen's name and ``window`` is ``stochastic`` (the evaluation episodes, primary), ``greedy``
or ``training`` (the last training episodes).
"""

from __future__ import annotations

import pandas as pd

from maddpgx.analysis.measures import episode_measures

WINDOWS = ("stochastic", "greedy", "training")
VALUE_COLUMNS = ["game", "setup", "config", "window", "seed", "measure", "value"]


def seed_values(episodes: pd.DataFrame, game: str, max_cycles: int) -> pd.DataFrame:
    """Index seed; a column per plan measure ``game`` has, each the mean over ``episodes`` (an episodes file's
    rows, or maddpgx.rl.greedy.greedy_episodes')."""
    m = episode_measures(episodes)
    if game == "simple_speaker_listener":
        out = {"target_reached": m.good_success, "distance": m.good_distance_mean}
    elif game == "simple_spread":  # collisions: pairs a step (mpe2 counts a pair once for each of its agents)
        out = {"distance": m.good_distance_mean, "collisions": m.collisions / 2 / max_cycles}
    elif game == "simple_tag":
        out = {"touches": m.touches}
    elif game == "simple_adversary":
        out = {"good_success": m.good_success, "adversary_success": m.adversary_success}
    elif game == "simple_crypto":
        out = {"good_success": m.good_success, "adversary_success": m.adversary_success,
               "bob_over_eve": m.good_success - m.adversary_success}  # fmt: skip
    else:
        raise ValueError(f"{game} is not one of the plan's games")
    return pd.DataFrame(out).astype(float)


def long_values(per_seed: pd.DataFrame, game: str, setup: str, config: str, window: str) -> pd.DataFrame:
    """:func:`seed_values`' table in the long layout of a values table."""
    table = per_seed.rename_axis("seed").reset_index().melt(id_vars="seed", var_name="measure", value_name="value")
    return table.assign(game=game, setup=setup, config=config, window=window)[VALUE_COLUMNS]
