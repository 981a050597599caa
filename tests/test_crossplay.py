"""Cross-play of trained teams: it measures what it should, its diagonal is self-play, bad input fails."""

from __future__ import annotations

import pandas as pd
import pytest
import yaml

from maddpgx.analysis import crossplay
from maddpgx.config import parse_params
from maddpgx.errors import LogError
from maddpgx.grids import maddpg_raw
from maddpgx.pages import crossplay as crossplay_page
from maddpgx.rl.rollout import greedy_stats
from maddpgx.rl.train import train_config
from maddpgx.summary import policies_only, write_policies

from .conftest import run_stage, tiny_raw


def _models(params, names):
    out = {}
    for name in names:
        result = train_config(params, name, progress=False)
        out[name] = {"seeds": params.train.seeds, "agents": result.models}
    return out


@pytest.fixture(scope="module")
def hunters():
    """Predators trained against a random prey long enough to chase it, and an all-random config.

    1,000 episodes, where 600 were too few for every CPU: at 600 the team learned on the AVX-512 Xeon
    (0.69 touches per episode) but not on an AVX2 EPYC (0.56; random predators 0.54 and 0.48), whose
    kernels round differently (docs/determinism.md). On the EPYC, by episodes
    800-1,000 both seeds touch 0.8-1.1 times per episode while exploring, with torch's AVX2 kernels and
    with ATEN_CPU_CAPABILITY=default alike. The vector backend (the same steps, tested) trains it in
    ≈ 260 s there, where mpe2's took ≈ 190 s for 600 episodes."""
    raw = tiny_raw(episodes=1000, hidden=32, batch_size=64, warmup_steps=500, update_every=5)
    raw["env"]["backend"] = "vector"
    raw["configs"] = {
        "hunters": {"predator": {"algo": "maddpg"}, "prey": {"algo": "random"}},
        "randoms": {"predator": {"algo": "random"}, "prey": {"algo": "random"}},
    }
    params = parse_params(raw)
    return params, _models(params, ["hunters", "randoms"])


@pytest.mark.slow  # a learning check (≈ 140-260 s of training): `make test-slow`
def test_trained_predators_beat_random_ones_against_the_same_prey(hunters):
    params, models = hunters
    results = crossplay.play(crossplay.teams_of(params, models), episodes=40, seed=1000)
    touches = crossplay.matrix(results, "touches")
    # Against the random prey of either configuration, the trained team touches it clearly more than
    # random predators do. Measured on the AVX2 EPYC: 1.31 (AVX2 kernels) and 1.04 (default kernels)
    # against 0.54 and 0.48 per episode; random play is ≈ 0.5.
    for prey in ("hunters", "randoms"):
        assert touches.loc["hunters", prey] > touches.loc["randoms", prey] + 0.25, touches
    ranked = crossplay.ranking(results, "predator", "touches", resamples=500, rng_seed=0)
    assert ranked["config"].tolist() == ["hunters", "randoms"]
    assert (ranked["low"] <= ranked["mean"]).all() and (ranked["mean"] <= ranked["high"]).all()


def test_diagonal_same_seed_pairs_are_greedy_self_play():
    params = parse_params(tiny_raw(episodes=12))
    models = _models(params, ["normal", "pred", "pred_online_all"])
    results = crossplay.play(crossplay.teams_of(params, models), episodes=3, seed=1000)
    assert len(results) == 3 * 2 * 3 * 2
    seeds = params.train.seeds
    for name in ("normal", "pred"):  # learning configs (a random agent's draws depend on its batch)
        reset = [crossplay.pair_seed(1000, i, i) for i in range(len(seeds))]
        own = greedy_stats(params, name, models[name], episodes=3, reset_seeds=reset)
        same = results[(results.predator_config == name) & (results.prey_config == name)
                       & (results.predator_seed == results.prey_seed)]  # fmt: skip
        assert same.touches.tolist() == own.greedy_touches.tolist()


def test_missing_model_is_a_one_line_error(tmp_path):
    raw = tiny_raw(episodes=2)
    raw["crossplay"] = {"episodes": 2, "seed": 1000}
    raw["report"] = {"tables": [{"number": 1, "metric": "prey_above_zero", "columns": ["normal"]}]}
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    params = parse_params(raw)
    for name, model in _models(params, [n for n in raw["configs"] if n != "pred"]).items():
        write_policies(policies_only(model, name), tmp_path / "data/summary/policies" / f"{name}.pt")
    proc = run_stage("crossplay", tmp_path)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.strip() == "error: data/summary/policies/pred.pt: model file not found"
    assert not (tmp_path / "reports").exists()


