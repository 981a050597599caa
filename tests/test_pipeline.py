"""The real pipeline on small params.yaml files, in scratch copies of the repository (git init, dvc).

Every stage's outputs on all ten configurations (the tiny profile, stages run in this process in the
order of DVC's graph), and DVC's caching by params on the mini profile (real `dvc repro`)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from maddpgx.analysis.metrics import HEADLINE_NAMES, counts_per_seed, escaped_per_seed, read_counts
from maddpgx.summary import read_episodes

from .conftest import copy_repo, edit_params, sh, stages_run


@pytest.fixture(scope="module")
def pipeline(full_pipeline) -> Path:
    return full_pipeline


@pytest.fixture(scope="module")
def mini(mini_pipeline, tmp_path_factory) -> Path:
    """A copy of the mini profile's trained pipeline (the build is shared by every worker of the run)."""
    return copy_repo(mini_pipeline.pristine, tmp_path_factory.mktemp("mini_copy") / "repo")


def test_every_output_exists_and_is_well_formed(pipeline):
    reports = pipeline / "reports"
    for n in range(1, 7):
        md = (reports / "tables" / f"table{n}.md").read_text()
        assert md.startswith(f"### Table {n}") and "| No. |" in md
        assert (reports / "tables" / f"table{n}.csv").read_text().startswith("No.,config,ours,paper")
        assert (reports / "figures" / f"table{n}.png").read_bytes()[:4] == b"\x89PNG"
    configs = _metrics(reports / "metrics")
    assert len(configs) == 10
    # The maddpg grid's counts, from its own runs (other numbers than the port grid's).
    maddpg = _metrics(reports / "maddpg/metrics")
    assert sorted(maddpg) == sorted(configs) and maddpg != configs
    read_counts(reports / "maddpg/counts.csv")
    # Both grids beside the paper, one page (the grids stage).
    grids = (reports / "GRIDS.md").read_text()
    assert "## The claims, per source" in grids and "## How many runs each comparison needs" in grids
    assert "## Findings\n\n" + (pipeline / "data/grids/findings.md").read_text().strip() in grids
    assert all(f"| `{name}` |" in grids for name in configs) and "random play on both sides: " in grids
    scored = pd.read_csv(reports / "grids_claims.csv")
    assert list(dict.fromkeys(scored.source)) == ["paper", "port", "maddpg"] and set(scored.claim) == {
        f"C{k}" for k in range(1, 6)
    }
    for name in configs:
        for fig in (f"curves_{name}.png", f"episode_{name}.png"):
            assert (reports / "figures" / fig).read_bytes()[:4] == b"\x89PNG"
        assert (reports / "curves" / f"{name}.csv").read_text().startswith("episode,prey_reward")
    claims = (reports / "claims.md").read_text()
    assert all(f"## C{k}." in claims for k in range(1, 6))
    readme = (reports / "README.md").read_text()
    assert "figures/table1.png" in readme and "\n## C1." not in readme and "\n### C1." in readme
    read_counts(reports / "counts.csv")
    assert "## Outcome modes" in readme and "\n## Cross-play" in readme and "crossplay.png" in readme
    assert (reports / "crossplay.png").read_bytes()[:4] == b"\x89PNG"
    crossplay = (reports / "crossplay.csv").read_text().splitlines()
    assert crossplay[0].startswith("predator_config,predator_seed,prey_config,prey_seed")
    assert len(crossplay) == 1 + 10 * 2 * 10 * 2  # every predator team against every prey, all seed pairs
    # Both grids' teams in one matrix (crossplay_grids), its grid-against-grid table in GRIDS.md too.
    across = pd.read_csv(reports / "grids_crossplay.csv")
    assert len(across) == 20 * 2 * 20 * 2 and set(across.prey_config) == {
        f"{grid}/{name}" for grid in ("port", "maddpg") for name in configs
    }
    assert "## Grid against grid" in (reports / "grids_crossplay.md").read_text()
    assert (reports / "grids_crossplay.png").read_bytes()[:4] == b"\x89PNG"
    assert "## Cross-play across the grids" in grids and "| `maddpg` | `port` | 20 | " in grids


def _metrics(folder: Path) -> dict[str, dict]:
    return {p.stem: json.loads(p.read_text()) for p in sorted(folder.glob("*.json"))}


def test_metrics_equal_counts_recomputed_from_the_episodes(pipeline):
    """The headline metrics and counts.csv say what the committed episodes files say, per configuration."""
    metrics, counts = _metrics(pipeline / "reports/metrics"), read_counts(pipeline / "reports/counts.csv")
    for name, entry in metrics.items():
        episodes = read_episodes(pipeline / "data/summary/episodes" / f"{name}.parquet")
        recomputed = counts_per_seed(episodes).join(escaped_per_seed(episodes))
        assert entry["runs"] == len(recomputed) == 2
        for metric, key in HEADLINE_NAMES.items():
            assert entry[key] == {"median": float(recomputed[metric].median()),
                                  "mean": pytest.approx(recomputed[metric].mean(), abs=0.05)}  # fmt: skip
        assert entry["escaped_share"] == pytest.approx(recomputed["prey_escaped"].mean(), abs=1e-3)
        ours = counts[counts.config == name].pivot(index="seed", columns="metric", values="value")
        pd.testing.assert_frame_equal(ours[list(recomputed.columns)], recomputed, check_names=False,
                                      check_dtype=False)  # fmt: skip


