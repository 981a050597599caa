# The one-team (cooperative) games (issue #61; docs/games.md): the MADDPG paper's cooperative communication
# (simple_speaker_listener: a speaker of 3 symbols, a listener of 5 moves) and cooperative navigation
# (simple_spread, N = 3), simple_reference (two agents that each move and speak: mpe2's Discrete(50), a
# move and a word) and simple (one agent), each on a grid's recipe. Every agent of such a game is
# mpe2's good agent, so a configuration names one side, good. Stage team_params writes
# data/teams/params/<game>.yaml, the grid's params file with the game's env and these configurations
# (MADDPGX's left out on simple, whose one agent has nobody to approximate). Train one with
#   python stages/train.py --params data/teams/params/simple_spread.yaml --config maddpg --out-dir data/teams/summary/simple_spread
grid: maddpg
games: [simple_speaker_listener, simple_spread, simple_reference, simple]
configs:
  # The MADDPG paper's section 5.1: MADDPG against its decentralised baseline, DDPG.
  maddpg: {good: {algo: maddpg}}
  ddpg: {good: {algo: ddpg}}
  # The paper's idea on a cooperative game: the approximator tracks the agent's allies (there are no enemies).
  maddpgx: {good: {algo: maddpgx}}
