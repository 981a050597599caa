"""Each grid's wall time on N cores (issue #63), from every train stage's measured cost.

Every train stage of dvc.yaml (the port grid's train@, the maddpg grid's train_maddpg@, the extra blocks'
train_extra@, the games grid's train_games@ and its extensions) and every run of issue #62's plan
(params.paper.yaml's games and screens, committed or not) is timed as benchmarks/train_speed.py times a
configuration: its real training loop over ``--episodes`` episodes at its own params with learning held off,
and the update rounds those episodes trigger on the buffer they filled, both scaled to the stage's length.
Stages of the same settings are timed once. Then, stages being independent and one a core (a stage is one
thread), the longest-first schedule's wall time on N cores (within 4/3 of the best schedule), and the longest
stage: no number of cores does better than it.

    python benchmarks/grid_wall_time.py                       # every grid, 1 to 64 cores
    python benchmarks/grid_wall_time.py --grids paper --episodes 10 --cores 1 2 16
    python benchmarks/grid_wall_time.py --grids paper --per-stage   # and each stage's predicted minutes
"""

from __future__ import annotations

import argparse
import json
import platform
import shlex
from collections import defaultdict

import torch
from train_speed import makespan, rollout, updates

from maddpgx.config import Params, load_params, parse_params
from maddpgx.machine import describe
from maddpgx.paper_params import PAPER_FILE, load_paper, paper_raw
from maddpgx.rl.train import configure_process

GROUPS = {"train": "port", "train_maddpg": "maddpg", "train_extra": "extra", "train_games": "games",
          "train_games_extension": "games", "train_paper": "paper", "train_paper_extension": "paper"}  # fmt: skip


def dvc_train_stages() -> dict[str, tuple[str, str]]:
    """Every train stage of dvc.yaml: its (params file, configuration), from its command."""
    from dvc.repo import Repo

    stages = {}
    with Repo(".") as repo:
        for stage in repo.index.stages:
            cmds = stage.cmd if isinstance(stage.cmd, list) else [stage.cmd]
            train = next((shlex.split(c) for c in cmds if "stages/train.py" in c), None)
            if train is not None:
                params = train[train.index("--params") + 1] if "--params" in train else "params.yaml"
                stages[stage.addressing] = (params, train[train.index("--config") + 1])
    return stages


def paper_runs() -> dict[str, tuple[Params, str]]:
    """Issue #62's planned runs (params.paper.yaml), trained or not."""
    paper, base = load_paper(PAPER_FILE)
    return {f"train_paper@{key}": (parse_params(paper_raw(base, run.game, run.setup, paper)), run.config)
            for key, run in paper.planned().items()}  # fmt: skip


def stage_minutes(params: Params, config: str, episodes: int) -> float:
    seeds = len(params.train.seeds)
    roll_s, result = rollout(params, config, seeds, episodes)
    upd_s = updates(params, result, episodes)
    return (roll_s + upd_s) * params.train.episodes / episodes / 60


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    grids = sorted(set(GROUPS.values()))
    parser.add_argument("--grids", nargs="+", default=grids, choices=grids)
    parser.add_argument("--episodes", type=int, default=20, help="timed per distinct stage, then scaled")
    parser.add_argument("--cores", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32, 64])
    parser.add_argument("--per-stage", action="store_true", help="also print each stage's predicted minutes alone")
    args = parser.parse_args()
    if args.episodes < 1 or min(args.cores) < 1:
        parser.error("--episodes and --cores must be at least 1")
    configure_process()
    runs: dict[str, tuple[Params, str]] = {}
    for address, (params_file, config) in dvc_train_stages().items():
        if GROUPS[address.split("@")[0]] in args.grids and not address.startswith("train_paper@"):
            runs[address] = (load_params(params_file), config)
    if "paper" in args.grids:
        runs.update(paper_runs())
    timed: dict[str, float] = {}
    minutes: dict[str, dict[str, float]] = defaultdict(dict)
    warmed = False
    for address, (params, config) in runs.items():
        train = params.train.model_dump(exclude={"seeds", "checkpoint_every"})
        shape = [params.env.model_dump(), train, len(params.train.seeds), params.config(config).model_dump()]
        settings = json.dumps(shape, sort_keys=True)
        if settings not in timed:
            if not warmed:  # the first run pays for imports and allocations
                rollout(params, config, 1, 2)
                warmed = True
            timed[settings] = stage_minutes(params, config, args.episodes)
        minutes[GROUPS[address.split("@")[0]]][address] = timed[settings]
    machine = describe()
    print(f"# {machine['cpu']} ({machine['vector_capability']}), {platform.machine()}, torch {torch.__version__}, 1 "
          f"thread a stage; {len(timed)} distinct stages timed over {args.episodes} episodes each, scaled")  # fmt: skip
    print("| grid | stages | CPU-hours | " + " | ".join(f"{n} cores" for n in args.cores) + " | longest stage |")
    print("|---|---|---|" + "---|" * len(args.cores) + "---|")
    for grid in args.grids:
        hours = [m / 60 for m in minutes[grid].values()]
        if not hours:
            continue
        walls = " | ".join(f"{makespan(hours, n):.1f} h" for n in args.cores)
        print(f"| {grid} | {len(hours)} | {sum(hours):.1f} | {walls} | {max(hours):.1f} h |", flush=True)
    if args.per_stage:
        print("\n| stage | predicted minutes, alone |\n|---|---|")
        for grid in args.grids:
            for address, m in minutes[grid].items():
                print(f"| `{address}` | {m:.0f} |")


if __name__ == "__main__":
    main()