def test_second_repro_runs_nothing(mini):
    out = sh(["dvc", "repro"], cwd=mini).stdout
    assert "Running stage" not in out
    assert sh(["dvc", "status"], cwd=mini).stdout.strip() == "Data and pipelines are up to date."


def test_crossplay_params_rerun_crossplay_only(mini, tmp_path):
    params = mini / "params.yaml"
    before = params.read_text()
    try:
        edit_params(params, lambda d: d["crossplay"].update(episodes=7))
        dry = stages_run(sh(["dvc", "repro", "--dry"], cwd=mini).stdout)
        # No train stage; --dry cannot know that crossplay.md will change, so it may leave out report
        # (nor that grids_crossplay.csv will, for grids); grid_params rewrites params.maddpg.yaml from any
        # params.yaml edit (no train_maddpg@ key changes); the approximator probe plays crossplay.episodes.
        assert {"crossplay", "crossplay_grids", "approximator"} <= dry <= {
            "crossplay", "crossplay_grids", "approximator", "report", "grids", "grid_params"}  # fmt: skip
    finally:
        params.write_text(before)


def test_dvc_plots_render(mini, tmp_path):
    sh(["dvc", "plots", "show", "-o", str(tmp_path / "plots")], cwd=mini)
    html = (tmp_path / "plots" / "index.html").read_text()
    assert "prey_reward" in html or "Prey reward" in html


def test_extra_blocks_train_beside_the_grid_and_are_read_by_the_plan(pipeline):
    """Each extra block trains its configuration on the grid's recipe over its own seeds, records its
    machine, and the extra_runs page reads the grid's seeds with the blocks' once the plan's N are in."""
    import yaml

    for block, config in (("prey_online_02", "prey_online"), ("prey_02", "prey"), ("normal_02", "normal")):
        params = yaml.safe_load((pipeline / f"data/extra/params/{block}.yaml").read_text())
        grid = yaml.safe_load((pipeline / "params.maddpg.yaml").read_text())
        assert params["train"].pop("seeds") == [2] and grid["train"].pop("seeds") == [0, 1] and params == grid
        episodes = read_episodes(pipeline / f"data/extra/summary/{block}/episodes/{config}.parquet")
        assert set(episodes.seed) == {2}
        machine = json.loads((pipeline / f"data/extra/summary/{block}/machine.json").read_text())
        assert set(machine) >= {"cpu", "vector_capability"}
        assert (pipeline / f"data/extra/summary/{block}/policies/{config}.pt").is_file()
    counts = pd.read_csv(pipeline / "reports/extra_counts.csv")
    assert set(counts.seed) == {0, 1, 2} and set(counts.source) == {"grid", "prey_online_02", "prey_02", "normal_02"}
    page = (pipeline / "reports/extra_runs.md").read_text()
    assert "| `prey_online` | 3 | 3 | 0–2 |" in page and "3 runs: mean [95 %]" in page and "Holm p" in page
    assert "| block `normal_02` | `normal` | 2 |" in page and "## The plan, as committed before the runs" in page
    assert (pipeline / "reports/extra_runs.png").read_bytes()[:4] == b"\x89PNG"
    # The N-run readings, and GRIDS.md reading them into the claims beside the grid's 2-run comparisons.
    readings = pd.read_csv(pipeline / "reports/extra_readings.csv")
    assert set(readings.grid) == {"maddpg"} and set(readings.n) == {3} and len(readings) == 4
    grids = (pipeline / "reports/GRIDS.md").read_text()
    assert "## The prey's open comparisons with more runs (issue #35)" in grids
    assert "| 3 runs: mean [95 % t] | plan's verdict |" in grids and "| C4. " in grids.split("(issue #35)")[1]


def test_the_approximator_probe_reads_both_grids_and_its_unchanged_play_is_cross_play(pipeline):
    """Stage approximator (#36): every MADDPGX configuration of both grids, both links, one figure; its
    unchanged greedy episodes are cross-play's same-seed pairings of the same teams."""
    reports = pipeline / "reports"
    use = pd.read_csv(reports / "approximator_use.csv")
    # Nine MADDPGX configurations per grid, and #43's trained history block (tests/conftest.py TINY_EXTRA).
    assert set(use.grid) == {"port", "maddpg"} and "normal" not in set(use.config) and use.config.nunique() == 10
    assert set(use[use.config == "prey_history"].grid) == {"maddpg"}
    across = pd.read_csv(reports / "grids_crossplay.csv")
    same = across[(across.predator_config == across.prey_config) & (across.predator_seed == across.prey_seed)]
    same = same.assign(grid=same.prey_config.str.split("/").str[0], config=same.prey_config.str.split("/").str[1])
    unchanged = use[use.condition == "unchanged"].merge(same, on=["grid", "config"], suffixes=("", "_crossplay"))
    unchanged = unchanged[unchanged.seed == unchanged.prey_seed]
    assert len(unchanged) == 2 * 9 * 2  # grids x configurations x seeds
    for column in ("touches", "prey_above_zero", "prey_above_predator_sum"):
        assert unchanged[column].to_numpy() == pytest.approx(unchanged[f"{column}_crossplay"].to_numpy())
    quality = pd.read_csv(reports / "approximator_quality.csv")
    assert set(quality["mode"]) == {"greedy", "explore"} and set(quality.relation) == {"enemy", "ally"}
    page = (reports / "approximator.md").read_text()
    assert "## Link 1" in page and "## Link 2" in page and "## The variants' mechanisms: C4 and C5" in page
    assert (reports / "approximator.png").read_bytes()[:4] == b"\x89PNG"
    assert "## Findings" in page
