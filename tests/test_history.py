"""History windows (issue #43): the acting windows, the buffer's rebuilt ones, and training with them."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import torch
import yaml
from scipy import stats

from maddpgx import machine
from maddpgx.analysis import crossplay, history_probe
from maddpgx.analysis.probe import probe
from maddpgx.config import parse_params
from maddpgx.envs.mpe2_tag import BatchedTagEnv, env_seeds
from maddpgx.errors import ParamsError
from maddpgx.extra_runs import Comparison, Plan, parse_extra
from maddpgx.pages import history as history_page
from maddpgx.rl.history import ObsWindows, latest
from maddpgx.rl.learner import EnvSpec, Learner, window_lengths
from maddpgx.rl.replay import ReplayBuffer
from maddpgx.rl.train import run, train_config

from .conftest import TINY_EXTRA, tiny_raw

HISTORY_CONFIGS = {
    "hist_prey": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpgx", "approximator": {"history": 3}}},
    "hist_pred_online": {
        "predator": {"algo": "maddpgx", "approximator": {"history": 2, "update": "online"}},
        "prey": {"algo": "maddpg"},
    },
    "mem_prey": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg", "actor_history": 3}},
    "hist_tracked": {
        "predator": {"algo": "maddpgx", "approximator": {"history": 2, "input": "tracked", "track": "all"}},
        "prey": {"algo": "maddpg", "actor_history": 2},
    },
}


def history_params(**train):
    raw = tiny_raw(**train)
    raw["configs"].update(HISTORY_CONFIGS)
    return parse_params(raw)


def test_window_is_newest_first_and_repeats_the_episodes_first_observation():
    windows = ObsWindows([3, 1], [2, 1])
    o = [[torch.tensor([[10.0 * t, 10.0 * t + 1]]), torch.tensor([[float(t)]])] for t in range(4)]
    first = windows.start(o[0])
    assert first[0].tolist() == [[0, 1, 0, 1, 0, 1]]  # the first observation, three times
    assert first[1] is o[0][1]  # a window of 1 is the observation itself
    windows.push(o[1])
    w = windows.push(o[2])
    assert w[0].tolist() == [[20, 21, 10, 11, 0, 1]]
    w = windows.push(o[3])
    assert w[0].tolist() == [[30, 31, 20, 21, 10, 11]]  # the oldest drops out
    assert latest(w[0], 2, 2).tolist() == [[30, 31, 20, 21]]
    assert windows.start(o[3])[0].tolist() == [[30, 31] * 3]  # a new episode forgets the last


def test_windows_of_each_world_are_its_own():
    windows = ObsWindows([2], [1])
    windows.start([torch.tensor([[1.0], [5.0]])])
    w = windows.push([torch.tensor([[2.0], [6.0]])])
    assert w[0].tolist() == [[2, 1], [6, 5]]


def test_push_before_start_is_an_error():
    with pytest.raises(RuntimeError, match="before start"):
        ObsWindows([2], [1]).push([torch.zeros(1, 1)])


def _naive_window(episodes: np.ndarray, g: int, oldest: int, k: int, steps: int) -> np.ndarray:
    """Row g's window from the list of every observation ever added (``episodes[g]``), oldest kept ``oldest``."""
    first = max(g - g % steps, oldest)
    return np.concatenate([episodes[max(g - lag, first)] for lag in range(k)], axis=-1)


