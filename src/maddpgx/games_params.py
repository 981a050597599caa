"""The games' params files (issue #42): a grid's recipe on each game of params.games.yaml.

params.games.yaml names a grid (its params file gives ``train``), the games and the configurations,
whose sides are named ``adversary`` and ``good``. A game's params file is the grid's with ``env`` the
game's (simple_tag keeps the grid's own env; another game takes mpe2's sizes on its vector twin, and the
grid's episode length) and ``configs`` these, sides renamed to the game's (``SIDES``); the grid's
report and crossplay sections, which name simple_tag's configurations, are left out.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field

from maddpgx.config import SIDES, PositiveInt, RunConfig, Scenario, _Strict, parse_params, read_yaml, validate_mapping
from maddpgx.errors import ParamsError
from maddpgx.grids import grid, known_grid

GAMES_FILE = "params.games.yaml"
GAMES_DIR = "data/games/params"
GENERIC_SIDES = ("adversary", "good")
TEAMS_FILE = "params.teams.yaml"
TEAMS_DIR = "data/teams/params"


class TrainedRun(_Strict):
    """One train stage of the games grid (dvc.yaml: ``train_games@<game>-<config>``)."""

    game: Scenario
    config: str


class Extension(_Strict):
    """Seeds ``first`` .. ``last`` of a trained configuration, beyond its params' train.seeds: the plan's
    internal pilot extends a comparison this way (dvc.yaml: ``train_games_extension@<key>``)."""

    game: Scenario
    config: str
    first: Annotated[int, Field(ge=0)]
    last: Annotated[int, Field(ge=0)]

    @property
    def seeds(self) -> list[int]:
        return list(range(self.first, self.last + 1))

    @property
    def block(self) -> str:
        """The folder its outputs go to under the game's summary (and its params file's suffix)."""
        return f"seeds{self.first}-{self.last}"


Positive = Annotated[float, Field(gt=0.0)]


class PlannedComparison(_Strict):
    """One of data/games_plan.md's comparisons: ``treated`` against ``baseline``, paired by seed, where
    ``side`` is the side whose algorithm differs (better is better for it)."""

    family: Literal["A", "B", "C"]
    treated: str
    baseline: str
    side: Literal["adversary", "good"]


class Deltas(_Strict):
    share: Positive  # a share of episodes (successes, the two counts)
    reward: Positive  # a team's summed reward per episode (simple_push)
    touches: Positive  # touches per episode (simple_tag)


class GamesPlan(_Strict):
    """data/games_plan.md's reading (stage games): every value is the plan's, none defaulted."""

    runs: PositiveInt  # N: seeds 0 .. runs-1
    max_runs: PositiveInt  # the cap of the internal pilot's extension
    window: PositiveInt  # the last training episodes read (the primary window)
    greedy_episodes: PositiveInt
    alpha: Annotated[float, Field(gt=0.0, lt=0.5)]
    delta: Deltas
    thresholds: dict[Scenario, Annotated[list[Positive], Field(min_length=1)]]  # the stated one first
    grid_runs: dict[Scenario, dict[str, str]]  # a game's configuration read from its grid's runs
    comparisons: Annotated[list[PlannedComparison], Field(min_length=1)]


class GamesCrossplay(_Strict):
    """Cross-play within each game (stage games_crossplay): greedy episodes per pairing of seeds, and the
    seed its worlds' resets derive from (maddpgx.analysis.crossplay.pair_seed)."""

    episodes: PositiveInt
    seed: Annotated[int, Field(ge=0)]


class GamesProbe(_Strict):
    """#36's two links on the games grid's MADDPGX configurations (stage games_probe, maddpgx.analysis.probe):
    episodes per seed and condition, and the seed its resets and shuffle derive from."""

    episodes: Annotated[int, Field(ge=2)]  # the shuffle needs another episode to read
    seed: Annotated[int, Field(ge=0)]


class GamesParams(_Strict):
    grid: str
    games: Annotated[list[Scenario], Field(min_length=1)]
    configs: Annotated[dict[str, RunConfig], Field(min_length=1)]
    # Issue #51: the configurations each game's grid trains (data/games_plan.md), and those trained so far.
    grid_configs: dict[Scenario, list[str]] = Field(default_factory=dict)
    trained: dict[str, TrainedRun] = Field(default_factory=dict)
    # More seeds of a trained configuration (the plan's extension to max_runs), one line as each trains.
    extensions: dict[str, Extension] = Field(default_factory=dict)
    plan: GamesPlan | None = None
    crossplay: GamesCrossplay | None = None
    probe: GamesProbe | None = None


