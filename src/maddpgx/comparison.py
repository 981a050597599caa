"""Both grids beside the paper (issue #20), as pure functions of each grid's counts and summaries.

Per claim and table, the paper's rows and each grid's seeds are scored alike (``maddpgx.claims``:
the paper's rule, the mean improvement with its bootstrap interval, P(better)); beside that, how
many runs per configuration a comparison needs before its interval excludes zero.

Runs needed: a comparison's improvement is a mean over paired rows (seed k of the variant against
seed k of the baseline: the same env resets). With the observed mean m and standard deviation s
of its n paired differences, the t interval at N runs is m ± t(0.975, N − 1) · s / √N; the runs
needed are the smallest N whose interval excludes zero, if the spread stays as observed. It is
an estimate from 8 runs (the paper's 8 rows give the paper's), none where m is 0.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from scipy import stats

from maddpgx.claims import CLAIMS, improvement, score, uncertainty, verdict

RUNS_NEEDED_CAP = 10_000  # beyond this, "> 10,000": the comparison is a tie for any practical grid


def runs_needed(differences: Sequence[float] | np.ndarray, confidence: float = 0.95) -> int | None:
    """The smallest N ≥ 2 at which the t interval of the mean of N paired differences, with the
    observed mean and spread, excludes zero (module docstring); None if it never does (mean 0, or
    beyond RUNS_NEEDED_CAP)."""
    d = np.asarray(differences, dtype=float)
    if len(d) < 2:
        return None
    mean, sd = abs(float(d.mean())), float(d.std(ddof=1))
    if mean == 0:
        return None
    if sd == 0:
        return 2
    n = np.arange(2, RUNS_NEEDED_CAP + 1)
    half = stats.t.ppf(0.5 + confidence / 2, n - 1) * sd / np.sqrt(n)
    ok = np.nonzero(half < mean)[0]
    return int(n[ok[0]]) if len(ok) else None


def claims_by_source(tables: Mapping[str, Mapping[int, pd.DataFrame]], resamples: int, seed: int) -> pd.DataFrame:
    """Per claim, table, comparison and source (the paper, then each grid, in ``tables``' order): the
    rule's score and verdict on the table, the mean improvement, its interval, P(better) and the runs
    needed. ``tables``: source -> {table number: rows x configurations}."""
    rows = []
    for claim in CLAIMS:
        for number in claim.tables:
            for c in claim.comparisons:
                for source, by_number in tables.items():
                    if number not in by_number:
                        continue
                    table = by_number[number]
                    if not {c.treated, c.baseline} <= set(table.columns):
                        continue
                    u = uncertainty(table, c, resamples, seed)
                    both = table[[c.treated, c.baseline]].dropna()
                    d = improvement(c.side, both[c.treated].to_numpy(float), both[c.baseline].to_numpy(float))
                    rows.append(
                        {
                            "claim": claim.key,
                            "table": number,
                            "comparison": c.label(),
                            "side": c.side,
                            "source": source,
                            "rule": score(claim, table),
                            "verdict": verdict(claim, table),
                            "n": u.n,
                            "mean": u.mean,
                            "low": u.low,
                            "high": u.high,
                            "p_better": u.p_improve,
                            "excludes_zero": bool(u.low > 0 or u.high < 0),
                            "runs_needed": runs_needed(d),
                            "text": u.text(),
                        }
                    )
    out = pd.DataFrame(rows)
    if not out.empty:
        out["runs_needed"] = out["runs_needed"].astype("Int64")  # <NA>: never, at the observed spread
    return out


def late_touches(episodes: Mapping[str, pd.DataFrame], last: int = 500) -> pd.DataFrame:
    """Per configuration: touches per episode over each run's last ``last`` episodes, mean over the
    runs with the lowest and highest run."""
    rows = []
    for config, ep in episodes.items():
        n = int(ep["episode"].max()) + 1
        per_run = ep[ep["episode"] >= n - min(last, n)].groupby("seed")["touches"].mean()
        rows.append({"config": config, "touches": float(per_run.mean()), "lowest": float(per_run.min()),
                     "highest": float(per_run.max())})  # fmt: skip
    return pd.DataFrame(rows, columns=["config", "touches", "lowest", "highest"])


def supported(claims: pd.DataFrame) -> pd.DataFrame:
    """Per claim and source: on how many of its tables the rule supports it, and how many of its
    comparisons have an interval that excludes zero."""
    verdicts = claims.drop_duplicates(["claim", "table", "source"])
    out = verdicts.groupby(["claim", "source"], sort=False).agg(
        tables=("table", "size"), supports=("verdict", lambda v: int((v == "supports the claim").sum()))
    )
    decided = claims.groupby(["claim", "source"], sort=False).agg(
        comparisons=("excludes_zero", "size"), decided=("excludes_zero", "sum")
    )
    return out.join(decided).reset_index()
