# The MADDPG paper's competitive games beside simple_tag (issue #42; docs/games.md), each trained on a
# grid's recipe: stage games_params writes data/games/params/<game>.yaml, the grid's params file with the
# game's env and these configurations, sides named as every game but simple_tag names them
# (simple_tag's file calls adversary predator and good prey). Train one with
#   python stages/train.py --params data/games/params/simple_push.yaml --config good_maddpg
grid: maddpg
games: [simple_tag, simple_adversary, simple_push, simple_crypto]
configs:
  # The MADDPG paper's section 5: MADDPG against its decentralised baseline, DDPG, on either side.
  maddpg: {adversary: {algo: maddpg}, good: {algo: maddpg}}
  ddpg: {adversary: {algo: ddpg}, good: {algo: ddpg}}
  good_maddpg: {adversary: {algo: ddpg}, good: {algo: maddpg}}
  adversary_maddpg: {adversary: {algo: maddpg}, good: {algo: ddpg}}
  # The paper's idea on each game: one side's MADDPG with the opponent approximator.
  good_maddpgx: {adversary: {algo: maddpg}, good: {algo: maddpgx}}
  adversary_maddpgx: {adversary: {algo: maddpgx}, good: {algo: maddpg}}
  # Issue #51's hidden-goal test, on the adversary's side (it is not told which landmark is the goal): MADDPGX
  # whose approximator reads the adversary's last 3 observations (#43's window), and its memory-only control.
  adversary_history: {adversary: {algo: maddpgx, approximator: {history: 3}}, good: {algo: maddpg}}
  adversary_memory: {adversary: {algo: maddpg, actor_history: 3}, good: {algo: maddpg}}
# Issue #51's games grid (data/games_plan.md, fixed before its first run): the configurations each game
# trains, 25,000 episodes x train.seeds on the grid's recipe. simple_tag trains the three with DDPG; its
# MADDPG and MADDPGX runs are the maddpg grid's (normal, pred, prey).
grid_configs:
  simple_tag: [ddpg, good_maddpg, adversary_maddpg]
  simple_adversary: [maddpg, ddpg, good_maddpg, adversary_maddpg, good_maddpgx, adversary_maddpgx,
                     adversary_history, adversary_memory]
  simple_push: [maddpg, ddpg, good_maddpg, adversary_maddpg, good_maddpgx, adversary_maddpgx,
                adversary_history, adversary_memory]
  simple_crypto: [maddpg, ddpg, good_maddpg, adversary_maddpg, good_maddpgx, adversary_maddpgx]
# The grid's train stages (dvc.yaml: train_games@<game>-<config>), one line added as each configuration
# trains and is committed with its outputs, so that a fresh clone's `dvc repro` trains nothing.
trained:
  simple_adversary-maddpg: {game: simple_adversary, config: maddpg}
  simple_adversary-ddpg: {game: simple_adversary, config: ddpg}
  simple_adversary-good_maddpg: {game: simple_adversary, config: good_maddpg}
  simple_adversary-adversary_maddpg: {game: simple_adversary, config: adversary_maddpg}
  simple_adversary-adversary_maddpgx: {game: simple_adversary, config: adversary_maddpgx}
  simple_adversary-adversary_history: {game: simple_adversary, config: adversary_history}
  simple_adversary-adversary_memory: {game: simple_adversary, config: adversary_memory}
  simple_adversary-good_maddpgx: {game: simple_adversary, config: good_maddpgx}
  simple_push-maddpg: {game: simple_push, config: maddpg}
  simple_push-ddpg: {game: simple_push, config: ddpg}
  simple_push-good_maddpg: {game: simple_push, config: good_maddpg}
  simple_push-adversary_maddpg: {game: simple_push, config: adversary_maddpg}
  simple_push-good_maddpgx: {game: simple_push, config: good_maddpgx}
  simple_push-adversary_maddpgx: {game: simple_push, config: adversary_maddpgx}
  simple_push-adversary_history: {game: simple_push, config: adversary_history}
  simple_push-adversary_memory: {game: simple_push, config: adversary_memory}
  simple_crypto-ddpg: {game: simple_crypto, config: ddpg}
  simple_crypto-maddpg: {game: simple_crypto, config: maddpg}
  simple_crypto-good_maddpg: {game: simple_crypto, config: good_maddpg}
  simple_crypto-adversary_maddpg: {game: simple_crypto, config: adversary_maddpg}
  simple_crypto-good_maddpgx: {game: simple_crypto, config: good_maddpgx}
  simple_crypto-adversary_maddpgx: {game: simple_crypto, config: adversary_maddpgx}
  simple_tag-ddpg: {game: simple_tag, config: ddpg}
  simple_tag-good_maddpg: {game: simple_tag, config: good_maddpg}
  simple_tag-adversary_maddpg: {game: simple_tag, config: adversary_maddpg}
