"""Learning: MADDPG, MADDPGX and DDPG on B worlds of any game, all seeds of a configuration in lockstep.

:mod:`.learner` holds the update rounds, read beside the paper's Algorithm 1, over :mod:`.networks`
(MLPs with a leading seed dimension, per-seed clipping, Adam), :mod:`.replay` (the seed-stacked buffer),
:mod:`.approximator` (MADDPGX's opponent approximator) and :mod:`.history` (#43's history windows).
:mod:`.train` is the training loop (``maddpgx.rl.train.run``), :mod:`.checkpoint` its crash-safe
checkpoints; :mod:`.rollout` and :mod:`.greedy` play trained policies greedily. Imports only
:mod:`maddpgx.envs` and the top's plumbing, never analysis or pages.
"""
