"""Train one configuration over all its seeds in lockstep, and produce its reward log.

One process, one batched env of S worlds (one per run seed), one learner whose
networks, optimizers and buffer carry a leading seed dimension. The schedule is
original MADDPG's: an update round every ``update_every`` env steps once the
buffer holds ``warmup_steps`` transitions.

With a checkpoint directory, the run saves a checkpoint every
``train.checkpoint_every`` episodes and, started again after a crash, resumes from
the last good one; the finished log is identical to an uninterrupted run's.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import torch
from tqdm import tqdm

from maddpgx.config import Params
from maddpgx.envs import make_batched_env
from maddpgx.envs.mpe2_tag import env_seeds
from maddpgx.errors import NumericsError, ParamsError
from maddpgx.rl import checkpoint
from maddpgx.rl.learner import EnvSpec, Learner
from maddpgx.rl.replay import ReplayBuffer

CHECKPOINT_FILE = "state.pt"


@dataclass
class TrainResult:
    log: pd.DataFrame
    models: dict[str, object]  # state_dicts per agent, tensors stacked over seeds
    learner: Learner
    buffer: ReplayBuffer


def configure_process() -> None:
    """What a training process sets once, before it trains (the train stage and the benchmarks do).

    * One intra-op thread: the networks are small (extra threads only spin), and parallelism
      comes from running configurations side by side (``make repro JOBS=N``).
    * Denormals flush to zero: Adam's moment estimates decay into the denormal range wherever
      gradients stay zero (dead ReLUs, one-sample online approximator steps), and x86 arithmetic
      on denormals takes microcode assists; Adam's foreach steps ran ~3x slower. Only values
      below 1.2e-38 are affected.
    """
    torch.set_num_threads(1)
    torch.set_flush_denormal(True)


def _stderr(message: str) -> None:
    print(message, file=sys.stderr)


def train_config(
    params: Params,
    name: str,
    progress: bool | None = None,
    checkpoint_dir: str | Path | None = None,
    notify: Callable[[str], None] = _stderr,
    progress_every_s: float = 180.0,
    progress_line: Callable[[str], None] = _stderr,
) -> TrainResult:
    """Train configuration ``name``; ``notify`` gets the resume and checkpoint messages.

    ``progress=None`` shows a bar on a TTY and otherwise (a CI or nohup log) a ``progress_line``
    every ``progress_every_s`` seconds and at the end: episode, elapsed, ETA."""
    config = params.config(name)
    tp, ep = params.train, params.env
    seeds, dev = tp.seeds, tp.device
    if dev == "cuda" and not torch.cuda.is_available():
        raise ParamsError("params.yaml: train.device is cuda, but torch finds no CUDA device on this machine")
    env = make_batched_env(ep, len(seeds))
    spec = EnvSpec.of(env, ep)
    learner = Learner(config, tp, spec, seeds)
    capacity = min(tp.buffer_size, tp.episodes * ep.max_cycles)
    buffer = ReplayBuffer(len(seeds), capacity, spec.obs_dims, spec.act_dims, dev, episode_length=ep.max_cycles)

    n_agents = len(spec.agents)
    rewards = np.zeros((tp.episodes, len(seeds), n_agents), dtype=np.float64)
    # What the log keeps of each episode beside rewards: simple_tag's touches (simple_spread's agent-agent
    # contacts), summed over its steps; another game's outcome for its good team and its adversaries
    # (VectorGame.outcome; a one-team game's for its one team) and their distances from it
    # (VectorGame.distances), at its end.
    tag = ep.scenario == "simple_tag"
    sides = len(ep.sides)
    touches = np.zeros((tp.episodes, len(seeds)), dtype=np.int64)
    outcome = np.zeros((tp.episodes, len(seeds), sides), dtype=bool)
    distance = np.zeros((tp.episodes, len(seeds), sides), dtype=np.float64)
    distance_sum = np.zeros((tp.episodes, len(seeds)), dtype=np.float64)  # a one-team game's, over the steps
    entropy = np.zeros((tp.episodes, len(seeds), n_agents), dtype=np.float64)
    adversaries, good = ep.sides[0], ep.sides[-1]  # e.g. predator, prey; a one-team game's good, twice
    good_idx = [i for i, t in enumerate(spec.teams) if t == good]
    adversary_idx = [i for i, t in enumerate(spec.teams) if t == adversaries and sides == 2]

    ckpt_path = Path(checkpoint_dir) / CHECKPOINT_FILE if checkpoint_dir is not None else None
    checkpoints = None
    if ckpt_path is not None:
        checkpoints = checkpoint.Checkpointer(ckpt_path, checkpoint.run_fingerprint(params, name), notify)
    start = 0
    state = checkpoints.load() if checkpoints is not None else None
    if state is not None:
        start = int(state["episode"])
        learner.load_training_state(state["learner"])
        buffer.load_state_dict(state["buffer"])
        env.set_rng_states(state["env_rng"])
        rewards[:start] = state["rewards"].numpy()
        touches[:start] = state["touches"].numpy()
        if not tag:
            outcome[:start] = state["outcome"].numpy()
            distance[:start] = state["distance"].numpy()
        if sides == 1:
            distance_sum[:start] = state["distance_sum"].numpy()
        entropy[:start] = state["entropy"].numpy()

    def check(values: torch.Tensor | np.ndarray, agent: str, quantity: str, episode: int) -> None:
        finite = np.isfinite(values) if isinstance(values, np.ndarray) else torch.isfinite(values).cpu().numpy()
        if not finite.all():  # the fast path is one reduction; find the seed only on failure
            seed = seeds[int(np.flatnonzero(~finite.reshape(len(seeds), -1).all(1))[0])]
            raise NumericsError(
                f"{name}: non-finite {quantity} for seed {seed}, agent {agent}, episode {episode}; "
                "the last good checkpoint is kept"
            )

    disable = None if progress is None else not progress
    bar = tqdm(
        range(start, tp.episodes),
        desc=name,
        unit="ep",
        disable=disable,
        file=sys.stderr,
        initial=start,
        total=tp.episodes,
    )
    steps = start * ep.max_cycles  # env steps so far: every episode has max_cycles
    progress_lines = progress is None and bar.disable
    started = last_line = time.monotonic()
    for episode in bar:
        obs_np = np.concatenate(env.reset(env_seeds(seeds)) if episode == 0 else env.reset(), axis=1)
        ep_entropy = np.zeros((len(seeds), n_agents))
        learner.start_episode()
        for _ in range(ep.max_cycles):
            # One packed row per seed, (o, a, r, o'), is built in numpy and moved to the device once.
            acting = learner.act(torch.from_numpy(obs_np).to(dev).split(spec.obs_dims, dim=-1))
            stepped = env.step(acting.env_actions)  # simple_tag's also holds its touches, simple_spread's its contacts
            next_list, step_rewards = stepped[0], stepped[1]
            next_np = np.concatenate(next_list, axis=1)
            if not np.isfinite(next_np).all():  # one reduction; name the agent only on failure
                for agent, o in zip(spec.agents, next_list, strict=True):
                    check(o, agent, "observation", episode)
            check(step_rewards, "all", "reward", episode)
            row_np = np.concatenate(
                [obs_np, learner.packed(acting.actions), step_rewards.astype(np.float32), next_np], axis=1
            )
            row = torch.from_numpy(row_np).to(dev)
            buffer.add_row(row)
            if learner.online:  # views of the row only where online approximators need them
                step = buffer.fields(row)
                learner.observe(step.obs, step.actions)
            steps += 1
            if steps % tp.update_every == 0 and buffer.size >= max(tp.warmup_steps, tp.batch_size):
                for (agent, quantity), values in learner.update(buffer).items():
                    check(values, agent, quantity, episode)
            rewards[episode] += step_rewards
            if len(stepped) > 2:
                touches[episode] += stepped[2]
            if sides == 1:
                distance_sum[episode] += env.distances()[0]  # type: ignore[union-attr]
            ep_entropy += acting.entropy
            obs_np = next_np
        entropy[episode] = ep_entropy / ep.max_cycles
        if not tag:
            outcome[episode] = np.stack(env.outcome(), axis=-1)  # type: ignore[union-attr]
            distance[episode] = np.stack(env.distances(), axis=-1)  # type: ignore[union-attr]
        done = episode + 1
        if checkpoints is not None and tp.checkpoint_every and done % tp.checkpoint_every == 0 and done < tp.episodes:
            checkpoints.save({
                "fingerprint": checkpoints.fingerprint, "episode": done,
                "learner": learner.training_state(), "env_rng": env.rng_states(),
                "rewards": torch.from_numpy(rewards[:done].copy()),
                "touches": torch.from_numpy(touches[:done].copy()),
                "entropy": torch.from_numpy(entropy[:done].copy()),
                **({} if tag else {"outcome": torch.from_numpy(outcome[:done].copy()),
                                    "distance": torch.from_numpy(distance[:done].copy())}),
                **({} if sides == 2 else {"distance_sum": torch.from_numpy(distance_sum[:done].copy())}),
            }, buffer, done)  # fmt: skip
        now = time.monotonic()
        if progress_lines and (now - last_line >= progress_every_s or done == tp.episodes):
            last_line = now
            eta = (now - started) / (done - start) * (tp.episodes - done)
            window = slice(max(0, episode - 99), done)
            measure = f"touches {touches[window].mean():.2f}" if tag else f"success {outcome[window, :, 0].mean():.2f}"
            progress_line(
                f"{name}: episode {done:,}/{tp.episodes:,}, {_clock(now - started)} elapsed, ETA {_clock(eta)}; "
                f"last 100: {good} {rewards[window][..., good_idx].sum(-1).mean():.1f}, {measure}"
            )
        if not bar.disable and episode % 10 == 0:
            recent = rewards[max(0, episode - 99) : episode + 1]
            bar.set_postfix({good: f"{recent[..., good_idx].sum(-1).mean():.1f}",
                             **({adversaries: f"{recent[..., adversary_idx].sum(-1).mean():.1f}"}
                                if adversary_idx else {})})  # fmt: skip
    bar.close()
    if tag:
        measures = {"touches": touches}
    elif sides == 1:  # logs.TEAM_SCHEMA
        measures = {"good_success": outcome[..., 0], "good_distance": distance[..., 0],
                    "good_distance_mean": distance_sum / ep.max_cycles, "collisions": touches}
    else:
        measures = {
            "good_success": outcome[..., 0], "adversary_success": outcome[..., 1],
            "good_distance": distance[..., 0], "adversary_distance": distance[..., 1],
        }  # fmt: skip
        if getattr(env, "contacts", None) == "touches":  # simple_world_comm's (logs.GAME_TOUCH_SCHEMA)
            measures["touches"] = touches
    return TrainResult(_as_frame(rewards, measures, entropy, seeds, spec), learner.state_dict(), learner, buffer)


def _clock(seconds: float) -> str:
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s"


def _as_frame(
    rewards: np.ndarray, measures: dict[str, np.ndarray], entropy: np.ndarray, seeds: list[int], spec: EnvSpec
) -> pd.DataFrame:
    """Long format, rows ordered by seed, episode, agent (the fixed agent order); ``measures``: the
    per-episode columns ``[episodes, seeds]`` (maddpgx.logs), repeated on each agent's row."""
    n_ep, n_seed, n_agent = rewards.shape
    order = (1, 0, 2)  # -> [seed, episode, agent]
    return pd.DataFrame(
        {
            "seed": np.repeat(np.asarray(seeds, dtype=np.int64), n_ep * n_agent),
            "episode": np.tile(np.repeat(np.arange(n_ep, dtype=np.int64), n_agent), n_seed),
            "agent": np.tile(np.asarray(spec.agents, dtype=object), n_ep * n_seed),
            "team": np.tile(np.asarray(spec.teams, dtype=object), n_ep * n_seed),
            "reward": rewards.transpose(order).reshape(-1),
            **{name: np.repeat(values.T.reshape(-1), n_agent) for name, values in measures.items()},
            "policy_entropy": entropy.transpose(order).reshape(-1),
        }
    )


def run(params: Params, name: str, progress: bool | None = False) -> pd.DataFrame:
    """Train configuration ``name`` and return its reward log (for notebooks and tests)."""
    return train_config(params, name, progress=progress).log
