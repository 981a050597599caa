"""Extra seeds of a grid's configurations, trained in blocks beside its committed runs (issue #35).

params.extra.yaml names the grid and its blocks: each block is one configuration over seeds that
the grid's own runs do not have. A block trains with the stage script the grids use, on its own
params file (data/extra/params/<block>.yaml: the grid's params file with ``train.seeds`` set to the
block's seeds and nothing else changed), so no train@ dependency changes, and a block
that is trained stays trained while others are added. Blocks are the unit a session can finish:
their size is chosen by wall time, not by the statistics (seed s's run does not depend on which
seeds share its batch, :mod:`maddpgx.rng`).
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field

from maddpgx.config import RunConfig, parse_params, read_yaml, validate_mapping
from maddpgx.errors import ParamsError
from maddpgx.grids import GRIDS, Grid, grid, known_grid

EXTRA_FILE = "params.extra.yaml"
EXTRA_DIR = "data/extra"  # {EXTRA_DIR}/params/<block>.yaml; {EXTRA_DIR}/<block>/runs, models, summary, ...
RESERVED = ("params", "summary")  # folders of EXTRA_DIR that are not a block's
Seed = Annotated[int, Field(ge=0, lt=2**31)]


class Block(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    config: str
    seeds: Annotated[list[Seed], Field(min_length=1)]


class Machine(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    cpu: str
    vector_capability: str


class Comparison(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    treated: str
    baseline: str
    better: Literal["higher", "lower"]  # which way the claim goes on the prey's counts

    @property
    def sign(self) -> int:
        return 1 if self.better == "higher" else -1

    @property
    def name(self) -> str:
        return f"{self.treated} vs {self.baseline}"


class Plan(BaseModel):
    """The reading fixed before the runs trained (data/plan.md; maddpgx.analysis.power.read)."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    runs: Annotated[int, Field(ge=2)]
    comparisons: Annotated[list[Comparison], Field(min_length=1)]
    delta: Annotated[float, Field(gt=0)]
    alpha: Annotated[float, Field(gt=0, lt=0.5)]
    # Touches per episode read too, with this equivalence bound (touches per episode), in the
    # direction opposite the prey's counts'; None: the counts only (issue #35's plan).
    touches_delta: Annotated[float, Field(gt=0)] | None = None

    def configs(self) -> list[str]:
        """The configurations the plan reads, in the order its comparisons name them."""
        return list(dict.fromkeys(n for c in self.comparisons for n in (c.treated, c.baseline)))


class HistoryProbe(BaseModel):
    """Stage history_probe (issue #43, maddpgx.analysis.history_probe): which trained runs it plays, how long, and
    which windows it fits."""

    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    config: str  # a configuration of the grid whose sides both read one observation (its final policies)
    episodes: Annotated[int, Field(ge=5)]  # per seed and mode: 70 % fit, 10 % stop, 20 % score
    fit_steps: Annotated[int, Field(gt=0)]
    histories: Annotated[list[Annotated[int, Field(gt=0)]], Field(min_length=1)]


class ExtraRuns(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, frozen=True)
    grid: str
    # Which machine trained the grid's own runs (the blocks record their own); None: not known.
    grid_machine: Machine | None = None
    plan: Plan | None = None  # None: blocks with no reading planned (a scratch copy's, scripts/pipeline_copy.sh)
    # Configurations beyond the grid's (issue #43's history runs): trained only as blocks, on the grid's
    # params with the configuration added; no seed of theirs is the grid's.
    extra_configs: dict[str, RunConfig] = {}
    # Issue #43's plan (data/history_plan.md), read by stage history; comparisons may name the configs above.
    history_plan: Plan | None = None
    # None (written `history_probe: null`: DVC tracks the key, so every params.extra.yaml has it): stage
    # history_probe writes its table's header alone.
    history_probe: HistoryProbe | None = None
    blocks: dict[str, Block]

    def grid_spec(self) -> Grid:
        return grid(self.grid)

    def seeds_of(self, config: str) -> list[int]:
        """Every extra seed of ``config``, in block order."""
        return [s for b in self.blocks.values() if b.config == config for s in b.seeds]


