"""The paper's five claims, scored by the paper's own rule on its numbers and on ours.

Rule (it gives back the paper's statements from its printed tables): for a
predator-side column, lower prey counts are better; for a prey-side column, higher
are better; a tie counts as a win. Beyond the paper, whose tables carry no
uncertainty, each comparison also gets, over seeds (rows), the mean improvement
with a bootstrap 95 % interval and the probability of improvement
P(treated better than baseline) (Mann-Whitney U / (n m), ties counted half).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import pandas as pd
from scipy import stats

Side = Literal["predator", "prey"]


@dataclass(frozen=True)
class Comparison:
    side: Side
    treated: str
    baseline: str

    def label(self) -> str:
        return f"{self.treated} vs {self.baseline}"


@dataclass(frozen=True)
class Claim:
    key: str
    statement: str
    kind: Literal["dominance", "wins"]
    tables: tuple[int, ...]
    comparisons: tuple[Comparison, ...]
    # What the paper states, per table where it states it.
    paper_states: dict[int, str]
    # The direction the paper claims: the treated variant is "better" or "not_better" than the baseline.
    expect: Literal["better", "not_better"]
    note: str = ""


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "C1",
        "MADDPGX beats MADDPG: per row, both sides better than `normal` (dominance), one (contested), none (worse).",
        "dominance",
        (1, 2),
        (Comparison("predator", "pred", "normal"), Comparison("prey", "prey", "normal")),
        {1: "3 / 4 / 1"},
        "better",
    ),
    Claim(
        "C2",
        "Actor dropout beats no dropout (16 comparisons per table: 8 rows × 2 sides).",
        "wins",
        (1, 2),
        (Comparison("predator", "pred_dropout_actor", "pred"), Comparison("prey", "prey_dropout_actor", "prey")),
        {1: "14/16", 2: "13/16"},
        "better",
        "The paper states 13/16 for Table 2; its own rule on its printed numbers gives 12/16.",
    ),
    Claim(
        "C3",
        "Critic dropout does not generally beat no dropout.",
        "wins",
        (3, 4),
        (Comparison("predator", "pred_dropout_critic", "pred"), Comparison("prey", "prey_dropout_critic", "prey")),
        {3: "7/16"},
        "not_better",
    ),
    Claim(
        "C4",
        "An approximator trained online at every step (V) beats one trained from replay.",
        "wins",
        (5, 6),
        (Comparison("predator", "pred_online", "pred"), Comparison("prey", "prey_online", "prey")),
        {5: "4/6"},
        "better",
    ),
    Claim(
        "C5",
        "Approximating allies too (V All) hurts the predators, against approximating enemies only (V).",
        "wins",
        (5, 6),
        (Comparison("predator", "pred_online_all", "pred_online"),),
        {5: '0/2 ("performance severely drops")'},
        "not_better",
        "The paper's Tables 5–6 row 3 has a blank `pred_online_all` cell; that row is left out of its score.",
    ),
)


def compares_within(claim: Claim, table: pd.DataFrame) -> bool:
    """Whether ``table`` has a column for every configuration the claim compares: a params.yaml with
    fewer configurations (a small profile, a study of a few) scores only the claims it can."""
    return all(name in table.columns for c in claim.comparisons for name in (c.treated, c.baseline))


def improvement(side: Side, treated: np.ndarray, baseline: np.ndarray) -> np.ndarray:
    """Positive = the treated variant is better for its side."""
    return baseline - treated if side == "predator" else treated - baseline


def _paired(table: pd.DataFrame, c: Comparison) -> tuple[np.ndarray, np.ndarray]:
    both = table[[c.treated, c.baseline]].dropna()
    return both[c.treated].to_numpy(float), both[c.baseline].to_numpy(float)


def wins(table: pd.DataFrame, comparisons: tuple[Comparison, ...]) -> tuple[int, int]:
    """(wins, comparisons) by the paper's rule over the rows where both cells are present."""
    won = total = 0
    for c in comparisons:
        t, b = _paired(table, c)
        won += int((improvement(c.side, t, b) >= 0).sum())
        total += len(t)
    return won, total


