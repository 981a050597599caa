"""The paper's two counts per run (section 4), as pure functions of a reward log.

* ``prey_above_zero``: episodes whose prey reward is > 0;
* ``prey_above_predator_sum``: episodes whose prey reward is > the sum of the
  predators' rewards.

The paper speaks of "mean" rewards; for a fixed 25-step episode, sums and per-step
means order the same way, so the counts are equal.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pandas as pd

from maddpgx.errors import LogError

METRICS = ("prey_above_zero", "prey_above_predator_sum")


def episode_totals(log: pd.DataFrame) -> pd.DataFrame:
    """One row per (seed, episode): the prey's reward and the predators' sum."""
    by_team = log.pivot_table(index=["seed", "episode"], columns="team", values="reward", aggfunc="sum")
    return pd.DataFrame({"prey": by_team["prey"], "predator_sum": by_team["predator"]}).reset_index()


def counts_per_seed(log: pd.DataFrame) -> pd.DataFrame:
    """Index: seed; columns: the two counts (int)."""
    ep = episode_totals(log)
    ep["prey_above_zero"] = ep["prey"] > 0
    ep["prey_above_predator_sum"] = ep["prey"] > ep["predator_sum"]
    return ep.groupby("seed")[list(METRICS)].sum().astype(int)


def tidy_counts(logs: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """Long table: config, seed, metric, value (rows in the order given, then seed, metric)."""
    rows = []
    for config, log in logs.items():
        per_seed = counts_per_seed(log)
        for seed, row in per_seed.iterrows():
            for metric in METRICS:
                rows.append({"config": config, "seed": int(seed), "metric": metric, "value": int(row[metric])})
    return pd.DataFrame(rows, columns=["config", "seed", "metric", "value"])


def metrics_json(tidy: pd.DataFrame) -> dict[str, dict[str, dict[str, float]]]:
    """``{config: {"seed_<s>": {metric: int}, "mean": {...}, "median": {...}}}`` for ``dvc metrics``."""
    out: dict[str, dict[str, dict[str, float]]] = {}
    for config, group in tidy.groupby("config", sort=False):
        wide = group.pivot(index="seed", columns="metric", values="value")[list(METRICS)]
        entry: dict[str, dict[str, float]] = {
            f"seed_{seed}": {m: int(row[m]) for m in METRICS} for seed, row in wide.iterrows()
        }
        entry["mean"] = {m: round(float(wide[m].mean()), 3) for m in METRICS}
        entry["median"] = {m: float(wide[m].median()) for m in METRICS}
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
    bad = set(df.metric) - set(METRICS)
    if bad:
        raise LogError(f"{path}: unknown metrics {sorted(bad)}")
    return df
