"""The power analysis behind data/history_plan.md (issue #43): how many paired runs each of its
comparisons needs to detect an effect of delta, and to show no effect larger than delta (TOST) when
there is none, at the spread of per-seed differences between committed configurations that differ
in one side's algorithm (the history runs have no pilot: their own spread is not known before they
train).

    python scripts/power_history.py        # the maddpg grid's committed runs (seeds 0-7) and blocks (8-31)

Per metric (the prey's two counts over 25,000 episodes; touches per episode, the mean over the run's
episodes) it prints the standard deviation of paired differences for each proxy comparison, and the
runs for 80 % power at effect delta (paired t-test, alpha 0.05) and for 80 % TOST power at zero
effect (the 90 % interval inside [-delta, +delta]: simulated, 20,000 draws, seeded).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pandas as pd

from maddpgx.analysis.power import runs_for_power, tost_runs
from maddpgx.cli import guarded
from maddpgx.extra_runs import load_extra
from maddpgx.pages.history import run_measures
from maddpgx.summary import read_episodes

PROXIES = (("prey", "normal"), ("pred", "normal"), ("prey_online", "prey"))
DELTA = {"prey_above_zero": 500.0, "prey_above_predator_sum": 500.0, "touches": 0.25}


def per_seed(config: str) -> pd.DataFrame:
    """Every run of ``config`` (the maddpg grid's seeds and params.extra.yaml's blocks of it): index seed,
    columns the two counts and mean touches (maddpgx.pages.history.run_measures)."""
    extra, _ = load_extra()
    files = [Path(f"{extra.grid_spec().episodes_dir}/{config}.parquet")]
    files += [Path(f"data/extra/summary/{name}/episodes/{config}.parquet")
              for name, block in extra.blocks.items() if block.config == config]  # fmt: skip
    measures = run_measures({config: [read_episodes(f) for f in files]})
    return measures.pivot(index="seed", columns="measure", values="value")


@guarded
def main() -> None:
    runs = {c: per_seed(c) for c in {c for pair in PROXIES for c in pair}}
    print("proxy,metric,pairs,sd,delta,runs_for_80_at_delta,tost_runs_for_80_at_0")
    for treated, baseline in PROXIES:
        both = runs[treated].add_suffix("_t").join(runs[baseline].add_suffix("_b"), how="inner")
        for metric, delta in DELTA.items():
            d = both[f"{metric}_t"] - both[f"{metric}_b"]
            sd = float(d.std(ddof=1))
            print(f"{treated} vs {baseline},{metric},{len(d)},{sd:.3f},{delta},{runs_for_power(delta, sd)},"
                  f"{tost_runs(sd, delta, np.random.default_rng(43))}")  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())