class TeamsParams(_Strict):
    """params.teams.yaml: the one-team (cooperative) games (issue #61), each on a grid's recipe with these
    configurations, whose one side is ``good`` (every agent of such a game is mpe2's good agent)."""

    grid: str
    games: Annotated[list[Scenario], Field(min_length=1)]
    configs: Annotated[dict[str, RunConfig], Field(min_length=1)]


def load_teams(path: str | Path = TEAMS_FILE) -> tuple[TeamsParams, dict[str, Any]]:
    """params.teams.yaml, validated, and its grid's params file as loaded (a mapping)."""
    source = str(path)
    teams = validate_mapping(TeamsParams, read_yaml(path), source, "grid, games and configs")
    known_grid(teams.grid, source)
    for i, game in enumerate(teams.games):
        if len(SIDES[game]) != 1:
            raise ParamsError(f"{source}: games.{i}: {game} has two sides ({', '.join(SIDES[game])}); "
                              f"its configurations are {GAMES_FILE}'s")  # fmt: skip
    if len(set(teams.games)) != len(teams.games):
        raise ParamsError(f"{source}: games lists a game twice")
    for name, config in teams.configs.items():
        if config.sides != ("good",):
            raise ParamsError(f"{source}: configs.{name} names sides {', '.join(config.sides)}; name good alone")
    return teams, read_yaml(grid(teams.grid).params_file)


def team_raw(base: dict[str, Any], game: str, teams: TeamsParams) -> dict[str, Any]:
    """Team game ``game``'s params file: ``base`` (the grid's params) with the game's env (mpe2's sizes, on its
    vector twin, the grid's episode length) and the configurations; MADDPGX's left out on a game of one agent
    (``simple``: nobody to approximate)."""
    raw = {"train": copy.deepcopy(base["train"])} if "train" in base else {}
    raw["env"] = twin_env(base, game)
    raw["configs"] = {name: config.model_dump(exclude_unset=True) for name, config in teams.configs.items()
                      if not (game == "simple" and config.side("good").algo == "maddpgx")}  # fmt: skip
    parse_params(raw, source=f"{game_params_file(game, TEAMS_DIR)} (from {TEAMS_FILE})")  # it validates as written
    return raw


def stage_key(game: str, config: str) -> str:
    """A games-grid train stage's key in ``trained`` (and its dvc.yaml name, ``train_games@<key>``)."""
    return f"{game}-{config}"


def extension_key(game: str, config: str, first: int, last: int) -> str:
    """An extension's key in ``extensions`` (and its dvc.yaml name, ``train_games_extension@<key>``)."""
    return f"{stage_key(game, config)}-seeds{first}-{last}"


def parse_games(raw: Any, source: str = GAMES_FILE) -> GamesParams:
    games = validate_mapping(GamesParams, raw, source, "grid, games and configs")
    known_grid(games.grid, source)
    if len(set(games.games)) != len(games.games):
        raise ParamsError(f"{source}: games lists a game twice")
    for name, config in games.configs.items():
        if config.sides != GENERIC_SIDES:
            sides = ", ".join(config.sides)
            raise ParamsError(f"{source}: configs.{name} names sides {sides}; name adversary and good")
    for game, names in games.grid_configs.items():
        if game not in games.games:
            raise ParamsError(f"{source}: grid_configs.{game} is not one of games ({', '.join(games.games)})")
        for name in names:
            if name not in games.configs:
                raise ParamsError(f"{source}: grid_configs.{game} names {name!r}, not one of configs")
        if len(set(names)) != len(names):
            raise ParamsError(f"{source}: grid_configs.{game} lists a configuration twice")
    for key, run in games.trained.items():
        if run.config not in games.grid_configs.get(run.game, []):
            raise ParamsError(f"{source}: trained.{key}: {run.config} is not in grid_configs.{run.game}")
        if key != stage_key(run.game, run.config):
            raise ParamsError(f"{source}: trained.{key} must be named {stage_key(run.game, run.config)}")
    _check_extensions(games, source)
    if games.plan is not None:
        _check_plan(games.plan, games, source)
    return games


