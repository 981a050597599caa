"""Cost of one checkpoint at the paper's scale: the whole buffer (as before) against its new rows only.

A run at the paper's scale stores 25,000 episodes x 25 steps = 625,000 rows per seed (8 seeds,
148 floats a row: 2.96 GB) and checkpoints every 500 episodes. Before, every checkpoint wrote
all rows stored so far (on average half the buffer; the last one almost all of it); now it
writes the 12,500 rows added since the last, as a segment file. Timed here: the last checkpoint
of a run both ways, and a resume that reads all segments back.

    python benchmarks/checkpoint_speed.py [--dir /tmp/ckpt-bench]
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path

import torch

from maddpgx.rl import checkpoint
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.train import configure_process

OBS_DIMS = [16, 16, 16, 14]  # simple_tag: 3 predators, 1 prey
SEEDS, EPISODES, STEPS, EVERY = 8, 25_000, 25, 500


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dir", default="/tmp/ckpt-bench", help="scratch folder (removed after)")
    args = parser.parse_args()
    configure_process()
    root = Path(args.dir)
    shutil.rmtree(root, ignore_errors=True)
    capacity = EPISODES * STEPS
    buffer = ReplayBuffer(SEEDS, capacity, OBS_DIMS, 5, "cpu")
    buffer.rows.uniform_()
    last = EPISODES - EVERY  # the last checkpoint (none is written at the end of the run)
    buffer.size = buffer.added = buffer.pos = last * STEPS
    print(f"# buffer: {SEEDS} seeds x {capacity:,} rows x {buffer.row_dim} floats = {buffer.rows.nbytes / 1e9:.2f} GB")

    # Before: the state held every stored row (ReplayBuffer.state_dict cloned them).
    t0 = time.perf_counter()
    checkpoint.save(root / "old" / "state.pt", {"buffer": {"rows": buffer.rows[:, : buffer.size].clone()}})
    old_s = time.perf_counter() - t0
    old_bytes = (root / "old" / "state.pt").stat().st_size
    shutil.rmtree(root / "old")

    # Now: segments; all but the last were written by earlier checkpoints.
    saver = checkpoint.Checkpointer(root / "new" / "state.pt", "bench", lambda _: None)
    for done in range(EVERY, last, EVERY):
        buffer.size = buffer.added = done * STEPS
        saver.save({"fingerprint": "bench", "episode": done}, buffer, done)
    buffer.size = buffer.added = last * STEPS
    t0 = time.perf_counter()
    saver.save({"fingerprint": "bench", "episode": last}, buffer, last)
    new_s = time.perf_counter() - t0
    segment = max((root / "new").glob(checkpoint.SEGMENT_GLOB)).stat().st_size

    t0 = time.perf_counter()
    state = checkpoint.load(root / "new" / "state.pt", "bench", lambda _: None)
    assert state is not None
    fresh = ReplayBuffer(SEEDS, capacity, OBS_DIMS, 5, "cpu")
    fresh.load_state_dict(state["buffer"])
    resume_s = time.perf_counter() - t0
    assert torch.equal(fresh.rows[:, : buffer.size], buffer.rows[:, : buffer.size])
    shutil.rmtree(root)

    n = last // EVERY
    print("| | bytes written | seconds |")
    print("|---|---|---|")
    print(f"| last checkpoint, whole buffer (before) | {old_bytes / 1e9:.2f} GB | {old_s:.1f} |")
    print(f"| last checkpoint, new rows only (now) | {segment / 1e6:.0f} MB | {new_s:.2f} |")
    print(f"| resume: read {n} segments back | | {resume_s:.1f} |")
    print(f"\nPer run ({n} checkpoints): before ≈ {old_bytes * (n + 1) / 2 / 1e9:.0f} GB written "
          f"(the k-th wrote k/{n} of the last one's rows), now {segment * n / 1e9:.1f} GB")  # fmt: skip


if __name__ == "__main__":
    main()