# Seeds beyond train.seeds of a trained configuration (dvc.yaml: train_games_extension@<key>, outputs under
# data/games/summary/<game>/seeds<first>-<last>/), for the comparisons the plan's internal pilot extends to
# plan.max_runs runs; one line added as each trains, as with trained.
extensions:
  simple_adversary-maddpg-seeds8-15: {game: simple_adversary, config: maddpg, first: 8, last: 15}
  simple_adversary-adversary_maddpg-seeds8-15: {game: simple_adversary, config: adversary_maddpg, first: 8, last: 15}
  simple_adversary-ddpg-seeds8-15: {game: simple_adversary, config: ddpg, first: 8, last: 15}
  simple_adversary-good_maddpg-seeds8-15: {game: simple_adversary, config: good_maddpg, first: 8, last: 15}
  simple_adversary-good_maddpgx-seeds8-15: {game: simple_adversary, config: good_maddpgx, first: 8, last: 15}
  simple_adversary-adversary_maddpgx-seeds8-15: {game: simple_adversary, config: adversary_maddpgx, first: 8, last: 15}
  simple_adversary-adversary_history-seeds8-15: {game: simple_adversary, config: adversary_history, first: 8, last: 15}
  simple_crypto-ddpg-seeds8-15: {game: simple_crypto, config: ddpg, first: 8, last: 15}
  simple_crypto-maddpg-seeds8-15: {game: simple_crypto, config: maddpg, first: 8, last: 15}
  simple_crypto-good_maddpg-seeds8-15: {game: simple_crypto, config: good_maddpg, first: 8, last: 15}
  simple_crypto-adversary_maddpg-seeds8-15: {game: simple_crypto, config: adversary_maddpg, first: 8, last: 15}
  simple_crypto-good_maddpgx-seeds8-15: {game: simple_crypto, config: good_maddpgx, first: 8, last: 15}
  simple_crypto-adversary_maddpgx-seeds8-15: {game: simple_crypto, config: adversary_maddpgx, first: 8, last: 15}
  simple_tag-ddpg-seeds8-15: {game: simple_tag, config: ddpg, first: 8, last: 15}
  simple_tag-good_maddpg-seeds8-15: {game: simple_tag, config: good_maddpg, first: 8, last: 15}
# Issue #51's reading (data/games_plan.md; stage games): N and its cap, the windows, δ per kind of measure,
# each game's thresholds (the stated one first), and the comparisons, each read on every game that trains
# both configurations (simple_tag's maddpg is the maddpg grid's normal).
plan:
  runs: 8
  max_runs: 16
  window: 1000
  greedy_episodes: 1000
  alpha: 0.05
  delta: {share: 0.05, reward: 1.0, touches: 0.25}
  thresholds:
    simple_adversary: [0.16, 0.08, 0.32]
    simple_push: [0.10, 0.05, 0.20]
  grid_runs:
    simple_tag: {maddpg: normal}
  comparisons:
    # A. MADDPG against DDPG, on either side, against either opponent
    - {family: A, treated: good_maddpg, baseline: ddpg, side: good}
    - {family: A, treated: maddpg, baseline: adversary_maddpg, side: good}
    - {family: A, treated: adversary_maddpg, baseline: ddpg, side: adversary}
    - {family: A, treated: maddpg, baseline: good_maddpg, side: adversary}
    # B. MADDPGX against MADDPG
    - {family: B, treated: good_maddpgx, baseline: maddpg, side: good}
    - {family: B, treated: adversary_maddpgx, baseline: maddpg, side: adversary}
    # C. the hidden-goal test
    - {family: C, treated: adversary_history, baseline: maddpg, side: adversary}
    - {family: C, treated: adversary_history, baseline: adversary_maddpgx, side: adversary}
    - {family: C, treated: adversary_history, baseline: adversary_memory, side: adversary}
    - {family: C, treated: adversary_memory, baseline: maddpg, side: adversary}
# Cross-play within each game (stage games_crossplay; not a reading): every trained adversary team against
# every good team of the same game, greedy, all seed pairs.
crossplay: {episodes: 20, seed: 51}
# #36's two links on each trained configuration with a MADDPGX side (stage games_probe): does its approximator
# predict the enemies' actions, and does its actor use the predictions? Episodes per seed and condition.
probe: {episodes: 100, seed: 51}
