"""scripts/recertify.py and certify_logs.py: every grid's train stages are certified, on short runs
that update."""

from __future__ import annotations

import sys
from pathlib import Path

import yaml

from maddpgx.config import load_params
from maddpgx.paper_params import PAPER_DIR

from .conftest import tiny_raw

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from certify_logs import hashes  # noqa: E402
from recertify import (  # noqa: E402
    certified,
    certified_downstream,
    certify_warmup,
    code_only,
    downstream_verdict,
    extra_configs_params,
    games_params_files,
    locked_games,
    locked_paper,
    same_outputs,
    stage_prefixes,
)
from sync_stage_deps import stage_scripts  # noqa: E402


def test_every_grids_train_stages_are_certified():
    stages = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]
    scripts = {name: stage_scripts(s.get("do", s)) for name, s in stages.items()}
    trained = {name for name, used in scripts.items() if "stages/train.py" in used}
    assert trained == {"train", "train_maddpg", "train_extra", "train_games", "train_games_extension", "train_paper",
                       "train_paper_extension"}  # fmt: skip
    assert set(stage_prefixes()) == {f"{name}@" for name in trained}


def test_only_stages_the_lock_holds_are_renewed():
    addresses = ["grid_params", "train@normal", "train_maddpg@normal", "train_maddpg@pred", "train_extra@prey_08_11",
                 "counts"]  # fmt: skip
    locked = ["grid_params", "train@normal", "train_maddpg@normal", "train_extra@prey_08_11", "counts"]
    # train_maddpg@pred is not trained yet: it gets no entry (its outputs would be recorded unproven).
    assert certified(addresses, locked) == ["train@normal", "train_maddpg@normal", "train_extra@prey_08_11"]


def test_the_certifying_warmup_is_one_minibatch_at_most():
    assert certify_warmup(ROOT / "params.yaml") == 1024  # the port recipe's own: from the first minibatch
    assert certify_warmup(ROOT / "params.maddpg.yaml") == 1024  # not its 25,600 (1,024 episodes)


def test_a_shorter_warmup_makes_the_short_run_update(tmp_path):
    raw = tiny_raw(warmup_steps=100_000)  # beyond the run's 8 episodes x 25 steps: no update round
    raw["configs"] = {"normal": raw["configs"]["normal"]}
    params = tmp_path / "params.yaml"
    params.write_text(yaml.safe_dump(raw))
    frozen = hashes(str(params), episodes=8, seeds=[0], warmup_steps=None)
    again = hashes(str(params), episodes=8, seeds=[0], warmup_steps=None)
    updated = hashes(str(params), episodes=8, seeds=[0], warmup_steps=32)
    assert frozen == again  # deterministic, so a difference below is the update rounds'
    assert updated["normal"]["policies"] != frozen["normal"]["policies"]
    assert updated["normal"]["log"] != frozen["normal"]["log"]


def test_extra_configurations_are_certified_on_their_grids_params(tmp_path):
    """#43's configurations train as blocks on the grid's params with the configuration added: the
    short runs that certify them use the same (scripts/recertify.py, extra_configs_params)."""
    path = extra_configs_params(ROOT, tmp_path / "extra.yaml")
    extra = yaml.safe_load((ROOT / "params.extra.yaml").read_text())
    params = load_params(path)
    assert set(params.configs) == set(extra["extra_configs"])
    grid = load_params(ROOT / "params.maddpg.yaml")
    assert params.train == grid.train and params.env == grid.env


def test_the_games_grids_stages_are_certified_on_their_games_params(tmp_path):
    """A locked train_games@<game>-<config> is certified by short runs of its game's params file with the
    trained configurations only; a --before that lacks one of them is an error naming it."""
    locked = ["train_games@simple_push-ddpg", "train_games@simple_push-good_maddpg",
              "train_games@simple_crypto-maddpg", "train@normal"]  # fmt: skip
    games = locked_games(locked)
    assert games == {"simple_crypto": ["maddpg"], "simple_push": ["ddpg", "good_maddpg"]}
    # an extension runs its configuration's code on other seeds: certified with it, once
    extended = [*locked, "train_games_extension@simple_push-ddpg-seeds8-15",
                "train_games_extension@simple_crypto-adversary_maddpg-seeds8-15"]  # fmt: skip
    assert locked_games(extended) == {"simple_crypto": ["maddpg", "adversary_maddpg"],
                                      "simple_push": ["ddpg", "good_maddpg"]}  # fmt: skip
    assert certified(extended, extended) == extended
    assert certified(locked, locked) == locked
    files = games_params_files(ROOT, games, tmp_path, "after")
    push = load_params(files["simple_push"])
    assert set(push.configs) == {"ddpg", "good_maddpg"} and push.env.scenario == "simple_push"
    old = tmp_path / "old"
    (old / "data/games/params").mkdir(parents=True)
    (old / "data/games/params/simple_push.yaml").write_text(yaml.safe_dump({"configs": {"ddpg": {}}}))
    try:
        games_params_files(old, {"simple_push": ["ddpg", "good_maddpg"]}, tmp_path, "before")
    except SystemExit as stop:
        assert "lacks good_maddpg" in str(stop.code)
    else:
        raise AssertionError("a --before without the trained configuration must stop")



