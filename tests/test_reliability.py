"""Crash-safe training: kill and resume, stale and corrupt checkpoints, atomic writes, NaN stops."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch
import yaml

from maddpgx.atomic import atomic_path, write_folder, write_text
from maddpgx.envs.mpe2_tag import BatchedTagEnv
from maddpgx.errors import NumericsError, ParamsError
from maddpgx.rl import checkpoint
from maddpgx.rl.train import train_config

from .conftest import run_stage, stop_after_checkpoint, tiny_params, tiny_raw

ROOT = Path(__file__).resolve().parents[1]


def _train_stage(cwd: Path, config: str = "pred") -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, str(ROOT / "stages/train.py"), "--config", config],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _write_params(path: Path, **train) -> None:
    path.mkdir(parents=True, exist_ok=True)
    (path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(**train)))


def test_kill_and_resume_gives_the_uninterrupted_log(tmp_path):
    settings = {"episodes": 40, "checkpoint_every": 4}
    clean, crashed = tmp_path / "clean", tmp_path / "crashed"
    for d in (clean, crashed):
        _write_params(d, **settings)
    done = run_stage("train", clean, "--config", "pred")  # uninterrupted: no process of its own needed
    assert done.returncode == 0, done.stderr

    proc = _train_stage(crashed)
    ckpt = crashed / "data/checkpoints/pred/state.pt"
    deadline = time.time() + 300
    while not ckpt.exists() and proc.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    time.sleep(0.3)  # let it run on past the checkpoint, then kill it without warning
    assert proc.poll() is None, "the run finished before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not [p for p in (crashed / "data/summary").rglob("*") if p.is_file()]  # no output yet

    proc = _train_stage(crashed)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert "resuming from" in err and "at episode 0" not in err
    for out in ("episodes/pred.parquet", "policies/pred.pt"):  # the log, and every actor's final weights
        assert (crashed / "data/summary" / out).read_bytes() == (clean / "data/summary" / out).read_bytes()
    assert not ckpt.parent.exists()  # removed once the outputs are written


def test_resume_is_exact_with_shared_online_approximators(tmp_path):
    """The predators' online approximators share one network and optimizer; a resumed run
    (after update rounds and online steps on both sides of the checkpoint) matches exactly."""
    params = tiny_params(episodes=8, checkpoint_every=4)
    clean = train_config(params, "pred_online_all").log
    stop_after_checkpoint(params, tmp_path, "pred_online_all")
    resumed = train_config(params, "pred_online_all", checkpoint_dir=tmp_path, notify=lambda _: None).log
    pd.testing.assert_frame_equal(resumed, clean, check_exact=True)


def _rows_per_episode(params) -> int:
    return params.env.max_cycles


def test_a_checkpoint_writes_only_the_rows_added_since_the_last(tmp_path):
    """state.pt holds no buffer rows; each checkpoint adds one segment with its new rows only,
    and the run resumed from the second checkpoint is the uninterrupted one."""
    params = tiny_params(episodes=9, checkpoint_every=3)
    path = stop_after_checkpoint(params, tmp_path, saves=2)
    segments = sorted(tmp_path.glob("buffer-*.pt"))
    assert [p.name for p in segments] == ["buffer-e0000003.pt", "buffer-e0000006.pt"]
    rows = [torch.load(p, weights_only=True)["rows"] for p in segments]
    new_rows = 3 * _rows_per_episode(params)
    assert [r.shape[1] for r in rows] == [new_rows, new_rows]
    state = torch.load(path, weights_only=True)
    expected = [["buffer-e0000003.pt", 0, new_rows], ["buffer-e0000006.pt", new_rows, 2 * new_rows]]
    assert state["buffer"]["segments"] == expected
    assert set(state["buffer"]) == {"size", "pos", "added", "segments"}  # no rows in state.pt
    resumed = train_config(params, "pred", checkpoint_dir=tmp_path, notify=lambda _: None).log
    pd.testing.assert_frame_equal(resumed, train_config(params, "pred").log, check_exact=True)


def test_a_wrapped_buffer_is_checkpointed_whole_and_resumes_exactly(tmp_path):
    """Once the ring buffer overwrites old rows, segments would be stale: a checkpoint writes all rows."""
    params = tiny_params(episodes=10, checkpoint_every=3, buffer_size=100, batch_size=32)  # 4 episodes of rows
    path = stop_after_checkpoint(params, tmp_path, saves=2)
    assert torch.load(path, weights_only=True)["buffer"]["segments"] == [["buffer-e0000006.pt", 0, 100]]
    assert torch.load(tmp_path / "buffer-e0000006.pt", weights_only=True)["rows"].shape[1] == 100
    resumed = train_config(params, "pred", checkpoint_dir=tmp_path, notify=lambda _: None).log
    pd.testing.assert_frame_equal(resumed, train_config(params, "pred").log, check_exact=True)


@pytest.mark.parametrize("damage", ["missing", "foreign"])
def test_a_missing_or_foreign_segment_starts_fresh(tmp_path, damage):
    params = tiny_params(episodes=9, checkpoint_every=3)
    stop_after_checkpoint(params, tmp_path, saves=2)
    first = tmp_path / "buffer-e0000003.pt"
    if damage == "missing":
        first.unlink()
    else:  # a segment of another run under the same name
        segment = torch.load(first, weights_only=True)
        torch.save({**segment, "fingerprint": "another run"}, first)
    messages: list[str] = []
    log = train_config(params, "pred", checkpoint_dir=tmp_path, notify=messages.append).log
    assert len(messages) == 1 and "buffer segment buffer-e0000003.pt" in messages[0] and "starting fresh" in messages[0]
    assert log.equals(train_config(params, "pred").log)


def test_an_orphaned_segment_is_removed_at_the_next_checkpoint(tmp_path):
    """A crash between writing a segment and the state.pt that lists it leaves a file no checkpoint
    lists: the resumed run ignores it, and its next checkpoint replaces or removes such files."""
    params = tiny_params(episodes=9, checkpoint_every=3)
    stop_after_checkpoint(params, tmp_path, saves=1)
    (tmp_path / "buffer-e0000006.pt").write_bytes(b"half a segment")
    stale = tmp_path / "buffer-e0000042.pt"
    stale.write_bytes(b"from a run long gone")
    log = train_config(params, "pred", checkpoint_dir=tmp_path, notify=lambda _: None).log  # saves at 6
    pd.testing.assert_frame_equal(log, train_config(params, "pred").log, check_exact=True)
    assert not stale.exists()
    assert sorted(p.name for p in tmp_path.glob("buffer-*.pt")) == ["buffer-e0000003.pt", "buffer-e0000006.pt"]
    assert torch.load(tmp_path / "buffer-e0000006.pt", weights_only=True)["start"] == 3 * _rows_per_episode(params)


def test_cuda_without_a_gpu_is_a_params_error(monkeypatch, tmp_path):
    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(ParamsError, match=r"train\.device is cuda"):
        train_config(tiny_params(device="cuda"), "normal", checkpoint_dir=tmp_path)
    assert not any(tmp_path.iterdir())  # nothing written


def test_changed_params_start_fresh(tmp_path):
    path = stop_after_checkpoint(tiny_params(checkpoint_every=3), tmp_path)
    assert path.is_file()
    messages: list[str] = []
    changed = tiny_params(checkpoint_every=3, lr=0.02)
    log = train_config(changed, "pred", checkpoint_dir=tmp_path, notify=messages.append).log
    assert any("different params" in m and "starting fresh" in m for m in messages)
    fresh = train_config(changed, "pred").log
    assert log.equals(fresh)


def test_checkpoint_every_does_not_invalidate(tmp_path):
    stop_after_checkpoint(tiny_params(checkpoint_every=3), tmp_path)
    messages: list[str] = []
    train_config(tiny_params(checkpoint_every=5), "pred", checkpoint_dir=tmp_path, notify=messages.append)
    assert any("resuming" in m for m in messages)


@pytest.mark.parametrize("damage", ["truncate", "garbage", "empty"])
def test_corrupt_checkpoint_starts_fresh(tmp_path, damage):
    path = stop_after_checkpoint(tiny_params(checkpoint_every=3), tmp_path)
    data = path.read_bytes()
    garbage = np.random.default_rng(7).bytes(4096)
    path.write_bytes({"truncate": data[: len(data) // 2], "garbage": garbage, "empty": b""}[damage])
    messages: list[str] = []
    log = train_config(tiny_params(checkpoint_every=3), "pred", checkpoint_dir=tmp_path, notify=messages.append).log
    assert len(messages) == 1 and "not a usable checkpoint" in messages[0] and "starting fresh" in messages[0]
    assert log.equals(train_config(tiny_params(), "pred").log)


def test_no_garbage_file_crashes_the_loader(tmp_path):
    """Random bytes make torch.load raise all sorts of errors (IndexError, KeyError, ...): none escapes."""
    path, rng = tmp_path / "state.pt", np.random.default_rng(0)
    messages: list[str] = []
    for size in (1, 7, 64, 4096) * 100:
        path.write_bytes(rng.bytes(size))
        assert checkpoint.load(path, "x", notify=messages.append) is None
    assert len(messages) == 400 and all("not a usable checkpoint" in m for m in messages)


class _Payload:
    def __reduce__(self):
        return (os.system, (f"touch {MARKER}",))


MARKER = Path("/tmp/maddpgx-pickle-payload-ran")


def test_pickle_payload_is_refused_without_running(tmp_path):
    MARKER.unlink(missing_ok=True)
    path = tmp_path / "state.pt"
    torch.save({"fingerprint": "x", "episode": 3, "evil": _Payload()}, path)
    messages: list[str] = []
    assert checkpoint.load(path, "x", notify=messages.append) is None
    assert not MARKER.exists()
    assert "not a usable checkpoint" in messages[0]


def test_interrupted_write_leaves_the_previous_file(tmp_path):
    target = tmp_path / "metrics.json"
    write_text(target, "old")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half of the new")
        raise RuntimeError("killed")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


def test_killed_writer_leaves_the_previous_file(tmp_path):
    target = tmp_path / "counts.csv"
    write_text(target, "old")
    code = (
        "import sys, time\nfrom maddpgx.atomic import atomic_path\n"
        f"with atomic_path({str(target)!r}) as tmp:\n"
        "    tmp.write_text('partial'); print('writing', flush=True); time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert target.read_text() == "old"


def test_nan_reward_stops_naming_where(monkeypatch):
    original = BatchedTagEnv.step
    calls = {"n": 0}

    def poisoned(self, actions):
        obs, rewards, touches = original(self, actions)
        calls["n"] += 1
        if calls["n"] == 60:  # episode 2, step 10
            rewards[1, 3] = np.nan
        return obs, rewards, touches

    monkeypatch.setattr(BatchedTagEnv, "step", poisoned)
    with pytest.raises(NumericsError, match=r"pred: non-finite reward for seed 1, agent all, episode 2"):
        train_config(tiny_params(), "pred")


def test_nan_loss_stops_naming_agent_and_quantity(monkeypatch, tmp_path):
    from maddpgx.rl.learner import Learner

    original = Learner.critic_step

    def poisoned(self, agent, batch):
        loss, q = original(self, agent, batch)
        if agent.name == "adversary_2":
            q = q.clone()
            q[0] = float("inf")
        return loss, q

    monkeypatch.setattr(Learner, "critic_step", poisoned)
    params = tiny_params(checkpoint_every=1)
    with pytest.raises(NumericsError, match=r"non-finite Q-value for seed 0, agent adversary_2, episode 2"):
        train_config(params, "pred", checkpoint_dir=tmp_path)
    # The last good checkpoint is kept: written after episode 1, it resumes at episode 2.
    state = torch.load(tmp_path / "state.pt", weights_only=True)
    assert state["episode"] == 2


def test_atomic_outputs_get_the_modes_a_plain_write_would(tmp_path):
    umask = os.umask(0o022)
    try:
        write_text(tmp_path / "a.txt", "x")
        write_folder(tmp_path / "folder", {"b.txt": "y"})
    finally:
        os.umask(umask)
    assert (tmp_path / "a.txt").stat().st_mode & 0o777 == 0o644  # not tempfile's 0600
    assert (tmp_path / "folder").stat().st_mode & 0o777 == 0o755  # not tempfile's 0700
    assert (tmp_path / "folder" / "b.txt").read_text() == "y"
