"""Issue #62's reading (maddpgx.analysis.paper) and its evaluation stage (stages/paper_eval.py)."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest
import yaml

from maddpgx import summary
from maddpgx.analysis import paper, paper_values
from maddpgx.analysis.power import EQUIVALENT, HOLDS, REVERSED
from maddpgx.chance_runs import CHANCE_RUNS, chance_runs, chance_runs_raw
from maddpgx.config import load_params, read_yaml
from maddpgx.envs import make_batched_env
from maddpgx.errors import ParamsError
from maddpgx.pages import paper as page
from maddpgx.paper_params import PAPER_FILE, PAPER_MEASURES, extension_raw, paper_params_file, parse_paper
from maddpgx.rl import chance
from maddpgx.rl.greedy import greedy_episodes

from .conftest import ROOT, TINY_PIPELINE_TRAIN, run_stage

RAW = read_yaml(ROOT / PAPER_FILE)
CHANCE = "data/paper/chance/simple_tag.csv"  # stage paper_chance's committed table
PLAN = parse_paper(RAW).plan


def _train_paper_run(cwd, game: str, config: str, block: str = "") -> None:
    """train_paper@'s commands on params/<game>-openai.yaml (train_paper_extension@'s on
    params/<game>-openai-<block>.yaml): train into full/, the compact copy into summary/."""
    params = f"params/{game}-openai{'-' + block if block else ''}.yaml"
    where = f"{game}-openai{'/' + block if block else ''}"
    for stage, *args in (
        ("train", "--params", params, "--config", config, "--out-dir", f"full/{where}"),
        ("compact_run", "--config", config, "--full-dir", f"full/{where}", "--entropy-block",
         str(RAW["entropy_block"]), "--out-dir", f"summary/{where}"),
        ("record_machine", "--out", f"summary/{where}/machine/{config}.json"),
    ):  # fmt: skip
        proc = run_stage(stage, cwd, *args)
        assert proc.returncode == 0, proc.stderr


def _tiny_trained_run(tmp_path, game: str, config: str, seeds: list[int] | None = None) -> str:
    """params.paper.yaml listing only ``game``'s one run of the setup (a short plan), its params file for a
    4-episode run, and the run trained as train_paper@ trains it; returns the run's key."""
    key = f"{game}-openai-{config}"
    raw = copy.deepcopy(RAW)
    raw["paper_runs"] = {key: {"game": game, "setup": "openai", "config": config}}
    raw["paper_extensions"] = {}  # the committed ones extend runs not listed here
    raw["plan"].update(stochastic_episodes=3, greedy_episodes=2, window=2)
    (tmp_path / "params.paper.yaml").write_text(yaml.safe_dump(raw))
    (tmp_path / "chance_runs.yaml").write_text(yaml.safe_dump(chance_runs_raw(parse_paper(raw))))  # paper_params'
    params = read_yaml(ROOT / paper_params_file(game, "openai"))
    params["train"].update({**TINY_PIPELINE_TRAIN, "episodes": 4, "checkpoint_every": 0,
                            **({"seeds": seeds} if seeds else {})})  # fmt: skip
    (tmp_path / "params").mkdir()
    (tmp_path / "params" / f"{game}-openai.yaml").write_text(yaml.safe_dump(params))
    _train_paper_run(tmp_path, game, config)
    return key


def _values(game: str, measure: str, by_config: dict[str, np.ndarray], setup: str = "openai",
            window: str = "stochastic") -> pd.DataFrame:  # fmt: skip
    rows = [{"game": game, "setup": setup, "config": config, "window": window, "seed": seed, "measure": measure,
             "value": float(v)} for config, values in by_config.items() for seed, v in enumerate(values)]  # fmt: skip
    return pd.DataFrame(rows, columns=paper_values.VALUE_COLUMNS)


