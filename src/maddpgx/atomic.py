"""Atomic file output: write to a temporary file beside the target, then rename.

A killed writer leaves the previous file intact (or no file), never a partial one.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

from maddpgx.errors import OutputError


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def _usual_mode(path: str | Path, mode: int) -> None:
    """tempfile makes files 0600 and folders 0700; an output gets what a plain open() or mkdir would."""
    os.chmod(path, mode & ~_umask())


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path`` in one rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    _usual_mode(tmp, 0o666)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def write_text(path: str | Path, text: str) -> None:
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def check_writable(directory: str | Path) -> None:
    """Make ``directory`` and write a file there, or raise :class:`OutputError`: a long run checks
    its output folders before it trains, not after."""
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".write-check.", dir=directory)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(f"{directory}: outputs cannot be written there ({exc.strerror})") from None


def write_folder(path: str | Path, files: dict[str, str]) -> None:
    """Make ``path`` a folder holding exactly ``files`` (name -> text): written beside it, then swapped in,
    so that a file of an earlier run (a configuration since removed) cannot linger there."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    new = Path(tempfile.mkdtemp(prefix=f".{path.name}.", dir=path.parent))
    _usual_mode(new, 0o777)
    old = new.with_name(new.name + ".old")
    try:
        for name, text in files.items():
            (new / name).write_text(text)
        if path.exists():
            os.replace(path, old)
        os.replace(new, path)
    except BaseException:
        shutil.rmtree(new, ignore_errors=True)
        if old.exists() and not path.exists():
            os.replace(old, path)
        raise
    shutil.rmtree(old, ignore_errors=True)
