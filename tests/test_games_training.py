"""Training on the MPE games beyond simple_tag (issue #42): env.scenario, the games' params files, the
DDPG baseline, the games' logs, and a one-line error for each kind of bad input."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest
import torch
from pettingzoo.test import parallel_api_test
from ruamel.yaml import YAML

from maddpgx.analysis import crossplay
from maddpgx.analysis.measures import episode_measures, team_counts
from maddpgx.analysis.metrics import counts_per_seed
from maddpgx.config import parse_params, read_yaml
from maddpgx.envs import make_batched_env
from maddpgx.envs.mpe2_tag import make_env
from maddpgx.errors import ParamsError
from maddpgx.games_params import extension_params_file, game_params_file, game_raw, load_games, parse_games
from maddpgx.logs import GAME_SCHEMA, SCHEMA, read_log, write_log
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.rollout import greedy_actions, greedy_measures
from maddpgx.rl.train import run, train_config
from maddpgx.summary import GAME_EPISODES_SCHEMA, episode_table, read_episodes, write_episodes

from .conftest import ROOT, TINY_PIPELINE_TRAIN, run_stage, tiny_params

GAMES = ("simple_adversary", "simple_push", "simple_crypto")


def _tiny(game: str) -> dict:
    """The committed params file of ``game`` on a schedule of seconds."""
    raw = read_yaml(ROOT / game_params_file(game))
    raw["train"].update(TINY_PIPELINE_TRAIN)
    return raw


@pytest.mark.parametrize("game", GAMES)
def test_each_game_trains_from_its_params_file_and_logs_its_outcomes(game, tmp_path):
    params = parse_params(_tiny(game))
    assert params.env.scenario == game and set(params.configs) >= {"maddpg", "ddpg", "good_maddpg"}
    log = run(params, "good_maddpg")
    assert set(log.team) == {"adversary", "good"}
    write_log(log, tmp_path / "log.parquet")
    assert pq.read_schema(tmp_path / "log.parquet").remove_metadata().equals(GAME_SCHEMA)
    again = read_log(tmp_path / "log.parquet")
    assert again.equals(log[again.columns])
    episodes = episode_table(log)
    assert len(episodes) == 2 * TINY_PIPELINE_TRAIN["episodes"]
    good = log[log.team == "good"].groupby(["seed", "episode"]).reward.sum().to_numpy()
    assert (episodes.good_above_zero.to_numpy() == (good > 0)).all()
    write_episodes(episodes, tmp_path / "episodes.parquet")
    assert pq.read_schema(tmp_path / "episodes.parquet").remove_metadata().equals(GAME_EPISODES_SCHEMA)
    assert read_episodes(tmp_path / "episodes.parquet").equals(episodes)


@pytest.mark.parametrize("game", GAMES)
def test_each_episodes_end_distances_are_the_outcomes_at_any_threshold(game):
    """The log's distances are each team's at the episode's end: its outcome at the game's threshold is
    the distance below it, and the episodes file keeps them to float16's 3 digits."""
    log = run(parse_params(_tiny(game)), "good_maddpg")
    first = log.groupby(["seed", "episode"]).first()
    threshold = 1.0 if game == "simple_crypto" else {"simple_adversary": 0.16, "simple_push": 0.10}[game]
    assert ((first.good_distance < threshold) == first.good_success).all()
    assert ((first.adversary_distance < threshold) == first.adversary_success).all()
    assert (first.good_distance >= 0).all() and first.good_distance.nunique() > 1
    episodes = episode_table(log)
    stored = episodes.good_distance.to_numpy(dtype=float)
    assert np.allclose(stored, first.good_distance.to_numpy(), rtol=1e-3, atol=1e-4)
    if game == "simple_crypto":  # a symbol's squared error is 0 or 2, exact in float16
        assert set(stored) <= {0.0, 2.0}
    else:
        assert not np.array_equal(stored, first.good_distance.to_numpy())  # rounded, as the schema says