def test_the_papers_figure_lies_inside_above_or_below_our_interval():
    rng = np.random.default_rng(0)
    values = pd.concat([
        _values("simple_tag", "touches", {"adversary_maddpg": 16.0 + rng.normal(0, 1, 8),  # the paper's 16.1
                                          "good_maddpg": 1.0 + rng.normal(0, 0.1, 8)}),  # far below its 10.3
        _values("simple_speaker_listener", "target_reached", {"maddpg": np.full(8, 0.9) + rng.normal(0, 0.01, 8)}),
    ])  # fmt: skip
    table = paper.figures(values, PLAN).set_index(["game", "measure", "config"])
    assert table.loc[("simple_tag", "touches", "adversary_maddpg"), "where"] == "inside"
    low_touches = table.loc[("simple_tag", "touches", "good_maddpg")]
    assert low_touches["where"] == "above" and low_touches["gap_in_delta"] == pytest.approx(
        (10.3 - low_touches["high"]) / PLAN.delta["touches"])
    assert table.loc[("simple_speaker_listener", "target_reached", "maddpg"), "where"] == "below"  # 0.84 < ours
    assert table.loc[("simple_spread", "distance", "maddpg"), "where"] == "not run"


def test_a_comparison_is_read_with_the_sides_sign_and_the_equivalence_first_rule():
    rng = np.random.default_rng(1)
    base = rng.normal(5.0, 1.0, 8)
    plan = PLAN.model_copy(update={"comparisons": [c for c in PLAN.comparisons if c.game == "simple_tag"]})
    cases = {  # the prey's side: fewer touches are better for it
        "more touches from MADDPG predators": (base + 2.0 + rng.normal(0, 0.1, 8), HOLDS),
        "fewer touches from MADDPG predators": (base - 2.0 + rng.normal(0, 0.1, 8), REVERSED),
        "a real but tiny difference": (base + 0.02 + rng.normal(0, 0.01, 8), EQUIVALENT),
    }
    for treated, verdict in cases.values():
        values = _values("simple_tag", "touches", {"adversary_maddpg": treated, "ddpg": base})
        row = paper.comparisons(values, plan).iloc[0]
        assert (row.treated, row.side, row.verdict, row.n) == ("adversary_maddpg", "adversary", verdict, 8)
    fewer = base - 2.0 + rng.normal(0, 0.1, 8)
    good = paper.comparisons(_values("simple_tag", "touches", {"good_maddpg": fewer, "ddpg": base}), plan)
    assert good.set_index("treated").loc["good_maddpg", "verdict"] == HOLDS  # fewer touches: the prey did better
    assert set(good.verdict) - {HOLDS} == {"not run"}


def test_the_internal_pilot_extends_a_comparison_to_16_pairs_only_where_its_spread_needs_it():
    rng = np.random.default_rng(2)
    (c,) = [c for c in PLAN.comparisons if c.game == "simple_tag" and c.treated == "adversary_maddpg"]
    base = rng.normal(5.0, 1.0, 16)
    noisy = _values("simple_tag", "touches", {"adversary_maddpg": base + rng.normal(0, 1.0, 16), "ddpg": base})
    quiet = _values("simple_tag", "touches", {"adversary_maddpg": base + rng.normal(0, 0.01, 16), "ddpg": base})
    assert len(paper.pairs(noisy, c, PLAN, "stochastic")) == 16  # σ 1 against δ 0.25: 8 pairs are too few
    assert len(paper.pairs(quiet, c, PLAN, "stochastic")) == 8
    half = noisy[(noisy.config == "ddpg") | (noisy.seed < 8)]  # the treated not extended yet
    assert len(paper.pairs(half, c, PLAN, "stochastic")) == 8


def test_a_games_direction_verdict():
    def readings(*verdicts):
        return pd.DataFrame({"game": "g", "direction": True, "verdict": list(verdicts)})

    assert paper.direction(readings(HOLDS, HOLDS)) == {"g": "agrees"}
    assert paper.direction(readings(HOLDS, EQUIVALENT)) == {"g": "agrees in part"}
    assert paper.direction(readings(HOLDS, REVERSED)) == {"g": "disagrees"}
    assert paper.direction(readings("undecided", EQUIVALENT)) == {"g": "does not show it"}
    assert paper.direction(readings(HOLDS, "not run")) == {"g": "not run"}
    waiting = readings("undecided", HOLDS).assign(pilot=["extend", ""])  # its seeds 8-15 not trained yet
    assert paper.direction(waiting) == {"g": "agrees in part, provisional"}
    assert paper.direction(waiting.assign(pilot="extended")) == {"g": "agrees in part"}
    assert paper.direction(waiting.assign(verdict="not run")) == {"g": "not run"}


