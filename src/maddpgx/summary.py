"""What git keeps of a configuration's training, and every later stage reads.

The train@ stage turns the trainer's reward log (one row per agent and episode, float64: 10 MB at
the paper's scale) and models (actors, critics, their targets, approximators: 4-6 MB) into two
small files, committed to git as its outputs (docs/durable-results.md):

* ``episodes``: the per-episode reward log, one row per (seed, episode): the prey's reward and the
  predators' sum (float32, for curves), the paper's two per-episode tests taken on the float64
  rewards (so the counts are exactly the trainer's), touches, each team's mean action entropy --
  3 MB a configuration; another game's (``env.scenario``) holds the good team's reward and the
  adversaries' sum, the two counts carried over, each team's outcome and its distance from it, in
  float16 (GAME_EPISODES_SCHEMA; 0.2-0.3 MB a run);
* ``policies``: the final actors and approximators (what acts), without critics and target
  networks -- 0.7-2.4 MB a configuration.
"""

from __future__ import annotations

import io
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from maddpgx.atomic import atomic_path
from maddpgx.errors import LogError
from maddpgx.logs import column_names, read_table

EPISODES_SCHEMA = pa.schema(
    [
        pa.field("seed", pa.int64(), nullable=False),
        pa.field("episode", pa.int64(), nullable=False),
        pa.field("prey", pa.float32(), nullable=False),  # the prey's reward, summed over the episode
        pa.field("predator_sum", pa.float32(), nullable=False),  # the predators' rewards, summed
        pa.field("prey_above_zero", pa.bool_(), nullable=False),  # the paper's two tests (metrics.py)
        pa.field("prey_above_predator_sum", pa.bool_(), nullable=False),
        pa.field("touches", pa.int64(), nullable=False),  # predator-prey contacts in the episode
        # Each team's acting entropy (nats), mean over its agents and the episode's steps; NaN for
        # continuous actions.
        pa.field("predator_entropy", pa.float32(), nullable=False),
        pa.field("prey_entropy", pa.float32(), nullable=False),
    ]
)
# Another game's (env.scenario; docs/games.md): the good team's reward and the adversaries' sum, the two
# counts carried over (taken on the float64 rewards), each team's outcome at the episode's end at the game's
# threshold (VectorGame.outcome) and its distance from it (VectorGame.distances, for other thresholds),
# and each team's entropy. Floats are float16: what the reports read of them (curves, means over
# episodes, outcomes at thresholds of 0.05 and up) needs 3 significant digits, and a run costs half the
# bytes (issue #51: at most 0.5 MB a run in git).
GAME_EPISODES_SCHEMA = pa.schema(
    [
        pa.field("seed", pa.int64(), nullable=False),  # int64 as simple_tag's: delta-packed, ~0 bytes a row
        pa.field("episode", pa.int64(), nullable=False),
        pa.field("good", pa.float16(), nullable=False),  # the good team's rewards, summed over agents and steps
        pa.field("adversary_sum", pa.float16(), nullable=False),
        pa.field("good_above_zero", pa.bool_(), nullable=False),  # maddpgx.analysis.measures
        pa.field("good_above_adversaries", pa.bool_(), nullable=False),
        pa.field("good_success", pa.bool_(), nullable=False),
        pa.field("adversary_success", pa.bool_(), nullable=False),
        pa.field("good_distance", pa.float16(), nullable=False),
        pa.field("adversary_distance", pa.float16(), nullable=False),
        pa.field("adversary_entropy", pa.float16(), nullable=False),
        pa.field("good_entropy", pa.float16(), nullable=False),
    ]
)
# A one-team (cooperative) game's (issue #61): its team's reward, outcome, distance and entropy in
# GAME_EPISODES_SCHEMA's good columns, and the agent-agent contacts of the episode (logs.TEAM_SCHEMA).
# The paper's two counts compare two teams: they do not apply.
TEAM_EPISODES_SCHEMA = pa.schema(
    [
        *(GAME_EPISODES_SCHEMA.field(n) for n in ("seed", "episode", "good", "good_success", "good_distance")),
        pa.field("good_distance_mean", pa.float16(), nullable=False),  # over the episode's steps
        pa.field("collisions", pa.int64(), nullable=False),
        GAME_EPISODES_SCHEMA.field("good_entropy"),
    ]
)
# A two-team game whose step counts adversary-good contacts (simple_world_comm): GAME_EPISODES_SCHEMA and the
# episode's touches, as simple_tag's.
GAME_TOUCH_EPISODES_SCHEMA = pa.schema([*(f for f in GAME_EPISODES_SCHEMA if not f.name.endswith("_entropy")),
                                        EPISODES_SCHEMA.field("touches"),
                                        *(f for f in GAME_EPISODES_SCHEMA if f.name.endswith("_entropy"))])  # fmt: skip
