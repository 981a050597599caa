"""Issue #62: the MADDPG paper's setup as params (params.paper.yaml -> data/paper/params/<game>-<setup>.yaml), and
its runs train from those files with the stage script every grid uses."""

from __future__ import annotations

import copy

import pytest
import yaml

from maddpgx import compact
from maddpgx.compact import read_compact
from maddpgx.config import parse_params, read_yaml
from maddpgx.errors import ParamsError
from maddpgx.paper_params import PAPER_DIR, PAPER_FILE, SETUP, load_paper, paper_params_file, parse_paper
from maddpgx.summary import read_episodes

from .conftest import ROOT, TINY_PIPELINE_TRAIN, run_stage

RAW = read_yaml(ROOT / PAPER_FILE)


def _paper_file(game: str, setup: str):
    return parse_params(read_yaml(ROOT / paper_params_file(game, setup)))


def test_the_committed_paper_params_are_what_the_stage_writes(tmp_path):
    proc = run_stage("paper_params", ROOT, "--out-dir", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.name for p in tmp_path.glob("*.yaml"))
    assert written == sorted(p.name for p in (ROOT / PAPER_DIR).glob("*.yaml"))
    for name in written:
        assert (tmp_path / name).read_text() == (ROOT / PAPER_DIR / name).read_text(), name


def test_every_run_of_the_grid_is_the_plans_setup():
    """data/paper_plan.md's setup on every game: openai/maddpg's learner and target order, the original
    pathway and rewards, 60,000 episodes; simple_tag unshaped; the configurations each game trains."""
    paper, _ = load_paper(ROOT / PAPER_FILE)
    assert sum(len(c) for c in paper.games.values()) == 16
    for game, names in paper.games.items():
        params = _paper_file(game, "openai")
        t, e = params.train, params.env
        assert (t.episodes, t.explore, t.target_update, t.lr, t.batch_size, t.update_every, t.warmup_steps) == (
            60_000, "gumbel_soft", "per_agent", 0.01, 1024, 100, 25_600)
        assert (t.gamma, t.tau, t.hidden, t.grad_clip, t.logits_l2) == (0.95, 0.01, 64, 0.5, 0.001)
        assert (e.scenario, e.action_input, e.reward, e.backend) == (game, "force", "openai", "vector")
        assert e.shaped_reward is (game != "simple_tag")  # simple_tag's is off; the others keep the default key
        assert list(params.configs) == names
    tag = _paper_file("simple_tag", "openai").configs["adversary_maddpg"]
    assert (tag.side("predator").algo, tag.side("prey").algo) == ("maddpg", "ddpg")
    team = _paper_file("simple_spread", "openai").configs["ddpg"]
    assert team.sides == ("good",) and team.side("good").algo == "ddpg"


def test_each_screen_departs_from_the_setup_in_one_thing_only():
    setup = _paper_file("simple_tag", "openai")
    changed = {}
    for screen in ("discrete", "shaped", "episodes_25k", "after_all"):
        params = _paper_file("simple_tag", screen)
        assert list(params.configs) == ["adversary_maddpg", "good_maddpg"]
        assert params.configs == {k: v for k, v in setup.configs.items() if k in params.configs}
        changed[screen] = {f"env.{k}" for k, v in params.env.model_dump().items() if v != getattr(setup.env, k)} | {
            f"train.{k}" for k, v in params.train.model_dump().items() if v != getattr(setup.train, k)}
    assert changed == {
        "discrete": {"env.action_input", "train.explore"},
        "shaped": {"env.shaped_reward"},
        "episodes_25k": {"train.episodes"},
        "after_all": {"train.target_update"},
    }


# The screens a game other than simple_tag gets under the plan's rule: each departure's one key, and its value
THE_OTHER_GAMES_SCREENS = {"discrete": ("env", "action_input", "mpe2"), "episodes_25k": ("train", "episodes", 25_000),
                           "after_all": ("train", "target_update", "after_all")}  # fmt: skip


def _assert_screened(game: str, configs: list[str]) -> None:
    """``game``'s screens are THE_OTHER_GAMES_SCREENS (``shaped`` sets only simple_tag's reward key), each a
    params file of ``configs`` alone, as the setup's, with its one departure."""
    paper, _ = load_paper(ROOT / PAPER_FILE)
    assert paper.screen_games[game] == configs and paper.screens_of(game) == list(THE_OTHER_GAMES_SCREENS)
    assert not (ROOT / paper_params_file(game, "shaped")).exists()
    setup = _paper_file(game, SETUP)
    for screen, (section, key, value) in THE_OTHER_GAMES_SCREENS.items():
        params = _paper_file(game, screen)
        assert list(params.configs) == configs and all(params.configs[c] == setup.configs[c] for c in configs)
        assert getattr(getattr(params, section), key) == value != getattr(getattr(setup, section), key)
    screened = {(r.game, r.setup, r.config) for r in paper.planned().values() if r.game == game and r.setup != SETUP}
    assert screened == {(game, s, c) for s in THE_OTHER_GAMES_SCREENS for c in configs}


def test_revision_1_screens_cooperative_communication_with_every_screen_but_simple_tags_own():
    """data/paper_plan.md's revision 1: speaker-listener's figures lie outside our intervals, so its two
    configurations get the screens that apply to it; revision 2 screens cooperative navigation alike."""
    paper, _ = load_paper(ROOT / PAPER_FILE)
    _assert_screened("simple_speaker_listener", ["maddpg", "ddpg"])
    _assert_screened("simple_spread", ["maddpg", "ddpg"])  # revision 2
    assert paper.screens_of("simple_tag") == list(paper.screens) and paper.screens_of("simple_adversary") == []
    assert len(paper.planned()) == 16 + 4 * 2 + 3 * 2 * 2 + 3 * 1  # revision 4's three
    assert set(paper.plan.screen_measures["simple_speaker_listener"]) == {"target_reached", "distance"}


