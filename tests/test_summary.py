"""What the train stage keeps of a configuration (git): small enough for git, and exactly what the later stages need."""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
import torch

from maddpgx.analysis import crossplay
from maddpgx.analysis.metrics import counts_per_seed
from maddpgx.config import parse_params
from maddpgx.errors import LogError
from maddpgx.logs import SCHEMA
from maddpgx.rl.train import run, train_config
from maddpgx.summary import episode_table, policies_only, read_episodes, write_episodes, write_policies

from .conftest import tiny_params, tiny_raw


def test_episode_table_keeps_the_raw_logs_counts_exactly(tmp_path):
    log = run(tiny_params(), "normal")
    # A near tie that float32 would blur: prey 0.1 + 1e-12 against predators summing to 0.1.
    first = (log.seed == 0) & (log.episode == 0)
    log.loc[first & (log.team == "prey"), "reward"] = 0.1 + 1e-12
    log.loc[first & (log.team == "predator"), "reward"] = 0.1 / 3
    episodes = episode_table(log)
    write_episodes(episodes, tmp_path / "a.parquet")
    back = read_episodes(tmp_path / "a.parquet")
    assert back.iloc[0].prey_above_predator_sum and back.iloc[0].prey == back.iloc[0].predator_sum  # float32 tie
    totals = log.groupby(["seed", "episode", "team"]).reward.sum().unstack()
    expected = pd.DataFrame({"prey_above_zero": totals.prey > 0,
                             "prey_above_predator_sum": totals.prey > totals.predator})  # fmt: skip
    assert counts_per_seed(back).to_dict() == expected.groupby("seed").sum().astype(int).to_dict()
    assert len(back) == log.groupby(["seed", "episode"]).ngroups
    assert back.touches.tolist() == log.groupby(["seed", "episode"]).touches.first().tolist()
    mean_entropy = log[log.team == "predator"].groupby(["seed", "episode"]).policy_entropy.mean()
    assert back.predator_entropy.to_numpy() == pytest.approx(mean_entropy.to_numpy(), rel=1e-6)
    write_episodes(episodes, tmp_path / "b.parquet")  # the bytes depend on the data only
    assert (tmp_path / "a.parquet").read_bytes() == (tmp_path / "b.parquet").read_bytes()


def test_read_episodes_refuses_repeated_episodes(tmp_path):
    episodes = episode_table(run(tiny_params(), "normal"))
    write_episodes(pd.concat([episodes, episodes.iloc[:1]]), tmp_path / "x.parquet")
    with pytest.raises(LogError, match=r"x\.parquet: seeds with repeated"):
        read_episodes(tmp_path / "x.parquet")


def test_policies_play_exactly_as_the_full_models(tmp_path):
    params = parse_params(tiny_raw(episodes=12))
    names = ["normal", "pred_online_all"]
    full = {n: {"seeds": params.train.seeds, "agents": train_config(params, n, progress=False).models} for n in names}
    kept = {}
    for name, models in full.items():
        write_policies(policies_only(models, name), tmp_path / f"{name}.pt")
        kept[name] = torch.load(tmp_path / f"{name}.pt", weights_only=True)
        assert set(kept[name]["agents"]["adversary_0"]) == {"actor"} | ({"approximator"} if name != "normal" else set())
        assert (tmp_path / f"{name}.pt").stat().st_size < 0.6 * len(_bytes(models))
    kept_play, full_play = (crossplay.play(crossplay.teams_of(params, m), 3, 1000) for m in (kept, full))
    pd.testing.assert_frame_equal(kept_play, full_play)


def test_policies_only_refuses_a_foreign_file():
    with pytest.raises(LogError, match=r"m\.pt: not a models file"):
        policies_only({"actor": {}}, "m.pt")


def _bytes(obj: object) -> bytes:
    buf = io.BytesIO()
    torch.save(obj, buf)
    return buf.getvalue()


def test_learning_curves_are_the_mean_of_the_seeds_rolling_curves():
    from maddpgx.pages.plots import learning_curves, seed_curves

    rng = np.random.default_rng(0)
    episodes = pd.DataFrame({"seed": np.repeat([0, 1], 50), "episode": np.tile(np.arange(50), 2),
                             "prey": rng.normal(size=100).astype("float32"),
                             "predator_sum": rng.normal(size=100).astype("float32")})  # fmt: skip
    per_seed = seed_curves(episodes, window=10)
    one = episodes[episodes.seed == 1].prey.astype(float).rolling(10).mean().dropna().to_numpy()
    assert np.allclose(per_seed[per_seed.seed == 1].prey.to_numpy(), one)
    assert per_seed.episode.min() == 9 and per_seed.attrs["window"] == 10
    curve = learning_curves(per_seed)
    assert np.allclose(curve.prey_reward, per_seed.groupby("episode").prey.mean().to_numpy())


def test_reading_episodes_does_not_import_torch():
    # The stages that read only episodes (counts, tables, claims, report, reproduction) start without
    # torch's 1-3 s import; load_models and write_policies import it when called.
    code = (
        "import sys, maddpgx.summary, maddpgx.analysis.metrics, maddpgx.pages.readme\n"
        "assert 'torch' not in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize(
    ("change", "said"),
    [
        (lambda t: t.drop(["prey_above_zero"]), "missing column prey_above_zero"),
        (lambda t: t.append_column("extra", pa.array(np.zeros(t.num_rows))), "unexpected column extra"),
        (lambda t: t.set_column(1, "episode", pa.array(t["episode"].to_numpy().astype(np.int32))),
         "column episode is int32, expected int64"),
    ],
    ids=["missing", "extra", "type"],
)
def test_a_foreign_episodes_file_names_the_column(tmp_path, change, said):
    """A hand-edited episodes file: the error names the column, not two lists of twelve to compare."""
    agents = [("adversary_0", "predator"), ("agent_0", "prey")]
    log = pd.DataFrame([(0, e, a, t, 1.0, 0, 1.0) for e in range(3) for a, t in agents], columns=SCHEMA.names)
    write_episodes(episode_table(log), tmp_path / "x.parquet")
    table = pq.read_table(tmp_path / "x.parquet")
    pq.write_table(pa.Table.from_arrays(change(table).columns, schema=pa.schema(
        [f.with_nullable(False) for f in change(table).schema])), tmp_path / "x.parquet")  # fmt: skip
    with pytest.raises(LogError, match=rf"x\.parquet: wrong schema for the episode summary: {said}$"):
        read_episodes(tmp_path / "x.parquet")
