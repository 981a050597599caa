"""scripts/match_grid.py: where this machine's run of a configuration parts from a committed grid's."""

from __future__ import annotations

import yaml

from maddpgx.rl.train import run
from maddpgx.summary import episode_table, write_episodes

from .conftest import run_script, tiny_params, tiny_raw


def _match(cwd, *args):
    return run_script("match_grid", cwd, *args)


def _rows(stdout: str) -> dict[str, list[str]]:
    """The per-seed table: seed -> first differing episode, prey > 0 here, prey > 0 in the grid."""
    lines = stdout.split("\n\n")[0].splitlines()[1:]
    return {line.split()[0]: line.split()[1:] for line in lines}


def test_a_grid_made_on_this_machine_matches_and_a_changed_episode_is_found(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=12)))
    episodes = episode_table(run(tiny_params(episodes=12), "normal"))
    path = tmp_path / "data/summary/episodes/normal.parquet"
    write_episodes(episodes, path)
    proc = _match(tmp_path, "--episodes", "10")
    assert proc.returncode == 0, proc.stderr
    above = episodes[episodes.episode < 10].groupby("seed").prey_above_zero.sum()
    assert _rows(proc.stdout) == {str(s): ["none", str(n), str(n)] for s, n in above.items()}

    changed = (episodes.seed == 1) & (episodes.episode == 7)
    episodes.loc[changed, "prey"] += 1.0  # seed 1's episode 7 is not what this machine trains
    write_episodes(episodes, path)
    rows = _rows(_match(tmp_path, "--episodes", "10").stdout)
    assert rows["0"][0] == "none" and rows["1"][0] == "7"


def test_bad_input_is_one_line(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw(episodes=12)))
    short = episode_table(run(tiny_params(episodes=4), "normal"))
    write_episodes(short, tmp_path / "data/summary/episodes/normal.parquet")
    for args, words in (
        (["--config", "nope"], "'nope'"),
        (["--config", "pred"], "not found"),
        (["--episodes", "0"], "at least 1"),
        (["--episodes", "6"], "--episodes 6: data/summary/episodes/normal.parquet holds 4 per seed"),
    ):
        proc = _match(tmp_path, *args)
        assert proc.returncode == 2 and words in proc.stderr and "Traceback" not in proc.stderr, (args, proc.stderr)
        assert len(proc.stderr.strip().splitlines()) == 1
