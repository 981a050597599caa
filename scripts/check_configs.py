"""Print the train stages of CONFIG... in GRID (default: every grid of maddpgx.grids), one a line;
exit 2 with one line unless every argument names a configuration in params.yaml and GRID a grid.

    python scripts/check_configs.py normal pred             # train@normal ... train_maddpg@pred
    GRID=maddpg python scripts/check_configs.py normal      # train_maddpg@normal
    python scripts/check_configs.py --all                   # every configuration in params.yaml
"""

from __future__ import annotations

import os
import sys

from maddpgx.cli import guarded
from maddpgx.config import load_params
from maddpgx.errors import ParamsError
from maddpgx.grids import GRIDS


@guarded
def main() -> None:
    params = load_params()
    names = list(params.configs) if sys.argv[1:] == ["--all"] else sys.argv[1:]
    for name in names:
        params.config(name)
    wanted = os.environ.get("GRID") or ""
    grids = [g for g in GRIDS if g.name == wanted] if wanted else list(GRIDS)
    if not grids:
        raise ParamsError(f"GRID={wanted!r} is not a grid; known: {', '.join(g.name for g in GRIDS)}")
    for g in grids:
        for name in names:
            print(f"train{g.stage_suffix}@{name}")


if __name__ == "__main__":
    sys.exit(main())
