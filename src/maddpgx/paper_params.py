"""The MADDPG paper's setup (issue #62; data/paper_plan.md): params.paper.yaml's params files.

params.paper.yaml names a grid (its params file gives ``train``: openai/maddpg's learner), the *setup* the
plan fixed on top of it (the original action pathway, the original MPE's rewards, 60,000 episodes,
openai/maddpg's target-update order), the games with the configurations each trains, and the *screens*:
each one departure from the setup, back toward #51's recipe, trained on a game's screened configurations.

A run's params file is ``data/paper/params/<game>-<setup>.yaml``, where ``setup`` is ``openai`` (the plan's
setup) or a screen's name; its train stage is ``train_paper@<game>-<setup>-<config>`` (dvc.yaml), listed in
``paper_runs`` once its outputs are committed, so that a fresh clone trains nothing.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field

from maddpgx.config import (
    SIDES,
    TAG_ONLY,
    PositiveInt,
    RunConfig,
    Scenario,
    _Strict,
    parse_params,
    read_yaml,
    validate_mapping,
)
from maddpgx.errors import ParamsError
from maddpgx.games_params import GENERIC_SIDES, Extension, twin_env
from maddpgx.grids import grid, known_grid

PAPER_FILE = "params.paper.yaml"
PAPER_DIR = "data/paper/params"
SETUP = "openai"  # the plan's setup, as a run's ``setup``; every other is a screen's name


class Overrides(_Strict):
    """Keys set over the grid's params: ``env`` and ``train`` sections (each validated in the files written)."""

    env: dict[str, Any] = Field(default_factory=dict)
    train: dict[str, Any] = Field(default_factory=dict)


class PaperRun(_Strict):
    """One train stage (dvc.yaml: ``train_paper@<game>-<setup>-<config>``)."""

    game: Scenario
    setup: str
    config: str


class PaperExtension(Extension):
    """Seeds ``first`` .. ``last`` of a committed run, beyond its params' train.seeds: the plan's internal pilot
    extends a comparison this way (dvc.yaml: ``train_paper_extension@<key>``; its files under the run's
    summary folder's ``seeds<first>-<last>/``)."""

    setup: str


Positive = Annotated[float, Field(gt=0.0)]
# The plan's measures (data/paper_plan.md; maddpgx.analysis.paper computes them), each better for one side.
PAPER_MEASURES = ("target_reached", "distance", "collisions", "touches", "good_success", "adversary_success",
                  "bob_over_eve")  # fmt: skip


class PaperFigure(_Strict):
    """One of the MADDPG paper's figures, in our measure's units (a share 0-1, a distance, a count)."""

    game: Scenario
    measure: str
    config: str
    value: float


class PaperComparison(_Strict):
    """``treated`` against ``baseline`` on ``game``, paired by seed; ``side`` changed its algorithm.
    ``direction``: the paper's figures order it (a game's direction verdict reads these)."""

    game: Scenario
    treated: str
    baseline: str
    side: Literal["adversary", "good"]
    measure: str
    primary: bool = True
    direction: bool = False


class PaperPlan(_Strict):
    """data/paper_plan.md's reading: every value is the plan's, none defaulted."""

    runs: PositiveInt
    max_runs: PositiveInt
    stochastic_episodes: PositiveInt  # the primary window: the policies sampled as in training
    greedy_episodes: PositiveInt
    window: PositiveInt  # the last training episodes read
    alpha: Annotated[float, Field(gt=0.0, lt=0.5)]
    delta: dict[str, Positive]
    figures: Annotated[list[PaperFigure], Field(min_length=1)]
    comparisons: Annotated[list[PaperComparison], Field(min_length=1)]
    # Each screened game's measures its screens are read on (simple_tag: touches; a revision adds a game).
    screen_measures: dict[Scenario, Annotated[list[str], Field(min_length=1)]]