@pytest.mark.parametrize("added", [40, 95])  # the ring not yet full; wrapped mid-episode
def test_buffer_rebuilds_the_windows_a_naive_reference_gives(added):
    steps, capacity, seeds, dims, act = 10, 64, 2, [3, 2], 2
    gen = torch.Generator().manual_seed(0)
    obs = torch.randn(added + 1, seeds, sum(dims), generator=gen)  # obs[g + 1] is row g's next obs
    buffer = ReplayBuffer(seeds, capacity, dims, act, "cpu", episode_length=steps)
    next_of = torch.randn(added, seeds, sum(dims), generator=gen)  # an episode's last next obs: not o_{g+1}
    for g in range(added):
        # Within an episode the next observation is the following row's observation.
        nxt = obs[g + 1] if (g + 1) % steps else next_of[g]
        o, n = obs[g].split(dims, -1), nxt.split(dims, -1)
        buffer.add(o, [torch.zeros(seeds, act)] * 2, torch.zeros(seeds, 2), n)
    oldest = added - buffer.size
    idx = torch.arange(buffer.size).repeat(seeds, 1)
    k = [3, 2]
    batch = buffer.sample(idx, k)
    for s in range(seeds):
        for p in range(buffer.size):
            g = p if added <= capacity else added - 1 - (buffer.pos - 1 - p) % capacity
            per_agent = obs[:, s].split(dims, -1)
            for j in range(2):
                want = _naive_window(per_agent[j].numpy(), g, oldest, k[j], steps)
                assert np.array_equal(batch.obs[j][s, p].numpy(), want), (s, p, j)
                nxt = (obs[g + 1] if (g + 1) % steps else next_of[g])[s].split(dims, -1)[j].numpy()
                want_next = np.concatenate([nxt, want[: (k[j] - 1) * dims[j]]])
                assert np.array_equal(batch.next_obs[j][s, p].numpy(), want_next), (s, p, j)
    # The critic's input keeps the current observations.
    assert torch.equal(batch.critic_input[..., : sum(dims)], buffer.rows[:, : buffer.size, : sum(dims)])


def test_buffer_without_windows_is_untouched():
    buffer = ReplayBuffer(1, 8, [2], 1, "cpu", episode_length=4)
    for _ in range(5):
        buffer.add([torch.randn(1, 2)], [torch.zeros(1, 1)], torch.zeros(1, 1), [torch.randn(1, 2)])
    idx = torch.tensor([[0, 3, 4]])
    plain, ones = buffer.sample(idx), buffer.sample(idx, [1])
    assert torch.equal(plain.obs[0], ones.obs[0]) and torch.equal(plain.next_obs[0], ones.next_obs[0])


def test_the_update_reads_the_windows_the_actors_acted_on():
    """Acting windows, kept step by step, equal what the buffer rebuilds for the same rows."""
    params = history_params(seeds=[0, 1])
    seeds = params.train.seeds
    env = BatchedTagEnv(params.env, len(seeds))
    spec = EnvSpec(env.agents, env.teams, env.obs_dims, env.act_dims, False)
    learner = Learner(params.config("hist_tracked"), params.train, spec, seeds)
    assert learner.windows.lengths == [2, 2, 2, 2]  # the predators' approximators read every agent
    buffer = ReplayBuffer(len(seeds), 200, spec.obs_dims, spec.act_dim, "cpu", episode_length=25)
    acted = []
    obs = [torch.from_numpy(o) for o in env.reset(env_seeds(seeds))]
    for t in range(75):
        if t and t % 25 == 0:
            obs = [torch.from_numpy(o) for o in env.reset()]
            learner.start_episode()
        acting = learner.act(obs)
        acted.append([w.clone() for w in learner.windows.windows])
        nxt, rew, _ = env.step(acting.env_actions)
        nxt = [torch.from_numpy(o) for o in nxt]
        buffer.add(obs, list(torch.from_numpy(acting.actions).unbind(1)), torch.from_numpy(rew).float(), nxt)
        obs = nxt
    batch = buffer.sample(torch.arange(75).repeat(2, 1), learner.windows.lengths)
    for t in range(75):
        for j in range(4):
            assert torch.equal(batch.obs[j][:, t], acted[t][j]), (t, j)
            if (t + 1) % 25:
                assert torch.equal(batch.next_obs[j][:, t], acted[t + 1][j]), (t, j)


def test_who_reads_whose_history():
    params = history_params()
    spec = EnvSpec(["a0", "a1", "a2", "p"], ["predator"] * 3 + ["prey"], [16, 16, 16, 14], [5] * 4, False)
    lengths = {
        name: window_lengths(Learner(params.config(name), params.train, spec, [0]).agents) for name in HISTORY_CONFIGS
    }
    assert lengths == {
        "hist_prey": [1, 1, 1, 3],
        "hist_pred_online": [2, 2, 2, 1],
        "mem_prey": [1, 1, 1, 3],
        "hist_tracked": [2, 2, 2, 2],
    }
    learner = Learner(params.config("hist_prey"), params.train, spec, [0])
    prey = learner.agents[3]
    assert prey.approximator is not None and prey.approximator.in_dims == [42, 42, 42]
    assert prey.actor.weights[0].shape[1] == 14 + 3 * 5  # the actor still reads its own observation
    memory = Learner(params.config("mem_prey"), params.train, spec, [0]).agents[3]
    assert memory.approximator is None and memory.actor.weights[0].shape[1] == 3 * 14


