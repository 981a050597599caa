"""Pure functions over the train stages' logs and policies: what the pages report.

:mod:`.metrics` (the paper's two counts, each run's outcome mode), :mod:`.tables` and :mod:`.claims`
(the six tables, the five claims), :mod:`.power` (paired power analysis, the reading of a plan fixed
before its runs, Holm's adjustment), :mod:`.crossplay` (every configuration's adversaries against every
one's good team), :mod:`.probe` and :mod:`.history_probe` (the approximator's two links, #36 and #43),
:mod:`.measures` and :mod:`.games` (each game's measures and the games grid's reading, #51), and
:mod:`.calibration` (the calibration pilots against the paper, #12). Imports rl and envs (to play
policies), never pages.
"""