# Sorted integers compress best as deltas, floats split by byte: 3 MB a configuration, not 6.
def encodings(schema: pa.Schema) -> dict[str, str]:
    """Each column's Parquet encoding: integers (seed, episode, touches, collisions) as deltas, floats split by
    byte; booleans as they are."""
    return {f.name: "DELTA_BINARY_PACKED" if pa.types.is_integer(f.type) else "BYTE_STREAM_SPLIT"
            for f in schema if pa.types.is_integer(f.type) or pa.types.is_floating(f.type)}  # fmt: skip
ACTING_NETS = ("actor", "approximator")  # what a policies file keeps of each agent's state


def episode_table(log: pd.DataFrame) -> pd.DataFrame:
    """A reward log (maddpgx.logs) reduced to one row per (seed, episode), in EPISODES_SCHEMA (simple_tag),
    TEAM_EPISODES_SCHEMA (a one-team game) or GAME_EPISODES_SCHEMA (another game)."""
    index = ["seed", "episode"]
    reward = log.pivot_table(index=index, columns="team", values="reward", aggfunc="sum")
    entropy = log.pivot_table(index=index, columns="team", values="policy_entropy", aggfunc="mean", dropna=False)
    if "collisions" in log:
        first = log.groupby(index)[["good_success", "good_distance", "good_distance_mean", "collisions"]].first()
        team = pd.DataFrame({
            "good": reward["good"].astype("float16"),
            "good_success": first["good_success"],
            "good_distance": first["good_distance"].astype("float16"),
            "good_distance_mean": first["good_distance_mean"].astype("float16"),
            "collisions": first["collisions"],
            "good_entropy": entropy["good"].astype("float16"),
        })  # fmt: skip
        return team.sort_index().reset_index()
    if "good_success" in log:
        per_episode = ["good_success", "adversary_success", "good_distance", "adversary_distance"]
        first = log.groupby(index)[per_episode].first()  # every agent's row holds them
        game = pd.DataFrame({
            "good": reward["good"].astype("float16"),
            "adversary_sum": reward["adversary"].astype("float16"),
            "good_above_zero": reward["good"] > 0,
            "good_above_adversaries": reward["good"] > reward["adversary"],
            "good_success": first["good_success"],
            "adversary_success": first["adversary_success"],
            "good_distance": first["good_distance"].astype("float16"),
            "adversary_distance": first["adversary_distance"].astype("float16"),
            "adversary_entropy": entropy["adversary"].astype("float16"),
            "good_entropy": entropy["good"].astype("float16"),
        })  # fmt: skip
        if "touches" in log:  # simple_world_comm's
            game.insert(len(game.columns) - 2, "touches", log.groupby(index)["touches"].first())
        return game.sort_index().reset_index()
    table = pd.DataFrame(
        {
            "prey": reward["prey"].astype("float32"),
            "predator_sum": reward["predator"].astype("float32"),
            "prey_above_zero": reward["prey"] > 0,
            "prey_above_predator_sum": reward["prey"] > reward["predator"],
            "touches": log.groupby(index)["touches"].first(),  # every agent's row holds the episode's
            "predator_entropy": entropy["predator"].astype("float32"),
            "prey_entropy": entropy["prey"].astype("float32"),
        }
    )
    return table.sort_index().reset_index()