@pytest.mark.parametrize("config", ["hist_pred_online", "hist_tracked"])
def test_history_seed_independent_of_batch(config):
    """With windows, seed 1 trained beside seed 0 gives seed 1's log alone: an online approximator's
    windows, and replay-trained approximators' and an actor's (hist_tracked has both)."""
    both = run(history_params(seeds=[0, 1]), config)
    alone = run(history_params(seeds=[1]), config)
    ours = both[both.seed == 1].reset_index(drop=True)
    cols = ["seed", "episode", "agent", "team", "reward", "touches"]
    pd.testing.assert_frame_equal(ours[cols], alone[cols], check_exact=True)
    assert np.isfinite(both.reward).all()


def test_history_one_written_out_trains_the_default():
    """k = 1 written out trains exactly the default (the committed grids' stages were re-certified
    from old and new code's byte-identical logs, scripts/recertify.py)."""
    raw = tiny_raw()
    raw["configs"]["explicit"] = {
        "predator": {"algo": "maddpgx", "approximator": {"history": 1}, "actor_history": 1},
        "prey": {"algo": "maddpg", "actor_history": 1},
    }
    params = parse_params(raw)
    pd.testing.assert_frame_equal(run(params, "explicit"), run(params, "pred"), check_exact=True)


@pytest.mark.parametrize(
    ("side", "message"),
    [
        ({"algo": "random", "actor_history": 2}, "configs.bad.prey: actor_history is for a learning side"),
        ({"algo": "maddpg", "approximator": {"history": 3}}, "approximator.history is MADDPGX's"),
        ({"algo": "maddpgx", "approximator": {"history": 0}}, "configs.bad.prey.approximator.history"),
    ],
)
def test_bad_history_is_a_one_line_error(side, message):
    raw = tiny_raw()
    raw["configs"]["bad"] = {"predator": {"algo": "maddpg"}, "prey": side}
    with pytest.raises(ParamsError, match=message.replace(".", r"\.")) as err:
        parse_params(raw)
    assert "\n" not in str(err.value)


# -- the probes with history ---------------------------------------------------------------------


def test_probe_windows_are_the_acting_windows():
    obs = torch.randn(2, 3, 6, 4)  # [S, E, T, d]
    for k in (1, 2, 4):
        w = history_probe.windows(obs, k)
        for e in range(3):
            acting = ObsWindows([k], [4])
            for t in range(6):
                got = (acting.start if t == 0 else acting.push)([obs[:, e, t]])[0]
                assert torch.equal(w[:, e, t], got), (k, e, t)


def test_history_probe_finds_what_only_the_past_says():
    """An enemy whose action is where the owner's first feature was a step ago: k = 2 predicts it,
    k = 1 cannot (beyond frequencies)."""
    seeds, episodes, steps = [0, 1], 60, 10
    gen = torch.Generator().manual_seed(0)
    obs = [torch.randn(2, episodes, steps, 3, generator=gen) for _ in range(2)]  # agents: owner, enemy
    past = torch.cat([obs[0][:, :, :1, 0], obs[0][:, :, :-1, 0]], dim=2)  # o_{t-1}'s feature 0 (clamped)
    enemy = torch.bucketize(past, torch.tensor([-0.84, -0.25, 0.25, 0.84]))  # five equally likely actions
    actions = torch.stack([torch.zeros_like(enemy), enemy], dim=-1)
    played = history_probe.Played(obs, actions, 5)
    gains = {}
    for k in (1, 2):
        rows = history_probe.fit_and_score(played, ["predator", "prey"], "predator", k, (42, 48), 700, 128, 32,
                                           1e-2, seeds)  # fmt: skip
        gains[k] = np.mean([r["loglik"] - r["loglik_freq"] for r in rows])
    assert gains[1] < 0.1 and gains[2] > 0.6, gains


