"""Figures: learning curves, each table as a picture, and one episode of trained policies."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only; no display

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from maddpgx.analysis.tables import CAPTIONS
from maddpgx.atomic import atomic_path
from maddpgx.config import TableSpec
from maddpgx.rl.rollout import Trajectory

PREY_COLOUR, PRED_COLOUR = "tab:green", "tab:red"


def save(fig: Figure, path: str | Path) -> None:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=110, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)


def effective_window(episodes: int, window: int) -> int:
    """The rolling window, shortened so that a short run still shows a curve."""
    return max(1, min(window, episodes // 5))


def seed_curves(episodes: pd.DataFrame, window: int) -> pd.DataFrame:
    """Per seed and episode of an episode summary (maddpgx.summary): the rolling mean (over
    episodes) of the prey reward and of the predators' sum; the window's first episodes are dropped."""
    ep = episodes.astype({"prey": "float64", "predator_sum": "float64"}).sort_values(["seed", "episode"])
    w = effective_window(int(ep.episode.max()) + 1, window)
    rolled = ep.groupby("seed")[["prey", "predator_sum"]].rolling(w, min_periods=w).mean().reset_index(level=0)
    rolled["episode"] = ep.episode.to_numpy()
    rolled = rolled.dropna().reset_index(drop=True)
    rolled.attrs["window"] = w
    return rolled


def learning_curves(rolled: pd.DataFrame) -> pd.DataFrame:
    """Per episode: the mean and standard deviation across seeds of their rolling means
    (``rolled``, from seed_curves)."""
    agg = rolled.groupby("episode")[["prey", "predator_sum"]].agg(["mean", "std"])
    out = pd.DataFrame(
        {
            "episode": agg.index.to_numpy(),
            "prey_reward": agg[("prey", "mean")].to_numpy(),
            "prey_reward_std": agg[("prey", "std")].fillna(0.0).to_numpy(),
            "predator_sum": agg[("predator_sum", "mean")].to_numpy(),
            "predator_sum_std": agg[("predator_sum", "std")].fillna(0.0).to_numpy(),
        }
    )
    out.attrs["window"] = rolled.attrs["window"]
    return out


def thin(curve: pd.DataFrame, points: int = 500) -> pd.DataFrame:
    """At most ``points`` evenly spaced rows (for the CSVs DVC plots)."""
    step = max(1, len(curve) // points)
    return curve.iloc[::step].reset_index(drop=True)


def plot_curves(curve: pd.DataFrame, config: str, seeds: pd.DataFrame) -> Figure:
    """The mean over seeds (bold) and, because runs split into modes that a mean and a band hide,
    each seed's prey curve (thin)."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for _, one in seeds.groupby("seed"):
        step = max(1, len(one) // 500)
        ax.plot(one.episode.iloc[::step], one.prey.iloc[::step], color=PREY_COLOUR, lw=0.6, alpha=0.45)
    for col, colour, label in (
        ("prey_reward", PREY_COLOUR, "prey, mean over seeds (thin: each seed)"),
        ("predator_sum", PRED_COLOUR, "predators' sum, mean over seeds"),
    ):
        ax.plot(curve.episode, curve[col], color=colour, lw=1.6, label=label)
    ax.axhline(0, color="grey", lw=0.6)
    ax.set_xlabel("episode")
    ax.set_ylabel(f"episode reward, rolling mean of {curve.attrs.get('window', '?')}")
    ax.set_title(f"{config}: {seeds.seed.nunique()} seeds")
    ax.legend(loc="best", frameon=False, fontsize=8)
    return fig


def plot_table(ours: pd.DataFrame, paper: pd.DataFrame, spec: TableSpec) -> Figure:
    """Seeds x configs: our per-seed counts as dots, the paper's rows as crosses."""
    fig, ax = plt.subplots(figsize=(1.6 * len(spec.columns) + 2, 3.8))
    rng = np.random.default_rng(0)  # horizontal jitter only
    for k, config in enumerate(spec.columns):
        o = ours[config].dropna().to_numpy(float)
        p = paper[config].dropna().to_numpy(float) if config in paper else np.array([])
        ax.scatter(
            k - 0.12 + rng.uniform(-0.05, 0.05, len(o)),
            o,
            color="tab:blue",
            s=22,
            label="ours (one dot a seed)" if k == 0 else None,
        )
        ax.scatter(
            k + 0.12 + rng.uniform(-0.05, 0.05, len(p)),
            p,
            color="black",
            marker="x",
            s=26,
            label="paper (one cross a row)" if k == 0 else None,
        )
        if len(o):
            ax.hlines(o.mean(), k - 0.25, k + 0.01, color="tab:blue", lw=2)
        if len(p):
            ax.hlines(p.mean(), k + 0.01, k + 0.25, color="black", lw=2)
    ax.set_yscale("symlog", linthresh=10)
    ax.set_xticks(range(len(spec.columns)), spec.columns, rotation=20, ha="right")
    ax.set_ylabel("episodes (symlog)")
    ax.set_title(f"Table {spec.number}: {CAPTIONS[spec.metric]}", fontsize=9)
    ax.legend(loc="best", fontsize=8, frameon=False)
    return fig


def plot_episode(traj: Trajectory, config: str) -> Figure:
    """One episode as trajectories, like the paper's Figures 4-5."""
    fig, ax = plt.subplots(figsize=(4.6, 4.6))
    for centre in traj.obstacles:
        ax.add_patch(plt.Circle(centre, traj.obstacle_size, color="0.35", alpha=0.8))
    for i, team in enumerate(traj.teams):
        colour = PREY_COLOUR if team == "prey" else PRED_COLOUR
        path = traj.positions[:, i]
        ax.plot(path[:, 0], path[:, 1], color=colour, lw=1.2, alpha=0.9)
        ax.scatter(path[0, 0], path[0, 1], color=colour, marker="o", s=18, facecolors="none")
        ax.add_patch(plt.Circle(path[-1], traj.sizes[i], color=colour, alpha=0.9))
    lim = max(1.2, float(np.abs(traj.positions).max()) + 0.1)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_title(f"{config}: one greedy episode, {traj.touches} touches\n(open circle: start; disc: end)", fontsize=9)
    return fig


def plot_calibration_counts(runs: dict[str, pd.DataFrame], paper: pd.DataFrame) -> Figure:
    """Per-seed counts of each pilot beside the paper's `normal` runs, both metrics, with the modes' lines.

    ``runs``: pilot name -> per-seed counts (columns prey_above_zero, prey_above_predator_sum)."""
    names = ["paper", *runs]
    fig, axes = plt.subplots(1, 2, figsize=(max(7.0, 1.1 * len(names) * 2), 3.9), sharey=True)
    rng = np.random.default_rng(0)  # horizontal jitter only
    for ax, metric in zip(axes, ("prey_above_zero", "prey_above_predator_sum"), strict=True):
        for k, name in enumerate(names):
            values = (paper if name == "paper" else runs[name])[metric].to_numpy(float)
            colour = "black" if name == "paper" else "tab:blue"
            ax.scatter(k + rng.uniform(-0.12, 0.12, len(values)), values, color=colour, s=20,
                       marker="x" if name == "paper" else "o")  # fmt: skip
        for line in (100, 1000):
            ax.axhline(line, color="grey", lw=0.6, ls=":")
        ax.set_yscale("symlog", linthresh=10)
        ax.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=8)
        ax.set_title(CAPTIONS[metric], fontsize=9)
    axes[0].set_ylabel("episodes of 25,000, one mark a run (symlog)")
    return fig