def parse_extra(raw: Any, base: dict[str, Any], source: str = EXTRA_FILE) -> ExtraRuns:
    """Validate params.extra.yaml against the grid's params (``base``, its file loaded)."""
    if not isinstance(raw, dict):
        raise ParamsError(f"{source}: the top level must be a mapping with grid and blocks")
    if raw.get("blocks") is None:
        raw = {**raw, "blocks": {}}  # `blocks:` with nothing under it: no blocks
    extra = validate_mapping(ExtraRuns, raw, source, "grid and blocks")
    params = parse_params(base, source=known_grid(extra.grid, source).params_file)
    for name in extra.extra_configs:
        if name in params.configs:
            raise ParamsError(
                f"{source}: extra_configs.{name} is already a configuration of the grid; pick another name"
            )
    configs = [*params.configs, *extra.extra_configs]
    for key, plan in (("plan", extra.plan), ("history_plan", extra.history_plan)):
        for k, comparison in enumerate(plan.comparisons if plan else []):
            for role in ("treated", "baseline"):
                name = getattr(comparison, role)
                if name not in configs:
                    where = f"{source}: {key}.comparisons[{k}].{role}"
                    raise ParamsError(f"{where} {name!r} is not a configuration; known: {', '.join(configs)}")
            if comparison.treated == comparison.baseline:
                raise ParamsError(f"{source}: {key}.comparisons[{k}] compares {comparison.treated} with itself")
    taken: dict[str, dict[int, str]] = {}  # config -> seed -> who has it
    for name, block in extra.blocks.items():
        if not name.replace("_", "").replace("-", "").isalnum():
            raise ParamsError(f"{source}: block name {name!r} must be letters, digits, '_' and '-' (a stage name)")
        if name in RESERVED:
            raise ParamsError(f"{source}: block name {name!r} is taken by {EXTRA_DIR}/{name}; pick another")
        where = f"{source}: blocks.{name}"
        if block.config not in configs:
            known = ", ".join(configs)
            raise ParamsError(f"{where}.config {block.config!r} is not a configuration of the grid; known: {known}")
        grid_seeds = params.train.seeds if block.config in params.configs else []
        owners = taken.setdefault(block.config, {s: "the grid's own runs" for s in grid_seeds})
        for seed in block.seeds:
            if seed in owners:
                raise ParamsError(f"{where}.seeds: seed {seed} of {block.config} is already in {owners[seed]}")
            owners[seed] = f"block {name}"
        if params.crossplay is not None and params.crossplay.seed in block.seeds:
            raise ParamsError(f"{where}.seeds: {params.crossplay.seed} is crossplay.seed, not a training seed")
    if extra.history_probe is not None and extra.history_probe.config not in params.configs:
        known = ", ".join(params.configs)
        where = f"{source}: history_probe.config {extra.history_probe.config!r}"
        raise ParamsError(f"{where} is not a configuration of the grid; known: {known}")
    for key, plan in (("plan", extra.plan), ("history_plan", extra.history_plan)):
        for name in plan.configs() if plan else []:
            have = len(params.train.seeds if name in params.configs else []) + len(extra.seeds_of(name))
            if have > plan.runs:
                raise ParamsError(
                    f"{source}: {name} has {have} runs with its blocks, more than {key}.runs ({plan.runs})"
                )
    return extra


def load_extra(path: str | Path = EXTRA_FILE) -> tuple[ExtraRuns, dict[str, Any]]:
    """params.extra.yaml, validated, and its grid's params file as loaded (a mapping)."""
    raw = read_yaml(path)
    grid_name = raw.get("grid") if isinstance(raw, dict) else None
    spec = next((g for g in GRIDS if g.name == grid_name), None)
    base = read_yaml(spec.params_file) if spec is not None else {}
    return parse_extra(raw, base, source=str(path)), base


def block_raw(base: dict[str, Any], block: Block, extra: ExtraRuns | None = None) -> dict[str, Any]:
    """A block's params file: the grid's, with train.seeds the block's (and, for a configuration of
    params.extra.yaml's ``extra_configs``, that configuration added as written there)."""
    raw = copy.deepcopy(base)
    raw["train"]["seeds"] = list(block.seeds)
    if extra is not None and block.config in extra.extra_configs:
        config = extra.extra_configs[block.config].model_dump(exclude_unset=True)
        raw["configs"] = {**raw["configs"], block.config: config}
    return raw


def block_params_file(name: str, root: str = EXTRA_DIR) -> str:
    return f"{root}/params/{name}.yaml"
