"""Issue #51's reading of the games grid (maddpgx.analysis.games) and its page (stage games), on synthetic
episodes files whose effects are known."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from ruamel.yaml import YAML

from maddpgx.analysis.games import (
    AGREES,
    CURVES,
    DISAGREES,
    EXTEND,
    INCOMPLETE,
    all_measures,
    check_plan,
    curve_columns,
    favoured_side,
    paper_agreement,
    readings,
    run_measures,
    sign_agreement,
)
from maddpgx.analysis.power import EQUIVALENT, HOLDS, REVERSED, read
from maddpgx.config import read_yaml
from maddpgx.errors import ParamsError
from maddpgx.games_params import load_games, parse_games
from maddpgx.summary import write_episodes

from .conftest import ROOT, games_trained, run_stage

EPISODES = 40


def fake_episodes(seeds: range, rng: np.random.Generator, good_success: float = 0.5, adversary_success: float = 0.3,
                  good_reward: float = -5.0, spread: float = 0.02) -> pd.DataFrame:  # fmt: skip
    """A game's episodes file (GAME_EPISODES_SCHEMA) whose success shares are given per seed, with
    distances consistent with them at 0.10 (the stated threshold of these tests)."""
    frames = []
    for seed in seeds:
        g = rng.random(EPISODES) < good_success + rng.normal(0, spread)
        a = rng.random(EPISODES) < adversary_success + rng.normal(0, spread)
        good_distance = np.where(g, rng.uniform(0.0, 0.099, EPISODES), rng.uniform(0.101, 0.5, EPISODES))
        adversary_distance = np.where(a, rng.uniform(0.0, 0.099, EPISODES), rng.uniform(0.101, 0.5, EPISODES))
        good = good_reward + rng.normal(0, 0.3, EPISODES)
        adversary = rng.normal(0, 1, EPISODES)
        frames.append(pd.DataFrame({
            "seed": seed, "episode": np.arange(EPISODES), "good": good.astype("float16"),
            "adversary_sum": adversary.astype("float16"), "good_above_zero": good > 0,
            "good_above_adversaries": good > adversary, "good_success": g, "adversary_success": a,
            "good_distance": good_distance.astype("float16"),
            "adversary_distance": adversary_distance.astype("float16"),
            "adversary_entropy": np.float16(1.0), "good_entropy": np.float16(1.0),
        }))  # fmt: skip
    return pd.concat(frames, ignore_index=True)


def _plan(**change: object):
    raw = read_yaml(ROOT / "params.games.yaml")
    raw["plan"] |= {"window": 20, "thresholds": {"simple_push": [0.10, 0.05, 0.30]}, **change}
    return parse_games(raw).plan


def test_an_outcome_is_the_trainers_at_the_stated_threshold_and_the_distances_elsewhere():
    ep = fake_episodes(range(1), np.random.default_rng(0))
    ep.loc[ep.episode == 39, ["good_success", "good_distance"]] = [False, np.float16(0.02)]  # disagree on purpose
    m = run_measures(ep, "simple_push", window=10, thresholds=[0.10, 0.05])
    last = ep[ep.episode >= 30]
    at = m.set_index(["measure", "threshold"]).value
    assert at[("good_success", 0.10)] == pytest.approx(last.good_success.mean())  # the booleans, not distances
    assert at[("good_success", 0.05)] == pytest.approx((last.good_distance.astype(float) < 0.05).mean())
    holds = (last.adversary_success & ~last.good_success).mean()
    assert at[("adversary_holds", 0.10)] == pytest.approx(holds)
    assert m[m.measure == "good_reward"].value.item() == pytest.approx(last.good.astype(float).mean())
    assert "good_above_zero" in set(m.measure) and "touches" not in set(m.measure)


def test_simple_tags_measures_are_the_prey_counts_and_touches():
    ep = pd.DataFrame({"seed": 0, "episode": np.arange(10), "prey": np.float32(1), "predator_sum": np.float32(0),
                       "prey_above_zero": np.arange(10) % 2 == 0, "prey_above_predator_sum": True,
                       "touches": np.arange(10), "predator_entropy": np.float32(1),
                       "prey_entropy": np.float32(1)})  # fmt: skip
    m = run_measures(ep, "simple_tag", window=4, thresholds=[]).set_index("measure").value
    assert m["touches"] == pytest.approx(7.5) and m["good_above_zero"] == pytest.approx(0.5)
    assert m["good_above_adversaries"] == 1.0


def _grid(effects: dict[str, float], seeds: range = range(8), rng_seed: int = 1) -> dict:
    rng = np.random.default_rng(rng_seed)
    return {("simple_push", c): fake_episodes(seeds, rng, good_success=0.5 + e, good_reward=-5.0 + 10 * e)
            for c, e in effects.items()}  # fmt: skip


def _row(table: pd.DataFrame, treated: str, baseline: str, name: str, threshold: float = np.nan) -> pd.Series:
    rows = table[(table.treated == treated) & (table.baseline == baseline) & (table.measure == name)]
    rows = rows[rows.threshold.isna()] if np.isnan(threshold) else rows[np.isclose(rows.threshold, threshold)]
    return rows.iloc[0]


def test_the_plans_readings_find_a_known_effect_and_its_absence():
    plan = _plan()
    runs = _grid({"ddpg": 0.0, "good_maddpg": 0.3, "adversary_maddpg": 0.0, "maddpg": 0.0})
    measures = all_measures(runs, plan)
    table = readings(measures, plan, {"simple_push": ["ddpg", "good_maddpg", "adversary_maddpg", "maddpg"]})
    good = _row(table, "good_maddpg", "ddpg", "good_reward")
    assert good.primary and good.verdict == HOLDS and good["mean"] == pytest.approx(3.0, abs=0.3)
    # The adversary's switch with no effect: its reward differs by noise only, read at delta 1.0.
    assert _row(table, "adversary_maddpg", "ddpg", "adversary_reward").verdict in (EQUIVALENT, "undecided")
    # Only the stated threshold gets a verdict; simple_push's impossible count is shown, not read.
    assert _row(table, "good_maddpg", "ddpg", "good_success", 0.05).verdict == "–"
    assert _row(table, "good_maddpg", "ddpg", "good_above_zero").verdict == "–"
    primaries = table[table.primary & table.p_holm.notna()]
    assert len(primaries) == 4 and table[~table.primary].p_holm.isna().all()
    assert (primaries.p_holm >= primaries.p).all()


def test_two_configurations_no_comparison_pairs_give_an_empty_reading():
    plan = _plan()
    table = readings(all_measures(_grid({"ddpg": 0.0, "maddpg": 0.1}), plan), plan, {"simple_push": ["ddpg", "maddpg"]})
    assert table.empty and "verdict" in table and paper_agreement(table).empty


def test_a_reading_waits_for_n_runs_and_the_pilot_extends_a_noisy_comparison():
    plan = _plan()
    short = _grid({"ddpg": 0.0, "good_maddpg": 0.3}, seeds=range(5))
    table = readings(all_measures(short, plan), plan, {"simple_push": ["ddpg", "good_maddpg"]})
    assert set(table[table.verdict != "–"].verdict) == {INCOMPLETE}
    rng = np.random.default_rng(3)
    noisy = {("simple_push", c): fake_episodes(range(8), rng, good_reward=float(r))
             for c, r in (("ddpg", -5.0), ("good_maddpg", -5.0))}  # fmt: skip
    for seed in range(8):  # per-seed spread of 3 reward units: TOST at delta 1 needs far more than 8 pairs
        frame = noisy[("simple_push", "good_maddpg")]
        frame.loc[frame.seed == seed, "good"] += np.float16(3.0 * (-1) ** seed)
    table = readings(all_measures(noisy, plan), plan, {"simple_push": ["ddpg", "good_maddpg"]})
    row = _row(table, "good_maddpg", "ddpg", "good_reward")
    assert row.verdict == EXTEND and row.runs == plan.max_runs


def test_a_secondary_window_is_read_at_the_n_the_primary_windows_pilot_decided():
    """Greedy play's readings follow the primary window's pilot: a comparison the plan read at 8 runs
    is not asked to extend because its greedy differences are noisier (and one it extended is read at 16)."""
    plan = _plan()
    quiet = _grid({"ddpg": 0.0, "good_maddpg": 0.3})
    rng = np.random.default_rng(3)
    noisy = {("simple_push", c): fake_episodes(range(8), rng, good_reward=-5.0) for c in ("ddpg", "good_maddpg")}
    for seed in range(8):
        frame = noisy[("simple_push", "good_maddpg")]
        frame.loc[frame.seed == seed, "good"] += np.float16(3.0 * (-1) ** seed)
    games = {"simple_push": ["ddpg", "good_maddpg"]}
    primary, secondary = all_measures(quiet, plan), all_measures(noisy, plan)
    assert _row(readings(secondary, plan, games), "good_maddpg", "ddpg", "good_reward").verdict == EXTEND
    row = _row(readings(secondary, plan, games, pilot=primary), "good_maddpg", "ddpg", "good_reward")
    assert row.runs == plan.runs and row.verdict not in (EXTEND, INCOMPLETE)
    extended = _row(readings(primary, plan, games, pilot=secondary), "good_maddpg", "ddpg", "good_reward")
    assert extended.runs == plan.max_runs and extended.verdict == EXTEND  # 8 runs of the 16 it asks


def test_equivalence_wins_over_a_small_effect_in_this_plan():
    d = np.array([0.010, 0.012, 0.011, 0.009, 0.010, 0.011, 0.012, 0.010])  # off zero, far inside ±0.05
    assert read(d, 1, 0.05).verdict == HOLDS  # #43's order
    assert read(d, 1, 0.05, equivalence_first=True).verdict == EQUIVALENT  # #51's


@pytest.mark.parametrize(("verdicts", "agreement"), [((HOLDS, HOLDS), AGREES), ((HOLDS, EQUIVALENT), "agrees in part"),
                         ((HOLDS, REVERSED), DISAGREES), ((EQUIVALENT, "undecided"), "does not show it"),
                         ((HOLDS, INCOMPLETE), "not read yet")])  # fmt: skip
def test_agreement_with_the_maddpg_paper_follows_the_plans_rule(verdicts, agreement):
    table = pd.DataFrame({"game": "simple_push", "family": "A", "side": "good", "primary": True, "verdict": verdicts})
    assert paper_agreement(table).agreement.item() == agreement


def test_the_favoured_side_is_the_one_whose_gain_is_larger():
    plan = _plan()
    runs = _grid({"ddpg": 0.0, "good_maddpg": 0.3, "adversary_maddpg": 0.0})
    favoured = favoured_side(
        all_measures(runs, plan), plan, {"simple_push": ["ddpg", "good_maddpg", "adversary_maddpg"]}
    )
    row = favoured.iloc[0]
    assert row.favours == "good" and row.good_gain == pytest.approx(3.0, abs=0.3) and abs(row.adversary_gain) < 0.5


def _write_trained(folder, config: str, episodes: pd.DataFrame, cpu: str = "AMD EPYC, AVX2") -> None:
    """A trained configuration's episodes file and machine record, as its train stage leaves them."""
    write_episodes(episodes, folder / "episodes" / f"{config}.parquet")
    (folder / "machine").mkdir(parents=True, exist_ok=True)
    name, capability = cpu.split(", ")
    (folder / "machine" / f"{config}.json").write_text(json.dumps({"cpu": name, "vector_capability": capability}))


