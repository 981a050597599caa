"""Issue #62: a 60,000-episode run's episodes file in at most 0.5 MB a run (maddpgx.compact), a function of the
train stage's own file, so that a committed run transcodes exactly and the plan's readings do not move."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from maddpgx.analysis.paper_values import seed_values
from maddpgx.compact import BLOCK_KEY, compact_episodes, equal_tables, read_compact, write_compact
from maddpgx.errors import LogError
from maddpgx.rl.train import run
from maddpgx.summary import episode_table, read_episodes, write_episodes

from .conftest import ROOT, run_stage, tiny_params


@pytest.fixture(scope="module")
def tag_episodes() -> pd.DataFrame:
    """summary's simple_tag episodes (float32 floats) of a tiny run: 2 seeds x 12 episodes."""
    return episode_table(run(tiny_params(episodes=12), "normal"))


def test_a_summary_file_transcodes_exactly_into_what_the_stage_writes(tmp_path, tag_episodes):
    write_episodes(tag_episodes, tmp_path / "full.parquet")  # what stages/train.py commits
    write_compact(read_episodes(tmp_path / "full.parquet"), tmp_path / "from_file.parquet", 5)
    write_compact(tag_episodes, tmp_path / "in_memory.parquet", 5)  # from the trainer's table itself
    assert (tmp_path / "from_file.parquet").read_bytes() == (tmp_path / "in_memory.parquet").read_bytes()
    back = read_compact(tmp_path / "from_file.parquet", "train_paper@x")
    assert back.attrs["entropy_block"] == 5 and equal_tables(back, compact_episodes(tag_episodes, 5))


def test_outcomes_stay_per_episode_and_entropies_are_block_means(tag_episodes):
    out = compact_episodes(tag_episodes, 5)
    for column in ("seed", "episode", "prey_above_zero", "prey_above_predator_sum", "touches"):
        assert out[column].dtype == tag_episodes[column].dtype and out[column].equals(tag_episodes[column])
    assert (out.prey.to_numpy() == tag_episodes.prey.to_numpy().astype(np.float16)).all()
    block = tag_episodes.episode // 5  # episodes 0-4, 5-9, 10-11
    for column in ("predator_entropy", "prey_entropy"):
        want = tag_episodes[column].astype("float64").groupby([tag_episodes.seed, block]).transform("mean")
        assert out[column].dtype == np.float16 and (out[column].to_numpy() == want.to_numpy().astype(np.float16)).all()
        assert out.groupby(["seed", block])[column].nunique().eq(1).all()  # one value a block
    with pytest.raises(ValueError, match="positive"):
        compact_episodes(tag_episodes, 0)


def test_the_plans_readings_of_the_training_window_do_not_move(tag_episodes):
    """What stage paper_eval reads of the training window (touches here, counts and flags) is per episode."""
    assert seed_values(compact_episodes(tag_episodes, 5), "simple_tag", 25).equals(
        seed_values(tag_episodes, "simple_tag", 25))


def test_a_file_that_is_not_compact_is_refused_naming_it(tmp_path, tag_episodes):
    write_episodes(tag_episodes, tmp_path / "full.parquet")
    with pytest.raises(LogError, match=r"full\.parquet: wrong schema .*column prey is float, expected halffloat"):
        read_compact(tmp_path / "full.parquet", "train_paper@x")
    # float16 columns but no block in the metadata: not the stage's file either
    write_compact(tag_episodes, tmp_path / "c.parquet", 5)
    table = pq.read_table(tmp_path / "c.parquet")
    pq.write_table(table.replace_schema_metadata({}), tmp_path / "bare.parquet")
    with pytest.raises(LogError, match=r"bare\.parquet: no entropy block in its metadata: .*train_paper@x"):
        read_compact(tmp_path / "bare.parquet", "train_paper@x")
    assert table.schema.metadata[BLOCK_KEY] == b"5"
    with pytest.raises(LogError, match=r"missing\.parquet: compact episode summary not found \(dvc repro -s"):
        read_compact(tmp_path / "missing.parquet", "train_paper@x")


@pytest.mark.parametrize("args, said", [
    (["--entropy-block", "0"], "argument --entropy-block: expected a positive number of episodes, got '0'"),
    (["--entropy-block", "100", "--config", "nope"], "nope.parquet: episode summary not found"),
])  # fmt: skip
def test_a_bad_compact_run_is_one_line_and_writes_nothing(tmp_path, tag_episodes, args, said):
    write_episodes(tag_episodes, tmp_path / "full" / "episodes" / "normal.parquet")
    base = {"--config": "normal", "--full-dir": "full", "--out-dir": "out"}
    base.update(dict(zip(args[::2], args[1::2], strict=True)))
    proc = run_stage("compact_run", tmp_path, *[x for kv in base.items() for x in kv])
    assert proc.returncode == 2 and said in proc.stderr.strip().splitlines()[-1]  # after argparse's usage, if any
    assert "Traceback" not in proc.stderr and not (tmp_path / "out").exists()


def test_the_committed_paper_runs_are_compact():
    """Every committed run of #62 in the stage's form, its block the params' (a file left in the old form
    would fail stages paper_eval and paper, and be 2-4 times the bytes)."""
    import yaml

    paper = yaml.safe_load((ROOT / "params.paper.yaml").read_text())
    for key, r in paper["paper_runs"].items():
        ep = read_compact(ROOT / f"data/paper/summary/{r['game']}-{r['setup']}/episodes/{r['config']}.parquet", key)
        assert ep.attrs["entropy_block"] == paper["entropy_block"]
        assert pa.types.is_float16(pa.from_numpy_dtype(ep.prey.dtype if "prey" in ep else ep.good.dtype))
