"""Exit 2 with one line unless every argument names a configuration in params.yaml."""

from __future__ import annotations

import sys

from maddpgx.cli import guarded
from maddpgx.config import load_params


@guarded
def main() -> None:
    params = load_params()
    for name in sys.argv[1:]:
        params.config(name)


if __name__ == "__main__":
    sys.exit(main())
