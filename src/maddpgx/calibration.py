"""Calibration pilots (issue #12): which of the paper's open choices reproduce its regime.

A pilot is params.yaml with the spec's ``defaults`` and then its own ``set`` applied as dotted
keys (``data/calibration/pilots.yaml``). Their summaries and the comparison with the paper are
:mod:`maddpgx.analysis.calibration`; the page, :mod:`maddpgx.pages.calibration`.
"""

from __future__ import annotations

import copy
from typing import Any

from maddpgx.config import Params, parse_params
from maddpgx.errors import ParamsError


def _set_dotted(raw: dict[str, Any], key: str, value: Any, source: str) -> None:
    parts = key.split(".")
    node = raw
    for part in parts[:-1]:
        child = node.get(part)
        if not isinstance(child, dict):
            raise ParamsError(f"{source}: {key!r} does not name a key inside a mapping of params.yaml")
        node = child
    node[parts[-1]] = value


def pilot_params(base: dict[str, Any], spec: dict[str, Any], name: str, episodes: int | None = None) -> Params:
    """The validated params of pilot ``name``: ``base`` (params.yaml, loaded) + defaults + the pilot's set."""
    source = "data/calibration/pilots.yaml"
    pilots = spec.get("pilots") or {}
    if name not in pilots:
        raise ParamsError(f"{source}: no pilot named {name!r}; known: {', '.join(sorted(pilots))}")
    raw = copy.deepcopy(base)
    for key, value in {**(spec.get("defaults") or {}), **(pilots[name].get("set") or {})}.items():
        _set_dotted(raw, key, value, source)
    if episodes is not None:
        raw["train"]["episodes"] = episodes
    return parse_params(raw, source=f"{source} (pilot {name})")
