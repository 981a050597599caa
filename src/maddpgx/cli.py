"""What every stage script shares: one-line errors and exit status 2 for bad input."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from maddpgx.errors import LogError, NumericsError, OutputError, ParamsError

USER_ERRORS = (ParamsError, LogError, OutputError)
# Not the user's input, but a clear stop all the same (exit status 3).
RUN_ERRORS = (NumericsError,)


def guarded(main: Callable[[], None]) -> Callable[[], int]:
    """Wrap a stage's main: a user error prints ``error: ...`` on stderr and returns 2."""

    def wrapper() -> int:
        try:
            main()
        except USER_ERRORS as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 2
        except RUN_ERRORS as exc:
            print(f"error: {exc}", file=sys.stderr)
            return 3
        return 0

    return wrapper


def stage_args(doc: str | None, *, config: bool = False, params: bool = True, **paths: str) -> argparse.Namespace:
    """A stage's command line: ``--config`` (a per-configuration stage's, required), ``--params``
    (``params=False``: a stage that reads its grids' own params files has none, so that a ``--params``
    given to it is refused, not ignored), and one ``--<name>`` per path it reads or writes, defaulting
    to where dvc.yaml puts it (``episodes_dir="data/summary/episodes"`` is ``--episodes-dir``)."""
    parser = argparse.ArgumentParser(description=doc)
    if config:
        parser.add_argument("--config", required=True, help="a key of params.yaml's configs")
    if params:
        parser.add_argument("--params", default="params.yaml")
    for name, default in paths.items():
        parser.add_argument(f"--{name.replace('_', '-')}", default=default)
    return parser.parse_args()
