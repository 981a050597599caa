"""One module per page under reports/, named for the page it writes, each rendering what analysis computed.

:mod:`.readme` (reports/README.md, the CI artefact), :mod:`.outcomes` (outcomes.md), :mod:`.tables`
(tables/table<N>.md), :mod:`.claims` (claims.md), :mod:`.crossplay` (crossplay.md, grids_crossplay.md),
:mod:`.reproduction` (REPRODUCTION.md), :mod:`.grids` (GRIDS.md), :mod:`.extra_runs` (extra_runs.md),
:mod:`.approximator` (approximator.md), :mod:`.history` (history.md), :mod:`.games` (GAMES.md),
:mod:`.calibration` (calibration.md), :mod:`.plots` (every figure); :mod:`.common` reads earlier stages'
outputs and formats cells for all of them. The top layer: nothing in maddpgx imports a page.
"""