def test_a_mistyped_plan_is_one_line_naming_the_key():
    for edit, says in (
        (lambda p: p["delta"].update(touchs=0.25), "plan.delta.touchs is not a measure"),
        (lambda p: p["figures"][0].update(config="maddpgx"), "plan.figures.0: 'maddpgx' is not one of games"),
        (lambda p: p["comparisons"][0].update(measure="reward"), "plan.comparisons.0: measure 'reward' has no plan"),
        (lambda p: p.update(max_runs=4), "plan.max_runs (4) is below plan.runs (8)"),
    ):
        raw = copy.deepcopy(RAW)
        edit(raw["plan"])
        with pytest.raises(ParamsError) as err:
            parse_paper(raw)
        assert says in str(err.value) and "\n" not in str(err.value), str(err.value)


@pytest.mark.parametrize("game", ["simple_speaker_listener", "simple_spread", "simple_crypto"])
def test_the_evaluation_stage_writes_every_seeds_measures_in_three_windows(tmp_path, game):
    """A tiny run of the setup trained with stages/train.py, then stages/paper_eval.py on it."""
    config = "maddpg"
    _tiny_trained_run(tmp_path, game, config, seeds=[0, 1])
    args = ["--run", f"{game}-openai-{config}", "--paper", "params.paper.yaml", "--params-dir", "params",
            "--summary-dir", "summary", "--out-dir", "eval"]  # fmt: skip
    proc = run_stage("paper_eval", tmp_path, *args)
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(tmp_path / "eval" / f"{game}-openai-{config}.csv")
    measures = {"simple_speaker_listener": {"target_reached", "distance"}, "simple_spread": {"distance", "collisions"},
                "simple_crypto": {"good_success", "adversary_success", "bob_over_eve"}}[game]  # fmt: skip
    assert set(table.measure) == measures and set(table.window) == set(paper_values.WINDOWS)
    assert len(table) == len(measures) * 3 * 2 and set(table.seed) == {0, 1} and table.value.notna().all()
    crypto = table.pivot_table(index=["window", "seed"], columns="measure", values="value")
    if game == "simple_crypto":
        assert np.allclose(crypto.bob_over_eve, crypto.good_success - crypto.adversary_success)
    proc = run_stage("paper_eval", tmp_path, *args[:1], "simple_tag-openai-ddpg", *args[2:])
    assert proc.returncode == 2 and "paper_runs has no simple_tag-openai-ddpg" in proc.stderr


def test_the_page_gives_each_figure_beside_ours_and_says_what_is_not_trained(tmp_path):
    """stages/paper.py on one tiny trained run (speaker-listener's maddpg) beside the plan's other runs."""
    game, config = "simple_speaker_listener", "maddpg"
    key = _tiny_trained_run(tmp_path, game, config)
    assert run_stage("paper_eval", tmp_path, "--run", key, "--paper", "params.paper.yaml", "--params-dir", "params",
                     "--summary-dir", "summary", "--out-dir", "eval").returncode == 0  # fmt: skip
    assert run_stage("paper_chance", tmp_path, "--paper", "params.paper.yaml", "--runs", "chance_runs.yaml",
                     "--params-dir", "params",
                     "--summary-dir", "summary", "--out", "chance.csv").returncode == 0  # no predator-prey run: no rows
    args = ["--paper", "params.paper.yaml", "--games", str(ROOT / "params.games.yaml"), "--eval-dir", "eval",
            "--summary-dir", "summary", "--chance", "chance.csv",
            "--games-summary", str(ROOT / "data/games/summary"), "--out-dir", "reports"]  # fmt: skip
    proc = run_stage("paper", tmp_path, *args)
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "reports" / "PAPER.md").read_text()
    planned = len(parse_paper(read_yaml(tmp_path / "params.paper.yaml")).planned())
    assert f"1 of the plan's {planned} runs" in text
    listener = text.split("## Cooperative communication")[1].split("## ")[0]
    assert "| target reached (share) | `maddpg` | 0.84 | " in listener and "(2) |" in listener  # ours, 2 runs
    assert "| target reached (share) | `ddpg` | 0.32 | not trained yet | – |" in listener
    assert "all at once (#51's recipe)" in text  # predator-prey's screen reads #51's committed runs
    crypto = text.split("## Covert communication")[1].split("## ")[1]  # revision 4's screens, #51's maddpg too
    assert "| Bob's success − Eve's (share) | `maddpg` | all at once (#51's recipe) | 0.1" in crypto  # no pair: not run
    assert "### Against opponents that do not learn" not in text
    assert sorted(p.name for p in (tmp_path / "reports" / "paper").glob("*.png")) == sorted(
        f"{g}.png" for g in RAW["games"])
    runs = text.split("## The runs")[1].split("## ")[0]
    assert f"| `{key}` | " in runs and "| good " in runs and " of 2) |" in runs  # its entropy, 2 seeds
    entropy = pd.read_csv(tmp_path / "reports" / "paper_entropy.csv")
    assert entropy.run.tolist() == [key] and entropy.side.tolist() == ["good"] and entropy.entropy.between(0, 2).all()
    figures = pd.read_csv(tmp_path / "reports" / "paper_figures.csv")
    assert set(figures.loc[figures.config.eq(config) & figures.game.eq(game), "where"]) <= {"inside", "above", "below"}
    public = pd.read_csv(tmp_path / "reports" / "paper_public.csv")  # openai/maddpg#23's report, beside our 2 seeds
    assert public.game.tolist() == [game] and public.runs.tolist() == [2] and public.reported.tolist() == [-60.0]
    section = text.split("## Cooperative communication")[1].split("\n## ")[0]
    assert "### Against openai/maddpg's own code" in section and "openai/maddpg#23" in section
    (tmp_path / "eval" / f"{key}.csv").unlink()
    proc = run_stage("paper", tmp_path, *args)
    assert proc.returncode == 2 and f"paper_eval@{key}" in proc.stderr and len(proc.stderr.splitlines()) == 1