def _write_greedy(greedy, name: str, game: str, config: str, episodes: pd.DataFrame, plan) -> None:
    measures = run_measures(episodes, game, EPISODES, list(plan.thresholds[game]))
    measures.assign(game=game, config=config).to_csv(greedy / f"{name}.csv", index=False)


def _no_probe(folder) -> tuple[str, ...]:
    """Stage games_probe's two tables with nothing probed (no MADDPGX configuration trained): its args."""
    pd.DataFrame(columns=["game", "config", "seed", "relation"]).to_csv(folder / "quality.csv", index=False)
    pd.DataFrame(columns=["game", "config", "seed", "condition"]).to_csv(folder / "use.csv", index=False)
    return ("--probe-quality", str(folder / "quality.csv"), "--probe-use", str(folder / "use.csv"))


def _write_tag_greedy(greedy) -> None:
    """The grid run the plan reads for simple_tag (the maddpg grid's normal): its greedy measures."""
    tag = pd.DataFrame({"game": "simple_tag", "config": "maddpg", "seed": range(8), "measure": "touches",
                        "threshold": np.nan, "value": 1.0})  # fmt: skip
    tag.to_csv(greedy / "simple_tag-maddpg.csv", index=False)


def test_the_games_stage_writes_the_page_from_the_trained_runs(tmp_path):
    """Stage games on four fake simple_push configurations: the page has their readings, figures, the
    MADDPG paper's direction, and a planned configuration not trained yet is not on it."""
    configs = {"ddpg": 0.0, "good_maddpg": 0.3, "adversary_maddpg": -0.2, "maddpg": 0.1}
    raw = games_trained(read_yaml(ROOT / "params.games.yaml"), "simple_push", configs)
    raw["plan"]["window"] = 20
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(raw, games_file)
    summary = tmp_path / "summary"
    for (game, config), ep in _grid(configs).items():
        _write_trained(summary / game, config, ep)
    greedy = tmp_path / "greedy"
    greedy.mkdir()
    plan = parse_games(raw).plan
    for (game, config), ep in _grid(configs, rng_seed=2).items():
        _write_greedy(greedy, f"{game}-{config}", game, config, ep, plan)
    _write_tag_greedy(greedy)
    out = tmp_path / "reports"
    pairs = [(a, i, g, j) for a in configs for i in range(2) for g in configs for j in range(2)]
    crossplay = pd.DataFrame(pairs, columns=["adversary_config", "adversary_seed", "good_config", "good_seed"])
    crossplay = crossplay.assign(game="simple_push", good_reward=-4.0, good_success=0.5)
    crossplay_file = tmp_path / "games_crossplay.csv"
    crossplay.to_csv(crossplay_file, index=False)
    proc = run_stage("games", ROOT, "--games", str(games_file), "--summary-dir", str(summary), "--out-dir", str(out),
                     "--greedy-dir", str(greedy), "--crossplay", str(crossplay_file), *_no_probe(tmp_path))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    page = (out / "GAMES.md").read_text()
    assert "Trained: 4 of the plan's 25 configurations" in page
    assert "A: `good_maddpg` vs `ddpg` | good | good reward / episode ★" in page
    assert "MADDPG beats DDPG on either side" in page and "AMD EPYC, AVX2" in page
    assert page.count("A: `good_maddpg` vs `ddpg` | good | good reward / episode ★") == 2  # both windows
    assert "| `ddpg` | **-4.00** | -4.00 |" in page  # cross-play's matrix, its diagonal in bold
    assert "No trained configuration of this game has a MADDPGX side yet." in page  # the probe's section
    assert "adversary_history" not in page.split("## Keep-away")[1].split("## ")[0]
    for kind in ("outcomes", "thresholds", "curves"):
        assert (out / "games" / f"simple_push_{kind}.png").stat().st_size > 1000
    table = pd.read_csv(out / "games_readings.csv")
    assert set(table.game) == {"simple_push"}  # simple_tag's grid run alone pairs with nothing yet
    # dvc metrics: each side's primary measure (keep-away's rewards), the mean over the runs of the window's
    measures = pd.read_csv(out / "games_measures.csv")
    metrics = json.loads((out / "games_metrics" / "simple_push-good_maddpg.json").read_text())
    ours = measures[(measures.config == "good_maddpg") & (measures.game == "simple_push")]
    assert metrics == {"runs": 8, "good": round(ours[ours.measure == "good_reward"].value.mean(), 4),
                       "adversary": round(ours[ours.measure == "adversary_reward"].value.mean(), 4)}  # fmt: skip
    assert sorted(p.name for p in (out / "games_metrics").iterdir()) == sorted(
        [f"simple_push-{c}.json" for c in configs] + ["simple_tag-maddpg.json"])


