"""The two grids (src/maddpgx/grids.py): the maddpg grid is params.yaml on original MADDPG's recipe."""

from __future__ import annotations

import subprocess
import sys

import yaml

from maddpgx.calibration import pilot_params
from maddpgx.config import load_params, read_yaml
from maddpgx.grids import GRIDS, MADDPG_RECIPE

from .conftest import BIN, ROOT, edit_params, pipeline_copy, sh

STAGES = yaml.safe_load((ROOT / "dvc.yaml").read_text())["stages"]


def test_the_maddpg_grid_is_the_baseline_pilot_and_differs_from_port_in_the_recipe_only():
    port, maddpg = load_params(ROOT / "params.yaml"), load_params(ROOT / "params.maddpg.yaml")
    baseline = pilot_params(
        read_yaml(ROOT / "params.yaml"), read_yaml(ROOT / "data/calibration/pilots.yaml"), "baseline"
    )
    assert maddpg == baseline  # the full-scale pilot #12 ran (reports/calibration/full/baseline.*)
    differ = {k for k, v in port.train.model_dump().items() if maddpg.train.model_dump()[k] != v}
    assert differ == {"warmup_steps", *MADDPG_RECIPE} and maddpg.train.warmup_steps == 25600
    assert (port.env, port.configs, port.report, port.crossplay) == (
        maddpg.env,
        maddpg.configs,
        maddpg.report,
        maddpg.crossplay,
    )


def test_params_maddpg_yaml_is_up_to_date():
    proc = subprocess.run(
        [sys.executable, "stages/grid_params.py", "--check"], cwd=ROOT, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr


def test_the_maddpg_stages_are_the_port_stages_on_other_paths():
    """Same script, modules and tracked keys: no train@ dependency is the grid's own."""
    port, maddpg = STAGES["train"]["do"], STAGES["train_maddpg"]["do"]
    assert port["cmd"].split()[:2] == maddpg["cmd"].split()[:2]
    assert "--params params.maddpg.yaml" in maddpg["cmd"]
    assert [d for d in port["deps"] if d.startswith(("src/", "stages/"))] == [
        d for d in maddpg["deps"] if d.startswith(("src/", "stages/"))
    ]
    outs = [next(iter(o)) if isinstance(o, dict) else o for o in maddpg["outs"]]
    assert all(o.startswith("data/maddpg/") for o in outs)
    assert STAGES["train_maddpg"]["do"]["params"] == [{"params.maddpg.yaml": STAGES["train"]["do"]["params"]}]
    assert [g.name for g in GRIDS] == ["port", "maddpg"]


def test_editing_params_yaml_regenerates_the_grid_params(tmp_path, mini_params_file):
    repo = pipeline_copy(tmp_path / "repo", mini_params_file)
    sh(["dvc", "repro", "-s", "grid_params"], cwd=repo)
    assert load_params(repo / "params.maddpg.yaml").train.episodes == load_params(repo / "params.yaml").train.episodes
    edit_params(repo / "params.yaml", lambda d: d["configs"]["pred"]["predator"].update(dropout="actor"))
    dry = sh(["dvc", "repro", "--dry", "train_maddpg@pred"], cwd=repo).stdout
    assert "Running stage 'grid_params'" in dry and "Running stage 'train_maddpg@pred'" in dry
    sh(["dvc", "repro", "-s", "grid_params"], cwd=repo)
    assert load_params(repo / "params.maddpg.yaml").configs["pred"].predator.dropout == "actor"


def test_check_configs_names_the_stages_of_one_grid_or_both(tmp_path):
    def run(*args: str, grid: str = "") -> subprocess.CompletedProcess[str]:
        env = {"PATH": f"{BIN}:/usr/bin:/bin", "GRID": grid}
        return subprocess.run(
            [sys.executable, "scripts/check_configs.py", *args], cwd=ROOT, capture_output=True, text=True, env=env
        )

    assert run("normal", "pred").stdout.split() == [
        "train@normal",
        "train@pred",
        "train_maddpg@normal",
        "train_maddpg@pred",
    ]
    assert run("normal", grid="maddpg").stdout.split() == ["train_maddpg@normal"]
    bad = run("normal", grid="madpg")
    assert bad.returncode == 2 and bad.stderr.strip() == "error: GRID='madpg' is not a grid; known: port, maddpg"
    bad = run("nope")
    assert bad.returncode == 2 and "'nope' is not a configuration" in bad.stderr and not bad.stdout
    # A block of params.extra.yaml names its one stage, on its grid's recipe (issue #35).
    block = next(iter(yaml.safe_load((ROOT / "params.extra.yaml").read_text())["blocks"]))
    assert run(block, "normal").stdout.split() == ["train@normal", "train_maddpg@normal", f"train_extra@{block}"]
    assert run(block, grid="port").stdout.split() == []
    every = run("--all").stdout.split()
    assert len(every) == 20 + len(yaml.safe_load((ROOT / "params.extra.yaml").read_text())["blocks"])


def test_a_pipeline_copy_holds_no_grids_kept_summaries():
    """Its params are another profile's: every grid's summaries are left out (scripts/pipeline_copy.sh)."""
    copy = (ROOT / "scripts/pipeline_copy.sh").read_text()
    assert all(f"':!{g.data_dir}/summary'" in copy for g in GRIDS)