def test_end_of_training_entropy_counts_the_collapsed_seeds():
    episodes = pd.DataFrame({"seed": np.repeat([0, 1, 2], 4), "episode": np.tile(range(4), 3),
                             "adversary_entropy": [1.0, 1.0, 0.05, 0.05, 1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 0.02, 0.06],
                             "good_entropy": np.full(12, 1.5)})  # fmt: skip
    table = paper.end_of_training({"g-openai-c": episodes}, window=2).set_index("side")
    assert table.loc["adversary", "entropy"] == pytest.approx((0.05 + 0.5 + 0.04) / 3)
    assert table.loc["adversary", "collapsed"] == 2 and table.loc["good", "collapsed"] == 0
    assert (table.runs == 3).all()


def test_the_pilot_flags_a_comparison_it_extends_until_its_seeds_are_in():
    """Widely spread pairs at N: the pilot asks for more, the verdict at N is provisional; with the extra
    seeds trained, it is read on them; tight pairs need no extension."""
    c = next(c for c in PLAN.comparisons if c.game == "simple_speaker_listener" and c.measure == "target_reached")
    rng = np.random.default_rng(0)
    wide = _values(c.game, c.measure, {"maddpg": rng.uniform(0, 0.4, 8), "ddpg": np.full(8, 0.02)})
    assert paper.pilot(wide, c, PLAN) == "extend"
    longer = _values(c.game, c.measure, {"maddpg": rng.uniform(0, 0.4, 16), "ddpg": np.full(16, 0.02)})
    assert paper.pilot(longer, c, PLAN) == "extended" and paper.comparisons(longer, PLAN).iloc[0].n == 16
    tight = _values(c.game, c.measure, {"maddpg": 0.5 + rng.uniform(0, 0.001, 8), "ddpg": np.full(8, 0.02)})
    assert paper.pilot(tight, c, PLAN) == ""


