"""Calibration pilots: their params, and the distribution summaries that compare them with the paper."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import torch

from maddpgx.analysis.calibration import (
    binned_summary,
    counts_from_summary,
    log_count_distance,
    mode_shares,
    projected_counts,
    starting_low,
)
from maddpgx.calibration import pilot_params
from maddpgx.config import read_yaml
from maddpgx.errors import ParamsError
from maddpgx.summary import episode_table

from .conftest import run_script

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def spec():
    return read_yaml(ROOT / "data/calibration/pilots.yaml")


@pytest.fixture(scope="module")
def base():
    return read_yaml(ROOT / "params.yaml")


def test_every_pilot_is_valid_and_names_every_varied_choice(spec, base):
    for name in spec["pilots"]:
        params = pilot_params(base, spec, name)
        assert params.train.episodes == base["train"]["episodes"]
    port = pilot_params(base, spec, "port", episodes=5000)
    assert port.train.episodes == 5000
    assert (port.train.warmup_steps, port.train.explore, port.train.logits_l2, port.train.grad_clip) == (
        1024, "softmax_noise", 0.0, None,
    )  # fmt: skip
    baseline = pilot_params(base, spec, "baseline")
    assert (baseline.train.warmup_steps, baseline.train.explore, baseline.env.reward) == (25600, "gumbel", "mpe2")


def test_bad_pilot_names_and_keys_are_one_line_errors(spec, base):
    with pytest.raises(ParamsError, match=r"no pilot named 'prot'; known: .*port"):
        pilot_params(base, spec, "prot")
    broken = {"defaults": {}, "pilots": {"x": {"set": {"train.learning_rate": 0.1}}}}
    with pytest.raises(ParamsError, match=r"train\.learning_rate is not a known key"):
        pilot_params(base, broken, "x")
    broken = {"defaults": {}, "pilots": {"x": {"set": {"trian.lr": 0.1}}}}
    with pytest.raises(ParamsError, match=r"'trian\.lr' does not name a key"):
        pilot_params(base, broken, "x")


def test_binned_summary_and_counts():
    rows = []
    for seed, prey in ((0, [1.0, -1.0, 3.0]), (1, [-2.0, -1.0, -0.5])):
        for episode, r in enumerate(prey):
            rows += [(seed, episode, f"adversary_{k}", "predator", -1.0, episode, 0.5) for k in range(3)]
            rows.append((seed, episode, "agent_0", "prey", r, episode, 1.5))
    log = pd.DataFrame(rows, columns=["seed", "episode", "agent", "team", "reward", "touches", "policy_entropy"])
    summary = binned_summary(episode_table(log), bin_size=2)
    assert summary[["seed", "bin_start", "episodes"]].values.tolist() == [[0, 0, 2], [0, 2, 1], [1, 0, 2], [1, 2, 1]]
    first = summary.iloc[0]
    assert (first.prey_above_zero, first.prey_above_predator_sum) == (1, 2)  # above the predators' -3: both
    assert (first.prey_reward, first.touches, first.predator_entropy, first.prey_entropy) == (0.0, 0.5, 0.5, 1.5)
    counts = counts_from_summary(summary)
    assert counts.loc[0].tolist() == [2, 3, 3] and counts.loc[1].tolist() == [0, 3, 3]
    assert counts_from_summary(summary, first_episodes=2).loc[0].tolist() == [1, 2, 2]


def test_mode_shares_and_distance():
    paper = np.array([20, 21, 49, 70, 2314, 20575, 1646, 436])
    assert mode_shares(paper) == (0.5, 0.375)  # 436 is in neither mode
    assert log_count_distance(paper, paper) == 0.0
    assert log_count_distance(paper * 0 + 9, paper * 0 + 99) == pytest.approx(1.0)
    assert log_count_distance(paper[::-1], paper) == 0.0  # sorted: a distance between distributions
    with pytest.raises(ValueError, match="as many runs"):
        log_count_distance(paper[:3], paper)


def test_report_script_writes_the_page_and_figures(tmp_path):
    """From synthetic pilot summaries: the paper's row, a pilot's sorted counts, the early-sign line."""
    rows = []
    for seed in range(8):
        for episode in range(25_000):
            low = seed < 4  # four runs whose prey is above zero only in its first 30 episodes
            prey = 1.0 if (episode < 30 if low else episode % 10 == 0) else -1.0
            rows.append((seed, episode // 500 * 500, prey))
    ep = pd.DataFrame(rows, columns=["seed", "bin_start", "prey"])
    summary = (
        ep.assign(above=ep.prey > 0)
        .groupby(["seed", "bin_start"])
        .agg(episodes=("prey", "size"), prey_above_zero=("above", "sum"), prey_reward=("prey", "mean"))
        .reset_index()
    )
    summary["prey_above_predator_sum"] = summary["prey_above_zero"]
    summary["touches"], summary["predator_entropy"], summary["prey_entropy"] = 0.5, 0.1, 0.2
    cols = ["seed", "bin_start", "episodes", "prey_above_zero", "prey_above_predator_sum", "prey_reward",
            "touches", "predator_entropy", "prey_entropy"]  # fmt: skip
    (tmp_path / "full").mkdir()
    summary[cols].to_csv(tmp_path / "full/port.summary.csv", index=False)
    # Every-step screens: five seeds that stay low, three at 20 % a bin; another configuration's screen.
    (tmp_path / "screens").mkdir()
    _screen([[20, 0, 0]] * 5 + [[100, 100, 100]] * 3).to_csv(
        tmp_path / "screens/port_every_step.summary.csv", index=False
    )
    _screen([[100]] * 8).to_csv(tmp_path / "screens/port_every_step.pred.summary.csv", index=False)
    _screen([[30]] * 4 + [[100]] * 4).to_csv(tmp_path / "screens/port_every_step.prey.summary.csv", index=False)
    out = tmp_path / "calibration.md"
    proc = run_script(
        "calibration_report", ROOT, "--dir", str(tmp_path), "--out", str(out),
        "--spec", str(ROOT / "data/calibration/pilots.yaml"), "--paper-tables", str(ROOT / "data/paper/tables.csv"),
        "--findings", str(tmp_path / "none.md"),
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    page = out.read_text()
    assert "| **paper** `normal` | 20, 21, 49, 70, 436, 1,646, 2,314, 20,575 |" in page
    assert "| `port_every_step` | 1,500 | 20, 20, 20, 20, 20, 300, 300, 300 |" in page
    # 300 + 0.2 x 23,500; d: mean |log10(1 + ours) - log10(1 + paper)| over the sorted counts
    assert "| 20, 20, 20, 20, 20, 5,000, 5,000, 5,000 | 5 of 8 | 0.46 |" in page
    # The paper: 20, 21, 49, 70 below 100; ours: five start low (20 of their first 500) and stay low.
    assert "| `normal` | 4 of 8 (22–78 %) | 5 of 8 (31–86 %) | 5 of 8 (31–86 %), 1,500 ep. |" in page
    assert "| `pred` | 5 of 8 (31–86 %) | 0 of 8 (0–32 %) | 0 of 8 (0–32 %), 500 ep. |" in page
    assert "| `prey` | 5 of 8 (31–86 %) | 4 of 8 (22–78 %) | 0 of 8 (0–32 %), 500 ep. |" in page
    assert "20–30 in the 9 that start low, 100–100 in the other 15." in page
    # The paper ranks normal below pred = prey (4, 5, 5 of 8 low); the screens pred < prey < normal.
    assert "`port_every_step` against the paper: Spearman's ρ -0.87 (two-sided p 0.33) over the 3" in page
    assert "| `port` | 30, 30, 30, 30, 2,500, 2,500, 2,500, 2,500 |" in page
    assert "| 50% | 0% | 50% |" in page  # four runs low, none between, four high
    assert "in 8 of the 8 full-scale runs." in page
    assert (tmp_path / "counts.png").stat().st_size > 0 and (tmp_path / "curves.png").stat().st_size > 0
    assert (tmp_path / "pattern.png").stat().st_size > 0 and "(calibration/pattern.png)" in page
    empty = tmp_path / "empty"
    (empty / "full").mkdir(parents=True)
    proc = run_script("calibration_report", ROOT, "--dir", str(empty), "--out", str(tmp_path / "x.md"))
    assert proc.returncode == 2 and "no pilot summaries" in proc.stderr and not (tmp_path / "x.md").exists()


def test_params_yaml_carries_the_chosen_pilot(spec, base):
    """params.yaml runs the settings reports/calibration.md chose: every choice the pilots vary."""
    chosen = pilot_params(base, spec, spec["chosen"])
    ours = pilot_params(base, {"defaults": {}, "pilots": {"as is": {}}}, "as is")
    for key in spec["defaults"]:
        section, name = key.split(".")
        assert getattr(getattr(ours, section), name) == getattr(getattr(chosen, section), name), key


def _screen(per_bin: list[list[int]]) -> pd.DataFrame:
    """A pilot summary: per seed, its prey > 0 count in each 500-episode bin."""
    rows = [(seed, 500 * b, 500, k) for seed, bins in enumerate(per_bin) for b, k in enumerate(bins)]
    summary = pd.DataFrame(rows, columns=["seed", "bin_start", "episodes", "prey_above_zero"])
    summary["prey_above_predator_sum"], summary["prey_reward"], summary["touches"] = 0, -1.0, 0.5
    summary["predator_entropy"], summary["prey_entropy"] = 0.1, 0.2
    return summary


def test_projection_carries_the_last_rate_to_25000():
    """Seed 0 had 20 early and none late: it stays at 20. Seed 1 runs at 10 % at the end: 30 + 0.1 x 23,500."""
    p = projected_counts(_screen([[20, 0, 0], [10, 10, 50]]))
    assert p["count"].tolist() == [20, 70] and p["episodes"].tolist() == [1500, 1500]
    assert p["last_rate"].tolist() == [0.0, 0.1]
    assert p["projected"].tolist() == [20, 70 + 2350]


def test_starting_low_reads_the_first_500_episodes_only():
    """Seed 0: 49 of its first 500 (< 10 %), low though it escapes later; seed 1: 50, not low; seed 2: 0."""
    low = starting_low(_screen([[49, 400, 400], [50, 0, 0], [0, 0, 0]]))
    assert low.tolist() == [True, False, True]
    assert starting_low(_screen([[49, 400, 400]]), first_episodes=1000).tolist() == [False]
    with pytest.raises(ValueError, match="a screen of 1500 episodes has no first 2000"):
        starting_low(_screen([[49, 400, 400]]), first_episodes=2000)


def test_an_unfinished_pilot_is_summarised_from_its_last_checkpoint(tmp_path):
    """scripts/pilot.py --from-checkpoint: the checkpoint's episodes are the run's first episodes, exactly."""
    import importlib.util

    from maddpgx.rl.train import CHECKPOINT_FILE, train_config

    from .conftest import tiny_params

    spec = importlib.util.spec_from_file_location("pilot", ROOT / "scripts/pilot.py")
    pilot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pilot)
    params = tiny_params(episodes=8, checkpoint_every=4)
    full = train_config(params, "pred", progress=False, checkpoint_dir=tmp_path)  # leaves its episode-4 checkpoint
    log, models = pilot.checkpoint_episodes(params, "pred", tmp_path / CHECKPOINT_FILE)
    pd.testing.assert_frame_equal(log, full.log[full.log["episode"] < 4].reset_index(drop=True))
    assert set(models["agents"]["adversary_0"]) >= {"actor", "approximator"} and models["seeds"] == [0, 1]


def test_order_agreement_needs_three_configurations_and_an_order():
    """The pattern's Spearman line: none under three configurations; undefined when a side is flat."""
    from maddpgx.pages import calibration as report

    def pattern(starting: dict[str, tuple[int, int] | None]):
        paper = {"normal": (4, 8), "pred": (5, 8), "prey": (8, 8), "pred_online": (0, 2)}
        return report.Pattern(list(paper), paper, {"p": starting}, {"p": {}}, [], [])

    assert report._order_agreement(pattern({"normal": (3, 8), "pred": (5, 8)}), "p") == ""
    assert report._order_agreement(pattern({"normal": (3, 8), "pred": (5, 8), "prey": None}), "p") == ""
    flat = report._order_agreement(pattern({"normal": (4, 8), "pred": (4, 8), "prey": (4, 8)}), "p")
    assert flat.endswith("undefined (equal shares).")
    same = report._order_agreement(
        pattern({"normal": (1, 8), "pred": (2, 8), "prey": (7, 8), "pred_online": (0, 8)}), "p"
    )
    assert "Spearman's ρ 1.00" in same and "over the 4 configurations" in same


