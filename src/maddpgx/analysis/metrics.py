"""The paper's two counts per run (section 4), as pure functions of an episode summary.

* ``prey_above_zero``: episodes whose prey reward is > 0;
* ``prey_above_predator_sum``: episodes whose prey reward is > the sum of the
  predators' rewards.

The paper speaks of "mean" rewards; for a fixed 25-step episode, sums and per-step
means order the same way, so the counts are equal.

Beside them, each run's outcome mode. The paper's per-seed counts are bimodal (Table 1's
`normal`: 20-70 in four runs, 1,646-20,575 in three, one run at 436 between): a run is *low* with
fewer than 100 of its 25,000 episodes counted, *high* with more than 1,000, *mid* between; a run of
another length is judged at the same rates (0.4 % and 4 % of its episodes). ``prey_escaped`` is 1
for a run in the high mode of ``prey_above_zero``, else 0: the one rule every table and page uses.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from maddpgx.errors import LogError

METRICS = ("prey_above_zero", "prey_above_predator_sum")
OUTCOME = "prey_escaped"
# The paper's two modes, in episodes counted of its 25,000-episode runs (module docstring).
PAPER_EPISODES = 25_000
LOW_MODE_BELOW = 100
HIGH_MODE_ABOVE = 1000
MODES = ("low", "mid", "high")


def run_modes(counts: Sequence[int] | np.ndarray, episodes: int = PAPER_EPISODES) -> np.ndarray:
    """Each run's mode ("low", "mid" or "high") from its count over a run of ``episodes`` episodes."""
    counts = np.asarray(counts, dtype=float)
    scale = episodes / PAPER_EPISODES
    return np.where(counts < LOW_MODE_BELOW * scale, "low", np.where(counts > HIGH_MODE_ABOVE * scale, "high", "mid"))


def mode_counts(counts: Sequence[int] | np.ndarray, episodes: int = PAPER_EPISODES) -> tuple[int, int, int]:
    """The runs in the low mode, between the modes, and in the high mode."""
    modes = run_modes(counts, episodes)
    low, mid, high = (int((modes == m).sum()) for m in MODES)
    return low, mid, high


def counts_per_seed(episodes: pd.DataFrame) -> pd.DataFrame:
    """Index: seed; columns: the two counts (int). ``episodes``: an episode summary (maddpgx.summary),
    whose per-episode tests were taken on the raw log's rewards."""
    return episodes.groupby("seed")[list(METRICS)].sum().astype(int)


def escaped_per_seed(episodes: pd.DataFrame) -> pd.Series:
    """Index: seed; 1 where the run is in the high mode of ``prey_above_zero`` (module docstring), else 0."""
    counts = episodes.groupby("seed")["prey_above_zero"].sum()
    high = run_modes(counts.to_numpy(), int(episodes["episode"].max()) + 1) == "high"
    return pd.Series(high.astype(int), index=counts.index, name=OUTCOME)


def tidy_counts(episodes: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Long table: config, seed, metric, value (rows in the order given, then seed, metric);
    the metrics are the two counts and the run's outcome mode."""
    rows = []
    for config, ep in episodes.items():
        per_seed = counts_per_seed(ep).join(escaped_per_seed(ep))
        for seed, row in per_seed.iterrows():
            for metric in (*METRICS, OUTCOME):
                rows.append({"config": config, "seed": int(seed), "metric": metric, "value": int(row[metric])})
    return pd.DataFrame(rows, columns=["config", "seed", "metric", "value"])


def wilson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson interval (low, high) of a share of ``k`` runs in ``n``: honest at 8 runs and at 0 or n."""
    if not 0 <= k <= n or n == 0:
        raise ValueError(f"no share of {k} in {n} runs")
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


def outcome_shares(tidy: pd.DataFrame) -> pd.DataFrame:
    """Per configuration: runs, runs whose prey escaped, the share and its Wilson 95 % interval."""
    rows = []
    for config, group in tidy[tidy["metric"] == OUTCOME].groupby("config", sort=False):
        k, n = int(group["value"].sum()), len(group)
        low, high = wilson_interval(k, n)
        rows.append({"config": config, "runs": n, "escaped": k, "share": k / n, "low": low, "high": high})
    return pd.DataFrame(rows, columns=["config", "runs", "escaped", "share", "low", "high"])


# What the headline calls each count: the metric's own name less what every one of them says (the
# prey's reward is above ...), so that `dvc metrics show --md` fits a screen.
HEADLINE_NAMES = {"prey_above_zero": "above_zero", "prey_above_predator_sum": "above_predators"}


def headline_metrics(tidy: pd.DataFrame) -> dict[str, dict[str, float | int | dict[str, float]]]:
    """Per configuration, what ``dvc metrics show`` / ``diff`` lists (one file a configuration): the runs,
    each count's median and mean over them (``above_zero``: episodes whose prey reward is above zero;
    ``above_predators``: above the predators' sum), and the share of runs whose prey escaped. The
    per-seed figures stay in counts.csv."""
    out: dict[str, dict[str, float | int | dict[str, float]]] = {}
    for config, group in tidy.groupby("config", sort=False):
        wide = group.pivot(index="seed", columns="metric", values="value")
        entry: dict[str, float | int | dict[str, float]] = {"runs": len(wide)}
        for m in METRICS:
            entry[HEADLINE_NAMES[m]] = {"median": float(wide[m].median()), "mean": round(float(wide[m].mean()), 1)}
        entry["escaped_share"] = round(float(wide[OUTCOME].mean()), 3)
        out[str(config)] = entry
    return out


COUNTS_COLUMNS = ["config", "seed", "metric", "value"]


def read_checked_csv(path: str | Path, columns: list[str], what: str) -> pd.DataFrame:
    """A CSV with exactly ``columns`` and at least one row, or a LogError naming the file."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: {what} not found")
    try:
        df = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise LogError(f"{path}: not a readable CSV ({exc})") from None
    if list(df.columns) != columns or df.empty:
        raise LogError(f"{path}: expected non-empty columns {columns}, found {list(df.columns)}")
    return df


def read_counts(path: str | Path) -> pd.DataFrame:
    """reports/counts.csv, checked (the tables, claims and plots stages read it)."""
    df = read_checked_csv(path, COUNTS_COLUMNS, "counts file (run the counts stage first)")
    bad = set(df.metric) - {*METRICS, OUTCOME}
    if bad:
        raise LogError(f"{path}: unknown metrics {sorted(bad)}")
    return df
