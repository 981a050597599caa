"""The power analysis behind data/plan.md (issue #35): per target comparison on a grid's committed
runs, the 8-run mean paired difference and its spread, the runs that give 80 % power at alpha 0.05
for that mean effect, and the power at the runs the plan can afford (--cap).

    python scripts/power_plan.py                        # the maddpg grid, cap 32
    python scripts/power_plan.py --counts reports/maddpg/counts.csv --cap 32
"""

from __future__ import annotations

import argparse
import sys

from maddpgx.analysis.metrics import METRICS, read_counts
from maddpgx.analysis.power import paired_power, runs_for_power
from maddpgx.cli import guarded
from maddpgx.errors import LogError

# (treated, baseline): the plan's targets, both on the prey's side (higher counts are better).
TARGETS = (("prey_online", "prey"), ("prey", "normal"))


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--counts", default="reports/maddpg/counts.csv")
    parser.add_argument("--cap", type=int, default=32, help="the most runs per configuration the plan can afford")
    args = parser.parse_args()
    if args.cap < 2:
        parser.error(f"--cap must be at least 2, got {args.cap}")
    counts = read_counts(args.counts)
    print("comparison,metric,runs,mean,sd,dz,runs_for_80,runs_planned,power_planned")
    for treated, baseline in TARGETS:
        for metric in METRICS:
            wide = counts[counts.metric == metric].pivot(index="seed", columns="config", values="value")
            missing = {treated, baseline} - set(wide.columns)
            if missing:
                raise LogError(f"{args.counts}: no runs of {sorted(missing)}")
            d = (wide[treated] - wide[baseline]).dropna()
            mean, sd = float(d.mean()), float(d.std(ddof=1))
            needed = runs_for_power(mean, sd)
            planned = min(needed or args.cap, args.cap)
            print(
                f"{treated} vs {baseline},{metric},{len(d)},{mean:.1f},{sd:.1f},{mean / sd:.3f},"
                f"{needed if needed is not None else 'never'},{planned},{paired_power(mean, sd, planned):.3f}"
            )


if __name__ == "__main__":
    sys.exit(main())
