"""Cross-play of trained teams: it measures what it should, its diagonal is self-play, bad input fails."""

from __future__ import annotations

import pytest
import yaml

from maddpgx import crossplay
from maddpgx.config import parse_params
from maddpgx.rollout import greedy_stats
from maddpgx.summary import policies_only, write_policies
from maddpgx.train import train_config

from .conftest import run_stage, tiny_raw


def _models(params, names):
    out = {}
    for name in names:
        result = train_config(params, name, progress=False)
        out[name] = {"seeds": params.train.seeds, "agents": result.models}
    return out


@pytest.fixture(scope="module")
def hunters():
    """Predators trained against a random prey long enough to chase it (≈ 40 s), and an all-random config."""
    raw = tiny_raw(episodes=600, hidden=32, batch_size=64, warmup_steps=500, update_every=5)
    raw["configs"] = {
        "hunters": {"predator": {"algo": "maddpg"}, "prey": {"algo": "random"}},
        "randoms": {"predator": {"algo": "random"}, "prey": {"algo": "random"}},
    }
    params = parse_params(raw)
    return params, _models(params, ["hunters", "randoms"])


def test_trained_predators_beat_random_ones_against_the_same_prey(hunters):
    params, models = hunters
    results = crossplay.play(params, models, episodes=40, seed=1000)
    touches = crossplay.matrix(results, "touches")
    # Against the random prey of either configuration, the trained team touches it more than random
    # predators do (measured here: 0.69 against 0.54 and 0.48 per episode; random play is ≈ 0.45).
    for prey in ("hunters", "randoms"):
        assert touches.loc["hunters", prey] > touches.loc["randoms", prey] + 0.1, touches
    ranked = crossplay.ranking(results, "predator", "touches", resamples=500, rng_seed=0)
    assert ranked["config"].tolist() == ["hunters", "randoms"]
    assert (ranked["low"] <= ranked["mean"]).all() and (ranked["mean"] <= ranked["high"]).all()


def test_diagonal_same_seed_pairs_are_greedy_self_play():
    params = parse_params(tiny_raw(episodes=12))
    models = _models(params, ["normal", "pred", "pred_online_all"])
    results = crossplay.play(params, models, episodes=3, seed=1000)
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