def test_an_extension_adds_its_seeds_to_its_runs_values_and_curves(tmp_path):
    """A committed run (seeds 0-1 of a plan of N 2, cap 4) and its extension (seeds 2-3), each trained, compacted
    and evaluated by its stages' commands: the page reads all four seeds, the comparison at the pilot's 4."""
    game, config, key = "simple_speaker_listener", "maddpg", "simple_speaker_listener-openai-maddpg"
    raw = copy.deepcopy(RAW)
    raw["paper_runs"] = {key: {"game": game, "setup": "openai", "config": config}}
    raw["paper_extensions"] = {f"{key}-seeds2-3": {"game": game, "setup": "openai", "config": config,
                                                   "first": 2, "last": 3}}  # fmt: skip
    raw["plan"].update(runs=2, max_runs=4, stochastic_episodes=3, greedy_episodes=2, window=2)
    (tmp_path / "params.paper.yaml").write_text(yaml.safe_dump(raw))
    paper_file = parse_paper(raw)
    run_raw = read_yaml(ROOT / paper_params_file(game, "openai"))
    run_raw["train"].update({**TINY_PIPELINE_TRAIN, "episodes": 4, "seeds": [0, 1], "checkpoint_every": 0})
    ext = paper_file.paper_extensions[f"{key}-seeds2-3"]
    (tmp_path / "params").mkdir()
    (tmp_path / "params" / f"{game}-openai.yaml").write_text(yaml.safe_dump(run_raw))
    (tmp_path / "params" / f"{game}-openai-seeds2-3.yaml").write_text(
        yaml.safe_dump(extension_raw(run_raw, ext, [0, 1])))
    with pytest.raises(ParamsError, match=r"seeds \[2, 3\] are the run's own train\.seeds"):
        extension_raw(run_raw, ext, [0, 1, 2, 3])
    _train_paper_run(tmp_path, game, config)
    _train_paper_run(tmp_path, game, config, "seeds2-3")
    for run in (key, f"{key}-seeds2-3"):
        assert run_stage("paper_eval", tmp_path, "--run", run, "--paper", "params.paper.yaml", "--params-dir",
                         "params", "--summary-dir", "summary", "--out-dir", "eval").returncode == 0  # fmt: skip
    assert set(pd.read_csv(tmp_path / "eval" / f"{key}-seeds2-3.csv").seed) == {2, 3}
    proc = run_stage("paper", tmp_path, "--paper", "params.paper.yaml", "--games", str(ROOT / "params.games.yaml"),
                     "--eval-dir", "eval", "--summary-dir", "summary", "--chance", str(ROOT / CHANCE),
                     "--games-summary", str(ROOT / "data/games/summary"),
                     "--out-dir", "reports")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    figures = pd.read_csv(tmp_path / "reports" / "paper_figures.csv")
    assert figures.loc[figures.config.eq(config) & figures.game.eq(game), "n"].eq(4).all()
    text = (tmp_path / "reports" / "PAPER.md").read_text()
    assert f"| `{key}-seeds2-3` | " in text.split("## The runs")[1]


def test_a_mistyped_extension_is_one_line_naming_it():
    run = {"game": "simple_tag", "setup": "openai", "config": "ddpg"}

    def bad(key: str, first: int, last: int, runs: dict | None = None) -> str:
        raw = copy.deepcopy(RAW)
        raw["paper_runs"] = {"simple_tag-openai-ddpg": run} if runs is None else runs
        raw["paper_extensions"] = {key: {**run, "first": first, "last": last}}
        with pytest.raises(ParamsError) as err:
            parse_paper(raw)
        assert "\n" not in str(err.value)
        return str(err.value)

    assert "must be named simple_tag-openai-ddpg-seeds8-15" in bad("x", 8, 15)
    assert "simple_tag-openai-ddpg is not in paper_runs; extend a committed run" in bad(
        "simple_tag-openai-ddpg-seeds8-15", 8, 15, runs={})
    assert "seeds 4-15 are not within the pilot's 8-15" in bad("simple_tag-openai-ddpg-seeds4-15", 4, 15)
    assert "seeds 8-16 are not within" in bad("simple_tag-openai-ddpg-seeds8-16", 8, 16)
    assert "last (8) is below first (9)" in bad("simple_tag-openai-ddpg-seeds9-8", 9, 8)


def test_a_screen_that_changes_nothing_reads_as_identical_runs():
    """after_all on DDPG: its critics read no other agent's target actor, so the runs are the setup's, byte for
    byte (as cooperative communication's are); the page says so instead of 'not run'."""
    assert paper.effect(np.zeros(8), 0.05, 0.05)["verdict"] == paper.IDENTICAL
    assert paper.effect(np.full(8, 0.1), 0.05, 0.05)["verdict"] == "no spread"
    assert paper.effect(np.zeros(1), 0.05, 0.05)["verdict"] == "not run"