def test_a_twins_distances_are_measured_from_its_goal():
    from maddpgx.envs import VectorAdversary, VectorCrypto, VectorPush

    push = VectorPush(2)
    push.pos[:] = [[[0.0, 0.0], [0.3, 0.4]], [[1.0, 1.0], [0.0, 0.0]]]
    push.landmarks[:] = 0.0
    good, adversary = push.distances()
    assert np.allclose(good, [0.5, 0.0]) and np.allclose(adversary, [0.0, np.sqrt(2)])
    deception = VectorAdversary(1)
    deception.landmarks[0] = [[0.0, 0.0], [5.0, 5.0]]
    deception.goal[0] = 0
    deception.pos[0] = [[0.0, 0.1], [3.0, 4.0], [0.6, 0.8]]  # adversary, then the good agents
    good, adversary = deception.distances()
    assert np.allclose(good, [1.0]) and np.allclose(adversary, [0.1])  # the nearest good agent's
    crypto = VectorCrypto(2)
    crypto.goal[:] = [0, 1]
    crypto.step(np.array([[0, 1, 2], [0, 1, 3]]))  # Eve, Bob, Alice
    good, adversary = crypto.distances()
    assert good.tolist() == [2.0, 0.0] and adversary.tolist() == [0.0, 2.0]


def test_simple_tags_log_keeps_its_schema():
    raw = read_yaml(ROOT / game_params_file("simple_tag"))
    raw["train"].update(TINY_PIPELINE_TRAIN)
    log = run(parse_params(raw), "good_maddpg")
    assert list(log.columns) == SCHEMA.names and set(log.team) == {"predator", "prey"}


def test_the_train_stage_trains_a_game(tmp_path):
    params_file = tmp_path / "params.yaml"
    raw = _tiny("simple_push")
    raw["train"]["seeds"] = [0]
    YAML(typ="safe", pure=True).dump(raw, params_file)
    out = tmp_path / "summary"
    proc = run_stage("train", ROOT, "--params", str(params_file), "--config", "adversary_maddpg",
                     "--out-dir", str(out), "--checkpoints-dir", str(tmp_path / "checkpoints"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    episodes = read_episodes(out / "episodes" / "adversary_maddpg.parquet")
    assert len(episodes) == TINY_PIPELINE_TRAIN["episodes"]
    assert torch.load(out / "policies" / "adversary_maddpg.pt", weights_only=True)["agents"].keys() == {
        "adversary_0",
        "agent_0",
    }


def _with(raw: dict, path: str, value: object) -> dict:
    raw = copy.deepcopy(raw)
    *parents, last = path.split(".")
    node = raw
    for p in parents:
        node = node[p]
    if value is None:
        del node[last]
    else:
        node[last] = value
    return raw


BAD = [
    ("env.scenario", "simple_tig", "env.scenario must be 'simple_tag'"),
    ("env.num_predators", 4, "env: num_predators is simple_tag's"),
    ("env.backend", "mpe2", "env.backend: simple_push trains on its vector twin"),
    ("env.continuous_actions", True, "simple_push takes discrete actions"),
    ("configs.maddpg", {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}},
     "configs.maddpg names sides predator, prey, but simple_push's sides are adversary, good"),
    ("configs.maddpg", {"adversary": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}},
     "configs.maddpg: names sides prey, adversary; a configuration names predator and prey or adversary and good"),
    ("configs.maddpg", {"adversary": {"algo": "maddpg"}}, "configs.maddpg: names sides adversary"),
    ("configs.ddpg.good.approximator", {"track": "all"}, "approximator is MADDPGX's: algo ddpg has no approximator"),
]  # fmt: skip


@pytest.mark.parametrize(("key", "value", "message"), BAD, ids=[b[0] + str(i) for i, b in enumerate(BAD)])
def test_bad_game_params_are_one_line_errors_naming_the_key(key, value, message):
    with pytest.raises(ParamsError) as err:
        parse_params(_with(_tiny("simple_push"), key, value))
    assert message in str(err.value) and "\n" not in str(err.value)