def _schema(columns: object) -> pa.Schema:
    """The episodes schema whose columns these are: a one-team game's, another game's, or simple_tag's."""
    if "collisions" in columns:  # type: ignore[operator]
        return TEAM_EPISODES_SCHEMA
    if "good" in columns:  # type: ignore[operator]
        return GAME_TOUCH_EPISODES_SCHEMA if "touches" in columns else GAME_EPISODES_SCHEMA  # type: ignore[operator]
    return EPISODES_SCHEMA


def write_episodes(episodes: pd.DataFrame, path: str | Path) -> None:
    schema = _schema(episodes)
    columns = [pa.array(episodes[f.name].to_numpy(), type=f.type, from_pandas=False) for f in schema]
    with atomic_path(path) as tmp:
        pq.write_table(
            pa.Table.from_arrays(columns, schema=schema),
            tmp,
            compression="zstd",
            use_dictionary=False,
            column_encoding=encodings(schema),
        )


def read_episodes(path: str | Path) -> pd.DataFrame:
    """An episodes file, checked; any problem is a LogError naming it."""
    hint = f" (its train stage makes it: dvc repro train@{Path(path).stem})"
    schema = _schema(column_names(path))
    episodes = read_table(path, schema, "episode summary", hint).to_pandas()
    per_seed = episodes.groupby("seed")["episode"].agg(["size", "nunique"])
    if (per_seed["size"] != per_seed["nunique"]).any() or per_seed["size"].nunique() != 1:
        raise LogError(f"{path}: seeds with repeated or differing numbers of episodes")
    return episodes


def load_models(path: str | Path) -> dict[str, object]:
    """A models or policies file (``{"seeds", "agents"}``), read as data only; a missing, corrupt or
    foreign one is a LogError naming it."""
    import torch  # here, not at the top: the stages that read only episodes skip its 1-3 s import

    try:
        models = torch.load(path, weights_only=True)
    except FileNotFoundError:
        raise LogError(f"{path}: model file not found") from None
    except Exception as exc:  # a corrupt or foreign file: say which, not a traceback
        raise LogError(f"{path}: not a loadable model file ({type(exc).__name__})") from None
    _check_models(models, str(path))
    return models


def _check_models(models: object, source: str) -> None:
    agents = models.get("agents") if isinstance(models, dict) else None
    if not isinstance(agents, dict) or "seeds" not in models or not all(isinstance(a, dict) for a in agents.values()):
        raise LogError(f"{source}: not a models file; expected keys 'seeds' and 'agents'")


def policies_only(models: dict[str, object], source: str) -> dict[str, object]:
    """Trained models (``{"seeds", "agents"}``, agents' state_dicts) without what acting never reads."""
    _check_models(models, source)
    kept = {name: {k: v for k, v in state.items() if k in ACTING_NETS} for name, state in models["agents"].items()}
    return {"seeds": models["seeds"], "agents": kept}


def write_policies(policies: dict[str, object], path: str | Path) -> None:
    # Through a buffer: torch.save names the zip's folder after the file it writes, which here would
    # be atomic_path's random temporary name, and the bytes would differ from run to run.
    import torch

    buffer = io.BytesIO()
    torch.save(policies, buffer)
    with atomic_path(path) as tmp:
        tmp.write_bytes(buffer.getvalue())


def write_summary(log: pd.DataFrame, models: dict[str, object], config: str, out_dir: str | Path) -> None:
    """A trained configuration's durable results: ``{out_dir}/episodes/{config}.parquet`` from its reward
    log and ``{out_dir}/policies/{config}.pt`` from its models, both reduced before either is written."""
    episodes, policies = episode_table(log), policies_only(models, config)
    write_episodes(episodes, Path(out_dir) / "episodes" / f"{config}.parquet")
    write_policies(policies, Path(out_dir) / "policies" / f"{config}.pt")