class PaperParams(_Strict):
    grid: str
    setup: Overrides  # data/paper_plan.md's setup, on every game
    game_env: dict[Scenario, dict[str, Any]] = Field(default_factory=dict)  # the setup's keys of one game
    # Two-team games' configurations (sides adversary and good) and one-team games' (side good).
    configs: Annotated[dict[str, RunConfig], Field(min_length=1)]
    team_configs: dict[str, RunConfig] = Field(default_factory=dict)
    games: Annotated[dict[Scenario, Annotated[list[str], Field(min_length=1)]], Field(min_length=1)]
    screens: dict[str, Overrides] = Field(default_factory=dict)  # each one departure from the setup
    screen_games: dict[Scenario, list[str]] = Field(default_factory=dict)  # a game's screened configurations
    paper_runs: dict[str, PaperRun] = Field(default_factory=dict)
    # More seeds of a committed run (the pilot's extension to plan.max_runs), one line as each is committed.
    paper_extensions: dict[str, PaperExtension] = Field(default_factory=dict)
    # What git keeps of a run's 60,000 episodes (maddpgx.compact): each team's action entropy as the mean
    # over blocks of this many episodes, the rest per episode.
    entropy_block: PositiveInt = 100
    plan: PaperPlan | None = None

    def configs_of(self, game: str) -> dict[str, RunConfig]:
        """The configurations a game's runs may name: a one-team game's ``team_configs``, else ``configs``."""
        return self.team_configs if len(SIDES[game]) == 1 else self.configs

    def screens_of(self, game: str) -> list[str]:
        """The screens a game trains: none unless it is screened; every one on simple_tag; elsewhere every one
        but those that set only simple_tag's keys (``shaped``: nothing to depart from there)."""
        if game not in self.screen_games:
            return []
        return [name for name, screen in self.screens.items() if game == "simple_tag" or not _tag_only(screen)]

    def setups(self, game: str) -> list[str]:
        """The setups a game's params files are written for: the plan's, and each of its screens."""
        return [SETUP, *self.screens_of(game)]

    def locate(self, key: str, params_dir: str = PAPER_DIR) -> tuple[PaperRun, str, str, str]:
        """A committed run's or extension's run (game, setup, config), its folder under the summary folder
        (``<game>-<setup>``, an extension's ``<game>-<setup>/seeds<first>-<last>``), its params file and its
        train stage; a key that is neither is a ParamsError naming the committed ones."""
        if key in self.paper_runs:
            run = self.paper_runs[key]
            params_file = paper_params_file(run.game, run.setup, params_dir)
            return run, f"{run.game}-{run.setup}", params_file, f"train_paper@{key}"
        if key in self.paper_extensions:
            ext = self.paper_extensions[key]
            run = PaperRun(game=ext.game, setup=ext.setup, config=ext.config)
            return (run, f"{ext.game}-{ext.setup}/{ext.block}", extension_params_file(ext, params_dir),
                    f"train_paper_extension@{key}")  # fmt: skip
        known = ", ".join([*self.paper_runs, *self.paper_extensions]) or "none yet"
        raise ParamsError(f"{PAPER_FILE}: paper_runs has no {key}, nor paper_extensions (trained: {known})")

    def planned(self) -> dict[str, PaperRun]:
        """Every run the plan trains, by stage key: the grid's, then the screens'."""
        runs = [PaperRun(game=g, setup=SETUP, config=c) for g, names in self.games.items() for c in names]
        runs += [PaperRun(game=g, setup=s, config=c) for g, names in self.screen_games.items()
                 for s in self.screens_of(g) for c in names]  # fmt: skip
        return {stage_key(r.game, r.setup, r.config): r for r in runs}


def _tag_only(screen: Overrides) -> bool:
    """A screen of simple_tag's env keys alone."""
    return not screen.train and bool(screen.env) and all(k in TAG_ONLY for k in screen.env)


def stage_key(game: str, setup: str, config: str) -> str:
    """A paper run's key in ``paper_runs`` (and its dvc.yaml name, ``train_paper@<key>``)."""
    return f"{game}-{setup}-{config}"


def extension_key(ext: PaperExtension) -> str:
    """An extension's key in ``paper_extensions`` (its dvc.yaml name: ``train_paper_extension@<key>``)."""
    return f"{stage_key(ext.game, ext.setup, ext.config)}-{ext.block}"