def test_the_games_stage_names_a_missing_run_in_one_line(tmp_path):
    raw = games_trained(read_yaml(ROOT / "params.games.yaml"), "simple_push", ["ddpg"])
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(raw, games_file)
    proc = run_stage("games", ROOT, "--games", str(games_file), "--summary-dir", str(tmp_path / "none"),
                     "--out-dir", str(tmp_path / "reports"))  # fmt: skip
    assert proc.returncode == 2 and "train_games@simple_push-ddpg" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "reports").exists()


def test_the_committed_plan_is_the_plan_pages():
    plan = load_games(ROOT / "params.games.yaml")[0].plan
    page = (ROOT / "data/games_plan.md").read_text()
    assert plan.runs == 8 and plan.max_runs == 16 and plan.window == 1000 and plan.greedy_episodes == 1000
    assert (plan.delta.share, plan.delta.reward, plan.delta.touches) == (0.05, 1.0, 0.25)
    assert plan.thresholds == {"simple_adversary": [0.16, 0.08, 0.32], "simple_push": [0.10, 0.05, 0.20]}
    for c in plan.comparisons:
        assert f"`{c.treated}` vs `{c.baseline}`" in page
    assert len(plan.comparisons) == 10


def test_games_crossplay_plays_every_one_step_team_of_a_game(tmp_path):
    """Stage games_crossplay on two tiny trained simple_push configurations and a history one: the two
    play every pairing of their seeds; the history configuration, which cross-play cannot feed, is left out."""
    from maddpgx.config import parse_params
    from maddpgx.rl.train import train_config
    from maddpgx.summary import policies_only, write_policies

    raw = read_yaml(ROOT / "data/games/params/simple_push.yaml")
    raw["train"] |= {"episodes": 4, "seeds": [0, 1], "batch_size": 32, "warmup_steps": 50, "update_every": 10}
    params = parse_params(raw)
    summary = tmp_path / "summary"
    for config in ("maddpg", "ddpg", "adversary_memory"):
        result = train_config(params, config, progress=False)
        models = policies_only({"seeds": [0, 1], "agents": result.models}, config)
        write_policies(models, summary / "simple_push" / "policies" / f"{config}.pt")
    games = games_trained(read_yaml(ROOT / "params.games.yaml"), "simple_push", ("maddpg", "ddpg", "adversary_memory"))
    games["crossplay"]["episodes"] = 2
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(games, games_file)
    proc = run_stage("games_crossplay", ROOT, "--games", str(games_file), "--summary-dir", str(summary),
                     "--out-dir", str(tmp_path))  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    table = pd.read_csv(tmp_path / "games_crossplay.csv")
    assert set(table.game) == {"simple_push"} and len(table) == 2 * 2 * 2 * 2
    assert set(table.adversary_config) == set(table.good_config) == {"maddpg", "ddpg"}
    assert {"good_reward", "good_success", "adversary_success"} <= set(table.columns)


