"""scripts/block_independence.py: a seed's log at two block sizes, compared column by column."""

from __future__ import annotations

import yaml

from .conftest import run_script, tiny_raw


def test_the_shared_seeds_logs_are_identical_across_blocks(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=6, batch_size=8)))
    out = run_script("block_independence", tmp_path, "--params", "params.yaml", "--config", "normal",
                     "--small", "1", "--large", "2", "--episodes", "6", "--warmup-steps", "8")  # fmt: skip
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[-1] == "identical"
    assert "reward: max |difference| 0" in lines and "touches: identical" in lines


def test_a_small_block_not_below_the_large_one_is_refused_in_one_line(tmp_path):
    out = run_script("block_independence", tmp_path, "--small", "16", "--large", "16")
    assert out.returncode == 2
    assert "--small 16 must be above 0 and below --large 16" in out.stderr
    assert not list(tmp_path.iterdir())  # nothing written
