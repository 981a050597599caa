"""The calibration pilots' summaries (issue #12) and their comparison with the paper's ``normal``
column as distributions: the share of runs near zero and far above, and a distance between the
sorted per-seed log-counts. (The pilots' params: :mod:`maddpgx.calibration`.)"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from maddpgx.analysis.metrics import mode_counts


def binned_summary(episodes: pd.DataFrame, bin_size: int = 500) -> pd.DataFrame:
    """Per seed and bin of ``bin_size`` episodes of an episode summary (maddpgx.summary): both
    counts, the prey's mean reward, touches per episode, and each team's mean action entropy."""
    ep = episodes.assign(bin_start=episodes["episode"] // bin_size * bin_size)
    grouped = ep.groupby(["seed", "bin_start"])
    return pd.DataFrame(
        {
            "episodes": grouped.size(),
            "prey_above_zero": grouped["prey_above_zero"].sum().astype(int),
            "prey_above_predator_sum": grouped["prey_above_predator_sum"].sum().astype(int),
            "prey_reward": grouped["prey"].mean().astype("float64"),
            "touches": grouped["touches"].mean(),
            "predator_entropy": grouped["predator_entropy"].mean().astype("float64"),
            "prey_entropy": grouped["prey_entropy"].mean().astype("float64"),
        }
    ).reset_index()


def counts_from_summary(summary: pd.DataFrame, first_episodes: int | None = None) -> pd.DataFrame:
    """Per seed counts over the whole run (or its first episodes, a multiple of the bin size)."""
    if first_episodes is not None:
        summary = summary[summary["bin_start"] < first_episodes]
    return summary.groupby("seed")[["prey_above_zero", "prey_above_predator_sum", "episodes"]].sum()


def projected_counts(summary: pd.DataFrame, total_episodes: int = 25_000, window: int = 500) -> pd.DataFrame:
    """Per seed, a short screen's count of episodes with prey reward > 0 carried to ``total_episodes``
    at the rate of its last ``window`` episodes (a multiple of the bin size): a low run that stays as it
    is ends near ``count + rate * (total - episodes)``. Columns: count, episodes, last_rate, projected."""
    counts = counts_from_summary(summary)
    end = int(counts["episodes"].max())  # the bins start at episode 0: the last one ends here
    tail = summary[summary["bin_start"] >= end - window].groupby("seed")[["prey_above_zero", "episodes"]].sum()
    rate = tail["prey_above_zero"] / tail["episodes"]
    remaining = (total_episodes - counts["episodes"]).clip(lower=0)
    return pd.DataFrame(
        {
            "count": counts["prey_above_zero"],
            "episodes": counts["episodes"],
            "last_rate": rate,
            "projected": (counts["prey_above_zero"] + rate * remaining).round().astype(int),
        }
    )


def starting_low(summary: pd.DataFrame, first_episodes: int = 500, share: float = 0.10) -> pd.Series:
    """Per seed, whether a screen's run has prey reward > 0 in fewer than ``share`` of its first
    episodes (a multiple of the bin size). Not a projection: it says which runs start in the low mode,
    comparable across screens of the same length while exploration still leaks (issue #19's pattern)."""
    early = counts_from_summary(summary, first_episodes=first_episodes)
    if int(early["episodes"].min()) < first_episodes:
        raise ValueError(f"a screen of {int(early['episodes'].min())} episodes has no first {first_episodes}")
    return early["prey_above_zero"] / early["episodes"] < share


def mode_shares(counts: np.ndarray) -> tuple[float, float]:
    """The share of runs in the low mode (< 100 episodes) and in the high mode (> 1,000)."""
    low, _, high = mode_counts(counts)
    return low / len(counts), high / len(counts)


def log_count_distance(ours: np.ndarray, paper: np.ndarray) -> float:
    """Mean |log10(1 + ours) - log10(1 + paper)| between the sorted per-seed counts.

    The 1-Wasserstein distance between the two empirical distributions of log-counts when
    both have the same number of runs; 1.0 means a factor of ten per run on average.
    """
    a, b = np.sort(np.log10(1.0 + np.asarray(ours, float))), np.sort(np.log10(1.0 + np.asarray(paper, float)))
    if len(a) != len(b):
        raise ValueError(f"need as many runs on both sides, got {len(a)} and {len(b)}")
    return float(np.abs(a - b).mean())


def paper_normal(paper_tables: pd.DataFrame) -> pd.DataFrame:
    """The paper's eight `normal` runs: Table 1 (prey > 0) and Table 2 (prey > predators' sum), by row."""
    normal = paper_tables[paper_tables["column"] == "normal"]
    out = {}
    for table, metric in ((1, "prey_above_zero"), (2, "prey_above_predator_sum")):
        values = normal[normal["table"] == table].set_index("row")["value"]
        out[metric] = values.astype(int)
    return pd.DataFrame(out)


def compare_with_paper(summary: pd.DataFrame, paper: pd.DataFrame, early_episodes: int = 2500) -> dict[str, Any]:
    """One pilot against the paper's `normal` on distributions: sorted per-seed counts, mode shares,
    the log-count distance for both metrics, and the signs that tell the regimes apart early."""
    counts = counts_from_summary(summary)
    early = counts_from_summary(summary, first_episodes=early_episodes)
    last = summary[summary["bin_start"] == summary["bin_start"].max()]
    low, high = mode_shares(counts["prey_above_zero"].to_numpy())
    row: dict[str, Any] = {
        "runs": len(counts),
        "episodes": int(counts["episodes"].iloc[0]),
        "above_zero": sorted(counts["prey_above_zero"].tolist()),
        "above_sum": sorted(counts["prey_above_predator_sum"].tolist()),
        "low_share": low,
        "high_share": high,
        "early_above_zero_share": float((early["prey_above_zero"] / early["episodes"]).mean()),
        "final_touches": float(last["touches"].mean()),
        "final_predator_entropy": float(last["predator_entropy"].mean()),
        "final_prey_entropy": float(last["prey_entropy"].mean()),
    }
    if len(counts) == len(paper) and row["episodes"] == 25_000:
        row["distance_above_zero"] = log_count_distance(counts["prey_above_zero"], paper["prey_above_zero"])
        row["distance_above_sum"] = log_count_distance(
            counts["prey_above_predator_sum"], paper["prey_above_predator_sum"]
        )
    return row