def _check_extensions(games: GamesParams, source: str) -> None:
    seeds: dict[tuple[str, str], set[int]] = {}
    for key, ext in games.extensions.items():
        where = f"{source}: extensions.{key}"
        if stage_key(ext.game, ext.config) not in games.trained:
            raise ParamsError(f"{where}: {stage_key(ext.game, ext.config)} is not in trained; extend a trained "
                              "configuration")  # fmt: skip
        if ext.last < ext.first:
            raise ParamsError(f"{where}: last ({ext.last}) is below first ({ext.first})")
        if key != extension_key(ext.game, ext.config, ext.first, ext.last):
            raise ParamsError(f"{where} must be named {extension_key(ext.game, ext.config, ext.first, ext.last)}")
        if games.plan is not None and ext.last >= games.plan.max_runs:
            raise ParamsError(f"{where}: seed {ext.last} is past plan.max_runs ({games.plan.max_runs} runs)")
        taken = seeds.setdefault((ext.game, ext.config), set())
        if taken & set(ext.seeds):
            raise ParamsError(f"{where}: seeds {sorted(taken & set(ext.seeds))} are another extension's")
        taken |= set(ext.seeds)


def _check_plan(plan: GamesPlan, games: GamesParams, source: str) -> None:
    if plan.max_runs < plan.runs:
        raise ParamsError(f"{source}: plan.max_runs ({plan.max_runs}) is below plan.runs ({plan.runs})")
    for i, c in enumerate(plan.comparisons):
        for name in (c.treated, c.baseline):
            if name not in games.configs:
                raise ParamsError(f"{source}: plan.comparisons.{i} names {name!r}, not one of configs")
        if c.treated == c.baseline:
            raise ParamsError(f"{source}: plan.comparisons.{i} compares {c.treated} with itself")
    for game, names in plan.grid_runs.items():
        for name in names:
            if name not in games.configs:
                raise ParamsError(f"{source}: plan.grid_runs.{game} names {name!r}, not one of configs")


def load_games(path: str | Path = GAMES_FILE) -> tuple[GamesParams, dict[str, Any]]:
    """params.games.yaml, validated, and its grid's params file as loaded (a mapping)."""
    games = parse_games(read_yaml(path), source=str(path))
    base = read_yaml(grid(games.grid).params_file)
    grid_seeds = set(parse_params(base, source=grid(games.grid).params_file).train.seeds)
    for key, ext in games.extensions.items():
        if grid_seeds & set(ext.seeds):
            raise ParamsError(f"{path}: extensions.{key}: seeds {sorted(grid_seeds & set(ext.seeds))} are "
                              f"the grid's own train.seeds")  # fmt: skip
    return games, base


def game_raw(base: dict[str, Any], game: str, games: GamesParams) -> dict[str, Any]:
    """Game ``game``'s params file: ``base`` (the grid's params) with the game's env and configurations."""
    raw = {key: copy.deepcopy(base[key]) for key in ("env", "train") if key in base}
    if game != "simple_tag":
        raw["env"] = twin_env(base, game)
    rename = dict(zip(GENERIC_SIDES, SIDES[game], strict=True))
    raw["configs"] = {
        name: {rename[side]: value for side, value in config.model_dump(exclude_unset=True).items()}
        for name, config in games.configs.items()
    }
    parse_params(raw, source=f"{game_params_file(game)} (from {GAMES_FILE})")  # it validates as written
    return raw


def twin_env(base: dict[str, Any], game: str) -> dict[str, Any]:
    """A game's env section beside simple_tag's grid params ``base``: mpe2's own sizes on its vector twin, with
    the grid's episode length."""
    env = base.get("env") or {}
    return {"scenario": game, "backend": "vector", **{k: env[k] for k in ("max_cycles",) if k in env}}


def game_params_file(game: str, root: str = GAMES_DIR) -> str:
    return f"{root}/{game}.yaml"


def extension_raw(game_params: dict[str, Any], ext: Extension) -> dict[str, Any]:
    """An extension's params file: its game's (``game_raw``) with train.seeds its seeds."""
    raw = copy.deepcopy(game_params)
    raw["train"] = {**raw.get("train", {}), "seeds": ext.seeds}
    return raw


def extension_params_file(ext: Extension, root: str = GAMES_DIR) -> str:
    return f"{root}/{ext.game}-{ext.block}.yaml"
