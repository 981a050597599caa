"""#36's two links on the games grid (stage games_probe, maddpgx.analysis.probe on another game): its unchanged play
is the runs' greedy self-play in cross-play, it probes the MADDPGX side alone, the page shows both links,
and bad input fails in one line with nothing written."""

from __future__ import annotations

import pandas as pd
import pytest
from ruamel.yaml import YAML

from maddpgx.analysis import crossplay
from maddpgx.analysis.games import MEASURES
from maddpgx.analysis.probe import CONDITIONS
from maddpgx.config import load_params, parse_params, read_yaml
from maddpgx.pages.approximator import quality_table, use_table
from maddpgx.pages.games import probe_markdown, probe_outcomes
from maddpgx.rl.train import train_config
from maddpgx.summary import load_models, policies_only, write_policies

from .conftest import ROOT, games_trained, run_stage

CONFIGS = ("maddpg", "adversary_maddpgx")
EPISODES = 3


@pytest.fixture(scope="module")
def probed(tmp_path_factory):
    """Two tiny trained simple_adversary configurations, one with a MADDPGX adversary, probed by the stage."""
    tmp = tmp_path_factory.mktemp("games_probe")
    raw = read_yaml(ROOT / "data/games/params/simple_adversary.yaml")
    raw["train"] |= {"episodes": 6, "seeds": [0, 1], "batch_size": 32, "warmup_steps": 50, "update_every": 10}
    params = parse_params(raw)
    summary = tmp / "summary"
    for config in CONFIGS:
        result = train_config(params, config, progress=False)
        models = policies_only({"seeds": [0, 1], "agents": result.models}, config)
        write_policies(models, summary / "simple_adversary" / "policies" / f"{config}.pt")
    games = games_trained(read_yaml(ROOT / "params.games.yaml"), "simple_adversary", CONFIGS)
    games["probe"]["episodes"] = EPISODES
    games_file = tmp / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(games, games_file)
    args = ("--games", str(games_file), "--summary-dir", str(summary))
    proc = run_stage("games_probe", ROOT, *args, "--out-dir", str(tmp / "reports"))
    assert proc.returncode == 0, proc.stderr
    quality = pd.read_csv(tmp / "reports" / "games_probe_quality.csv")
    use = pd.read_csv(tmp / "reports" / "games_probe_use.csv")
    return tmp, args, summary, quality, use, games


def test_only_the_maddpgx_side_is_probed_and_its_predictions_are_of_its_enemies(probed):
    _, _, _, quality, use, _ = probed
    assert set(quality.config) == set(use.config) == {"adversary_maddpgx"}
    assert set(quality.side) == {"adversary"} and set(quality.agent) == {"adversary_0"}
    assert sorted(set(quality.tracked)) == ["agent_0", "agent_1"] and set(quality.relation) == {"enemy"}
    assert set(quality["mode"]) == {"greedy", "explore"} and len(quality) == 2 * 2 * 2  # modes x seeds x enemies
    assert (quality.loglik <= 0).all() and (quality.loglik_freq >= quality.loglik_uniform - 1e-12).all()
    assert sorted(use.condition.unique()) == sorted(CONDITIONS) and len(use) == len(CONDITIONS) * 2
    measures = set(use.columns) - {"game", "config", "side", "seed", "condition", "actions_changed"}
    assert measures == {m.name for m in MEASURES["simple_adversary"]}  # every measure the game's reading reads
    assert (use[use.condition == "unchanged"].actions_changed == 0).all()
    assert use.actions_changed.between(0, 1).all()


def test_unchanged_play_is_the_runs_greedy_self_play_in_cross_play(probed):
    """Same resets, same greedy teams: the probe's unchanged outcomes are cross-play's same-seed pairs."""
    _, _, summary, _, use, games = probed
    params = load_params(ROOT / "data/games/params/simple_adversary.yaml")
    models = load_models(summary / "simple_adversary" / "policies" / "adversary_maddpgx.pt")
    played = crossplay.play({"x": crossplay.Team(params, "adversary_maddpgx", models)}, EPISODES,
                            games["probe"]["seed"])  # fmt: skip
    diagonal = played[played.adversary_seed == played.good_seed].set_index("adversary_seed")
    unchanged = use[use.condition == "unchanged"].set_index("seed")
    for column in ("good_success", "adversary_success", "good_above_zero", "good_above_adversaries"):
        assert unchanged[column].tolist() == pytest.approx(diagonal[column].tolist()), column


def test_the_page_shows_both_links_per_game(probed):
    _, _, _, quality, use, _ = probed
    q = quality_table(quality.rename(columns={"game": "grid"}), 200, 0)
    u = use_table(use.rename(columns={"game": "grid"}), 200, 0, probe_outcomes("simple_adversary"))
    lines = "\n".join(probe_markdown(q, u, "simple_adversary", EPISODES))
    for play in ("greedy", "explore"):
        assert f"| `adversary_maddpgx` | adversary | {play} |" in lines
    for condition in ("oracle", "neutral", "shuffled"):
        assert f"| `adversary_maddpgx` | {condition} |" in lines
    assert "good agent at the goal (unchanged) | Δ [95 %] | adversary at the goal (unchanged)" in lines
    assert probe_markdown(q, u, "simple_push", EPISODES) == ["No trained configuration of this game has a MADDPGX "
                                                             "side yet."]  # fmt: skip
    assert "reports/approximator.md" in probe_markdown(q, u, "simple_tag", EPISODES)[0]


def test_a_missing_policy_or_section_is_one_line_and_writes_nothing(probed, tmp_path):
    _, args, _, _, _, games = probed
    proc = run_stage("games_probe", ROOT, *args[:2], "--summary-dir", str(tmp_path / "none"),
                     "--out-dir", str(tmp_path / "out"))  # fmt: skip
    assert proc.returncode != 0 and "adversary_maddpgx.pt" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()
    games = {k: v for k, v in games.items() if k != "probe"}
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(games, games_file)
    proc = run_stage("games_probe", ROOT, "--games", str(games_file), "--out-dir", str(tmp_path / "out"))
    assert proc.returncode == 2 and "no probe" in proc.stderr and not (tmp_path / "out").exists()
