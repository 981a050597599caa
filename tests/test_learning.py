"""The learning check (slow: minutes; `make test-slow`). Left out of `make test` and CI.

Against uniform random play (≈ 0.45 predator-prey touches per episode), with a scaled-down
schedule (batch 256, an update round every 25 steps, warm-up 2,500 steps; the paper's lr 0.01):
MADDPG predators against a random prey touch it clearly more often; a MADDPG prey against random
predators is touched clearly less often; and no learned policy has collapsed to one action.
"""

from __future__ import annotations

import pytest
import torch

from maddpgx.config import parse_params
from maddpgx.rl.train import run

# Four seeds: with two, one change of random streams moved the prey's figure from 0.34 to
# 0.38 touches per episode, across the 0.85 x random line.
SCHEDULE = {"seeds": [0, 1, 2, 3], "batch_size": 256, "update_every": 25, "warmup_steps": 2500}
CONFIGS = {
    "random": ({"predator": {"algo": "random"}, "prey": {"algo": "random"}}, 2000),
    "pred_learns": ({"predator": {"algo": "maddpg"}, "prey": {"algo": "random"}}, 2000),
    # The prey first learns to stay inside the boundary (its largest penalty), then to flee.
    "prey_learns": ({"predator": {"algo": "random"}, "prey": {"algo": "maddpg"}}, 10000),
}
LAST = 1000  # episodes the figures are taken over


@pytest.fixture(scope="module")
def results():
    torch.set_num_threads(1)
    out = {}
    for name, (config, episodes) in CONFIGS.items():
        params = parse_params({
            "env": {"backend": "vector"}, "train": {**SCHEDULE, "episodes": episodes}, "configs": {name: config},
        })  # fmt: skip
        log = run(params, name)
        last = log[log.episode >= episodes - LAST]
        prey = last[last.team == "prey"]
        out[name] = {
            "touches": float(prey.touches.mean()),
            "prey_reward": float(prey.reward.mean()),
            "touches_per_seed": prey.groupby("seed").touches.mean().round(3).tolist(),
            "entropy": last.groupby("agent").policy_entropy.mean().round(3).to_dict(),
        }
        print(f"\n{name} ({episodes} episodes, last {LAST}): {out[name]}")
    return out


@pytest.mark.slow
def test_maddpg_predators_touch_more_than_random(results):
    assert results["pred_learns"]["touches"] >= 1.5 * results["random"]["touches"]


@pytest.mark.slow
def test_maddpg_prey_is_touched_less_than_random(results):
    assert results["prey_learns"]["touches"] <= 0.85 * results["random"]["touches"]
    assert results["prey_learns"]["prey_reward"] > results["random"]["prey_reward"]


@pytest.mark.slow
def test_no_learned_policy_collapsed(results):
    for name in ("pred_learns", "prey_learns"):
        team = "adversary" if name == "pred_learns" else "agent"
        for agent, h in results[name]["entropy"].items():
            if agent.startswith(team):
                assert h > 0.1, f"{name}: {agent} has collapsed (entropy {h})"
