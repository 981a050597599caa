"""A long run's episodes file in at most 0.5 MB a run (issue #62: 60,000 episodes a run).

maddpgx.summary's episodes file keeps every float of every episode: 4.9 MB for simple_tag's 8 runs at
60,000 episodes (float32), 3.2 MB for speaker-listener's (float16), most of it the teams' action
entropies, which nothing reads episode by episode. The compact file has the same columns, one row per
(seed, episode), and keeps:

* every outcome, count, reward and distance of every episode, floats in float16 (3 significant digits:
  what the page reads of them, as GAME_EPISODES_SCHEMA's note says);
* each team's action entropy as the mean over its run's block of ``entropy_block`` episodes, repeated
  in every row of the block, so that a mean over whole blocks (the last 1,000 episodes) is the
  per-episode mean; the file's metadata names the block.

It is a function of summary's file alone (floats reach float16 through the float32 or float16 written
there), so a committed summary file transcodes exactly into what the stage would write.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from maddpgx.atomic import atomic_path
from maddpgx.errors import LogError
from maddpgx.logs import column_names, read_table
from maddpgx.summary import _schema, encodings

BLOCK_KEY = b"maddpgx.entropy_block"  # the file's metadata: the episodes an entropy value is the mean of


def compact_schema(columns: object) -> pa.Schema:
    """summary's episodes schema for these columns with every float column float16."""
    return pa.schema([pa.field(f.name, pa.float16(), nullable=False) if pa.types.is_floating(f.type) else f
                      for f in _schema(columns)])  # fmt: skip


def entropy_columns(columns: object) -> list[str]:
    return [c for c in columns if str(c).endswith("_entropy")]  # type: ignore[attr-defined]


def compact_episodes(episodes: pd.DataFrame, entropy_block: int) -> pd.DataFrame:
    """An episodes table (summary.episode_table's or read_episodes') in the compact form: floats in float16,
    each entropy the float64 mean over its seed's ``entropy_block``-episode block, then float16."""
    if entropy_block < 1:
        raise ValueError(f"entropy_block must be a positive number of episodes, got {entropy_block}")
    out = episodes.copy()
    block = out["episode"].to_numpy() // entropy_block
    for column in entropy_columns(out.columns):
        means = out[column].astype("float64").groupby([out["seed"].to_numpy(), block]).transform("mean")
        out[column] = means.astype("float16")
    for f in compact_schema(out.columns):
        if pa.types.is_floating(f.type):
            out[f.name] = out[f.name].astype("float16")
    return out


def write_compact(episodes: pd.DataFrame, path: str | Path, entropy_block: int) -> None:
    """``compact_episodes(episodes, entropy_block)`` written atomically, its block in the file's metadata."""
    table = compact_episodes(episodes, entropy_block)
    schema = compact_schema(table.columns).with_metadata({BLOCK_KEY: str(entropy_block).encode()})
    columns = [pa.array(table[f.name].to_numpy(), type=f.type, from_pandas=False) for f in schema]
    with atomic_path(path) as tmp:
        # Level 19: a few seconds once a run, 5 % fewer bytes than the default's (measured on #51's files).
        pq.write_table(pa.Table.from_arrays(columns, schema=schema), tmp, compression="zstd",
                       compression_level=19, use_dictionary=False, column_encoding=encodings(schema))  # fmt: skip


def read_compact(path: str | Path, stage: str) -> pd.DataFrame:
    """A compact episodes file, checked (schema, block, one row per seed and episode); its block is in
    ``.attrs["entropy_block"]``. Any problem is a LogError naming the file (and ``stage``, which makes it)."""
    hint = f" (dvc repro -s {stage} makes it)"
    table = read_table(path, compact_schema(column_names(path)), "compact episode summary", hint)
    raw = (table.schema.metadata or {}).get(BLOCK_KEY, b"")
    if not raw.isdigit() or int(raw) < 1:
        raise LogError(f"{path}: no entropy block in its metadata: not a compact episodes file{hint}")
    episodes = table.to_pandas()
    per_seed = episodes.groupby("seed")["episode"].agg(["size", "nunique"])
    if (per_seed["size"] != per_seed["nunique"]).any() or per_seed["size"].nunique() != 1:
        raise LogError(f"{path}: seeds with repeated or differing numbers of episodes")
    episodes.attrs["entropy_block"] = int(raw)
    return episodes


def equal_tables(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    """The same columns, dtypes and values (NaN equal to NaN): a transcoding's check."""
    return list(a.columns) == list(b.columns) and all(
        a[c].dtype == b[c].dtype and np.array_equal(a[c].to_numpy(), b[c].to_numpy(), equal_nan=a[c].dtype.kind == "f")
        for c in a.columns)  # fmt: skip
