"""Extra seeds of a grid (issue #35): params.extra.yaml's checks, the blocks' params files, the machine
record, and the plan's reading of the pooled runs (maddpgx.extra_runs, maddpgx.pages.extra_runs)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import torch
import yaml
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure

from maddpgx.analysis.power import EQUIVALENT, HOLDS, REVERSED
from maddpgx.config import read_yaml
from maddpgx.errors import ParamsError
from maddpgx.extra_runs import block_raw, load_extra, parse_extra
from maddpgx.pages.extra_runs import (
    NO_SPREAD,
    claims_at_n,
    complete,
    holm,
    machine_check,
    plot_differences,
    pooled_counts,
    readings,
    readings_frame,
    render,
    render_claims_at_n,
)

from .conftest import ROOT, run_stage

BASE = read_yaml(ROOT / "params.maddpg.yaml")  # seeds 0-7, the ten configurations
PLAN = {
    "runs": 12,
    "comparisons": [
        {"treated": "prey_online", "baseline": "prey", "better": "higher"},
        {"treated": "prey", "baseline": "normal", "better": "higher"},
    ],
    "delta": 500.0,
    "alpha": 0.05,
}


def extra_raw(**changes: Any) -> dict[str, Any]:
    raw = {
        "grid": "maddpg",
        "grid_machine": {"cpu": "Intel Xeon", "vector_capability": "AVX512"},
        "plan": PLAN,
        "blocks": {
            "prey_08_11": {"config": "prey", "seeds": [8, 9, 10, 11]},
            "normal_08_11": {"config": "normal", "seeds": [8, 9, 10, 11]},
        },
    }
    return raw | changes


def test_the_committed_file_plans_32_runs_of_three_configurations():
    extra, _ = load_extra(ROOT / "params.extra.yaml")
    assert extra.plan is not None and extra.plan.runs == 32
    assert extra.plan.configs() == ["prey_online", "prey", "normal"]
    for config in extra.plan.configs():
        seeds = extra.seeds_of(config)
        assert sorted(seeds) == list(range(8, 32))  # every seed the plan adds, once, none of the grid's


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"grid": "port2"}, "grid 'port2' is not a grid; known: port, maddpg"),
        ({"blocks": {"x": {"config": "nope", "seeds": [8]}}}, "blocks.x.config 'nope' is not a configuration"),
        ({"blocks": {"x": {"config": "prey", "seeds": [7]}}}, "seed 7 of prey is already in the grid's own runs"),
        (
            {"blocks": {"a": {"config": "prey", "seeds": [8]}, "b": {"config": "prey", "seeds": [8, 9]}}},
            "blocks.b.seeds: seed 8 of prey is already in block a",
        ),
        ({"blocks": {"summary": {"config": "prey", "seeds": [8]}}}, "block name 'summary' is taken"),
        ({"blocks": {"a b": {"config": "prey", "seeds": [8]}}}, "block name 'a b' must be letters"),
        ({"blocks": {"x": {"config": "prey", "seeds": []}}}, "blocks.x.seeds must not be empty"),
        ({"blocks": {"x": {"config": "prey", "seeds": ["8"]}}}, "blocks.x.seeds.0 must be a valid integer"),
        ({"blocks": {"x": {"config": "prey", "seeds": [1000]}}}, "1000 is crossplay.seed"),
        ({"blocks": {"x": {"config": "prey", "seeds": list(range(8, 13))}}}, "prey has 13 runs with its blocks"),
        ({"plan": PLAN | {"runs": 1}}, "plan.runs must be greater than or equal to 2"),
        ({"plan": PLAN | {"delta": 0}}, "plan.delta must be greater than 0"),
        (
            {"plan": PLAN | {"comparisons": [{"treated": "prey", "baseline": "prey", "better": "higher"}]}},
            "plan.comparisons[0] compares prey with itself",
        ),
        (
            {"plan": PLAN | {"comparisons": [{"treated": "prye", "baseline": "prey", "better": "higher"}]}},
            "plan.comparisons[0].treated 'prye' is not a configuration",
        ),
        (
            {"plan": PLAN | {"comparisons": [{"treated": "prey", "baseline": "normal", "better": "up"}]}},
            "plan.comparisons.0.better must be 'higher' or 'lower'",
        ),
        ({"blocks": {"x": {"config": "prey", "seeds": [8], "seed": 8}}}, "blocks.x.seed is not a known key"),
    ],
)
def test_a_bad_extra_file_is_one_clear_error(changes, message):
    with pytest.raises(ParamsError) as err:
        parse_extra(extra_raw(**changes), BASE)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_no_plan_and_no_blocks_is_a_valid_extra_file():
    extra = parse_extra({"grid": "maddpg", "blocks": None}, BASE)
    assert extra.plan is None and extra.blocks == {}


def test_a_block_is_the_grid_with_its_seeds():
    extra = parse_extra(extra_raw(), BASE)
    raw = block_raw(BASE, extra.blocks["prey_08_11"])
    assert raw["train"]["seeds"] == [8, 9, 10, 11] and BASE["train"]["seeds"] == list(range(8))
    raw["train"]["seeds"] = BASE["train"]["seeds"]
    assert raw == BASE


def test_extra_params_writes_a_file_per_block_and_removes_stale_ones(tmp_path):
    (tmp_path / "params.maddpg.yaml").write_text((ROOT / "params.maddpg.yaml").read_text())
    (tmp_path / "params.extra.yaml").write_text(yaml.safe_dump(extra_raw()))
    stale = tmp_path / "data/extra/params/old_block.yaml"
    stale.parent.mkdir(parents=True)
    stale.write_text("x")
    proc = run_stage("extra_params", tmp_path)
    assert proc.returncode == 0, proc.stderr
    written = sorted(p.name for p in (tmp_path / "data/extra/params").iterdir())
    assert written == ["README.md", "normal_08_11.yaml", "prey_08_11.yaml"]  # the note: git keeps the folder
    block = read_yaml(tmp_path / "data/extra/params/normal_08_11.yaml")
    assert block["train"]["seeds"] == [8, 9, 10, 11] and block["configs"] == BASE["configs"]
    before = (tmp_path / "data/extra/params/normal_08_11.yaml").stat().st_mtime_ns
    assert run_stage("extra_params", tmp_path).returncode == 0
    assert (tmp_path / "data/extra/params/normal_08_11.yaml").stat().st_mtime_ns == before  # unchanged bytes


def test_extra_params_with_a_bad_block_writes_nothing(tmp_path):
    (tmp_path / "params.maddpg.yaml").write_text((ROOT / "params.maddpg.yaml").read_text())
    bad = extra_raw(blocks={"ok": {"config": "prey", "seeds": [8]}, "bad": {"config": "prey", "seeds": [3]}})
    (tmp_path / "params.extra.yaml").write_text(yaml.safe_dump(bad))
    proc = run_stage("extra_params", tmp_path)
    assert proc.returncode == 2 and proc.stderr.startswith("error: params.extra.yaml: blocks.bad.seeds: seed 3")
    assert not (tmp_path / "data/extra/params").exists()


def test_record_machine_names_the_cpu_and_torchs_vector_capability(tmp_path):
    proc = run_stage("record_machine", tmp_path, "--out", "m/machine.json")
    assert proc.returncode == 0, proc.stderr
    record = json.loads((tmp_path / "m/machine.json").read_text())
    assert record["vector_capability"] == torch.backends.cpu.get_cpu_capability() and record["cpu"]


# --- the reading -------------------------------------------------------------------------------------


def episodes(counts: dict[int, tuple[int, int]], n: int = 100) -> pd.DataFrame:
    """A summary whose seed s has counts[s] episodes over each of the two tests."""
    rows = []
    for seed, (above_zero, above_sum) in counts.items():
        for e in range(n):
            rows.append(
                {
                    "seed": seed,
                    "episode": e,
                    "prey_above_zero": e < above_zero,
                    "prey_above_predator_sum": e < above_sum,
                }
            )
    return pd.DataFrame(rows)


def sample(config_shift: dict[str, int], seeds: range, rng: np.random.Generator) -> dict[int, tuple[int, int]]:
    base = {s: int(rng.integers(30, 60)) for s in seeds}
    return {c: {s: (base[s] + shift + int(rng.integers(-2, 3)), base[s] + shift) for s in seeds}
            for c, shift in config_shift.items()}  # fmt: skip


def pooled(shift: dict[str, int], runs: int, grid_seeds: int = 8) -> pd.DataFrame:
    rng = np.random.default_rng(0)
    counts = sample(shift, range(runs), rng)
    grid = {c: episodes({s: v for s, v in per.items() if s < grid_seeds}) for c, per in counts.items()}
    blocks = {f"{c}_new": (c, episodes({s: v for s, v in per.items() if s >= grid_seeds})) for c, per in counts.items()}
    return pooled_counts(grid, blocks)


def plan(runs: int, delta: float = 5.0):
    return parse_extra(extra_raw(plan=PLAN | {"runs": runs, "delta": delta}, blocks={}), BASE).plan


def test_holm_matches_the_textbook_step_down():
    # p = (0.01, 0.04, 0.03, 0.005): sorted 0.005, 0.01, 0.03, 0.04 -> 0.02, 0.03, 0.06, max(0.06, 0.04)
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_the_reading_waits_for_all_n_runs():
    counts = pooled({"prey_online": 10, "prey": 0, "normal": 0}, runs=12)
    partial = counts[counts.seed < 10]
    assert complete(counts, plan(12)) and not complete(partial, plan(12))
    table = readings(partial, plan(12), range(8))
    assert "atN_verdict" not in table and set(table.n8) == {8}
    extra = parse_extra(extra_raw(plan=PLAN | {"runs": 12}, blocks={}), BASE)
    page = render(extra, partial, readings_frame(extra, partial, range(8)), {}, "# Plan", "# F", range(8))
    assert "**No verdict at N yet:**" in page and "12 runs: mean" not in page


def test_the_n_run_reading_decides_what_the_grids_runs_could_not():
    counts = pooled({"prey_online": 10, "prey": 0, "normal": 0}, runs=12)
    table = readings(counts, plan(12), range(8)).set_index(["comparison", "metric"])
    assert table.loc[("prey_online vs prey", "prey_above_zero"), "atN_verdict"] == HOLDS  # +10, noise of ±4
    assert table.loc[("prey vs normal", "prey_above_predator_sum"), "atN_verdict"] == NO_SPREAD  # 0 exactly
    assert table.loc[("prey vs normal", "prey_above_zero"), "atN_verdict"] == EQUIVALENT  # noise of ±4 < 5
    assert np.isfinite(table.loc[("prey_online vs prey", "prey_above_zero"), "atN_p_holm"])
    worse = readings(pooled({"prey_online": -10, "prey": 0, "normal": 0}, runs=12), plan(12), range(8))
    assert (
        worse.set_index(["comparison", "metric"]).loc[("prey_online vs prey", "prey_above_zero"), "atN_verdict"]
        == REVERSED
    )


def test_the_machine_check_flags_blocks_that_differ_and_the_page_reads_them_alone():
    rng = np.random.default_rng(1)
    counts = sample({"prey_online": 5, "prey": 0, "normal": 0}, range(16), rng)
    counts["prey"] = {s: (a + 30, b + 30) if s >= 8 else (a, b) for s, (a, b) in counts["prey"].items()}  # new CPU
    grid = {c: episodes({s: v for s, v in per.items() if s < 8}) for c, per in counts.items()}
    blocks = {f"{c}_08_15": (c, episodes({s: v for s, v in per.items() if s >= 8})) for c, per in counts.items()}
    tidy = pooled_counts(grid, blocks)
    check = machine_check(tidy, ["prey_online", "prey", "normal"]).set_index("config")
    assert check.loc["prey", "p"] < 0.05 and check.loc["normal", "p"] > 0.05
    table = readings(tidy, plan(16), range(8))
    assert table.new_n.notna().all() and set(table.new_n) == {8}  # both comparisons read prey
    extra = parse_extra(extra_raw(plan=PLAN | {"runs": 16}, blocks={}), BASE)
    machines = {name: {"cpu": "AMD EPYC", "vector_capability": "AVX2"} for name in blocks}
    page = render(
        extra.model_copy(update={"blocks": {}}), tidy, table, machines, "# Plan\ntext", "# Findings\nby hand", range(8)
    )
    assert "the blocks' runs alone too" in page and "| `prey` | 8 |" in page and "| yes |" in page
    assert "## Findings\nby hand" in page and "### Plan\ntext" in page


def grid_claims(decided: dict[tuple[str, int, str], bool]) -> pd.DataFrame:
    """claims_by_source's shape for the maddpg grid and the paper: C1 on tables 1-2, C4 on tables 5-6,
    each comparison's 8-run interval excluding zero where ``decided`` says so."""
    rows = []
    for (claim, table, comparison), excludes in decided.items():
        for source in ("paper", "maddpg"):
            rows.append({"claim": claim, "table": table, "comparison": comparison, "source": source, "n": 8,
                         "excludes_zero": excludes and source == "maddpg",
                         "text": f"{source}:{claim}/{table}"})  # fmt: skip
    return pd.DataFrame(rows)