def test_an_extensions_seeds_join_their_configurations_reading(tmp_path):
    """Two simple_push configurations whose first 8 paired differences spread widely: the pilot asks for
    16 runs; with both extensions' seeds 8-15 in their folders, stage games reads the comparison on 16
    pairs, names the extensions' CPU, and a missing extension's run is a one-line error."""
    configs = {"ddpg": 0.0, "good_maddpg": 0.1}
    offsets = np.random.default_rng(7).normal(0, 3.0, 16)  # each seed's own good reward, apart from its config

    def runs(seeds: range) -> dict:
        out = _grid(configs, seeds=seeds)
        for key, ep in out.items():
            ep["good"] = (ep.good.astype(float) + offsets[ep.seed] * (key[1] == "ddpg")).astype("float16")
        return out

    plan = _plan()
    first = all_measures(runs(range(8)), plan)
    row = _row(readings(first, plan, {"simple_push": list(configs)}), "good_maddpg", "ddpg", "good_reward")
    assert row.verdict == EXTEND and row.runs == 16

    raw = read_yaml(ROOT / "params.games.yaml")
    raw["trained"] = {f"simple_push-{c}": {"game": "simple_push", "config": c} for c in configs}
    raw["extensions"] = {f"simple_push-{c}-seeds8-15": {"game": "simple_push", "config": c, "first": 8, "last": 15}
                         for c in configs}  # fmt: skip
    raw["plan"]["window"] = 20
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(raw, games_file)
    summary, greedy = tmp_path / "summary", tmp_path / "greedy"
    greedy.mkdir()
    for block, seeds, cpu in (("", range(8), "EPYC, AVX2"), ("seeds8-15", range(8, 16), "EPYC, AVX512")):
        for (game, config), ep in runs(seeds).items():
            _write_trained(summary / game / block, config, ep, cpu)
            _write_greedy(greedy, f"{game}-{config}" + (f"-{block}" if block else ""), game, config, ep, plan)
    _write_tag_greedy(greedy)
    crossplay_file = tmp_path / "games_crossplay.csv"
    pd.DataFrame({"game": []}).to_csv(crossplay_file, index=False)
    out = tmp_path / "reports"
    args = ("--games", str(games_file), "--summary-dir", str(summary), "--greedy-dir", str(greedy),
            "--crossplay", str(crossplay_file), *_no_probe(tmp_path), "--out-dir", str(out))  # fmt: skip
    proc = run_stage("games", ROOT, *args)
    assert proc.returncode == 0, proc.stderr
    for name in ("games_readings.csv", "games_greedy_readings.csv"):
        table = pd.read_csv(out / name)
        row = _row(table, "good_maddpg", "ddpg", "good_reward")
        assert row.pairs == 16 and row.runs == 16 and row.verdict not in (EXTEND, INCOMPLETE), name
    assert "seeds 8–15: EPYC, AVX512" in (out / "GAMES.md").read_text()
    (summary / "simple_push" / "seeds8-15" / "episodes" / "ddpg.parquet").unlink()
    proc = run_stage("games", ROOT, *args[:-1], str(tmp_path / "none"))
    assert proc.returncode == 2 and "train_games_extension@simple_push-ddpg-seeds8-15" in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and not (tmp_path / "none").exists()