@pytest.fixture(scope="module")
def trained_history():
    raw = tiny_raw(episodes=12)
    raw["env"]["backend"] = "vector"
    raw["configs"] = {"hist_prey": HISTORY_CONFIGS["hist_prey"], "normal": tiny_raw()["configs"]["normal"]}
    params = parse_params(raw)
    models = {"seeds": params.train.seeds, "agents": train_config(params, "hist_prey", progress=False).models}
    return params, models


def test_the_probe_plays_history_teams_with_their_windows(trained_history):
    params, models = trained_history
    quality, use = probe(params, "hist_prey", models, 3, 1000)
    assert set(quality.relation) == {"enemy"} and len(quality) == 2 * 2 * 3
    assert (quality.loglik <= 0).all()
    assert set(use.condition) == {"unchanged", "oracle", "neutral", "shuffled"}
    # An actor whose weights on the predictions are zero ignores every replacement.
    deaf = copy.deepcopy(models)
    deaf["agents"]["agent_0"]["actor"]["weights.0"][:, 14:] = 0.0  # the rows after the prey's 14-dim o: m
    _, deaf_use = probe(params, "hist_prey", deaf, 3, 1000)
    assert (deaf_use.actions_changed == 0).all()


def test_greedy_play_refuses_a_team_that_reads_a_history(trained_history):
    params, models = trained_history
    with pytest.raises(ParamsError, match="read a history of observations"):
        crossplay.play({"h": crossplay.Team(params, "hist_prey", models)}, 2, 1000)


# -- the stages, on the tiny profile (tests/conftest.py TINY_EXTRA) ---------------------------------


def test_history_stages_read_the_plan_and_probe_the_trained_blocks(full_pipeline):
    reports = full_pipeline / "reports"
    probed = pd.read_csv(reports / "history_probe.csv")
    assert set(probed.history) == {1, 2} and set(probed["mode"]) == {"explore", "greedy"}
    assert set(probed.side) == {"predator", "prey"}
    readings = pd.read_csv(reports / "history_readings.csv")
    assert len(readings) == 2 * 3  # two comparisons x three measures
    done = readings[readings.treated == "prey_history"]
    assert (done.pairs == 3).all() and (done.verdict != "incomplete").all()  # tiny runs: often "no spread"
    waiting = readings[readings.treated == "pred_memory"]
    assert (waiting.pairs == 2).all() and (waiting.verdict == "incomplete").all()
    measures = pd.read_csv(reports / "history_measures.csv")
    assert sorted(set(measures[measures.config == "prey_history"].seed)) == [0, 1, 2]
    page = (reports / "history.md").read_text()
    assert "incomplete (2 of 3)" in page and "block `prey_history_00_02`" in page
    # The grid's runs (a made-up CPU, "test") beside blocks trained here, on this CPU's vector capability
    # (AVX2 on the project's EPYC, AVX512 on a Xeon): the plan's check before pooling.
    here = machine.describe()["vector_capability"]
    assert f"| `prey` | 2 (test) | 1 ({here}) |" in page and "\n| `pred` | 2 (" not in page  # pred: one CPU
    assert (reports / "history.png").read_bytes()[:4] == b"\x89PNG"
    # Stage approximator probed the trained history block beside the one-step configurations.
    quality = pd.read_csv(reports / "approximator_quality.csv")
    assert sorted(set(quality[quality.config == "prey_history"].seed)) == [0, 1, 2]
    assert "history 2" in (reports / "approximator.md").read_text()


HISTORY_CONFIGS_TINY = yaml.safe_load(TINY_EXTRA)["extra_configs"]