METRIC_OF_TABLE = {1: "prey_above_zero", 2: "prey_above_predator_sum", 5: "prey_above_zero",
                   6: "prey_above_predator_sum"}  # fmt: skip
DECIDED_AT_8 = {("C1", 1, "pred vs normal"): False, ("C1", 1, "prey vs normal"): False,
                ("C1", 2, "pred vs normal"): False, ("C1", 2, "prey vs normal"): True,
                ("C4", 5, "pred_online vs pred"): False, ("C4", 5, "prey_online vs prey"): False,
                ("C4", 6, "pred_online vs pred"): False, ("C4", 6, "prey_online vs prey"): False}  # fmt: skip


def test_the_n_run_readings_replace_the_grids_in_its_claims_and_nothing_else():
    extra = parse_extra(extra_raw(plan=PLAN | {"runs": 12, "delta": 5.0}, blocks={}), BASE)
    table = readings_frame(extra, pooled({"prey_online": 10, "prey": 0, "normal": 0}, runs=12), range(8))
    claims = grid_claims(DECIDED_AT_8)
    at_n = claims_at_n(claims, table, METRIC_OF_TABLE).set_index(["claim", "table"])
    # Only the plan's comparisons, each on its table's count; the predators' are not read.
    assert set(at_n.comparison) == {"prey vs normal", "prey_online vs prey"} and len(at_n) == 4
    assert at_n.loc[("C4", 5), "atN_verdict"] == HOLDS and at_n.loc[("C4", 5), "excludes_zero"]
    assert at_n.loc[("C4", 6), "atN_verdict"] == NO_SPREAD and not at_n.loc[("C4", 6), "excludes_zero"]
    assert at_n.loc[("C1", 2), "atN_verdict"] == NO_SPREAD  # decided at 8 runs, not at 12: the count drops
    assert at_n.loc[("C4", 5), "text"] == "maddpg:C4/5"  # the grid's 8-run text, not the paper's
    lines = render_claims_at_n(claims, table, METRIC_OF_TABLE, {"C1": "MADDPGX helps.", "C4": "Online helps."})
    page = "\n".join(lines)
    assert "| 5 | prey_online vs prey | maddpg:C4/5 | +11 [" in page and "| **holds** |" in page
    assert "| C1. MADDPGX helps. | 1 of 4 | 0 of 4 |" in page and "| C4. Online helps. | 0 of 4 | 1 of 4 |" in page
    assert "12 runs: mean [95 % t]" in page and "keep the 8-run comparisons as they are" in page


