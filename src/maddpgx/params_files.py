"""Params files that stages write from other params files (stages grid_params, extra_params and
games_params): their YAML text, and a folder of them rewritten only where the bytes change."""

from __future__ import annotations

import io
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML

from maddpgx.atomic import write_text


def yaml_text(raw: Mapping[str, Any]) -> str:
    """``raw`` as block-style YAML, keys in their given order (params.yaml's order of configurations is
    the reports' order)."""
    yaml = YAML(typ="safe", pure=True)
    yaml.default_flow_style = False
    yaml.sort_base_mapping_type_on_output = False
    buffer = io.StringIO()
    yaml.dump(raw, buffer)
    return buffer.getvalue()


def write_if_changed(path: str | Path, text: str) -> None:
    """Write ``text`` unless ``path`` holds it already: unchanged bytes stay untouched."""
    path = Path(path)
    if not path.is_file() or path.read_text() != text:
        write_text(path, text)


def write_folder_of_yaml(folder: str | Path, texts: Mapping[str, str]) -> None:
    """``folder``'s YAML files become ``texts`` (file name -> text): each written if its bytes change,
    every other ``*.yaml`` there removed."""
    folder = Path(folder)
    for name, text in texts.items():
        write_if_changed(folder / name, text)
    for stale in folder.glob("*.yaml"):
        if stale.name not in texts:
            stale.unlink()