def test_a_block_of_an_extra_configuration_trains_it_as_written(full_pipeline):
    block = yaml.safe_load((full_pipeline / "data/extra/params/prey_history_00_02.yaml").read_text())
    assert block["configs"]["prey_history"] == HISTORY_CONFIGS_TINY["prey_history"]
    assert block["train"]["seeds"] == [0, 1, 2]


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d["extra_configs"].update(normal={"predator": {}, "prey": {}}), "extra_configs.normal is already"),
        (lambda d: d["history_plan"]["comparisons"].append({"treated": "nope", "baseline": "prey", "better": "higher"}),
         "history_plan.comparisons[2].treated 'nope' is not a configuration"),
        (lambda d: d["history_probe"].update(config="prey_history"), "history_probe.config 'prey_history' is not"),
        (lambda d: d["extra_configs"]["prey_history"]["prey"].update(actor_history=0),
         "extra_configs.prey_history.prey.actor_history"),
    ],
)  # fmt: skip
def test_bad_history_study_is_a_one_line_error(edit, message):
    raw = yaml.safe_load(TINY_EXTRA)
    edit(raw)
    base = tiny_raw()
    base["configs"]["prey_online"] = {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpgx"}}
    base["configs"]["prey"] = base["configs"]["prey_online"]
    with pytest.raises(ParamsError) as err:
        parse_extra(raw, base)
    assert message in str(err.value) and "\n" not in str(err.value)


def _measures(values: dict[str, list[float]], measure: str = "prey_above_zero") -> pd.DataFrame:
    rows = [
        {"config": c, "seed": s, "measure": measure, "value": v} for c, vs in values.items() for s, v in enumerate(vs)
    ]
    return pd.DataFrame(rows)


def test_readings_follow_the_plan_direction_and_wait_for_n():
    plan = Plan(runs=4, comparisons=[Comparison(treated="t", baseline="b", better="lower")], delta=500, alpha=0.05)
    base = [1000.0, 2000.0, 3000.0, 4000.0]
    lower = _measures({"t": [b - 900 + 10 * i for i, b in enumerate(base)], "b": base})
    row = history_page.readings(lower, plan).iloc[0]
    assert row.verdict == "holds" and row.better == "lower" and row["mean"] < 0 and row.p_holm == row.p
    early = _measures({"t": [0.0, 5.0, 9.0], "b": [1.0, 2.0, 3.0]})  # 3 of 4 runs: no verdict yet
    assert history_page.readings(early, plan).iloc[0].verdict == "incomplete"
    # Touches go the other way from the prey's counts, with their own delta.
    touch_plan = plan.model_copy(update={"touches_delta": 0.25})
    touches = _measures({"t": [1.0, 1.2, 1.1, 1.3], "b": [0.5, 0.6, 0.4, 0.5]}, "touches")
    rows = history_page.readings(touches, touch_plan).set_index("measure")
    assert rows.loc["touches"].better == "higher" and rows.loc["touches"].verdict == "holds"


def test_the_cpu_check_tests_only_configurations_trained_on_two_kinds_of_cpu():
    # `a`: its grid runs (seeds 0-3, AVX-512) all above its block's (4-7, AVX2); `b`: one CPU throughout.
    measures = pd.concat([_measures({"a": [900.0, 950.0, 990.0, 1000.0, 100.0, 120.0, 140.0, 160.0]}),
                          _measures({"b": [5.0] * 8}), _measures({"a": [1.0] * 8}, "touches")])  # fmt: skip
    runs = pd.DataFrame(
        [("a", s, "grid" if s < 4 else "a_04_07", "AVX-512" if s < 4 else "AVX2") for s in range(8)]
        + [("b", s, "grid" if s < 4 else "b_04_07", "AVX2") for s in range(8)],
        columns=["config", "seed", "source", "vector_capability"],
    )
    check = history_page.cpu_check(measures, runs)
    assert list(check.config) == ["a"] and (check.grid_runs.item(), check.new_runs.item()) == (4, 4)
    expected = stats.mannwhitneyu([900, 950, 990, 1000], [100, 120, 140, 160], alternative="two-sided").pvalue
    assert check.p.item() == pytest.approx(expected) and check.grid_median.item() == 970.0
    lines = history_page.cpu_check_markdown(check, runs, alpha=0.05)
    assert "| `a` | 4 (AVX-512) | 4 (AVX2) | 970 / 130 | 0.03 |" in lines
    assert lines[-1] == "At α = 0.05 the two CPUs' runs differ for `a`: a reading that pools them says so."
    same = history_page.cpu_check(measures, runs.assign(vector_capability="AVX2"))
    assert history_page.cpu_check_markdown(same, runs, alpha=0.05) == [
        "Every configuration read here was trained on one kind of CPU: there is nothing to check."
    ]