def test_the_grids_page_waits_for_all_n_runs_and_says_nothing_without_a_plan():
    extra = parse_extra(extra_raw(plan=PLAN | {"runs": 12}, blocks={}), BASE)
    counts = pooled({"prey_online": 10, "prey": 0, "normal": 0}, runs=12)
    partial = readings_frame(extra, counts[counts.seed < 10], range(8))
    claims = grid_claims(DECIDED_AT_8)
    assert claims_at_n(claims, partial, METRIC_OF_TABLE).empty
    assert "are not all in yet, so nothing above changes" in "\n".join(
        render_claims_at_n(claims, partial, METRIC_OF_TABLE, {})
    )
    none = readings_frame(extra.model_copy(update={"plan": None}), counts, range(8))
    assert none.empty and list(none.columns) == ["grid", "comparison", "metric"]
    assert render_claims_at_n(claims, none, METRIC_OF_TABLE, {}) == []


def test_the_figure_has_a_panel_per_comparison_and_count_with_each_seeds_difference():
    counts = pooled({"prey_online": 10, "prey": 0, "normal": 0}, runs=12)
    full = plot_differences(counts, plan(12), range(8))
    partial = plot_differences(counts[counts.seed < 10], plan(12), range(8))
    assert len(full.axes) == 4 and len(partial.axes) == 4

    def dots(fig: Figure) -> list[int]:
        return [sum(len(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)) for ax in fig.axes]

    assert dots(full) == [8 + 12] * 4 and dots(partial) == [8] * 4  # the grid's 8, then all 12 once they are in
    assert "12 runs: holds" in full.axes[0].get_title()


def test_a_seed_in_two_sources_is_an_error():
    ep = episodes({8: (1, 1)})
    with pytest.raises(ValueError, match="prey seed 8 is in more than one source"):
        pooled_counts({"prey": ep}, {"prey_08": ("prey", ep)})


def test_the_extra_runs_stage_names_a_block_without_its_summary(tmp_path):
    for name in ("params.maddpg.yaml", "data/plan.md"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text((ROOT / name).read_text())
    (tmp_path / "params.extra.yaml").write_text(yaml.safe_dump(extra_raw()))
    proc = run_stage("extra_runs", tmp_path)
    assert proc.returncode == 2 and "error: data/maddpg/summary/episodes/prey_online.parquet" in proc.stderr
    assert not (tmp_path / "reports").exists()


def test_the_committed_report_is_what_the_stage_writes(tmp_path):
    """reports/extra_runs.md in git is the stage's output on what git holds (dvc.lock keeps them in step)."""
    proc = run_stage("extra_runs", ROOT, "--out-dir", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "extra_runs.md").read_text() == (ROOT / "reports/extra_runs.md").read_text()
    assert Path(tmp_path / "extra_counts.csv").read_text() == (ROOT / "reports/extra_counts.csv").read_text()