def test_a_bad_game_params_file_exits_2_from_the_train_stage(tmp_path):
    params_file = tmp_path / "params.yaml"
    params_file.write_text("env: {scenario: simple_push, backend: vector}\ntrain: {}\n"
                           "configs: {x: {predator: {algo: maddpg}, prey: {algo: maddpg}}}\n")  # fmt: skip
    proc = run_stage("train", ROOT, "--params", str(params_file), "--config", "x",
                     "--out-dir", str(tmp_path / "out"), "--checkpoints-dir", str(tmp_path / "ck"))  # fmt: skip
    assert proc.returncode == 2 and "simple_push's sides are adversary, good" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "out").exists()


def test_the_committed_game_params_files_are_what_the_stage_writes(tmp_path):
    proc = run_stage("games_params", ROOT, "--out-dir", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.name for p in tmp_path.glob("*.yaml"))
    committed = sorted(p.name for p in (ROOT / "data/games/params").glob("*.yaml"))
    extensions = load_games(ROOT / "params.games.yaml")[0].extensions.values()
    blocks = {Path(extension_params_file(ext)).name for ext in extensions}  # one file per extension block
    assert written == committed == sorted({f"{g}.yaml" for g in ("simple_tag", *GAMES)} | blocks)
    for name in written:
        assert (tmp_path / name).read_text() == (ROOT / "data/games/params" / name).read_text(), name


def test_games_params_renames_sides_for_simple_tag_and_refuses_bad_files():
    games, base = load_games(ROOT / "params.games.yaml")
    tag = game_raw(base, "simple_tag", games)
    assert tag["env"] == base["env"] and set(tag["configs"]["good_maddpg"]) == {"predator", "prey"}
    assert tag["configs"]["good_maddpg"]["prey"] == {"algo": "maddpg"}
    raw = read_yaml(ROOT / "params.games.yaml")
    with pytest.raises(ParamsError, match=re.escape("configs.x names sides predator, prey; name adversary and good")):
        parse_games({**raw, "configs": {"x": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}}}})
    with pytest.raises(ParamsError, match=re.escape("games.0 must be 'simple_tag'")):
        parse_games({**raw, "games": ["simple_tog"]})
    with pytest.raises(ParamsError, match="grid 'mad' is not a grid"):
        parse_games({**raw, "grid": "mad"})


def _extension(key: str, first: int, last: int, game: str = "simple_adversary", config: str = "maddpg") -> dict:
    return {key: {"game": game, "config": config, "first": first, "last": last}}


GRID_BAD = [
    ({"grid_configs": {"simple_world_comm": ["maddpg"]}}, "grid_configs.simple_world_comm"),
    ({"grid_configs": {"simple_push": ["madpg"]}}, "grid_configs.simple_push names 'madpg', not one of configs"),
    ({"grid_configs": {"simple_push": ["ddpg", "ddpg"]}}, "grid_configs.simple_push lists a configuration twice"),
    ({"trained": {"simple_push-maddpg": {"game": "simple_push", "config": "adversary_history2"}}},
     "trained.simple_push-maddpg: adversary_history2 is not in grid_configs.simple_push"),
    ({"trained": {"push-maddpg": {"game": "simple_push", "config": "maddpg"}}},
     "trained.push-maddpg must be named simple_push-maddpg"),
    ({"trained": {"simple_push-maddpg": {"game": "simple_push"}}}, "trained.simple_push-maddpg.config"),
    ({"trained": {}, "extensions": _extension("simple_push-maddpg-seeds8-15", 8, 15, game="simple_push")},
     "extensions.simple_push-maddpg-seeds8-15: simple_push-maddpg is not in trained"),
    ({"extensions": _extension("more", 8, 15)}, "extensions.more must be named simple_adversary-maddpg-seeds8-15"),
    ({"extensions": _extension("simple_adversary-maddpg-seeds15-8", 15, 8)}, "last (8) is below first (15)"),
    ({"extensions": _extension("simple_adversary-maddpg-seeds8-16", 8, 16)},
     "extensions.simple_adversary-maddpg-seeds8-16: seed 16 is past plan.max_runs (16 runs)"),
    ({"extensions": {**_extension("simple_adversary-maddpg-seeds8-11", 8, 11),
                     **_extension("simple_adversary-maddpg-seeds10-15", 10, 15)}},
     "extensions.simple_adversary-maddpg-seeds10-15: seeds [10, 11] are another extension's"),
    ({"extensions": _extension("simple_adversary-maddpg-seeds-1-15", -1, 15)},
     "extensions.simple_adversary-maddpg-seeds-1-15.first"),
    ({"probe": {"episodes": 1, "seed": 51}}, "probe.episodes"),
    ({"probe": {"episodes": 100}}, "probe.seed"),
]  # fmt: skip