@pytest.mark.parametrize("game", ["simple_crypto", "simple_tag"])
def test_thresholds_for_a_game_read_at_none_are_refused_by_name(game):
    """simple_crypto's outcome is exact and simple_tag has touches: a threshold there would read nothing
    (simple_crypto's reading crashed, simple_tag's page said "also .")."""
    plan = _plan(thresholds={"simple_push": [0.1], game: [0.1]})
    with pytest.raises(ParamsError, match=rf"^x\.yaml: plan\.thresholds\.{game}: {game} has no measure read at"):
        check_plan(plan, "x.yaml")
    check_plan(_plan(), "x.yaml", {("simple_push", "ddpg"): 20})  # the window fits the runs


def test_a_window_longer_than_the_runs_stops_the_games_stage_in_one_line(tmp_path):
    """The page would say "the last 30,000 training episodes" of 25,000; here 30 of fake runs' 40 fit and
    41 do not: exit 2, the key named, nothing written."""
    raw = games_trained(read_yaml(ROOT / "params.games.yaml"), "simple_push", ["ddpg"])
    raw["plan"]["window"] = EPISODES + 1
    raw["plan"]["grid_runs"] = {}
    games_file = tmp_path / "params.games.yaml"
    YAML(typ="safe", pure=True).dump(raw, games_file)
    _write_trained(tmp_path / "summary" / "simple_push", "ddpg", fake_episodes(range(2), np.random.default_rng(0)))
    proc = run_stage("games", ROOT, "--games", str(games_file), "--summary-dir", str(tmp_path / "summary"),
                     "--out-dir", str(tmp_path / "reports"))  # fmt: skip
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == (f"error: {games_file}: plan.window (41 episodes) is longer than simple_push "
                                   "ddpg's runs (40 episodes)")  # fmt: skip
    assert not (tmp_path / "reports").exists()


