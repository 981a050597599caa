from __future__ import annotations

import copy
from typing import Any

import pytest
import torch

from maddpgx.config import Params, parse_params

# As in stages/train.py: one intra-op thread (small networks; also keeps float sums deterministic).
torch.set_num_threads(1)

# A scaled-down schedule that still runs many update rounds in a few seconds.
TINY: dict[str, Any] = {
    "env": {},
    "train": {
        "episodes": 8,
        "seeds": [0, 1],
        "batch_size": 32,
        "warmup_steps": 64,
        "update_every": 10,
        "hidden": 16,
    },
    "configs": {
        "normal": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpg"}},
        "pred": {"predator": {"algo": "maddpgx"}, "prey": {"algo": "maddpg"}},
        "pred_dropout_actor": {"predator": {"algo": "maddpgx", "dropout": "actor"}, "prey": {"algo": "maddpg"}},
        "prey_dropout_critic": {"predator": {"algo": "maddpg"}, "prey": {"algo": "maddpgx", "dropout": "critic"}},
        "pred_online_all": {
            "predator": {"algo": "maddpgx", "approximator": {"update": "online", "track": "all"}},
            "prey": {"algo": "random"},
        },
    },
}


def tiny_raw(**train: Any) -> dict[str, Any]:
    raw = copy.deepcopy(TINY)
    raw["train"].update(train)
    return raw


def tiny_params(**train: Any) -> Params:
    return parse_params(tiny_raw(**train))


@pytest.fixture
def tiny() -> Params:
    return tiny_params()