def dominance(table: pd.DataFrame, comparisons: tuple[Comparison, ...]) -> tuple[int, int, int]:
    """(dominance, contested, worse) rows: every / some / no side better than its baseline."""
    per_row = pd.concat(
        [pd.Series(improvement(c.side, table[c.treated], table[c.baseline]) >= 0) for c in comparisons], axis=1
    )
    present = table[[col for c in comparisons for col in (c.treated, c.baseline)]].notna().all(axis=1)
    n_better = per_row[present.to_numpy()].sum(axis=1)
    k = len(comparisons)
    return int((n_better == k).sum()), int(((n_better > 0) & (n_better < k)).sum()), int((n_better == 0).sum())


def score(claim: Claim, table: pd.DataFrame) -> str:
    if claim.kind == "dominance":
        return "{} / {} / {}".format(*dominance(table, claim.comparisons))
    return "{}/{}".format(*wins(table, claim.comparisons))


@dataclass(frozen=True)
class Uncertainty:
    n: int
    mean: float
    low: float
    high: float
    p_improve: float

    def text(self) -> str:
        if self.n == 0:
            return "—"
        interval = "" if np.isnan(self.low) else f" [{_signed(self.low)}, {_signed(self.high)}]"
        return f"{_signed(self.mean)}{interval}; P(better) = {self.p_improve:.2f}"


def _signed(x: float) -> str:
    """A whole number with its sign, never "-0"."""
    return f"{round(x):+d}"


def uncertainty(table: pd.DataFrame, c: Comparison, resamples: int, seed: int) -> Uncertainty:
    """Mean improvement over rows with a percentile-bootstrap 95 % interval, and P(improvement)."""
    t, b = _paired(table, c)
    n = len(t)
    if n == 0:
        return Uncertainty(0, np.nan, np.nan, np.nan, np.nan)
    d = improvement(c.side, t, b)
    low = high = np.nan
    if n >= 2 and np.ptp(d) > 0:
        res = stats.bootstrap(
            (d,),
            np.mean,
            n_resamples=resamples,
            confidence_level=0.95,
            method="percentile",
            rng=np.random.default_rng(seed),
        )
        low, high = float(res.confidence_interval.low), float(res.confidence_interval.high)
    elif n >= 2:
        low = high = float(d[0])
    better, worse = (b, t) if c.side == "predator" else (t, b)
    u = stats.mannwhitneyu(better, worse, alternative="two-sided").statistic
    return Uncertainty(n, float(d.mean()), low, high, float(u) / (len(better) * len(worse)))


def verdict(claim: Claim, table: pd.DataFrame) -> str:
    """Does the table support the paper's direction, by the paper's rule?"""
    if claim.kind == "dominance":
        dom, _, worse_rows = dominance(table, claim.comparisons)
        better = dom > worse_rows
    else:
        won, total = wins(table, claim.comparisons)
        if total == 0:
            return "no data"
        better = won > total / 2
    agrees = better if claim.expect == "better" else not better
    return "supports the claim" if agrees else "contradicts the claim"


def score_all(
    paper: dict[int, pd.DataFrame], ours: dict[int, pd.DataFrame], resamples: int, seed: int
) -> list[dict[str, object]]:
    """Every claim on every table it names, paper and ours: a list of JSON-able rows."""
    rows: list[dict[str, object]] = []
    for claim in CLAIMS:
        for number in claim.tables:
            if number not in ours or not compares_within(claim, ours[number]):
                continue
            row: dict[str, object] = {
                "claim": claim.key,
                "table": number,
                "paper_states": claim.paper_states.get(number, ""),
                "paper_rule": score(claim, paper[number]) if number in paper else "",
                "ours_rule": score(claim, ours[number]),
                "paper_verdict": verdict(claim, paper[number]) if number in paper else "",
                "ours_verdict": verdict(claim, ours[number]),
                "comparisons": [],
            }
            for c in claim.comparisons:
                u_ours = uncertainty(ours[number], c, resamples, seed)
                u_paper = uncertainty(paper[number], c, resamples, seed) if number in paper else None
                row["comparisons"].append(  # type: ignore[union-attr]
                    {
                        "comparison": c.label(),
                        "side": c.side,
                        "ours": u_ours.__dict__,
                        "paper": None if u_paper is None else u_paper.__dict__,
                        "ours_text": u_ours.text(),
                        "paper_text": "" if u_paper is None else u_paper.text(),
                    }
                )
            rows.append(row)
    return rows
