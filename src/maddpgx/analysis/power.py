"""How many runs a paired comparison needs, and how a plan fixed before the runs reads them.

A comparison pairs configuration A's run of seed s with configuration B's run of seed s (the same
sequence of initial states; docs/paper-choices.md, "Tables' rows"), so the test is the paired t-test
on the per-seed differences d_s = count_A(s) - count_B(s). Its power at n pairs, for a true mean
difference mu and a standard deviation of differences sigma, is that of the noncentral t
distribution with n - 1 degrees of freedom and noncentrality mu / sigma * sqrt(n) (the textbook
computation, as G*Power's "matched pairs" does it).

The reading, for a claim that A is better than B in the direction ``sign`` (+1: higher counts are
better, the prey's side; -1: lower are better, the predators'):
- *holds*: the two-sided 95 % t interval of the mean difference excludes zero on the claim's side;
- *reversed*: it excludes zero on the other side;
- *no effect larger than delta*: two one-sided tests at alpha each (TOST), i.e. the 90 % interval
  lies inside [-delta, +delta];
- *undecided*: none of these.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

HOLDS, REVERSED, EQUIVALENT, UNDECIDED = "holds", "reversed", "no effect larger than delta", "undecided"


def paired_power(effect: float, sd: float, n: int, alpha: float = 0.05) -> float:
    """Power of the two-sided paired t-test at level ``alpha`` with ``n`` pairs, when the differences
    have mean ``effect`` and standard deviation ``sd``."""
    if n < 2 or sd <= 0:
        raise ValueError(f"paired power needs n >= 2 and sd > 0, got n={n}, sd={sd}")
    df = n - 1
    noncentrality = effect / sd * math.sqrt(n)
    critical = stats.t.ppf(1 - alpha / 2, df)
    return float(stats.nct.sf(critical, df, noncentrality) + stats.nct.cdf(-critical, df, noncentrality))


def runs_for_power(effect: float, sd: float, power: float = 0.8, alpha: float = 0.05, cap: int = 10_000) -> int | None:
    """The fewest pairs (at least 2) at which ``paired_power`` reaches ``power``; None beyond ``cap``."""
    for n in range(2, cap + 1):
        if paired_power(effect, sd, n, alpha) >= power:
            return n
    return None


@dataclass(frozen=True)
class Reading:
    n: int
    mean: float
    low: float  # the two-sided 1 - alpha interval of the mean difference
    high: float
    low_90: float  # the 1 - 2 alpha interval that TOST reads
    high_90: float
    p: float  # the two-sided paired t-test's p-value
    verdict: str


def tost_runs(
    sd: float, delta: float, rng: np.random.Generator, alpha: float = 0.05, power: float = 0.8, cap: int = 64
) -> int | None:
    """The fewest pairs (at least 2) at which TOST at ``alpha`` declares |effect| < ``delta`` with probability
    ``power`` when the true effect is 0 and the differences' standard deviation ``sd`` (simulated: 20,000
    draws a size); None beyond ``cap``."""
    if sd <= 0:
        return 2
    for n in range(2, cap + 1):
        d = rng.normal(0.0, sd, size=(20_000, n))
        mean, se = d.mean(1), d.std(1, ddof=1) / np.sqrt(n)
        half = stats.t.ppf(1 - alpha, n - 1) * se
        if ((mean - half > -delta) & (mean + half < delta)).mean() >= power:
            return n
    return None


def read(
    differences: np.ndarray, sign: int, delta: float, alpha: float = 0.05, equivalence_first: bool = False
) -> Reading:
    """The plan's verdict on paired differences (treated minus baseline, one per seed). Where the 95 %
    interval excludes zero and the 90 % one lies inside ±delta, the verdict is *holds* or *reversed*, or,
    with ``equivalence_first`` (#51's plan), *no effect larger than delta*: a real effect below delta."""
    if sign not in (1, -1):
        raise ValueError(f"sign must be +1 (higher is better) or -1 (lower is better), got {sign}")
    d = np.asarray(differences, dtype=float)
    if len(d) < 2 or np.ptp(d) == 0:
        raise ValueError(f"a paired reading needs at least 2 differences that vary, got {d.tolist()}")
    test = stats.ttest_1samp(d, 0.0)
    ci, ci_tost = test.confidence_interval(1 - alpha), test.confidence_interval(1 - 2 * alpha)
    equivalent = -delta < ci_tost.low and ci_tost.high < delta
    if equivalent and equivalence_first:
        verdict = EQUIVALENT
    elif ci.low > 0 or ci.high < 0:
        verdict = HOLDS if (ci.low > 0) == (sign > 0) else REVERSED
    elif equivalent:
        verdict = EQUIVALENT
    else:
        verdict = UNDECIDED
    bounds = (float(ci.low), float(ci.high), float(ci_tost.low), float(ci_tost.high))
    return Reading(len(d), float(d.mean()), *bounds, float(test.pvalue), verdict)


def holm(pvalues: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjustment (family-wise error), in the order given."""
    p = np.asarray(pvalues, dtype=float)
    order = np.argsort(p)
    adjusted = np.maximum.accumulate((len(p) - np.arange(len(p))) * p[order]).clip(max=1.0)
    out = np.empty_like(p)
    out[order] = adjusted
    return out