@pytest.mark.parametrize(("change", "message"), GRID_BAD, ids=[m for _, m in GRID_BAD])
def test_a_bad_games_grid_is_a_one_line_error_naming_it(change, message):
    raw = read_yaml(ROOT / "params.games.yaml")
    with pytest.raises(ParamsError) as err:
        parse_games({**raw, **change})
    assert message in str(err.value) and "\n" not in str(err.value)


def test_the_games_grid_is_the_plans():
    """params.games.yaml's grid is data/games_plan.md's: 25 configurations, the history pair on the two
    hidden-goal games only, simple_tag's three with DDPG."""
    games, _ = load_games(ROOT / "params.games.yaml")
    assert sum(len(c) for c in games.grid_configs.values()) == 25
    assert games.grid_configs["simple_tag"] == ["ddpg", "good_maddpg", "adversary_maddpg"]
    hidden = {g for g, c in games.grid_configs.items() if "adversary_history" in c and "adversary_memory" in c}
    assert hidden == {"simple_adversary", "simple_push"}


def test_a_ddpg_critic_reads_only_its_agents_observation_and_action():
    params = parse_params(_tiny("simple_adversary"))
    env = make_batched_env(params.env, 2)
    spec = EnvSpec.of(env, params.env)
    ddpg = Learner(params.config("ddpg"), params.train, spec, [0, 1])
    maddpg = Learner(params.config("maddpg"), params.train, spec, [0, 1])
    n = len(spec.agents)
    for i, (a, m) in enumerate(zip(ddpg.agents, maddpg.agents, strict=True)):
        assert a.critic.weights[0].shape[1] == spec.obs_dims[i] + spec.act_dim
        assert m.critic.weights[0].shape[1] == sum(spec.obs_dims) + n * spec.act_dim
    buffer = ReplayBuffer(2, 64, spec.obs_dims, spec.act_dim, "cpu", episode_length=25)
    for _ in range(64):
        buffer.add_row(torch.randn(2, buffer.row_dim))
    batch = buffer.sample(torch.arange(32).expand(2, 32), None)
    agent = ddpg.agents[1]
    x = ddpg.critic_input(agent, batch)
    assert torch.equal(x, torch.cat([batch.obs[1], batch.actions[1]], dim=-1))
    # Its target reads agent 1's next observation only: another agent's does not move it.
    y = ddpg.critic_target(agent, batch)
    batch.next_obs_all[..., : spec.obs_dims[0]] += 1.0
    batch.next_obs[0] += 1.0
    assert torch.equal(ddpg.critic_target(agent, batch), y)
    # An update round moves every DDPG critic and actor.
    before = [(a.critic.weights[0].clone(), a.actor.weights[0].clone()) for a in ddpg.agents]
    stats = ddpg.update(buffer)
    assert all(torch.isfinite(v).all() for v in stats.values())
    for a, (critic, actor) in zip(ddpg.agents, before, strict=True):
        assert not torch.equal(a.critic.weights[0], critic) and not torch.equal(a.actor.weights[0], actor)