def test_tanh_saturation_reads_a_pilots_folder_and_plays_greedy_stats_episodes(tmp_path):
    """scripts/tanh_saturation.py: shares of |tanh| above the threshold per agent and seed, on the
    greedy episodes greedy_stats plays (its prey-outside share is theirs, exactly); discrete runs refused."""
    import importlib.util

    from ruamel.yaml import YAML

    from maddpgx.config import parse_params
    from maddpgx.rl.rollout import greedy_stats
    from maddpgx.rl.train import train_config

    from .conftest import tiny_raw

    spec = importlib.util.spec_from_file_location("tanh_saturation", ROOT / "scripts/tanh_saturation.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    raw = tiny_raw(episodes=4)
    raw["env"] = {"continuous_actions": True, "action_input": "force"}
    params = parse_params(raw)
    models = {"seeds": params.train.seeds, "agents": train_config(params, "normal", progress=False).models}
    YAML().dump(params.model_dump(mode="json"), tmp_path / "params.yaml")
    torch.save(models, tmp_path / "models.pt")

    table = script.saturation(tmp_path, "normal", episodes=3, threshold=0.99)
    shares = table.filter(like="saturated_")
    assert list(shares.columns) == [f"saturated_{a}" for a in ("adversary_0", "adversary_1", "adversary_2", "agent_0")]
    assert ((shares >= 0) & (shares <= 1)).all().all()
    greedy = greedy_stats(params, "normal", models, episodes=3)
    np.testing.assert_allclose(table["prey_outside"], greedy["greedy_prey_outside"])
    # Every component of a tanh is nonzero (above a tiny threshold) and below 1.
    assert (script.saturation(tmp_path, "normal", 1, 1e-12).filter(like="saturated_") == 1).all().all()
    assert (script.saturation(tmp_path, "normal", 1, 1 - 1e-12).filter(like="saturated_") == 0).all().all()

    discrete = tmp_path / "discrete"
    discrete.mkdir()
    YAML().dump(parse_params(tiny_raw()).model_dump(mode="json"), discrete / "params.yaml")
    with pytest.raises(ParamsError, match="discrete actions"):
        script.saturation(discrete, "normal", 1, 0.99)
