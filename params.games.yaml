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