@pytest.mark.parametrize("game", ["simple_push", "simple_crypto", "simple_tag"])
def test_a_games_cross_play_diagonal_is_its_greedy_evaluation(game):
    raw = read_yaml(ROOT / game_params_file(game))
    raw["train"].update(TINY_PIPELINE_TRAIN, episodes=12)
    params = parse_params(raw)
    names = ["maddpg", "good_maddpg"]
    models = {n: {"seeds": params.train.seeds, "agents": train_config(params, n, progress=False).models} for n in names}
    results = crossplay.play(crossplay.teams_of(params, models), episodes=3, seed=1000)
    adversaries, good = params.env.sides
    assert len(results) == 2 * 2 * 2 * 2 and {f"{adversaries}_config", f"{good}_seed"} <= set(results.columns)
    tag = game == "simple_tag"
    outcomes = ["touches"] if tag else ["good_success", "adversary_success"]
    # simple_tag's columns keep the paper's names; they are the same two counts
    results = results.rename(columns={"prey_above_zero": "good_above_zero",
                                      "prey_above_predator_sum": "good_above_adversaries"})  # fmt: skip
    shares = ["good_above_zero", "good_above_adversaries", *([] if tag else outcomes)]
    assert results[shares].stack().between(0, 1).all()
    reset = [crossplay.pair_seed(1000, i, i) for i in range(len(params.train.seeds))]
    for name in names:
        own = greedy_measures(params, name, models[name], episodes=3, reset_seeds=reset)
        same = results[(results[f"{adversaries}_config"] == name) & (results[f"{good}_config"] == name)
                       & (results[f"{adversaries}_seed"] == results[f"{good}_seed"])]  # fmt: skip
        for column in ["good_above_zero", "good_above_adversaries", *outcomes]:
            assert same[column].tolist() == own[column].tolist(), (name, column)


def test_episode_measures_read_any_games_episodes_file():
    log = run(parse_params(_tiny("simple_adversary")), "maddpg")
    measures = episode_measures(episode_table(log))
    assert measures.columns.tolist() == ["episodes", "good_above_zero", "good_above_adversaries",
                                         "good_success", "adversary_success"]  # fmt: skip
    assert measures.good_above_zero.tolist() == team_counts(log, "simple_adversary").good_above_zero.tolist()
    tag = run(tiny_params(episodes=6), "normal")
    tag_measures = episode_measures(episode_table(tag))
    assert tag_measures.good_above_zero.tolist() == counts_per_seed(episode_table(tag)).iloc[:, 0].tolist()
    assert tag_measures.touches.tolist() == tag.groupby("seed").touches.mean().tolist()


@pytest.mark.parametrize("game", GAMES)
def test_make_env_builds_mpe2s_own_env_of_each_game(game):
    env = make_env(scenario=game, max_cycles=5)
    twin = make_batched_env(parse_params(_tiny(game)).env, 1)
    assert env.possible_agents == twin.agents and env.unwrapped.max_cycles == 5
    parallel_api_test(env, num_cycles=5)


@pytest.mark.parametrize("game", GAMES)
def test_the_twin_is_bit_identical_to_mpe2_under_trained_play(game):
    """Greedy actions of policies trained on the twin (a few update rounds), fed to both the twin and
    mpe2's own env from the same resets: observations and rewards stay equal to the bit."""
    params = parse_params(_tiny(game))
    seeds = params.train.seeds
    result = train_config(params, "maddpg", progress=False)
    twin = make_batched_env(params.env, len(seeds))
    envs = [make_env(scenario=game, max_cycles=params.env.max_cycles) for _ in seeds]
    resets = [100 + s for s in seeds]
    ours = twin.reset(resets)
    theirs = [env.reset(seed=r)[0] for env, r in zip(envs, resets, strict=True)]
    assert all(np.array_equal(ours[k], np.stack([t[a] for t in theirs])) for k, a in enumerate(twin.agents))
    for step in range(params.env.max_cycles):
        actions = greedy_actions(result.learner, ours, vectors=False)
        ours, rewards = twin.step(actions)
        moves = [dict(zip(twin.agents, a.tolist(), strict=True)) for a in actions]
        stepped = [env.step(m) for env, m in zip(envs, moves, strict=True)]
        for k, agent in enumerate(twin.agents):
            assert np.array_equal(ours[k], np.stack([s[0][agent] for s in stepped])), (step, agent)
        assert np.array_equal(rewards, np.array([[s[1][a] for a in twin.agents] for s in stepped])), step