def test_a_stage_that_reads_no_params_file_refuses_params():
    """Stage games reads params.games.yaml (--games): a --params given to it was silently ignored."""
    proc = run_stage("games", ROOT, "--params", "params.yaml")
    assert proc.returncode == 2 and "unrecognized arguments: --params" in proc.stderr


def test_a_comparison_the_pilot_did_not_extend_is_read_at_n_pairs_though_more_seeds_trained():
    """#62's first fix: both configurations have 16 seeds (another comparison extended them) but this one's
    pilot asked no more than N = 8: it is read on seeds 0-7 alone."""
    plan = _plan()
    measures = all_measures(_grid({"ddpg": 0.0, "good_maddpg": 0.3}, seeds=range(16)), plan)
    table = readings(measures, plan, {"simple_push": ["ddpg", "good_maddpg"]})
    row = _row(table, "good_maddpg", "ddpg", "good_reward")
    assert row.runs == plan.runs == 8 and row.pairs == 8 and (table.pairs <= 8).all()
    reward = measures[(measures.measure == "good_reward") & (measures.seed < 8)].pivot(
        index="seed", columns="config", values="value")
    assert row["mean"] == pytest.approx((reward.good_maddpg - reward.ddpg).mean())


def test_greedy_plays_sign_agreement_is_counted_per_game_kind_and_verdict():
    columns = ["game", "family", "treated", "baseline", "side", "measure", "threshold", "primary", "mean", "verdict"]
    train = pd.DataFrame([("g", "A", "t", "b", "good", "m1", np.nan, True, 0.3, "holds"),
                          ("g", "A", "t", "b", "good", "m2", np.nan, False, 0.01, "no effect larger than delta"),
                          ("g", "A", "t", "b", "good", "m3", 0.1, False, -0.02, "undecided"),
                          ("g", "A", "t", "b", "good", "m3", 0.2, False, -0.02, "–"),  # no verdict: not counted
                          ("g", "A", "t", "b", "good", "m4", np.nan, False, 0.0, "undecided")],  # zero: no sign
                         columns=columns)  # fmt: skip
    greedy = train.assign(mean=[0.2, -0.01, 0.03, 0.03, -0.5])
    signs = sign_agreement(train, greedy).set_index(["kind", "verdict"])
    assert signs.loc[("primary", "holds")].tolist() == ["g", 1, 0]
    assert signs.loc[("secondary", "no effect larger than delta")].tolist() == ["g", 1, 1]
    assert signs.loc[("secondary", "undecided")].tolist() == ["g", 2, 1]


def test_keep_aways_curves_are_its_planned_measures():
    """#62's third fix: the adversary's reward (its primary measure) and the adversary holding the goal, not the
    bare adversary-at-the-goal proxy the plan does not read."""
    names = [c for c, _ in CURVES["simple_push"]]
    assert "adversary_sum" in names and "adversary_holds" in names and "adversary_success" not in names
    episodes = fake_episodes(range(2), np.random.default_rng(0))
    holds = curve_columns(episodes, "simple_push").adversary_holds
    assert (holds == (episodes.adversary_success & ~episodes.good_success)).all() and holds.any()
