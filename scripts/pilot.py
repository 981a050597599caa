"""Train one calibration pilot of `normal` (issue #12); see data/calibration/pilots.yaml.

    python scripts/pilot.py port --out pilots/port                # full scale (params.yaml's episodes)
    python scripts/pilot.py port --episodes 5000 --out pilots/s   # a screen
    python scripts/pilot.py port_every_step --config pred --episodes 500 --out pilots/p   # another configuration
    python scripts/pilot.py port_every_step --episodes 1500 --out pilots/e --from-checkpoint
                                    # an unfinished screen: the episodes of its last checkpoint

The raw outputs go to OUT (params.yaml as run, CONFIG.parquet, models.pt); what the calibration
report keeps goes to reports/calibration/{full,screens}/: NAME.summary.csv (per seed and 500
episodes), NAME.greedy.csv (greedy episodes of the final policies), NAME.episode.png; with
--config other than normal, NAME.CONFIG.* (issue #19's pattern across configurations).
Resumes from OUT/checkpoints after a crash, as the train stage does.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import pandas as pd
import torch
from ruamel.yaml import YAML

from maddpgx.analysis.calibration import binned_summary
from maddpgx.atomic import atomic_path, check_writable, write_text
from maddpgx.calibration import pilot_params
from maddpgx.cli import guarded
from maddpgx.config import Params, read_yaml
from maddpgx.envs import make_batched_env
from maddpgx.errors import LogError
from maddpgx.logs import read_log, write_log
from maddpgx.pages import plots
from maddpgx.rl.learner import EnvSpec
from maddpgx.rl.rollout import greedy_stats, play_episode
from maddpgx.rl.train import CHECKPOINT_FILE, _as_frame, configure_process, train_config
from maddpgx.summary import episode_table, load_models


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", help="a pilot of data/calibration/pilots.yaml")
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--episodes", type=int, help="a screen: train this many episodes only")
    parser.add_argument("--config", default="normal", help="which configuration of params.yaml (default: normal)")
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--spec", default="data/calibration/pilots.yaml")
    parser.add_argument("--report-dir", type=Path, help="default: reports/calibration/full or .../screens")
    parser.add_argument("--summarise-only", action="store_true", help="no training: summarise OUT's log and models")
    unfinished = "no training: summarise the episodes of OUT's last checkpoint (an unfinished screen)"
    parser.add_argument("--from-checkpoint", action="store_true", help=unfinished)
    args = parser.parse_args()

    params = pilot_params(read_yaml(args.params), read_yaml(args.spec), args.name, args.episodes)
    config = args.config
    params.config(config)  # an unknown name fails here
    stem = args.name if config == "normal" else f"{args.name}.{config}"
    report = args.report_dir or Path("reports/calibration") / ("screens" if args.episodes else "full")
    for folder in (args.out, report):
        check_writable(folder)
    with atomic_path(args.out / "params.yaml") as tmp:
        YAML().dump(params.model_dump(mode="json"), tmp)
    configure_process()
    if args.summarise_only:
        log = read_log(args.out / f"{config}.parquet")
        models = load_models(args.out / "models.pt")
    elif args.from_checkpoint:
        log, models = checkpoint_episodes(params, config, args.out / "checkpoints" / CHECKPOINT_FILE)
    else:
        result = train_config(params, config, checkpoint_dir=args.out / "checkpoints")
        log, models = result.log, {"seeds": params.train.seeds, "agents": result.models}
        write_log(log, args.out / f"{config}.parquet")
        with atomic_path(args.out / "models.pt") as tmp:
            torch.save(models, tmp)
    write_text(report / f"{stem}.summary.csv", binned_summary(episode_table(log)).to_csv(index=False))
    greedy = greedy_stats(params, config, models)
    write_text(report / f"{stem}.greedy.csv", greedy.to_csv(index=False))
    # One greedy episode: of the seed whose prey does worst (a low-mode run, if there is one).
    worst = int(greedy["greedy_prey_reward"].to_numpy().argmin())
    label = f"{stem}, seed {params.train.seeds[worst]}"
    episode = plots.plot_episode(play_episode(params, config, models, seed_index=worst), label)
    plots.save(episode, report / f"{stem}.episode.png")
    if not args.from_checkpoint:  # an unfinished run may still resume from it
        shutil.rmtree(args.out / "checkpoints", ignore_errors=True)  # up to GBs; the outputs are written


def checkpoint_episodes(params: Params, config: str, path: Path) -> tuple[pd.DataFrame, dict[str, object]]:
    """The reward log of the episodes an unfinished run's checkpoint holds, and its policies then."""
    if not path.is_file():
        raise LogError(f"{path}: no checkpoint to summarise")
    state = torch.load(path, weights_only=True)
    done = int(state["episode"])
    env = make_batched_env(params.env, len(params.train.seeds))
    spec = EnvSpec.of(env, params.env)
    rewards, touches, entropy = (state[k][:done].numpy() for k in ("rewards", "touches", "entropy"))
    log = _as_frame(rewards, {"touches": touches}, entropy, params.train.seeds, spec)  # pilots play simple_tag
    nets = ("actor", "critic", "target_actor", "target_critic", "approximator")
    agents = {name: {k: v for k, v in agent.items() if k in nets} for name, agent in state["learner"]["agents"].items()}
    print(f"{path}: {done:,} of {params.train.episodes:,} episodes", file=sys.stderr)
    return log, {"seeds": params.train.seeds, "agents": agents}


if __name__ == "__main__":
    sys.exit(main())