def test_evaluation_seed_must_not_be_a_training_seed():
    raw = tiny_raw()
    raw["crossplay"] = {"episodes": 2, "seed": 1}
    with pytest.raises(ValueError, match=r"crossplay\.seed 1 is one of train\.seeds"):
        parse_params(raw)


def test_two_grids_play_in_one_matrix_as_each_grid_alone():
    # Teams of two recipes meet in one matrix; a pairing's outcome depends on its two teams and the
    # seed pair only (common random numbers), so the port-against-port block is the port grid's own cross-play.
    port = parse_params(tiny_raw(episodes=12))
    maddpg = parse_params(maddpg_raw(tiny_raw(episodes=12)))
    names = ["normal", "pred"]
    port_models, maddpg_models = _models(port, names), _models(maddpg, names)
    teams = {crossplay.team_label("port", n): crossplay.Team(port, n, m) for n, m in port_models.items()}
    teams |= {crossplay.team_label("maddpg", n): crossplay.Team(maddpg, n, m) for n, m in maddpg_models.items()}
    both = crossplay.play(teams, episodes=3, seed=1000)
    assert len(both) == 4 * 2 * 4 * 2
    alone = crossplay.play(crossplay.teams_of(port, port_models), episodes=3, seed=1000)
    block = both[both.predator_config.str.startswith("port/") & both.prey_config.str.startswith("port/")]
    block = block.assign(predator_config=block.predator_config.str.removeprefix("port/"),
                         prey_config=block.prey_config.str.removeprefix("port/")).reset_index(drop=True)  # fmt: skip
    pd.testing.assert_frame_equal(block, alone, check_exact=False, rtol=1e-9)
    blocks = crossplay.grid_blocks(both, resamples=200, rng_seed=0)
    assert [(r.predator_grid, r.prey_grid) for r in blocks.itertuples()] == [
        ("port", "port"), ("maddpg", "port"), ("port", "maddpg"), ("maddpg", "maddpg")]  # fmt: skip
    # Each grid's predators against the same prey, the other's difference mirrored.
    for prey in ("port", "maddpg"):
        rows = blocks[blocks.prey_grid == prey].set_index("predator_grid")
        assert rows.loc["port", "vs_other"] == pytest.approx(-rows.loc["maddpg", "vs_other"])
        assert rows.loc["port", "vs_other"] == pytest.approx(
            rows.loc["port", "touches"] - rows.loc["maddpg", "touches"]
        )


def test_grid_blocks_measure_which_predators_touch_more():
    rows = []
    for pc, touch in (("a/x", 2.0), ("a/y", 2.2), ("b/x", 1.0), ("b/y", 1.1)):
        for seed in (0, 1, 2):
            for qc in ("a/x", "b/x"):
                rows.append({"predator_config": pc, "predator_seed": seed, "prey_config": qc, "prey_seed": 0,
                             "episodes": 10, "touches": touch + 0.01 * seed, "prey_above_zero": 0.5})  # fmt: skip
    blocks = crossplay.grid_blocks(pd.DataFrame(rows), resamples=500, rng_seed=0).set_index(
        ["predator_grid", "prey_grid"]
    )
    a, b = blocks.loc[("a", "a")], blocks.loc[("b", "a")]
    assert a.predator_teams == 6 and a.touches == pytest.approx(2.11)
    assert a.touches_low < a.touches < a.touches_high
    assert a.vs_other == pytest.approx(1.05) and 0.9 < a.vs_other_low < 1.05 < a.vs_other_high < 1.2
    assert b.vs_other_high < 0
    assert "| `a` | `a` | 6 | 2.11 (" in "\n".join(crossplay_page.render_grid_blocks(blocks.reset_index()))


def test_teams_of_other_games_do_not_meet():
    port = parse_params(tiny_raw(episodes=2))
    other = port.model_copy(update={"env": port.env.model_copy(update={"max_cycles": 30})})
    models = _models(port, ["normal"])
    teams = {"a/normal": crossplay.Team(port, "normal", models["normal"]),
             "b/normal": crossplay.Team(other, "normal", models["normal"])}  # fmt: skip
    with pytest.raises(LogError, match="b/normal: trained on other env params"):
        crossplay.play(teams, episodes=1, seed=1000)