def test_the_screens_bound_how_much_of_a_gap_they_could_close():
    """A gap the screens cannot close is bounded by their intervals' far ends toward the paper's figure, summed
    over the one-at-a-time screens (all-at-once apart); a screen that moves ours away bounds nothing; one large
    enough says the screens could close it."""
    rng = np.random.default_rng(1)
    base = 1.0 + rng.normal(0, 0.1, 8)  # far below the paper's 16.1
    values = pd.concat([
        _values("simple_tag", "touches", {"adversary_maddpg": base}),
        _values("simple_tag", "touches", {"adversary_maddpg": base + 0.5 + rng.normal(0, 0.05, 8)}, "shaped"),
        _values("simple_tag", "touches", {"adversary_maddpg": base - 0.5 + rng.normal(0, 0.05, 8)}, "discrete"),
        _values("simple_tag", "touches", {"adversary_maddpg": base}, window="training"),
        _values("simple_tag", "touches", {"adversary_maddpg": base}, window="greedy"),
    ])  # fmt: skip
    screens = paper.screens(values, PLAN, "simple_tag", ["discrete", "shaped", "episodes_25k"], ["adversary_maddpg"],
                            "touches")  # fmt: skip
    gaps = paper.gap_bounds(paper.figures(values, PLAN), screens)
    assert list(gaps.config) == ["adversary_maddpg"]  # good_maddpg is not run: no gap to read
    g = gaps.iloc[0]
    shaped = screens.set_index("screen").loc["shaped"]
    assert g.gap == pytest.approx(16.1 - base.mean())
    assert (g.read, g.planned) == (4, 5)  # episodes_25k is not run
    assert g.moves == [("discrete", pytest.approx(-0.5, abs=0.1)), ("shaped", pytest.approx(0.5, abs=0.1))]
    assert g.largest == "shaped" and g.largest_bound == pytest.approx(shaped.high)
    assert g.together_bound == pytest.approx(shaped.high)  # discrete moves it away; identical windows add 0
    assert g.share == pytest.approx(shaped.high / g.gap) and np.isnan(g.all_at_once)
    text = "\n".join(page.gaps_markdown(gaps, "simple_tag"))
    assert "4 of 5 screens read: provisional" in text and "**bounded: so far the screened choices close at most" in text
    far = values.assign(value=np.where(values.setup == "shaped", values.value + 20, values.value))
    closing = paper.gap_bounds(paper.figures(far, PLAN), paper.screens(far, PLAN, "simple_tag", ["shaped"],
                                                                       ["adversary_maddpg"], "touches"))  # fmt: skip
    assert closing.share.iloc[0] > 1
    assert "**the screens could close it**" in "\n".join(page.gaps_markdown(closing, "simple_tag"))


def test_chance_opponents_play_as_described():
    rng = np.random.default_rng(0)
    soft = chance.chance_actions(rng, (64, 3, 5))
    assert np.allclose(soft.sum(-1), 1) and (soft > 0).all() and soft.argmax(-1).std() > 0  # random, not one action
    still = chance.still_actions((4, 1, 5))
    assert (still[..., 0] == 1).all() and (still[..., 1:] == 0).all()  # u = (a1 - a2, a3 - a4) = 0
    env = make_batched_env(load_params(ROOT / paper_params_file("simple_tag", "openai")).env, 16)
    env.reset(list(range(16)))
    a = chance.chaser_actions(env)
    u = np.stack([a[..., 1] - a[..., 2], a[..., 3] - a[..., 4]], axis=-1)  # at rest: pure pursuit
    to_prey = env.pos[:, env.prey_idx[0], None] - env.pos[:, env.pred_idx]
    cos = (u * to_prey).sum(-1) / np.linalg.norm(u, axis=-1) / np.linalg.norm(to_prey, axis=-1)
    assert np.allclose(cos, 1) and np.linalg.norm(u, axis=-1).max() <= 1 + 1e-12


def test_chance_play_refuses_what_it_cannot_play():
    params = load_params(ROOT / paper_params_file("simple_tag", "openai"))
    with pytest.raises(ParamsError, match="the prey cannot be 'chaser'"):
        chance.touches(params, "maddpg", {}, 1, "trained", "chaser", np.random.default_rng(0))
    with pytest.raises(ParamsError, match="the predators cannot be 'idle'"):
        chance.touches(params, "maddpg", {}, 1, "idle", "trained", np.random.default_rng(0))
    with pytest.raises(ParamsError, match="no world 'accel 5/5'"):
        chance.touches(params, "maddpg", {}, 1, "chaser", "still", np.random.default_rng(0), "accel 5/5")
    spread = load_params(ROOT / paper_params_file("simple_spread", "openai"))
    with pytest.raises(ParamsError, match="not simple_spread"):
        chance.touches(spread, "maddpg", {}, 1, "trained", "still", np.random.default_rng(0))


