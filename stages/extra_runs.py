"""DVC stage extra_runs: reports/extra_runs.md, the extra runs read by the plan (issue #35).

Reads params.extra.yaml (the plan, and the blocks of the grid's configurations), the grid's episode
summaries of the configurations the plan reads, each block's summary and machine record
(data/extra/summary/<block>), data/plan.md and the findings written by hand (data/extra/findings.md);
writes reports/extra_runs.md, reports/extra_counts.csv (every run's two counts, with its source),
reports/extra_readings.csv (the plan's readings, which stage grids reads into GRIDS.md) and
reports/extra_runs.png (the per-seed differences behind them).
"""

from __future__ import annotations

import sys
from pathlib import Path

from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.errors import LogError
from maddpgx.extra_runs import load_extra
from maddpgx.pages import plots
from maddpgx.pages.common import read_block_machine, read_stage_episodes, read_upstream
from maddpgx.pages.extra_runs import plot_differences, pooled_counts, readings_frame, render


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, extra="params.extra.yaml", blocks_dir="data/extra/summary",
                      plan="data/plan.md", findings="data/extra/findings.md", out_dir="reports")  # fmt: skip
    extra, _ = load_extra(args.extra)
    # The grid's configurations' extra seeds only: blocks of params.extra.yaml's own configurations are
    # #43's (stage history).
    own = {name: b for name, b in extra.blocks.items() if b.config not in extra.extra_configs}
    extra = extra.model_copy(update={"blocks": own})
    spec = extra.grid_spec()
    grid_params = load_params(spec.params_file)
    # Everything is read and checked before anything is written.
    planned = extra.plan.configs() if extra.plan is not None else []
    grid = {
        c: read_stage_episodes(Path(f"{spec.episodes_dir}/{c}.parquet"), f"train{spec.stage_suffix}@{c}")
        for c in planned
    }
    blocks, machines = {}, {}
    for name, block in extra.blocks.items():
        folder = Path(args.blocks_dir) / name
        blocks[name] = (
            block.config,
            read_stage_episodes(folder / "episodes" / f"{block.config}.parquet", f"train_extra@{name}"),
        )
        machines[name] = read_block_machine(folder, name)
    try:
        counts = pooled_counts(grid, blocks)
    except ValueError as exc:
        raise LogError(str(exc)) from None
    # A copy with no plan reads neither page (scripts/pipeline_copy.sh).
    plan_text, findings = (read_upstream(args.plan), read_upstream(args.findings)) if planned else ("", "")
    grid_seeds = grid_params.train.seeds
    table = readings_frame(extra, counts, grid_seeds)
    page = render(extra, counts, table, machines, plan_text, findings, grid_seeds)
    write_text(f"{args.out_dir}/extra_counts.csv", counts.to_csv(index=False))
    write_text(f"{args.out_dir}/extra_readings.csv", table.to_csv(index=False))
    plots.save(plot_differences(counts, extra.plan, grid_seeds), f"{args.out_dir}/extra_runs.png")
    write_text(f"{args.out_dir}/extra_runs.md", page)


if __name__ == "__main__":
    sys.exit(main())