@pytest.mark.parametrize("game", ["simple_push", "simple_tag"])
def test_greedy_episodes_are_greedy_evaluation_and_history_agents_play_too(game):
    """maddpgx.rl.greedy plays as rollout.greedy_measures does (the same resets and shares), and a
    configuration whose adversary reads a history window plays there, where greedy_measures refuses it."""
    from maddpgx.analysis.games import run_measures
    from maddpgx.rl.greedy import greedy_episodes

    params = parse_params(_tiny(game))
    result = train_config(params, "adversary_maddpg", progress=False)
    models = {"seeds": params.train.seeds, "agents": result.models}
    played = greedy_episodes(params, "adversary_maddpg", models, episodes=5)
    shares = greedy_measures(params, "adversary_maddpg", models, episodes=5).set_index("seed")
    measures = run_measures(played, game, window=5, thresholds=[0.10] if game == "simple_push" else [])
    at = measures[measures.threshold.isna() | (measures.threshold == 0.10)].pivot(index="seed", columns="measure",
                                                                                values="value")  # fmt: skip
    columns = [
        "good_above_zero",
        "good_above_adversaries",
        *(["touches"] if game == "simple_tag" else ["good_success"]),
    ]
    for column in columns:
        assert np.allclose(at[column].to_numpy(), shares[column].to_numpy()), column
    history = train_config(params, "adversary_history", progress=False)
    models = {"seeds": params.train.seeds, "agents": history.models}
    with pytest.raises(ParamsError, match="history"):
        greedy_measures(params, "adversary_history", models, episodes=2)
    assert len(greedy_episodes(params, "adversary_history", models, episodes=2)) == 2 * len(params.train.seeds)


def test_an_extension_trains_and_plays_its_own_seeds(tmp_path):
    """An extension of a trained configuration: games_params writes its params file (its game's, seeds
    first..last), the train stage trains those seeds from it, games_greedy --extension plays them; a
    seed of the grid's own train.seeds is a one-line error, and nothing is written."""
    raw = read_yaml(ROOT / "params.games.yaml")
    raw["trained"] = {"simple_push-ddpg": {"game": "simple_push", "config": "ddpg"}}
    raw["extensions"] = _extension("simple_push-ddpg-seeds8-9", 8, 9, game="simple_push", config="ddpg")
    raw["plan"]["greedy_episodes"] = 3
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(raw, games_file)
    params_dir = tmp_path / "params"
    proc = run_stage("games_params", ROOT, "--games", str(games_file), "--out-dir", str(params_dir))
    assert proc.returncode == 0, proc.stderr
    extension = read_yaml(params_dir / "simple_push-seeds8-9.yaml")
    game = read_yaml(params_dir / "simple_push.yaml")
    assert extension["train"]["seeds"] == [8, 9] and game["train"]["seeds"] == list(range(8))
    assert {**extension["train"], "seeds": game["train"]["seeds"]} == game["train"]
    assert extension["configs"] == game["configs"] and extension["env"] == game["env"]
    extension["train"].update(TINY_PIPELINE_TRAIN, seeds=[8, 9], episodes=3)
    YAML(typ="safe", pure=True).dump(extension, params_dir / "simple_push-seeds8-9.yaml")
    block = tmp_path / "summary" / "simple_push" / "seeds8-9"
    proc = run_stage("train", ROOT, "--params", str(params_dir / "simple_push-seeds8-9.yaml"), "--config", "ddpg",
                     "--out-dir", str(block), "--checkpoints-dir", str(tmp_path / "ck"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert set(read_episodes(block / "episodes" / "ddpg.parquet").seed) == {8, 9}
    proc = run_stage("games_greedy", ROOT, "--extension", "simple_push-ddpg-seeds8-9", "--games", str(games_file),
                     "--params-dir", str(params_dir), "--summary-dir", str(tmp_path / "summary"),
                     "--out-dir", str(tmp_path / "greedy"))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    greedy = pd.read_csv(tmp_path / "greedy" / "simple_push-ddpg-seeds8-9.csv")
    assert set(greedy.seed) == {8, 9} and set(greedy.config) == {"ddpg"}
    raw["extensions"] = _extension("simple_push-ddpg-seeds7-9", 7, 9, game="simple_push", config="ddpg")
    YAML(typ="safe", pure=True).dump(raw, games_file)
    proc = run_stage("games_params", ROOT, "--games", str(games_file), "--out-dir", str(tmp_path / "none"))
    assert proc.returncode == 2 and "extensions.simple_push-ddpg-seeds7-9: seeds [7] are the grid's own" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "none").exists()