def test_the_paper_runs_are_certified_on_their_game_and_setups_params(tmp_path):
    """A locked train_paper@<game>-<setup>-<config> is certified by short runs of data/paper/params/<game>-<setup>.yaml
    with its locked configurations only (a screen's file apart from the setup's)."""
    locked = ["train_paper@simple_tag-openai-adversary_maddpg", "train_paper@simple_tag-openai-ddpg",
              "train_paper@simple_tag-after_all-good_maddpg", "train_paper@simple_spread-openai-maddpg",
              "train_paper_extension@simple_spread-openai-maddpg-seeds8-15",  # its run's configuration, once
              "train_paper_extension@simple_spread-openai-ddpg-seeds8-15", "train_games@simple_push-ddpg"]  # fmt: skip
    paper = locked_paper(locked)
    assert paper == {"simple_spread-openai": ["ddpg", "maddpg"], "simple_tag-after_all": ["good_maddpg"],
                     "simple_tag-openai": ["adversary_maddpg", "ddpg"]}  # fmt: skip
    assert certified(locked, locked) == locked
    files = games_params_files(ROOT, paper, tmp_path, "after", PAPER_DIR)
    screen = load_params(files["simple_tag-after_all"])
    assert set(screen.configs) == {"good_maddpg"} and screen.train.target_update == "after_all"
    assert files["simple_tag-openai"].name == "paper.simple_tag-openai.after.yaml"

def test_a_downstream_stage_is_certified_only_where_its_code_alone_changed():
    moved = [{"changed deps": {"src/maddpgx/analysis/games.py": "modified", "stages/games.py": "modified"}}]
    assert code_only(moved)
    assert not code_only([{"changed deps": {"data/games/greedy": "modified"}}])  # new data: a real re-run
    assert not code_only([{"changed deps": {"src/maddpgx/config.py": "modified"}}, {"changed params": {"x": "y"}}])
    assert not code_only([{"changed outs": {"reports/GAMES.md": "modified"}}])
    assert not code_only(["changed checksum"])
    assert not code_only([])
    # --params-too: a new param at its default reaches a stage's params and the generated params files
    added = [{"changed deps": {"src/maddpgx/config.py": "modified", "params.yaml": {"train": "modified"},
                               "data/extra/params": "modified"}}]  # fmt: skip
    assert not code_only(added) and code_only(added, params_too=True)
    assert not code_only([{"changed deps": {"data/games/greedy": "modified"}}], params_too=True)


def test_a_downstream_stage_passes_on_git_s_outputs_or_on_both_trees_agreeing_on_this_cpu():
    assert downstream_verdict(after_is_git=True, after_is_before=None) == "identical"
    assert downstream_verdict(after_is_git=False, after_is_before=True) == "cpu"  # another CPU's sample
    assert downstream_verdict(after_is_git=False, after_is_before=False) == "changed"


def test_the_certified_stages_are_recorded_beside_a_changed_one():
    verdicts = {"games_greedy@simple_tag-ddpg": "identical", "approximator": "changed", "games_crossplay": "cpu"}
    assert certified_downstream(verdicts) == ["games_greedy@simple_tag-ddpg", "games_crossplay"]


def test_outputs_compare_byte_for_byte_and_file_for_file(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    for tree in (a, b):
        (tree / "reports" / "games").mkdir(parents=True)
        (tree / "reports" / "games" / "x.png").write_bytes(b"\x89PNG 1")
        (tree / "reports" / "GAMES.md").write_text("same")
    outs = ["reports/games", "reports/GAMES.md"]
    assert same_outputs(a, b, outs)
    (b / "reports" / "games" / "x.png").write_bytes(b"\x89PNG 2")
    assert not same_outputs(a, b, outs)
    (b / "reports" / "games" / "x.png").write_bytes(b"\x89PNG 1")
    (b / "reports" / "games" / "y.png").write_bytes(b"new")  # a file only one tree wrote
    assert not same_outputs(a, b, outs)
