"""The approximator probe (issue #36): its unchanged play is the runs' greedy self-play, each input
replacement is what it says, an actor that ignores its input shows no use, and bad input fails."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import torch

from maddpgx.analysis import crossplay
from maddpgx.analysis.probe import CONDITIONS, _replace, derangement, maddpgx_side, probe
from maddpgx.config import load_params, parse_params
from maddpgx.errors import ParamsError
from maddpgx.extra_runs import load_extra
from maddpgx.pages.approximator import quality_table, render, use_table
from maddpgx.rl.train import train_config

from .conftest import run_stage, tiny_raw

EPISODES = 3


@pytest.fixture(scope="module")
def trained():
    raw = tiny_raw(episodes=12)
    raw["env"]["backend"] = "vector"
    raw["configs"] = {
        "prey": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpgx"}},
        "pred_online_all": {
            "predator": {"algo": "maddpgx", "approximator": {"update": "online", "track": "all"}},
            "prey": {"algo": "maddpg"},
        },
        "both": {"predator": {"algo": "maddpgx"}, "prey": {"algo": "maddpgx"}},
        "normal": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}},
    }
    params = parse_params(raw)
    models = {}
    for name in ("prey", "pred_online_all"):
        models[name] = {"seeds": params.train.seeds, "agents": train_config(params, name, progress=False).models}
    return params, models


def test_unchanged_play_is_the_runs_cross_play_self_play(trained):
    params, models = trained
    for name in ("prey", "pred_online_all"):
        _, use = probe(params, name, models[name], EPISODES, 1000)
        teams = {name: crossplay.Team(params, name, models[name])}
        results = crossplay.play(teams, EPISODES, 1000)
        diagonal = results[results.predator_seed == results.prey_seed].set_index("predator_seed")
        unchanged = use[use.condition == "unchanged"].set_index("seed")
        for column in ("touches", "prey_above_zero", "prey_above_predator_sum"):
            assert unchanged[column].tolist() == pytest.approx(diagonal[column].tolist()), column


def test_quality_rows_name_each_tracked_agent_and_sit_between_their_bounds(trained):
    params, models = trained
    quality, _ = probe(params, "prey", models["prey"], EPISODES, 1000)
    assert set(quality["mode"]) == {"greedy", "explore"} and set(quality.relation) == {"enemy"}
    assert sorted(set(quality.tracked)) == ["adversary_0", "adversary_1", "adversary_2"]
    assert len(quality) == 2 * len(params.train.seeds) * 3  # modes x seeds x (one prey x three predators)
    assert (quality.loglik <= 0).all() and ((0 <= quality.accuracy) & (quality.accuracy <= 1)).all()
    # Frequencies are never worse than uniform, and never better than certainty.
    assert (quality.loglik_freq >= quality.loglik_uniform - 1e-12).all() and (quality.loglik_freq <= 0).all()
    assert (quality.accuracy_freq >= 0.2 - 1e-12).all()
    allies, _ = probe(params, "pred_online_all", models["pred_online_all"], EPISODES, 1000)
    per_agent = allies[(allies["mode"] == "greedy") & (allies.seed == 0) & (allies.agent == "adversary_0")]
    assert per_agent.set_index("tracked").relation.to_dict() == {
        "adversary_1": "ally", "adversary_2": "ally", "agent_0": "enemy"}  # fmt: skip


def test_an_actor_that_ignores_its_input_shows_no_use(trained):
    params, models = trained
    deaf = copy.deepcopy(models["prey"])
    actor = deaf["agents"]["agent_0"]["actor"]
    obs_dim = 14  # simple_tag's prey: the rest of its actor's input is m
    actor["weights.0"][:, obs_dim:, :] = 0.0
    _, use = probe(params, "prey", deaf, EPISODES, 1000)
    assert (use.actions_changed == 0).all()
    by_condition = use.set_index(["condition", "seed"])
    for condition in CONDITIONS[1:]:
        for column in ("touches", "prey_above_zero", "prey_above_predator_sum"):
            assert by_condition.loc[condition][column].tolist() == by_condition.loc["unchanged"][column].tolist()
    # An actor that plays the argmax of its first block of m (the prediction for adversary_0): under
    # the oracle it plays adversary_0's true action instead, so the share of actions the oracle changes
    # is one minus the approximator's greedy accuracy on adversary_0, on the same states.
    echo = copy.deepcopy(models["prey"])
    actor = echo["agents"]["agent_0"]["actor"]
    for name, tensor in actor.items():
        tensor.zero_()
        for k in range(5):
            if name == "weights.0":
                tensor[:, obs_dim + k, k] = 100.0
            elif name.startswith("weights."):
                tensor[:, k, k] = 1.0
    quality, heard = probe(params, "prey", echo, EPISODES, 1000)
    oracle = heard[heard.condition == "oracle"].set_index("seed").actions_changed
    greedy = quality[(quality["mode"] == "greedy") & (quality.tracked == "adversary_0")].set_index("seed")
    assert oracle.tolist() == pytest.approx((1 - greedy.accuracy).tolist())
    assert (oracle > 0).all()


def test_each_replacement_is_what_it_says():
    act_dim, enemy = 5, np.array([True, False, True])
    m = torch.softmax(torch.randn(2, 1, 3 * act_dim), -1)
    truth = torch.nn.functional.one_hot(torch.tensor([[[1, 2, 3]], [[0, 4, 4]]]), act_dim).float()
    truths = list(truth.unbind(2))
    other = torch.rand(2, 1, 3 * act_dim)
    dims = [act_dim] * 3
    oracle = _replace(m, "oracle", enemy, truths, other, dims).view(2, 1, 3, act_dim)
    assert torch.equal(oracle[:, :, 0], truth[:, :, 0]) and torch.equal(oracle[:, :, 2], truth[:, :, 2])
    assert torch.equal(oracle[:, :, 1], m.view(2, 1, 3, act_dim)[:, :, 1])  # an ally keeps its prediction
    assert torch.equal(_replace(m, "neutral", enemy, truths, other, dims), torch.full_like(m, 0.2))
    assert _replace(m, "shuffled", enemy, truths, other, dims) is other
    assert _replace(m, "unchanged", enemy, truths, other, dims) is m


def test_a_replacement_keeps_each_tracked_agents_own_width():
    """Tracked agents of 20 and 5 actions (simple_world_comm's leader and a follower): blocks of their sizes."""
    m = torch.cat([torch.softmax(torch.randn(2, 1, 20), -1), torch.softmax(torch.randn(2, 1, 5), -1)], -1)
    truths = [torch.nn.functional.one_hot(torch.tensor([[7], [19]]), 20).float(),
              torch.nn.functional.one_hot(torch.tensor([[1], [4]]), 5).float()]  # fmt: skip
    neutral = _replace(m, "neutral", np.array([True, True]), truths, m, [20, 5])
    assert torch.equal(neutral[..., :20], torch.full((2, 1, 20), 1 / 20))
    assert torch.equal(neutral[..., 20:], torch.full((2, 1, 5), 0.2))
    oracle = _replace(m, "oracle", np.array([False, True]), truths, m, [20, 5])
    assert torch.equal(oracle[..., :20], m[..., :20]) and torch.equal(oracle[..., 20:], truths[1])


def test_the_shuffle_gives_every_episode_another():
    perm = derangement(20, np.random.default_rng(0))
    assert sorted(perm) == list(range(20)) and (perm != np.arange(20)).all()
    with pytest.raises(ValueError, match="at least 2 episodes"):
        derangement(1, np.random.default_rng(0))


def test_configurations_the_probe_cannot_read_are_clear_errors(trained):
    params, models = trained
    assert maddpgx_side(params, "normal") is None and maddpgx_side(params, "prey") == "prey"
    with pytest.raises(ParamsError, match=r"configs\.both: both sides run MADDPGX"):
        maddpgx_side(params, "both")
    with pytest.raises(ParamsError, match="normal: no side runs MADDPGX"):
        probe(params, "normal", models["prey"], EPISODES, 1000)


def test_the_page_gives_both_links_with_intervals(trained):
    params, models = trained
    quality, use = probe(params, "prey", models["prey"], EPISODES, 1000)
    quality, use = quality.assign(grid="g", config="prey"), use.assign(grid="g", config="prey", side="prey")
    q, u = quality_table(quality, 200, 0), use_table(use, 200, 0)
    assert set(u.condition) == {"oracle", "neutral", "shuffled"}
    assert (q.gain_low <= q.gain + 1e-12).all() and (q.gain <= q.gain_high + 1e-12).all()
    page = render(q, u, {("g", "prey"): "prey: replay, enemies"}, EPISODES, "# Findings\nby hand", "fig.png")
    assert (
        "## Link 1: does the approximator predict?" in page and "## Link 2: does the actor use the predictions?" in page
    )
    assert "| `prey` | oracle |" in page and "## Findings\nby hand" in page and "![both links](fig.png)" in page


def test_the_stage_names_missing_policies_and_writes_nothing(tmp_path):
    from .conftest import ROOT

    for name in ("params.yaml", "params.maddpg.yaml", "data/approximator/findings.md"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text((ROOT / name).read_text())
    proc = run_stage("approximator", tmp_path)
    assert proc.returncode == 2 and proc.stderr.startswith("error: data/summary/policies/pred.pt")
    assert not (tmp_path / "reports").exists()


def test_the_committed_page_is_the_committed_tables():
    """reports/approximator.md in git reads the committed csvs (the stage writes both at once)."""
    from .conftest import ROOT

    use = pd.read_csv(ROOT / "reports/approximator_use.csv")
    assert set(use.grid) == {"port", "maddpg"} and set(use.condition) == set(CONDITIONS)
    grids = use[use.config.isin(load_params(ROOT / "params.yaml").configs)]
    assert len(grids) == 2 * 9 * 8 * len(CONDITIONS)  # grids x MADDPGX configurations x seeds x conditions
    # and every trained block of params.extra.yaml's own configurations with a MADDPGX side (#43)
    extra, _ = load_extra(ROOT / "params.extra.yaml")
    sides = {name: (c.predator.algo, c.prey.algo) for name, c in extra.extra_configs.items()}
    history = [b for b in extra.blocks.values() if "maddpgx" in sides.get(b.config, ())]
    assert len(use) - len(grids) == sum(len(b.seeds) for b in history) * len(CONDITIONS)
    page = (ROOT / "reports/approximator.md").read_text()
    assert "## Findings" in page and "To be written" not in page