def test_the_chance_stage_plays_the_setups_predator_prey_runs_alone_and_refuses_a_stale_list(tmp_path):
    """data/paper/chance_runs.yaml (stage paper_params) lists paper_runs' predator-prey runs of the setup, stage
    paper_chance's dependency instead of paper_runs whole: a run of another game or screen leaves it as it is,
    a predator-prey run of the setup changes it; a list that is not params.paper.yaml's is one line, exit 2."""
    paper = parse_paper(RAW)
    assert read_yaml(ROOT / CHANCE_RUNS) == chance_runs_raw(paper)  # the committed list is up to date
    listed = list(chance_runs(paper))
    assert listed and all(paper.paper_runs[k].game == "simple_tag" and k.startswith("simple_tag-openai-")
                          for k in listed)  # fmt: skip
    raw = copy.deepcopy(RAW)
    raw["paper_extensions"] = {}  # the committed ones extend runs an edit may drop
    raw["paper_runs"] = {k: v for k, v in raw["paper_runs"].items() if k in listed}  # every other run dropped
    assert chance_runs_raw(parse_paper(raw)) == chance_runs_raw(paper)
    del raw["paper_runs"][listed[0]]
    assert list(chance_runs(parse_paper(raw))) == listed[1:]
    (tmp_path / "params.paper.yaml").write_text(yaml.safe_dump(raw))
    (tmp_path / "chance_runs.yaml").write_text(yaml.safe_dump(chance_runs_raw(paper)))  # before the edit
    proc = run_stage("paper_chance", tmp_path, "--paper", "params.paper.yaml", "--runs", "chance_runs.yaml",
                     "--out", "chance.csv")  # fmt: skip
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "chance_runs.yaml is not params.paper.yaml's" in proc.stderr and "dvc repro -s paper_params" in proc.stderr
    assert not (tmp_path / "chance.csv").exists()


def test_the_chance_stage_plays_each_pairing_and_the_page_sets_the_paper_beside_the_chaser(tmp_path):
    """A tiny predator-prey run of the setup: stage paper_chance writes each pairing's seeds, its trained v trained
    play is the plan's stochastic evaluation exactly, and the page shows the table and the chaser's line."""
    game, config = "simple_tag", "adversary_maddpg"
    key = _tiny_trained_run(tmp_path, game, config, seeds=[0, 1])
    proc = run_stage("paper_chance", tmp_path, "--paper", "params.paper.yaml", "--runs", "chance_runs.yaml",
                     "--params-dir", "params",
                     "--summary-dir", "summary", "--out", "chance.csv")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    rows = pd.read_csv(tmp_path / "chance.csv")
    own = rows[rows.run == key]
    environment = rows[rows.run == chance.ENVIRONMENT]
    assert len(own) == 4 * 2 and set(own.seed) == {0, 1} and len(environment) == 3 * 2
    assert set(own.world) == {chance.RELEASED} and set(environment.world) == set(chance.WORLDS)
    assert (rows.touches >= 0).all()
    params = load_params(tmp_path / "params" / f"{game}-openai.yaml")
    models = summary.load_models(tmp_path / "summary" / f"{game}-openai" / "policies" / f"{config}.pt")
    evaluation = greedy_episodes(params, config, models, 3, explore=True).groupby("seed").touches.mean()
    played = chance.touches(params, config, models, 3, "trained", "trained", np.random.default_rng(0))
    assert np.array_equal(played, evaluation.to_numpy())
    assert run_stage("paper_eval", tmp_path, "--run", key, "--paper", "params.paper.yaml", "--params-dir", "params",
                     "--summary-dir", "summary", "--out-dir", "eval").returncode == 0  # fmt: skip
    proc = run_stage("paper", tmp_path, "--paper", "params.paper.yaml", "--games", str(ROOT / "params.games.yaml"),
                     "--eval-dir", "eval", "--summary-dir", "summary", "--chance", "chance.csv", "--games-summary",
                     str(ROOT / "data/games/summary"), "--out-dir", "reports")  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    tag = (tmp_path / "reports" / "PAPER.md").read_text().split("## Predator-prey")[1].split("\n## ")[0]
    assert f"| `{key}` | the run's | standing still | " in tag and "| (no run: the environment) | " in tag
    chaser = tag.split("- `adversary_maddpg`: the paper's 16.1 touches lie, ")[1].split("\n")[0]
    assert chaser.startswith("against what the scripted chaser reaches on a prey that never moves, ")
    assert "our trained predators reach " in chaser and "its run is not trained yet" in tag  # good_maddpg's
    assert "at the released (3 / 4) accelerations; " in chaser and "at the commented out (20 / 25) accel" in chaser


