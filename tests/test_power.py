"""The plan's power analysis and reading (maddpgx.analysis.power)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from maddpgx.analysis.power import EQUIVALENT, HOLDS, REVERSED, UNDECIDED, paired_power, read, runs_for_power


def test_power_is_the_textbook_matched_pairs_figure():
    # G*Power's matched-pairs example: d = 0.5, two-sided alpha 0.05, 80 % power -> 34 pairs (0.808).
    assert runs_for_power(0.5, 1.0) == 34
    assert paired_power(0.5, 1.0, 34) == pytest.approx(0.808, abs=0.002)
    assert paired_power(0.0, 1.0, 20) == pytest.approx(0.05, abs=1e-9)  # no effect: the test's level


def test_power_agrees_with_simulated_t_tests():
    rng = np.random.default_rng(0)
    d = rng.normal(226.0, 558.0, size=(20_000, 32))  # the 8-run prey_online - prey spread, 32 runs
    rejected = stats.ttest_1samp(d, 0.0, axis=1).pvalue < 0.05
    assert rejected.mean() == pytest.approx(paired_power(226.0, 558.0, 32), abs=0.01)


def test_the_readings():
    up = np.array([3.0, 4.0, 5.0, 4.0, 3.5, 4.5])
    assert read(up, +1, delta=1.0).verdict == HOLDS  # higher is better and it is higher
    assert read(up, -1, delta=1.0).verdict == REVERSED  # lower is better and it is higher
    flat = np.array([0.1, -0.1, 0.05, -0.05, 0.0, 0.02])
    assert read(flat, +1, delta=1.0).verdict == EQUIVALENT
    assert read(flat, +1, delta=0.05).verdict == UNDECIDED  # too tight a bound to show
    r = read(up, +1, delta=1.0)
    assert r.low < r.low_90 < r.mean < r.high_90 < r.high and r.n == 6
    with pytest.raises(ValueError, match="sign must be"):
        read(up, 0, delta=1.0)
    with pytest.raises(ValueError, match="at least 2"):
        read(up[:1], 1, delta=1.0)
    with pytest.raises(ValueError, match="that vary"):
        read(np.ones(4), 1, delta=1.0)