def paper_params_file(game: str, setup: str, root: str = PAPER_DIR) -> str:
    return f"{root}/{game}-{setup}.yaml"


def parse_paper(raw: Any, source: str = PAPER_FILE) -> PaperParams:
    paper = validate_mapping(PaperParams, raw, source, "grid, setup, configs and games")
    known_grid(paper.grid, source)
    for name, config in paper.configs.items():
        if config.sides != GENERIC_SIDES:
            sides = ", ".join(config.sides)
            raise ParamsError(f"{source}: configs.{name} names sides {sides}; name adversary and good")
    for name, config in paper.team_configs.items():
        if config.sides != ("good",):
            raise ParamsError(f"{source}: team_configs.{name} names sides {', '.join(config.sides)}; name good alone")
    if SETUP in paper.screens:
        raise ParamsError(f"{source}: screens.{SETUP}: {SETUP} is the setup's own name; name the screen otherwise")
    for section, games in (("games", paper.games), ("screen_games", paper.screen_games)):
        for game, names in games.items():
            known = paper.configs_of(game)
            kind = "team_configs" if known is paper.team_configs else "configs"
            for name in names:
                if name not in known:
                    raise ParamsError(f"{source}: {section}.{game} names {name!r}, not one of {kind}")
            if len(set(names)) != len(names):
                raise ParamsError(f"{source}: {section}.{game} lists a configuration twice")
    for game in paper.game_env:
        if game not in paper.games:
            raise ParamsError(f"{source}: game_env.{game} is not one of games ({', '.join(paper.games)})")
    for game in paper.screen_games:
        if game not in paper.games:
            raise ParamsError(f"{source}: screen_games.{game} is not one of games ({', '.join(paper.games)})")
    if paper.plan is not None:
        _check_plan(paper.plan, paper, source)
    _check_extensions(paper, source)
    planned = paper.planned()
    for key, run in paper.paper_runs.items():
        if stage_key(run.game, run.setup, run.config) != key:
            raise ParamsError(f"{source}: paper_runs.{key} must be named {stage_key(run.game, run.setup, run.config)}")
        if key not in planned:
            raise ParamsError(f"{source}: paper_runs.{key} is not a run of the plan (games, or screen_games x screens)")
    return paper


def _check_extensions(paper: PaperParams, source: str) -> None:
    taken: dict[str, set[int]] = {}
    for key, ext in paper.paper_extensions.items():
        where, run = f"{source}: paper_extensions.{key}", stage_key(ext.game, ext.setup, ext.config)
        if key != extension_key(ext):
            raise ParamsError(f"{where} must be named {extension_key(ext)}")
        if run not in paper.paper_runs:
            raise ParamsError(f"{where}: {run} is not in paper_runs; extend a committed run")
        if ext.last < ext.first:
            raise ParamsError(f"{where}: last ({ext.last}) is below first ({ext.first})")
        if paper.plan is not None and (ext.first < paper.plan.runs or ext.last >= paper.plan.max_runs):
            raise ParamsError(f"{where}: seeds {ext.first}-{ext.last} are not within the pilot's "
                              f"{paper.plan.runs}-{paper.plan.max_runs - 1} (plan.runs, plan.max_runs)")  # fmt: skip
        seen = taken.setdefault(run, set())
        if seen & set(ext.seeds):
            raise ParamsError(f"{where}: seeds {sorted(seen & set(ext.seeds))} are another extension's")
        seen |= set(ext.seeds)


