"""DVC stage history: reports/history.md, issue #43's plan read on its runs.

Reads params.extra.yaml (the plan, the blocks and their configurations), the `maddpg` grid's episode
summaries and every block's (data/extra/summary/<block>: episodes and machine record) of the
configurations the plan reads, reports/history_probe.csv (stage history_probe), stage approximator's
reports/approximator_quality.csv and approximator_use.csv, data/history_plan.md and the findings
written by hand (data/history/findings.md); writes reports/history.md, reports/history.png (learning
curves), reports/history_measures.csv (every run's three measures) and reports/history_readings.csv.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd

from maddpgx.analysis.history_probe import COLUMNS
from maddpgx.atomic import write_text
from maddpgx.cli import guarded, stage_args
from maddpgx.config import load_params
from maddpgx.errors import LogError
from maddpgx.extra_runs import load_extra
from maddpgx.pages import plots
from maddpgx.pages.common import read_block_machine, read_stage_episodes, read_upstream, read_upstream_csv
from maddpgx.pages.extra_runs import GRID_SOURCE
from maddpgx.pages.history import (
    cpu_check,
    cpu_check_markdown,
    links_markdown,
    plot_curves,
    probe_table,
    readings,
    render,
    run_measures,
)


@guarded
def main() -> None:
    args = stage_args(__doc__, params=False, extra="params.extra.yaml", blocks_dir="data/extra/summary",
                      probe="reports/history_probe.csv", quality="reports/approximator_quality.csv",
                      use="reports/approximator_use.csv", plan="data/history_plan.md",
                      findings="data/history/findings.md", out_dir="reports")  # fmt: skip
    extra, _ = load_extra(args.extra)
    plan = extra.history_plan
    spec = extra.grid_spec()
    grid_params = load_params(spec.params_file)
    report = grid_params.require_report()
    # Everything is read and checked before anything is written.
    episodes: dict[str, list[pd.DataFrame]] = {}
    machines = []
    runs: list[tuple[str, int, str, str]] = []  # config, seed, source, CPU: the plan's check before pooling
    for config in plan.configs() if plan else []:
        frames = []
        if config in grid_params.configs:
            stage = f"train{spec.stage_suffix}@{config}"
            frames.append(read_stage_episodes(Path(f"{spec.episodes_dir}/{config}.parquet"), stage))
            cpu = extra.grid_machine
            where = f"{cpu.cpu}, {cpu.vector_capability}" if cpu else "not recorded"
            machines.append(f"| `{config}` | the grid's | {', '.join(map(str, grid_params.train.seeds))} | {where} |")
            capability = cpu.vector_capability if cpu else "not recorded"
            runs += [(config, seed, GRID_SOURCE, capability) for seed in grid_params.train.seeds]
        for name, block in extra.blocks.items():
            if block.config != config:
                continue
            folder = Path(args.blocks_dir) / name
            frames.append(read_stage_episodes(folder / "episodes" / f"{config}.parquet", f"train_extra@{name}"))
            m = read_block_machine(folder, name)
            seeds = ", ".join(map(str, block.seeds))
            machines.append(f"| `{config}` | block `{name}` | {seeds} | {m['cpu']}, {m['vector_capability']} |")
            runs += [(config, seed, name, m["vector_capability"]) for seed in block.seeds]
        episodes[config] = frames
    probe = read_upstream_csv(args.probe, COLUMNS, "history_probe")
    quality = read_upstream_csv(args.quality, ["grid", "config", "mode", "relation", "seed", "loglik"], "approximator")
    use = read_upstream_csv(args.use, ["grid", "config", "condition", "seed", "actions_changed"], "approximator")
    findings = read_upstream(args.findings) if plan else ""
    try:
        measures = run_measures(episodes)
    except ValueError as exc:
        raise LogError(str(exc)) from None
    table = readings(measures, plan) if plan else pd.DataFrame()
    probed = probe_table(probe, report.bootstrap_resamples, report.bootstrap_seed) if len(probe) else probe
    sides: dict[str, list[str]] = {}
    for c in plan.comparisons if plan else []:
        side = "prey" if c.better == "higher" else "predators"
        sides.setdefault(side, [])
        sides[side] += [n for n in (c.baseline, c.treated) if n not in sides[side]]
    read = [n for group in sides.values() for n in group]
    ordered = [n for n in read if n in grid_params.configs] + [n for n in read if n in extra.extra_configs]
    links = links_markdown(quality[quality.grid == extra.grid], use[use.grid == extra.grid], ordered)
    machine_lines = ["| configuration | runs | seeds | CPU |", "|---|---|---|---|", *machines]
    run_cpus = pd.DataFrame(runs, columns=["config", "seed", "source", "vector_capability"])
    cpu_lines = cpu_check_markdown(cpu_check(measures, run_cpus), run_cpus, plan.alpha) if plan else []
    page = render(plan, table, probed, links, machine_lines, cpu_lines, findings, "history.png")
    write_text(f"{args.out_dir}/history_measures.csv", measures.to_csv(index=False))
    write_text(f"{args.out_dir}/history_readings.csv", table.to_csv(index=False))
    curves = {c: pd.concat(f, ignore_index=True) for c, f in episodes.items() if f}
    plots.save(plot_curves(curves, sides, report.rolling_window), f"{args.out_dir}/history.png")
    write_text(f"{args.out_dir}/history.md", page)


if __name__ == "__main__":
    sys.exit(main())
