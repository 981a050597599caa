"""What every page shares: reading the outputs of earlier stages (each missing one a LogError that
names the stage to run) and formatting figures for Markdown cells."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from maddpgx.errors import LogError
from maddpgx.summary import read_episodes


def read_upstream(path: str | Path) -> str:
    """A text file an earlier stage writes, or a LogError naming it."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: missing (run the upstream stage first)")
    return path.read_text()


def read_upstream_csv(path: str | Path, columns: Sequence[str], stage: str) -> pd.DataFrame:
    """A CSV an earlier stage (``stage``) writes, with at least ``columns``, or a LogError naming it."""
    try:
        table = pd.read_csv(path)
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
        raise LogError(f"{path}: cannot be read ({exc}); dvc repro -s {stage} makes it") from None
    missing = sorted(set(columns) - set(table.columns))
    if missing:
        raise LogError(f"{path}: not stage {stage}'s table, no column {', '.join(missing)}; dvc repro -s {stage}")
    return table


def read_block_machine(folder: str | Path, block: str) -> dict[str, str]:
    """A trained block's machine record (stage record_machine), or a LogError naming the stage to run."""
    return read_machine(Path(folder) / "machine.json", f"train_extra@{block}")


def read_machine(path: str | Path, stage: str) -> dict[str, str]:
    """A train stage's machine record (stage record_machine), or a LogError naming the stage to run."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise LogError(f"{path}: no machine record ({exc}); train it: dvc repro -s {stage}") from None


def read_stage_episodes(path: str | Path, stage: str) -> pd.DataFrame:
    """A train stage's episode summary, or a LogError naming the stage that makes it."""
    path = Path(path)
    if not path.is_file():
        raise LogError(f"{path}: episode summary not found (dvc repro -s {stage} makes it)")
    return read_episodes(path)


def nested(markdown: str) -> str:
    """A page with its own title, one heading level down (it becomes a section here)."""
    return "\n".join(("#" + ln) if ln.startswith("#") else ln for ln in markdown.splitlines())


def signed(x: float, digits: int) -> str:
    """A signed figure with thousands separators and a true minus; ``–`` for a missing one."""
    return "–" if pd.isna(x) else f"{x:+,.{digits}f}".replace("-", "−")


def interval(mean: float, low: float, high: float, digits: int) -> str:
    """``mean [low, high]``, or the mean alone where there is no interval."""
    return (
        signed(mean, digits)
        if pd.isna(low)
        else f"{signed(mean, digits)} [{signed(low, digits)}, {signed(high, digits)}]"
    )


def reading_cells(r: Any, digits: int) -> str:
    """A paired reading's middle cells (maddpgx.analysis.power.read's fields and ``p_holm``): the mean difference
    with its 95 % interval, the 90 % interval, p and Holm p."""
    p = "–" if pd.isna(r.p) else f"{r.p:.3f}"
    holm = "–" if pd.isna(r.p_holm) else f"{r.p_holm:.3f}"
    return (f"{interval(r.mean, r.low, r.high, digits)} | [{signed(r.low_90, digits)}, {signed(r.high_90, digits)}] | "
            f"{p} | {holm}")  # fmt: skip