def _check_plan(plan: PaperPlan, paper: PaperParams, source: str) -> None:
    if plan.max_runs < plan.runs:
        raise ParamsError(f"{source}: plan.max_runs ({plan.max_runs}) is below plan.runs ({plan.runs})")
    for measure in plan.delta:
        if measure not in PAPER_MEASURES:
            raise ParamsError(f"{source}: plan.delta.{measure} is not a measure ({', '.join(PAPER_MEASURES)})")
    for section, rows in (("figures", plan.figures), ("comparisons", plan.comparisons)):
        for i, row in enumerate(rows):
            where = f"{source}: plan.{section}.{i}"
            if row.game not in paper.games:
                raise ParamsError(f"{where}: {row.game} is not one of games")
            if row.measure not in plan.delta:
                raise ParamsError(f"{where}: measure {row.measure!r} has no plan.delta")
            configs = [row.config] if isinstance(row, PaperFigure) else [row.treated, row.baseline]
            for config in configs:
                if config not in paper.games[row.game]:
                    raise ParamsError(f"{where}: {config!r} is not one of games.{row.game}")
    for game in paper.screen_games:
        if game not in plan.screen_measures:
            raise ParamsError(f"{source}: plan.screen_measures has no {game}: what are its screens read on?")
    for game, measures in plan.screen_measures.items():
        if game not in paper.screen_games:
            raise ParamsError(f"{source}: plan.screen_measures.{game} is not one of screen_games")
        figured = {f.measure for f in plan.figures if f.game == game}
        for measure in measures:
            if measure not in figured:
                raise ParamsError(f"{source}: plan.screen_measures.{game}: {measure!r} is not one of its figures' "
                                  f"measures ({', '.join(sorted(figured))})")  # fmt: skip


def load_paper(path: str | Path = PAPER_FILE) -> tuple[PaperParams, dict[str, Any]]:
    """params.paper.yaml, validated, and its grid's params file as loaded (a mapping)."""
    paper = parse_paper(read_yaml(path), source=str(path))
    return paper, read_yaml(grid(paper.grid).params_file)


def extension_raw(run_raw: dict[str, Any], ext: PaperExtension, run_seeds: list[int]) -> dict[str, Any]:
    """An extension's params file: its run's (``paper_raw``) with train.seeds its seeds, which must not be
    the run's own ``run_seeds``."""
    if set(run_seeds) & set(ext.seeds):
        raise ParamsError(f"{PAPER_FILE}: paper_extensions.{extension_key(ext)}: seeds "
                          f"{sorted(set(run_seeds) & set(ext.seeds))} are the run's own train.seeds")  # fmt: skip
    raw = copy.deepcopy(run_raw)
    raw["train"] = {**raw.get("train", {}), "seeds": ext.seeds}
    return raw


def extension_params_file(ext: PaperExtension, root: str = PAPER_DIR) -> str:
    return f"{root}/{ext.game}-{ext.setup}-{ext.block}.yaml"


def paper_raw(base: dict[str, Any], game: str, setup: str, paper: PaperParams) -> dict[str, Any]:
    """The params file of ``game`` on ``setup``: ``base`` (the grid's params) with the game's env (simple_tag: the
    grid's own), the plan's setup, the game's setup keys, then the screen's departure (``setup`` not the plan's),
    and the game's configurations, sides named as the game names them."""
    raw = {key: copy.deepcopy(base[key]) for key in ("env", "train") if key in base}
    if game != "simple_tag":
        raw["env"] = twin_env(base, game)
    screen = paper.screens[setup] if setup != SETUP else Overrides()
    if game != "simple_tag" and (tag_keys := [k for k in TAG_ONLY if k in screen.env]):
        raise ParamsError(f"{PAPER_FILE}: screens.{setup} sets {', '.join(tag_keys)}, simple_tag's; "
                          f"it would do nothing on {game}")  # fmt: skip
    for overrides in (paper.setup, Overrides(env=paper.game_env.get(game, {})), screen):
        raw["env"] = {**raw.get("env", {}), **overrides.env}
        raw["train"] = {**raw.get("train", {}), **overrides.train}
    sides = GENERIC_SIDES if len(SIDES[game]) == 2 else ("good",)
    rename = dict(zip(sides, SIDES[game], strict=True))
    names = paper.games[game] if setup == SETUP else paper.screen_games[game]
    configs = paper.configs_of(game)
    raw["configs"] = {}
    for name in names:
        raw["configs"][name] = {
            rename[side]: value for side, value in configs[name].model_dump(exclude_unset=True).items()
        }
    parse_params(raw, source=f"{paper_params_file(game, setup)} (from {PAPER_FILE})")  # it validates as written
    return raw
