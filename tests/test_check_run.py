"""scripts/check_run.py: a finished configuration's counts, learning and collapsed runs at a glance."""

from __future__ import annotations

import yaml

from maddpgx.rl.train import run
from maddpgx.summary import episode_table, write_episodes

from .conftest import run_script, tiny_params, tiny_raw


def _check(cwd, *args):
    return run_script("check_run", cwd, *args)


def test_names_the_collapsed_side_of_each_seed(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw()))
    log = run(tiny_params(), "normal")
    log.loc[(log.seed == 1) & (log.team == "predator"), "policy_entropy"] = 0.01
    write_episodes(episode_table(log), tmp_path / "data/summary/episodes/normal.parquet")
    proc = _check(tmp_path, "normal")
    assert proc.returncode == 0, proc.stderr
    rows = {line.split("|")[1].strip(): line for line in proc.stdout.splitlines() if line.startswith("| ")}
    assert "collapsed" not in rows["0"] and "(collapsed: predator)" in rows["1"]
    totals = log.groupby(["seed", "episode", "team"]).reward.sum().unstack()
    above = int((totals.loc[0, "prey"] > 0).sum())
    assert rows["0"].split("|")[2].strip() == f"{above:,}"


def test_an_unknown_config_or_missing_log_is_one_line(tmp_path):
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(tiny_raw()))
    for args, words in ((["nope"], "'nope'"), (["pred"], "not found")):
        proc = _check(tmp_path, *args)
        assert proc.returncode == 2 and words in proc.stderr and "Traceback" not in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1
