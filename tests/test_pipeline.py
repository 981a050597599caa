"""The real pipeline on a tiny params.yaml, in a scratch copy of the repository (git init, dvc repro)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from maddpgx.logs import read_log
from maddpgx.metrics import counts_per_seed, escaped_per_seed, read_counts
from maddpgx.summary import episode_table

from .conftest import edit_params, sh


def _stages_run(output: str) -> set[str]:
    return {line.split("'")[1] for line in output.splitlines() if line.startswith("Running stage")}


@pytest.fixture(scope="module")
def pipeline(single_machine) -> Path:
    return single_machine.repo


def test_every_output_exists_and_is_well_formed(pipeline):
    reports = pipeline / "reports"
    for n in range(1, 7):
        md = (reports / "tables" / f"table{n}.md").read_text()
        assert md.startswith(f"### Table {n}") and "| No. |" in md
        assert (reports / "tables" / f"table{n}.csv").read_text().startswith("No.,config,ours,paper")
        assert (reports / "figures" / f"table{n}.png").read_bytes()[:4] == b"\x89PNG"
    configs = json.loads((reports / "metrics.json").read_text())
    assert len(configs) == 10
    # The maddpg grid's counts, from its own runs (other numbers than the port grid's).
    maddpg = json.loads((reports / "maddpg/metrics.json").read_text())
    assert list(maddpg) == list(configs) and maddpg != configs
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


def test_metrics_equal_counts_recomputed_from_logs(pipeline):
    metrics = json.loads((pipeline / "reports/metrics.json").read_text())
    for name, entry in metrics.items():
        episodes = episode_table(read_log(pipeline / "data/runs" / f"{name}.parquet"))  # from the raw log
        recomputed = counts_per_seed(episodes).join(escaped_per_seed(episodes))
        for seed, row in recomputed.iterrows():
            assert entry[f"seed_{seed}"] == {k: int(v) for k, v in row.items()}
        assert entry["mean"]["prey_above_zero"] == pytest.approx(recomputed["prey_above_zero"].mean(), abs=1e-3)


def test_second_repro_runs_nothing(pipeline):
    out = sh(["dvc", "repro"], cwd=pipeline).stdout
    assert "Running stage" not in out
    assert sh(["dvc", "status"], cwd=pipeline).stdout.strip() == "Data and pipelines are up to date."


def test_crossplay_params_rerun_crossplay_only(pipeline, tmp_path):
    params = pipeline / "params.yaml"
    before = params.read_text()
    try:
        edit_params(params, lambda d: d["crossplay"].update(episodes=7))
        dry = _stages_run(sh(["dvc", "repro", "--dry"], cwd=pipeline).stdout)
        # No train stage; --dry cannot know that crossplay.md will change, so it may leave out report
        # (nor that grids_crossplay.csv will, for grids); grid_params rewrites params.maddpg.yaml from any
        # params.yaml edit (no train_maddpg@ key changes).
        assert {"crossplay", "crossplay_grids"} <= dry <= {"crossplay", "crossplay_grids", "report", "grids",
                                                          "grid_params"}  # fmt: skip
    finally:
        params.write_text(before)


def test_editing_one_config_reruns_only_it_and_downstream(pipeline):
    sh(["git", "add", "-A"], cwd=pipeline)
    sh(["git", "-c", "user.email=t@localhost", "-c", "user.name=t", "commit", "-qm", "first results"], cwd=pipeline)

    def edit(d):
        d["configs"]["pred_dropout_actor"]["predator"]["algo"] = "random"

    edit_params(pipeline / "params.yaml", edit)
    downstream = {"summary@pred_dropout_actor", "counts", "tables", "claims", "plots", "crossplay", "report",
                  "reproduction", "crossplay_grids"}  # fmt: skip
    # params.yaml's edit reaches the maddpg grid through grid_params: its stage of that config retrains too.
    downstream |= {
        "grid_params",
        "train_maddpg@pred_dropout_actor",
        "summary_maddpg@pred_dropout_actor",
        "counts_maddpg",
        "grids",
    }
    dry = _stages_run(sh(["dvc", "repro", "--dry"], cwd=pipeline).stdout)
    # --dry cannot know that counts.csv will change, so it may leave out tables and claims.
    assert {s for s in dry if s.startswith("train@")} == {"train@pred_dropout_actor"}
    # Nor can it see through grid_params to the maddpg grid's stage: that one shows in what ran.
    assert dry - {"train@pred_dropout_actor"} <= downstream and {"counts", "grid_params"} <= dry
    counts_before = (pipeline / "reports/counts.csv").read_bytes()
    ran = _stages_run(sh(["dvc", "repro"], cwd=pipeline).stdout)
    counts_changed = (pipeline / "reports/counts.csv").read_bytes() != counts_before
    assert counts_changed, "the edit should change the counts, or the diff below checks nothing"
    assert ran == {"train@pred_dropout_actor"} | downstream

    # What CI writes into its job summary: the diffs against the committed results.
    params_diff = sh(["dvc", "params", "diff", "--md"], cwd=pipeline).stdout
    assert "configs.pred_dropout_actor.predator.algo" in params_diff
    diff = sh(["dvc", "metrics", "diff", "--md"], cwd=pipeline).stdout
    assert "reports/metrics.json" in diff
    changed = [line for line in diff.splitlines() if line.startswith("| reports/metrics.json")]
    assert changed and all("pred_dropout_actor." in line for line in changed)


def test_dvc_plots_render(pipeline, tmp_path):
    sh(["dvc", "plots", "show", "-o", str(tmp_path / "plots")], cwd=pipeline)
    html = (tmp_path / "plots" / "index.html").read_text()
    assert "prey_reward" in html or "Prey reward" in html
