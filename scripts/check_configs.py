"""Print the train stages of CONFIG... in GRID (default: every grid of maddpgx.grids), one a line;
exit 2 with one line unless every argument names a configuration in params.yaml or a block of
params.extra.yaml, and GRID a grid.

    python scripts/check_configs.py normal pred             # train@normal ... train_maddpg@pred
    GRID=maddpg python scripts/check_configs.py normal      # train_maddpg@normal
    python scripts/check_configs.py prey_08_11              # train_extra@prey_08_11 (a block)
    python scripts/check_configs.py --all                   # every configuration and every block
"""

from __future__ import annotations

import os
import sys

from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.extra_runs import EXTRA_FILE, load_extra
from maddpgx.grids import GRIDS


@guarded
def main() -> None:
    params = load_params()
    extra, _ = load_extra()
    every = sys.argv[1:] == ["--all"]
    names = [*params.configs, *extra.blocks] if every else sys.argv[1:]
    for name in names:
        if name not in params.configs and name not in extra.blocks:
            raise ParamsError(
                f"{name!r} is not a configuration in params.yaml nor a block of {EXTRA_FILE}; "
                f"configurations: {', '.join(sorted(params.configs))}"
                + (f"; blocks: {', '.join(extra.blocks)}" if extra.blocks else "")
            )
    wanted = os.environ.get("GRID") or ""
    grids = [g for g in GRIDS if g.name == wanted] if wanted else list(GRIDS)
    if not grids:
        raise ParamsError(f"GRID={wanted!r} is not a grid; known: {', '.join(g.name for g in GRIDS)}")
    for g in grids:
        for name in names:
            if name in params.configs:
                print(f"train{g.stage_suffix}@{name}")
    if extra.grid in [g.name for g in grids]:  # a block trains on its grid's recipe
        for name in names:
            if name in extra.blocks:
                print(f"train_extra@{name}")


if __name__ == "__main__":
    sys.exit(main())