def plot_calibration_curves(summaries: dict[str, pd.DataFrame]) -> Figure:
    """Per pilot: each seed's share of episodes with prey reward > 0, and each team's action entropy,
    per bin of episodes."""
    fig, axes = plt.subplots(2, len(summaries), figsize=(3.0 * len(summaries), 5.2), sharex=True, squeeze=False)
    for k, (name, summary) in enumerate(summaries.items()):
        for _, seed in summary.groupby("seed"):
            share = seed["prey_above_zero"] / seed["episodes"]
            axes[0, k].plot(seed["bin_start"], share, color="tab:blue", lw=0.9, alpha=0.7)
            axes[1, k].plot(seed["bin_start"], seed["predator_entropy"], color=PRED_COLOUR, lw=0.8, alpha=0.6)
            axes[1, k].plot(seed["bin_start"], seed["prey_entropy"], color=PREY_COLOUR, lw=0.8, alpha=0.6)
        axes[0, k].set_ylim(-0.02, 1.02)
        axes[1, k].set_ylim(-0.05, np.log(5) + 0.05)
        axes[0, k].set_title(name, fontsize=9)
        axes[1, k].set_xlabel("episode")
    axes[0, 0].set_ylabel("share of episodes, prey reward > 0")
    axes[1, 0].set_ylabel("action entropy (nats)\nred predators, green prey")
    return fig


def plot_crossplay(matrix: pd.DataFrame) -> Figure:
    """Predator configurations × prey configurations: touches per episode, as a heatmap."""
    fig, ax = plt.subplots(figsize=(0.75 * len(matrix.columns) + 2.5, 0.55 * len(matrix.index) + 1.8))
    values = matrix.to_numpy(float)
    image = ax.imshow(values, cmap="viridis", aspect="auto")  # rows: predators
    threshold = values.mean()  # light text on the dark half of the colour map
    for (r, c), v in np.ndenumerate(values):
        ax.text(c, r, f"{v:.2f}", ha="center", va="center", fontsize=7, color="white" if v < threshold else "black")
    ax.set_xticks(range(len(matrix.columns)), matrix.columns, rotation=35, ha="right", fontsize=8)
    ax.set_yticks(range(len(matrix.index)), matrix.index, fontsize=8)
    ax.set_xlabel("prey configuration")
    ax.set_ylabel("predator configuration")
    fig.colorbar(image, ax=ax, label="touches per episode (greedy, all seed pairs)")
    ax.set_title("Cross-play: trained predators against trained prey", fontsize=9)
    return fig