def test_revision_4_screens_covert_communications_maddpg_alone():
    """data/paper_plan.md's revision 4: covert communication's MADDPG figure lies outside our interval, its
    DDPG figure inside, so ``maddpg`` alone gets the screens that apply to the game, read on Bob − Eve."""
    paper, _ = load_paper(ROOT / PAPER_FILE)
    _assert_screened("simple_crypto", ["maddpg"])
    assert paper.plan.screen_measures["simple_crypto"] == ["bob_over_eve"]


def _bad(edit) -> str:
    raw = copy.deepcopy(RAW)
    raw["paper_extensions"] = {}  # the committed ones extend runs an edit may drop
    edit(raw)
    with pytest.raises(ParamsError) as err:
        parse_paper(raw)
    assert "\n" not in str(err.value)
    return str(err.value)


def test_a_mistyped_paper_file_is_one_line_naming_the_key():
    assert "games.simple_tag names 'maddgp', not one of configs" in _bad(
        lambda r: r["games"].update(simple_tag=["maddgp"]))
    assert "games.simple_spread names 'good_maddpg', not one of team_configs" in _bad(
        lambda r: r["games"].update(simple_spread=["good_maddpg"]))
    assert "screens.openai" in _bad(lambda r: r["screens"].update(openai={}))
    assert "team_configs.pair names sides adversary, good" in _bad(
        lambda r: r["team_configs"].update(pair={"adversary": {"algo": "maddpg"}, "good": {"algo": "maddpg"}}))
    assert "paper_runs.x must be named simple_tag-openai-ddpg" in _bad(
        lambda r: r.update(paper_runs={"x": {"game": "simple_tag", "setup": "openai", "config": "ddpg"}}))
    assert "paper_runs.simple_spread-shaped-maddpg is not a run of the plan" in _bad(
        lambda r: r.update(paper_runs={"simple_spread-shaped-maddpg": {
            "game": "simple_spread", "setup": "shaped", "config": "maddpg"}}))
    assert "screen_games.simple_push is not one of games" in _bad(
        lambda r: r["screen_games"].update(simple_push=["maddpg"]))
    assert "plan.screen_measures has no simple_adversary: what are its screens read on?" in _bad(
        lambda r: r["screen_games"].update(simple_adversary=["maddpg"]))
    assert "plan.screen_measures.simple_tag: 'touchs' is not one of its figures' measures (touches)" in _bad(
        lambda r: r["plan"]["screen_measures"].update(simple_tag=["touchs"]))
    assert "plan.screen_measures.simple_adversary is not one of screen_games" in _bad(
        lambda r: r["plan"]["screen_measures"].update(simple_adversary=["good_success"]))


def test_a_screen_that_breaks_a_game_is_refused_before_any_file_is_written(tmp_path):
    raw = copy.deepcopy(RAW)
    raw["screen_games"]["simple_adversary"] = ["maddpg"]
    raw["plan"]["screen_measures"]["simple_adversary"] = ["good_success"]
    raw["screens"]["shaped"]["train"] = {"episodes": 25_000}  # half of it applies; shaped_reward is simple_tag's
    (tmp_path / "params.paper.yaml").write_text(yaml.safe_dump(raw))
    out = tmp_path / "out"
    proc = run_stage("paper_params", ROOT, "--paper", str(tmp_path / "params.paper.yaml"), "--out-dir", str(out))
    assert proc.returncode == 2
    assert "screens.shaped sets shaped_reward, simple_tag's; it would do nothing on simple_" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not out.exists()


@pytest.mark.parametrize("game, setup", [("simple_speaker_listener", "openai"), ("simple_spread", "openai"),
                                         ("simple_tag", "openai"), ("simple_speaker_listener", "discrete")])
def test_a_paper_run_trains_from_its_params_file(tmp_path, game, setup):
    """The setup's (or a screen's) params file on a tiny schedule, through stages/train.py: the original
    pathway, the openai reward and per-agent target updates together, update rounds included."""
    raw = read_yaml(ROOT / paper_params_file(game, setup))
    raw["train"].update({**TINY_PIPELINE_TRAIN, "episodes": 4, "seeds": [0], "checkpoint_every": 0})
    params = tmp_path / "p.yaml"
    params.write_text(yaml.safe_dump(raw))
    proc = run_stage("train", tmp_path, "--params", str(params), "--config", "maddpg", "--out-dir", "full")
    assert proc.returncode == 0, proc.stderr
    # train_paper@'s second command: what git keeps of the run
    proc = run_stage("compact_run", tmp_path, "--config", "maddpg", "--full-dir", "full", "--entropy-block",
                     str(RAW["entropy_block"]), "--out-dir", "out")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    full = read_episodes(tmp_path / "full" / "episodes" / "maddpg.parquet")
    assert compact.equal_tables(read_compact(tmp_path / "out" / "episodes" / "maddpg.parquet", "train_paper@x"),
                                compact.compact_episodes(full, RAW["entropy_block"]))  # fmt: skip
    assert (tmp_path / "out/policies/maddpg.pt").read_bytes() == (tmp_path / "full/policies/maddpg.pt").read_bytes()