def test_the_printed_reward_is_openais_every_agent_sum_over_its_last_1000_episodes():
    """openai/maddpg's train.py prints the mean over the last save_rate episodes of the reward summed over every
    agent: both teams' columns summed, each seed on its own last episodes; a report beside our seeds."""
    episodes = pd.DataFrame({"seed": np.repeat([0, 1], 1500), "episode": np.tile(range(1500), 2),
                             "good": np.tile(np.r_[np.full(500, -100.0), np.full(1000, -30.0)], 2),
                             "adversary_sum": np.r_[np.full(1500, -10.0), np.full(1500, -40.0)]})  # fmt: skip
    assert paper.printed_reward(episodes).tolist() == [-40.0, -70.0]
    assert paper.printed_reward(episodes, last=1500).tolist() == pytest.approx([-160 / 3 - 10, -160 / 3 - 40])
    with pytest.raises(ValueError, match="none of the team rewards"):
        paper.printed_reward(episodes[["seed", "episode"]])
    report = paper.PublicReport("g", "maddpg", -60.0, "a thread", -20.0, "the paper as the thread reads it")
    table = paper.against_reports({"g": {"maddpg": episodes}}, 0.05, (report,))
    row = table.iloc[0]
    assert (row.runs, row["mean"], row.lowest, row.highest, row.at_or_below) == (2, -55.0, -70.0, -40.0, 1)
    assert row.low < -55.0 < row.high
    assert paper.against_reports({}, 0.05, (report,)).empty  # its run not trained yet: left out


def test_a_screen_trained_on_another_cpu_than_its_baseline_is_marked():
    """A screen's run from an AVX2 box paired with the setup's AVX-512 run: marked, and the page says its pairs
    share seeds, not trajectories; same-CPU screens and the window screens (the setup's own runs) are not."""
    rows = [{"game": "simple_tag", "config": "good_maddpg", "screen": s, "measure": "touches", "value": 1.0,
             **paper.effect(np.linspace(-0.1, 0.1, 8), 0.25, 0.05)}
            for s in ("episodes_25k", "shaped", "greedy play")]  # fmt: skip
    machines = {"simple_tag-openai-good_maddpg": "AMD EPYC, AVX512",
                "simple_tag-shaped-good_maddpg": "AMD EPYC, AVX512",
                "simple_tag-episodes_25k-good_maddpg": "AMD EPYC, AVX2"}
    marked = paper.mark_cpus(pd.DataFrame(rows), machines)
    assert marked.cpus.tolist() == ["AMD EPYC, AVX2 against AMD EPYC, AVX512", "", ""]
    text = "\n".join(page.screens_markdown(marked, "simple_tag"))
    assert "| episodes_25k † |" in text and "| shaped |" in text and "shares its seeds, not its trajectories" in text
    assert "†" not in "\n".join(page.screens_markdown(paper.mark_cpus(pd.DataFrame(rows), {}), "simple_tag"))


def test_every_plan_measure_has_a_learning_curve():
    """Each figure's measure is plotted: covert communication's Bob − Eve is no column of an episodes file
    (paper.curve_columns adds it), and without it the game's curves came out as one empty axis."""
    assert set(page.CURVES) == set(PAPER_MEASURES)
    rng = np.random.default_rng(0)
    ep = pd.DataFrame({"seed": np.repeat([0, 1], 50), "episode": np.tile(np.arange(50), 2),
                       "good_success": rng.random(100) < 0.8, "adversary_success": rng.random(100) < 0.5})  # fmt: skip
    curve = paper.curve_columns(ep, "simple_crypto")
    assert np.array_equal(curve.bob_over_eve, ep.good_success.astype(float) - ep.adversary_success.astype(float))
    assert "bob_over_eve" not in paper.curve_columns(ep, "simple_adversary")
    fig = page.plot_curves({"maddpg": curve}, ["bob_over_eve"], "simple_crypto", 10)
    assert [len(ax.lines) for ax in fig.axes] == [1] and fig.axes[0].lines[0].get_label() == "maddpg (2)"
    with pytest.raises(KeyError, match="no_such_measure"):  # a measure without a curve fails, not an empty axis
        page.plot_curves({"maddpg": curve}, ["no_such_measure"], "simple_crypto", 10)
