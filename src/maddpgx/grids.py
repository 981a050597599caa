"""The project's two grids of the paper's ten configurations (issue #20), side by side.

* ``port``: params.yaml, the recipe #12 chose as the closest to the paper's regime (its policies
  collapse). Stages train@; data/summary (in git); reports/.
* ``maddpg``: the same params on original MADDPG's recipe (warm-up batch_size x max_cycles = 25,600,
  Gumbel sampling, logit penalty 1e-3, gradient clipping 0.5), a MADDPG that learns without collapsing. Its params file,
  params.maddpg.yaml, is written from params.yaml by the grid_params stage, so that the two
  grids differ in the recipe and nothing else. Stages
  train_maddpg@; data/maddpg/summary (in git); reports/maddpg/.

Both run the same stage script with other paths: no train@ dependency is a grid's own.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

from maddpgx.config import EnvParams, TrainParams
from maddpgx.errors import ParamsError


@dataclass(frozen=True)
class Grid:
    name: str
    params_file: str
    stage_suffix: str  # train{suffix}@<config>
    data_dir: str  # {data_dir}/summary: the train stages' outputs (git); {data_dir}/checkpoints: scratch
    reports_dir: str

    @property
    def episodes_dir(self) -> str:
        return f"{self.data_dir}/summary/episodes"


GRIDS = (
    Grid("port", "params.yaml", "", "data", "reports"),
    Grid("maddpg", "params.maddpg.yaml", "_maddpg", "data/maddpg", "reports/maddpg"),
)

# Original MADDPG's recipe (Lowe et al. 2017, its reference code): what the maddpg grid sets in train.
# Its warm-up is a rule there, batch_size * max_episode_len transitions (25,600 at params.yaml's 1,024 x 25),
# and stays one here, so that a small profile keeps the recipe's proportions.
MADDPG_RECIPE: dict[str, Any] = {"explore": "gumbel", "logits_l2": 0.001, "grad_clip": 0.5}


def grid(name: str) -> Grid:
    for g in GRIDS:
        if g.name == name:
            return g
    raise KeyError(name)


def known_grid(name: str, source: str) -> Grid:
    """Grid ``name``, named in file ``source``: a ParamsError naming the file where there is none."""
    known = [g.name for g in GRIDS]
    if name not in known:
        raise ParamsError(f"{source}: grid {name!r} is not a grid; known: {', '.join(known)}")
    return grid(name)


def maddpg_raw(base: dict[str, Any]) -> dict[str, Any]:
    """params.maddpg.yaml's content: ``base`` (params.yaml, loaded) with original MADDPG's recipe."""
    raw = copy.deepcopy(base)
    train, episode_steps = raw["train"], (raw.get("env") or {}).get("max_cycles", EnvParams().max_cycles)
    train.update(
        MADDPG_RECIPE,
        warmup_steps=train.get("batch_size", TrainParams.model_fields["batch_size"].default) * episode_steps,
    )
    return raw
