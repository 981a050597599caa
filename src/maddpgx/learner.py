"""MADDPG (Lowe et al. 2017; paper section 2.6) and MADDPGX (paper section 3), for S seeds at once.

Read it beside the paper's Algorithm 1. Every network has a leading seed
dimension; losses are a per-seed mean over the minibatch summed over seeds, so each
seed's gradient is its own. Agents are kept in mpe2's fixed order, which is also
the order of the centralised critic's input ``x = (o_1..o_N), (a_1..a_N)``.

Choices the paper leaves open (also in the README):
* discrete actions use straight-through Gumbel-softmax (tau = 1) for exploration and
  in the actor loss; target actions are the one-hot argmax of the target actors;
* there is no done-masking: the 25-step limit is a truncation;
* all target networks are updated after every agent's update, as in Algorithm 1;
* target actors of MADDPGX agents read approximations of o' from the current
  approximator (the approximator has no target copy);
* dropout is active in gradient updates only (actor loss, critic loss), off when
  acting and in target networks.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import torch
import torch.nn.functional as F

from maddpgx.approximator import OpponentApproximator, tracked_agents
from maddpgx.config import RunConfig, SideParams, TrainParams
from maddpgx.networks import StackedMLP, clip_grad_norm_per_seed, init_generators, soft_update
from maddpgx.replay import Batch, ReplayBuffer
from maddpgx.rng import CounterRNG


@dataclass(frozen=True)
class EnvSpec:
    agents: list[str]
    teams: list[str]
    obs_dims: list[int]
    act_dim: int
    continuous: bool


class Agent:
    """One agent's actor, critic, targets, optimizers and (MADDPGX) approximator."""

    def __init__(
        self, index: int, side: SideParams, spec: EnvSpec, train: TrainParams, run_seeds: Sequence[int]
    ) -> None:
        self.index = index
        self.name = spec.agents[index]
        self.side = side
        self.spec = spec
        self.continuous = spec.continuous
        n = len(spec.agents)
        dev = train.device

        def gens(net_id: int) -> list[torch.Generator]:
            return init_generators(run_seeds, index * 16 + net_id)

        self.explore_rng = CounterRNG(run_seeds, "explore", index, device=dev)
        self.random_rng = CounterRNG(run_seeds, "random_agent", index, device=dev)
        self.replay_rng = CounterRNG(run_seeds, "replay", index, device=dev)
        self.actor_dropout_rng = CounterRNG(run_seeds, "dropout", index, 0, device=dev)
        self.critic_dropout_rng = CounterRNG(run_seeds, "dropout", index, 1, device=dev)
        self.noise_std = train.noise_std
        self.learns = side.algo != "random"
        self.approximator: OpponentApproximator | None = None
        if not self.learns:
            return

        if side.algo == "maddpgx":
            tracked = tracked_agents(index, spec.teams, side.approximator.track)
            self.approximator = OpponentApproximator(
                index,
                tracked,
                side.approximator,
                spec.obs_dims,
                spec.act_dim,
                train.hidden,
                train.lr,
                spec.continuous,
                gens(2),
                dev,
            )
        m_dim = self.approximator.out_dim if self.approximator else 0
        p_actor = side.dropout_p if side.dropout in ("actor", "both") else 0.0
        p_critic = side.dropout_p if side.dropout in ("critic", "both") else 0.0
        critic_in = sum(spec.obs_dims) + n * spec.act_dim
        self.actor = StackedMLP(gens(0), spec.obs_dims[index] + m_dim, train.hidden, spec.act_dim, p_actor).to(dev)
        self.critic = StackedMLP(gens(1), critic_in, train.hidden, 1, p_critic).to(dev)
        self.target_actor = self.actor.target_copy()
        self.target_critic = self.critic.target_copy()
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), lr=train.lr)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), lr=train.lr)

    # -- policies -------------------------------------------------------------------
    def actor_input(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """(o_i, m_i): the agent's observation and, for MADDPGX, the detached approximations."""
        if self.approximator is None:
            return obs[self.index]
        return torch.cat([obs[self.index], self.approximator.predict(obs)], dim=-1)

    def random_action(self, shape: Sequence[int]) -> torch.Tensor:
        """Uniform random actions ``[S, *shape, act_dim]``; ``shape`` excludes the seed dimension."""
        if self.continuous:
            return self.random_rng.uniform(*shape, self.spec.act_dim)
        index = self.random_rng.integers(self.spec.act_dim, *shape)
        return F.one_hot(index, self.spec.act_dim).float()

    @torch.no_grad()
    def explore(self, obs: Sequence[torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Exploring action ``[S, B, act_dim]`` (one-hot or in [0, 1]) and its policy entropy ``[S, B]``."""
        shape = obs[0].shape[:2]
        if not self.learns:
            # Uniform over the discrete actions; no such number for continuous ones.
            h = float("nan") if self.continuous else math.log(self.spec.act_dim)
            entropy = torch.full(shape, h, device=obs[0].device)
            return self.random_action(shape[1:]), entropy
        out = self.actor(self.actor_input(obs))  # no dropout when acting
        if self.continuous:
            noise = self.explore_rng.normal(*out.shape[1:]) * self.noise_std
            action = ((torch.tanh(out) + 1.0) * 0.5 + noise).clamp(0.0, 1.0)
            return action, torch.full(shape, float("nan"), device=out.device)
        # Gumbel-max = a sample of softmax(logits); the one-hot is what the buffer stores.
        index = (out + self.explore_rng.gumbel(*out.shape[1:])).argmax(-1)
        log_p = torch.log_softmax(out, dim=-1)
        entropy = -(log_p.exp() * log_p).sum(-1)
        return F.one_hot(index, self.spec.act_dim).float(), entropy

    @torch.no_grad()
    def _deterministic(self, actor: StackedMLP | None, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """One-hot argmax (discrete) or the noiseless action (continuous); random agents stay random."""
        if actor is None:
            return self.random_action(obs[0].shape[1:2])
        out = actor(self.actor_input(obs))
        if self.continuous:
            return (torch.tanh(out) + 1.0) * 0.5
        return F.one_hot(out.argmax(-1), self.spec.act_dim).float()

    def greedy(self, obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """The trained policy without exploration."""
        return self._deterministic(getattr(self, "actor", None), obs)

    def target_action(self, next_obs: Sequence[torch.Tensor]) -> torch.Tensor:
        """mu'_i(o'_i, m'_i), the target actor's action."""
        return self._deterministic(getattr(self, "target_actor", None), next_obs)

    def load_state_dict(self, state: dict[str, object]) -> None:
        if not self.learns:
            return
        for net in ("actor", "critic", "target_actor", "target_critic"):
            getattr(self, net).load_state_dict(state[net])
        if self.approximator is not None:
            self.approximator.load_state_dict(state["approximator"])

    def policy_action(self, obs: Sequence[torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Differentiable action for the actor loss, and the pre-activation output (logits)."""
        rng = self.actor_dropout_rng if self.actor.dropout_p > 0 else None
        out = self.actor(self.actor_input(obs), rng)
        if self.continuous:
            return (torch.tanh(out) + 1.0) * 0.5, out
        soft = torch.softmax(out + self.explore_rng.gumbel(*out.shape[1:]), dim=-1)
        hard = F.one_hot(soft.argmax(-1), self.spec.act_dim).float()
        return hard + soft - soft.detach(), out  # straight-through

    def q(
        self, critic: StackedMLP, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor], dropout: bool
    ) -> torch.Tensor:
        rng = self.critic_dropout_rng if dropout and critic.dropout_p > 0 else None
        return critic(torch.cat([*obs, *actions], dim=-1), rng).squeeze(-1)

    def parameters_of(self, net: str) -> list[torch.nn.Parameter]:
        return list(getattr(self, net).parameters())

    def state_dict(self) -> dict[str, object]:
        if not self.learns:
            return {}
        state: dict[str, object] = {
            "actor": self.actor.state_dict(),
            "critic": self.critic.state_dict(),
            "target_actor": self.target_actor.state_dict(),
            "target_critic": self.target_critic.state_dict(),
        }
        if self.approximator is not None:
            state["approximator"] = self.approximator.state_dict()
        return state

    def _rngs(self) -> dict[str, CounterRNG]:
        return {
            "explore": self.explore_rng,
            "random": self.random_rng,
            "replay": self.replay_rng,
            "actor_dropout": self.actor_dropout_rng,
            "critic_dropout": self.critic_dropout_rng,
        }

    def training_state(self) -> dict[str, object]:
        """Everything needed to continue bit-exactly: networks, optimizers, RNG counters."""
        state = self.state_dict()
        state["rng_counters"] = {name: rng.counter for name, rng in self._rngs().items()}
        if self.learns:
            state["actor_opt"] = self.actor_opt.state_dict()
            state["critic_opt"] = self.critic_opt.state_dict()
        return state

    def load_training_state(self, state: dict[str, object]) -> None:
        self.load_state_dict(state)
        for name, rng in self._rngs().items():
            rng.counter = int(state["rng_counters"][name])  # type: ignore[index]
        if self.learns:
            self.actor_opt.load_state_dict(state["actor_opt"])  # type: ignore[arg-type]
            self.critic_opt.load_state_dict(state["critic_opt"])  # type: ignore[arg-type]


class Learner:
    """Every agent of one configuration: acting, online approximator steps, update rounds."""

    def __init__(self, config: RunConfig, train: TrainParams, spec: EnvSpec, run_seeds: Sequence[int]) -> None:
        self.train = train
        self.spec = spec
        sides = {"predator": config.predator, "prey": config.prey}
        self.agents = [Agent(i, sides[team], spec, train, run_seeds) for i, team in enumerate(spec.teams)]

    def act(self, obs: Sequence[torch.Tensor]) -> tuple[list[torch.Tensor], torch.Tensor]:
        """Exploring actions per agent ``[S, act_dim]`` and policy entropies ``[S, N]`` for one env step."""
        batched = [o.unsqueeze(1) for o in obs]
        results = [a.explore(batched) for a in self.agents]
        actions = [r[0].squeeze(1) for r in results]
        entropy = torch.stack([r[1].squeeze(1) for r in results], dim=1)
        return actions, entropy

    def observe(self, obs: Sequence[torch.Tensor], actions: Sequence[torch.Tensor]) -> None:
        """Online approximators (the paper's "V") take one step on the actions just taken."""
        batched_obs = [o.unsqueeze(1) for o in obs]
        batched_act = [a.unsqueeze(1) for a in actions]
        for agent in self.agents:
            if agent.approximator is not None and agent.approximator.params.update == "online":
                agent.approximator.update(batched_obs, batched_act)

    def update(self, buffer: ReplayBuffer) -> dict[tuple[str, str], torch.Tensor]:
        """One update round: each learning agent samples its own minibatch and updates; then all targets.

        Returns per-seed diagnostics ``[S]`` keyed by (agent, quantity), for the numerics check.
        """
        stats: dict[tuple[str, str], torch.Tensor] = {}
        learning = [a for a in self.agents if a.learns]
        for agent in learning:
            idx = agent.replay_rng.integers(buffer.size, self.train.batch_size)
            stats.update(self._update_agent(agent, buffer.sample(idx)))
        for agent in learning:
            soft_update(agent.target_actor, agent.actor, self.train.tau)
            soft_update(agent.target_critic, agent.critic, self.train.tau)
        return stats

    def _update_agent(self, agent: Agent, batch: Batch) -> dict[tuple[str, str], torch.Tensor]:
        # Algorithm 1's order: approximator, then critic, then actor (on the updated critic).
        stats: dict[tuple[str, str], torch.Tensor] = {}
        if agent.approximator is not None and agent.approximator.params.update == "replay":
            stats[agent.name, "approximator loss"] = agent.approximator.update(batch.obs, batch.actions)
        stats[agent.name, "critic loss"], stats[agent.name, "Q-value"] = self.critic_step(agent, batch)
        stats[agent.name, "actor loss"] = self.actor_step(agent, batch)
        return stats

    def critic_target(self, agent: Agent, batch: Batch) -> torch.Tensor:
        """y = r_i + gamma * Q'_i(x', mu'_1(o'_1), ..., mu'_N(o'_N)), all target networks, no grad.

        No done-mask: the episode limit is a truncation, not a terminal state.
        """
        with torch.no_grad():
            next_actions = [a.target_action(batch.next_obs) for a in self.agents]
            q_next = agent.q(agent.target_critic, batch.next_obs, next_actions, dropout=False)
            return batch.rewards[..., agent.index] + self.train.gamma * q_next

    def critic_step(self, agent: Agent, batch: Batch) -> tuple[torch.Tensor, torch.Tensor]:
        """One critic step; returns the per-seed loss and largest |Q| ``[S]``."""
        y = self.critic_target(agent, batch)
        q = agent.q(agent.critic, batch.obs, batch.actions, dropout=True)
        per_seed = (q - y).pow(2).mean(1)
        agent.critic_opt.zero_grad(set_to_none=True)
        per_seed.sum().backward()
        clip_grad_norm_per_seed(agent.parameters_of("critic"), self.train.grad_clip)
        agent.critic_opt.step()
        return per_seed.detach(), q.detach().abs().amax(1)

    def actor_step(self, agent: Agent, batch: Batch) -> torch.Tensor:
        """Gradient only through agent i's fresh action; the others' actions come from the buffer."""
        action_i, logits = agent.policy_action(batch.obs)
        actions = [a.detach() for a in batch.actions]
        actions[agent.index] = action_i
        q_pi = agent.q(agent.critic, batch.obs, actions, dropout=True)
        # Original MADDPG's regulariser on the actor's pre-activation outputs.
        per_seed = -q_pi.mean(1) + self.train.logits_l2 * logits.pow(2).mean(dim=(1, 2))
        params = agent.parameters_of("actor")
        grads = torch.autograd.grad(per_seed.sum(), params)  # the critic's parameters get none
        agent.actor_opt.zero_grad(set_to_none=True)
        for p, g in zip(params, grads, strict=True):
            p.grad = g
        clip_grad_norm_per_seed(params, self.train.grad_clip)
        agent.actor_opt.step()
        return per_seed.detach()

    def state_dict(self) -> dict[str, object]:
        return {a.name: a.state_dict() for a in self.agents}

    def load_state_dict(self, state: dict[str, object]) -> None:
        for agent in self.agents:
            agent.load_state_dict(state[agent.name])  # type: ignore[arg-type]

    def training_state(self) -> dict[str, object]:
        return {a.name: a.training_state() for a in self.agents}

    def load_training_state(self, state: dict[str, object]) -> None:
        for agent in self.agents:
            agent.load_training_state(state[agent.name])  # type: ignore[arg-type]
