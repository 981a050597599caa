"""Training end to end: seed independence, determinism, the stage script and its outputs."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import torch
import yaml

from maddpgx.logs import read_log, write_log
from maddpgx.rl.train import run
from maddpgx.summary import read_episodes

from .conftest import run_stage, tiny_params, tiny_raw

ROOT = Path(__file__).resolve().parents[1]


def test_log_layout(tiny):
    log = run(tiny, "pred")
    assert list(log.columns) == ["seed", "episode", "agent", "team", "reward", "touches", "policy_entropy"]
    assert len(log) == 2 * 8 * 4
    first = log.iloc[:4]
    assert list(first.agent) == ["adversary_0", "adversary_1", "adversary_2", "agent_0"]
    assert list(first.team) == ["predator"] * 3 + ["prey"]
    assert (log.groupby(["seed", "episode"]).touches.nunique() == 1).all()
    # The shaped predator reward is a team reward: the three predators get the same sum.
    preds = log[log.team == "predator"].groupby(["seed", "episode"]).reward.nunique()
    assert (preds == 1).all()


@pytest.mark.parametrize("config", ["normal", "pred_dropout_actor", "pred_online_all"])
def test_seed_independent_of_batch(config):
    """Seed 1 trained with seed 0 beside it gives the same log as seed 1 alone."""
    both = run(tiny_params(seeds=[0, 1]), config)
    alone = run(tiny_params(seeds=[1]), config)
    ours = both[both.seed == 1].reset_index(drop=True)
    warm = ours.episode < 64 // 25  # episodes finished before the first update round
    assert warm.any()
    pd.testing.assert_frame_equal(ours[warm], alone[warm], check_exact=True)
    # After learning starts, rewards and touches stay bit-identical here (a seed's bmm slice does
    # not see the others); the float32 entropy diagnostic differs by round-off (SIMD tails).
    cols = ["seed", "episode", "agent", "team", "reward", "touches"]
    pd.testing.assert_frame_equal(ours[cols], alone[cols], check_exact=True)
    assert (ours.policy_entropy - alone.policy_entropy).abs().max() < 1e-5


def test_same_params_give_identical_parquet(tiny, tmp_path):
    for name in ("a", "b"):
        write_log(run(tiny, "prey_dropout_critic"), tmp_path / f"{name}.parquet")
    assert (tmp_path / "a.parquet").read_bytes() == (tmp_path / "b.parquet").read_bytes()


def test_continuous_actions_write_their_log(tmp_path):
    """Through the stage: the NaN entropy of continuous actions is written as NaN, not refused as null."""
    raw = tiny_raw(episodes=4)
    raw["env"]["continuous_actions"] = True
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    proc = run_stage("train", tmp_path, "--config", "pred_online_all")
    assert proc.returncode == 0, proc.stderr
    episodes = read_episodes(tmp_path / "data/summary/episodes/pred_online_all.parquet")
    assert len(episodes) == 2 * 4 and episodes.prey.notna().all()
    assert episodes.predator_entropy.isna().all()


def test_unwritable_output_fails_before_training(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=400)))  # minutes, were it to train
    (tmp_path / "data").mkdir()
    (tmp_path / "data/summary").mkdir(parents=True)
    (tmp_path / "data/summary/policies").write_text("a file where the policies folder should be")
    proc = run_stage("train", tmp_path, "--config", "normal")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines() == [proc.stderr.strip()]
    assert "data/summary/policies" in proc.stderr and "cannot be written" in proc.stderr
    assert not (tmp_path / "data/summary/episodes/normal.parquet").exists()


def test_stage_script_writes_episodes_and_policies(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=4)))
    proc = run_stage("train", tmp_path, "--config", "pred")
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.relative_to(tmp_path).as_posix() for p in (tmp_path / "data").rglob("*") if p.is_file())
    # The two outputs, and no checkpoint left behind: the run finished.
    assert written == ["data/summary/episodes/pred.parquet", "data/summary/policies/pred.pt"]
    episodes = read_episodes(tmp_path / "data/summary/episodes/pred.parquet")
    assert len(episodes) == 2 * 4 and list(episodes.seed.unique()) == [0, 1]
    policies = torch.load(tmp_path / "data/summary/policies/pred.pt", weights_only=True)
    assert policies["seeds"] == [0, 1]
    actor = policies["agents"]["adversary_0"]["actor"]
    assert actor["weights.0"].shape == (2, 16 + 5, 16)  # own obs + the prey's approximated action
    assert set(policies["agents"]["adversary_0"]) == {"actor", "approximator"}  # no critics, no targets
    assert policies["agents"]["agent_0"]["actor"]["weights.0"].shape == (2, 14, 16)


def test_stage_writes_what_the_two_step_path_wrote(tmp_path):
    """The committed grids were written by train@ (reward log, models) and then summary@ (episodes,
    policies from those files); the train stage now writes the last two itself, from memory. Both
    paths give the same bytes, on a configuration with every kind of network (dropout, online
    approximators of all agents): what let the grids' lock entries be re-recorded without retraining."""
    from maddpgx.rl.train import train_config
    from maddpgx.summary import episode_table, load_models, policies_only, write_episodes, write_policies

    for name in ("pred_online_all", "prey_dropout_critic"):
        params = tiny_params(episodes=6)
        (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=6)))
        assert run_stage("train", tmp_path, "--config", name).returncode == 0
        result = train_config(params, name, progress=False)  # as the old train@ did, through its files
        write_log(result.log, tmp_path / "log.parquet")
        torch.save({"seeds": params.train.seeds, "agents": result.models}, tmp_path / "models.pt")
        write_episodes(episode_table(read_log(tmp_path / "log.parquet")), tmp_path / "episodes.parquet")
        write_policies(policies_only(load_models(tmp_path / "models.pt"), name), tmp_path / "policies.pt")
        out = tmp_path / "data/summary"
        assert (out / f"episodes/{name}.parquet").read_bytes() == (tmp_path / "episodes.parquet").read_bytes()
        assert (out / f"policies/{name}.pt").read_bytes() == (tmp_path / "policies.pt").read_bytes()


def test_stage_script_unknown_config(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw()))
    proc = run_stage("train", tmp_path, "--config", "nope")
    assert proc.returncode == 2
    assert "'nope'" in proc.stderr and "normal" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "data").exists()


def test_progress_lines_when_not_a_terminal():
    """Under pytest stderr is no TTY: progress=None writes lines (episode, elapsed, ETA)."""
    from maddpgx.rl.train import train_config

    lines: list[str] = []
    train_config(tiny_params(), "normal", progress_line=lines.append, progress_every_s=0.0)
    assert len(lines) == 8 and lines[-1].startswith("normal: episode 8/8, ")
    assert "elapsed, ETA 0m00s; last 100: prey " in lines[-1]
    quiet: list[str] = []
    train_config(tiny_params(), "normal", progress=False, progress_line=quiet.append, progress_every_s=0.0)
    assert quiet == []
