"""The per-episode reward log: the primary data of the project.

Long format, one row per (seed, episode, agent), in that order. The schema is
written explicitly (no pandas metadata, so the bytes depend only on the data) and
checked on every read.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from maddpgx.atomic import atomic_path
from maddpgx.errors import LogError

SCHEMA = pa.schema(
    [
        pa.field("seed", pa.int64(), nullable=False),
        pa.field("episode", pa.int64(), nullable=False),  # 0-based
        pa.field("agent", pa.string(), nullable=False),  # mpe2's name
        pa.field("team", pa.string(), nullable=False),  # predator | prey
        pa.field("reward", pa.float64(), nullable=False),  # summed over the episode
        pa.field("touches", pa.int64(), nullable=False),  # predator-prey contacts in the episode
        # Mean over the episode's steps of the acting distribution's entropy (nats);
        # NaN for continuous actions. ~0 means the policy has collapsed to one action.
        pa.field("policy_entropy", pa.float64(), nullable=False),
    ]
)
TEAMS = ("predator", "prey")
# Another game's log (env.scenario; docs/games.md): no touches, but each team's own outcome at the
# episode's end (VectorGame.outcome) and its distance from it, repeated on every agent's row as touches are.
GAME_SCHEMA = pa.schema(
    [
        *(f for f in SCHEMA if f.name not in ("touches", "policy_entropy")),
        pa.field("good_success", pa.bool_(), nullable=False),
        pa.field("adversary_success", pa.bool_(), nullable=False),
        # How far each team is from its outcome at the episode's end (VectorGame.distances): an outcome
        # at another threshold than the game's is read from these.
        pa.field("good_distance", pa.float64(), nullable=False),
        pa.field("adversary_distance", pa.float64(), nullable=False),
        SCHEMA.field("policy_entropy"),
    ]
)
GAME_TEAMS = ("adversary", "good")
# A one-team (cooperative) game's log (issue #61): its team's outcome and distance at the episode's end as
# GAME_SCHEMA's good team's, the distance's mean over the episode's steps (openai/maddpg's benchmark mode
# reads it every step), and the episode's collisions as mpe2's benchmark_data counts them, summed over the
# steps and the agents (each agent counts the others overlapping it; simple_spread's, 0 in a game whose
# agents do not collide), repeated on every agent's row.
TEAM_SCHEMA = pa.schema(
    [
        *(f for f in GAME_SCHEMA if not f.name.startswith("adversary") and f.name != "policy_entropy"),
        pa.field("good_distance_mean", pa.float64(), nullable=False),
        pa.field("collisions", pa.int64(), nullable=False),
        SCHEMA.field("policy_entropy"),
    ]
)


# A two-team game whose step counts adversary-good contacts (simple_world_comm, issue #61): GAME_SCHEMA and
# the episode's touches, as simple_tag's.
GAME_TOUCH_SCHEMA = pa.schema([*(f for f in GAME_SCHEMA if f.name != "policy_entropy"), SCHEMA.field("touches"),
                               SCHEMA.field("policy_entropy")])  # fmt: skip


def schema_of(df: pd.DataFrame) -> pa.Schema:
    """The schema a log calls for: simple_tag's, a one-team game's, or the other games' (with touches or not)."""
    return _schema(list(df.columns), set(df["team"]) <= set(TEAMS))


def _schema(names: list[str], tag_teams: bool = False) -> pa.Schema:
    if tag_teams or "good_success" not in names:
        return SCHEMA
    if "collisions" in names:
        return TEAM_SCHEMA
    return GAME_TOUCH_SCHEMA if "touches" in names else GAME_SCHEMA


def to_table(df: pd.DataFrame) -> pa.Table:
    """The log as an Arrow table of SCHEMA. NaN stays NaN (pandas' conversion would make it a
    null, which the non-nullable policy_entropy refuses: continuous actions have NaN there)."""
    schema = schema_of(df)
    columns = [pa.array(df[f.name].to_numpy(), type=f.type, from_pandas=False) for f in schema]
    return pa.Table.from_arrays(columns, schema=schema)


def write_log(df: pd.DataFrame, path: str | Path) -> None:
    table = to_table(df)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd")


def read_table(path: str | Path, schema: pa.Schema, what: str, missing_hint: str = "") -> pa.Table:
    """A non-empty Parquet file of exactly ``schema`` (a reward log, an episode summary); any problem
    raises :class:`LogError` naming the file and ``what`` it should hold."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: {what} not found{missing_hint}")
    try:
        table = pq.read_table(path)
    except (pa.ArrowException, OSError) as exc:
        raise LogError(f"{path}: not a readable Parquet file ({exc})") from None
    got = table.schema.remove_metadata()
    if not got.equals(schema):
        raise LogError(f"{path}: wrong schema for the {what}: {schema_difference(schema, got)}")
    if table.num_rows == 0:
        raise LogError(f"{path}: the {what} is empty")
    return table


def schema_difference(want: pa.Schema, got: pa.Schema) -> str:
    """What differs between the schema a file should have and the one it has, first things first: the
    columns it lacks, those it has in excess, a column of the wrong type, or the order."""
    missing = [n for n in want.names if n not in got.names]
    extra = [n for n in got.names if n not in want.names]
    parts = []
    if missing:
        parts.append(f"missing column{'s' * (len(missing) > 1)} {', '.join(missing)}")
    if extra:
        parts.append(f"unexpected column{'s' * (len(extra) > 1)} {', '.join(extra)}")
    for f in want:
        if f.name in got.names and got.field(f.name).type != f.type:
            parts.append(f"column {f.name} is {got.field(f.name).type}, expected {f.type}")
    if not parts:
        nullable = [f.name for f in want if f.name in got.names and got.field(f.name).nullable != f.nullable]
        parts.append(f"columns {', '.join(nullable)} must not be nullable" if nullable
                     else f"columns in the order {', '.join(got.names)}, expected {', '.join(want.names)}")
    return "; ".join(parts)


def read_log(path: str | Path) -> pd.DataFrame:
    """Read and check a log; any problem raises :class:`LogError` naming the file."""
    schema = _schema(column_names(path))
    teams = TEAMS if schema is SCHEMA else GAME_TEAMS
    df = read_table(path, schema, "reward log").to_pandas()
    bad = set(df["team"]) - set(teams)
    if bad:
        raise LogError(f"{path}: unknown team names {sorted(bad)}")
    per_episode = df.groupby(["seed", "episode"]).size()
    if per_episode.nunique() != 1:
        raise LogError(f"{path}: episodes with differing agent counts")
    return df


def column_names(path: str | Path) -> list[str]:
    """The columns of a Parquet file, or none where it cannot be read (read_table then says why)."""
    try:
        return pq.read_schema(path).names
    except (pa.ArrowException, OSError):
        return []
