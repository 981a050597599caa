"""Carry trained stages between machines as bundles: their git-kept outputs and their dvc.lock entries.

    python scripts/bundles.py make --out bundles train@normal train_maddpg@normal   # on a worker
    python scripts/bundles.py assemble bundles/*                                     # on the assembler

A train stage's outputs are committed to git (`cache: false`), and DVC 3 keeps no run-cache entry for
a stage with such outputs, so DVC's remote cannot carry them from a worker to an assembler. A bundle
does: a folder ``<out>/<stage>`` (``@`` written as ``+``) holding ``lock.yaml`` (the stage's dvc.lock
entry, as the worker's DVC recorded it) and ``files/`` (its outputs at their repository paths),
written under a temporary name and renamed, so a killed worker leaves whole bundles only.

``assemble`` takes each bundle only if DVC itself then sees the stage as up to date: its outputs'
md5s match the entry, and the entry's command, dependencies and params match this checkout's (same
code, same params). Otherwise it restores what it replaced and stops with one line and exit status 2.
Then ``dvc repro`` runs the stages downstream, and git commits it all.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import sys
import tempfile
from collections.abc import Callable
from pathlib import Path

from dvc.utils.serialize import YAMLFileCorruptedError, dump_yaml, load_yaml, modify_yaml

from maddpgx.atomic import write_text
from maddpgx.cli import guarded
from maddpgx.errors import ParamsError

LOCK = Path("dvc.lock")


def _md5(path: Path) -> str:
    return hashlib.md5(path.read_bytes()).hexdigest()


def bundle_name(stage: str) -> str:
    return stage.replace("@", "+")


# DVC's Python API rather than its command line: each `dvc` command is a new interpreter that imports DVC
# and parses dvc.yaml and dvc.lock again (1.7 s a `dvc stage list` here, against 0.9 s in this process).
def _known_stages(root: Path = Path(".")) -> set[str]:
    """The stages of ``root``'s dvc.yaml, as `dvc stage list --name-only` names them."""
    from dvc.repo import Repo

    with Repo(str(root)) as repo:
        return {stage.addressing for stage in repo.index.stages}


def dvc_status(
    stages: list[str], root: Path = Path("."), is_wanted: Callable[[str], bool] = lambda _: True, what: str = "a stage"
) -> dict[str, list]:
    """What `dvc status --json STAGES` prints, read in this process: the stages DVC would run, and why; after
    checking that each of ``stages`` is a stage of ``root``'s dvc.yaml and ``is_wanted`` (named ``what``), on
    the same DVC index (building it is most of either's cost)."""
    from dvc.repo import Repo

    with Repo(str(root)) as repo:  # a new one each time: the lock may have changed since the last
        known = {stage.addressing for stage in repo.index.stages}
        wrong = [s for s in stages if s not in known or not is_wanted(s)]
        if wrong:
            raise ParamsError(f"{', '.join(wrong)}: not {what} of this checkout's dvc.yaml (dvc stage list)")
        return repo.status(targets=stages)


def make(stages: list[str], out: Path) -> list[Path]:
    """One bundle per stage, from this checkout's dvc.lock and outputs; each must be up to date."""
    status = dvc_status(stages)
    locked = load_yaml(LOCK)["stages"] if LOCK.is_file() else {}
    stale = [s for s in stages if s not in locked or s in status]
    if stale:
        raise ParamsError(f"{', '.join(stale)}: not trained or not up to date here (dvc repro -s {stale[0]} first)")
    out.mkdir(parents=True, exist_ok=True)
    made = []
    for stage in stages:
        entry = locked[stage]
        tmp = Path(tempfile.mkdtemp(prefix=f".{bundle_name(stage)}.", dir=out))
        for o in entry["outs"]:
            dest = tmp / "files" / o["path"]
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(o["path"], dest)
        dump_yaml(tmp / "lock.yaml", {stage: entry})
        final = out / bundle_name(stage)
        shutil.rmtree(final, ignore_errors=True)
        os.replace(tmp, final)
        made.append(final)
    return made


def _is_out(out: object) -> bool:
    """An output of a lock entry, with an md5 and a path inside the repository."""
    if not isinstance(out, dict) or not isinstance(out.get("path"), str) or not isinstance(out.get("md5"), str):
        return False
    path = Path(out["path"])
    return not path.is_absolute() and ".." not in path.parts


def _read_bundle(bundle: Path) -> tuple[str, dict]:
    try:
        (stage, entry), *more = load_yaml(bundle / "lock.yaml").items()
    except (OSError, ValueError, AttributeError, YAMLFileCorruptedError):
        raise ParamsError(f"{bundle}: not a bundle (no readable lock.yaml with one stage)") from None
    outs = entry.get("outs") if isinstance(entry, dict) else None
    if more or not isinstance(outs, list) or not outs or not all(_is_out(o) for o in outs):
        raise ParamsError(f"{bundle}: not a bundle (lock.yaml must hold one stage's entry with its outputs)")
    for o in outs:
        path = bundle / "files" / o["path"]
        if not path.is_file() or _md5(path) != o.get("md5"):
            raise ParamsError(f"{bundle}: {o['path']} is missing or not the file its lock entry names (md5)")
    return stage, entry


def assemble_one(bundle: Path, known: set[str]) -> str:
    """Put one bundle's outputs and lock entry in place if DVC then sees its stage (one of ``known``, this
    checkout's stages) as up to date."""
    stage, entry = _read_bundle(bundle)
    if stage not in known:
        raise ParamsError(f"{bundle}: stage {stage} is not in this checkout's dvc.yaml")
    lock_before = LOCK.read_text() if LOCK.is_file() else None
    saved = {}
    for o in entry["outs"]:
        path = Path(o["path"])
        saved[path] = path.read_bytes() if path.is_file() else None
    try:
        for o in entry["outs"]:
            path = Path(o["path"])
            path.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(bundle / "files" / o["path"], path)
        with modify_yaml(LOCK) as lock:  # DVC's own reader and writer: the lock as DVC writes it
            lock.setdefault("schema", "2.0")
            lock.setdefault("stages", {})[stage] = entry
        changed = dvc_status([stage]).get(stage)
        if changed:
            raise ParamsError(f"{bundle}: trained on other code or params than this checkout ({stage}: {changed})")
    except BaseException:
        for path, data in saved.items():
            if data is None:
                path.unlink(missing_ok=True)
            else:
                path.write_bytes(data)
        if lock_before is None:
            LOCK.unlink(missing_ok=True)
        else:
            write_text(LOCK, lock_before)
        raise
    return stage


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    mk = sub.add_parser("make", help="bundle trained, up-to-date stages of this checkout")
    mk.add_argument("--out", type=Path, default=Path("bundles"))
    mk.add_argument("stages", nargs="+")
    asm = sub.add_parser("assemble", help="take bundles into this checkout")
    asm.add_argument("bundles", nargs="+", type=Path)
    args = parser.parse_args()
    if args.command == "make":
        for path in make(args.stages, args.out):
            print(f"bundled {path}")
    else:
        known = _known_stages()
        for bundle in args.bundles:
            print(f"assembled {assemble_one(bundle, known)} from {bundle}")


if __name__ == "__main__":
    sys.exit(main())
