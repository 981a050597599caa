"""Training the grid on several machines: workers bundle their stages, an assembler takes the bundles.

Three clones of one repository stand in for machines, a shared folder for whatever carries the
bundles: clone A trains half the configurations, clone B the other half, at the same time; clone C
assembles (scripts/bundles.py), trains nothing, and its metrics equal one machine's. A bundle of
other code or params, or with a damaged file, is refused in one line and leaves the checkout as it
was. On the mini profile (tests/conftest.py): one configuration a worker, of both grids.
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import yaml

from .conftest import BIN, edit_params, metrics_files, pipeline_copy, sh, stages_run


def _clone(origin: Path, dest: Path) -> Path:
    sh(["git", "clone", "-q", str(origin), str(dest)], cwd=origin.parent)
    return dest


def _env(bundles: Path) -> dict[str, str]:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1",
            "BUNDLES": str(bundles)}  # fmt: skip


def _worker(clone: Path, configs: list[str], bundles: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        ["bash", "scripts/worker.sh", *configs], cwd=clone, env=_env(bundles),
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
    )  # fmt: skip


def _assemble(clone: Path, *bundles: Path) -> subprocess.CompletedProcess[str]:
    cmd = [str(BIN / "python"), "scripts/bundles.py", "assemble", *map(str, bundles)]
    return subprocess.run(cmd, cwd=clone, env=_env(Path("unused")), capture_output=True, text=True, timeout=300)


def test_two_workers_and_an_assembler(tmp_path, mini_params_file, mini_pipeline):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    configs = list(yaml.safe_load((origin / "params.yaml").read_text())["configs"])
    half, shared = len(configs) // 2, tmp_path / "shared"
    a, b = (
        _worker(_clone(origin, tmp_path / "A"), configs[:half], shared),
        _worker(_clone(origin, tmp_path / "B"), configs[half:], shared),
    )
    for proc in (a, b):  # both write into the same folder at once
        out, _ = proc.communicate(timeout=900)
        assert proc.returncode == 0, out
    bundles = sorted(shared.iterdir())
    assert [p.name for p in bundles] == sorted(f"train{g}+{c}" for g in ("", "_maddpg") for c in configs)

    c = _clone(origin, tmp_path / "C")
    proc = _assemble(c, *bundles)
    assert proc.returncode == 0, proc.stderr
    status = sh(["dvc", "status", "--json"], cwd=c).stdout
    assert not any(s.startswith("train") for s in json.loads(status))  # every train stage up to date
    # The counts from the assembled outputs (the stages after them: tests/test_pipeline.py).
    out = sh(["dvc", "repro", "counts", "counts_maddpg"], cwd=c, timeout=900).stdout
    assert stages_run(out) == {"grid_params", "counts", "counts_maddpg"}  # no train stage
    assert metrics_files(c) == mini_pipeline.metrics and mini_pipeline.metrics


def test_a_bundle_of_other_params_or_a_damaged_one_is_refused(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    worker, shared = _clone(origin, tmp_path / "A"), tmp_path / "shared"
    edit_params(worker / "params.yaml", lambda d: d["configs"]["normal"]["prey"].update(algo="random"))
    sh(["dvc", "repro", "-s", "train@normal"], cwd=worker)
    sh([str(BIN / "python"), "scripts/bundles.py", "make", "--out", str(shared), "train@normal"], cwd=worker)

    c = _clone(origin, tmp_path / "C")
    before = sh(["git", "status", "--porcelain", "--untracked-files=all"], cwd=c).stdout
    proc = _assemble(c, shared / "train+normal")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("error: ") and len(proc.stderr.strip().splitlines()) == 1
    assert "other code or params" in proc.stderr and "train@normal" in proc.stderr
    assert sh(["git", "status", "--porcelain", "--untracked-files=all"], cwd=c).stdout == before  # as it was

    (shared / "train+normal/files/data/summary/episodes/normal.parquet").write_bytes(b"PAR1 damaged")
    proc = _assemble(c, shared / "train+normal")
    assert proc.returncode == 2 and "normal.parquet is missing or not the file its lock entry names" in proc.stderr


def test_a_worker_bundles_only_stages_that_are_up_to_date(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    proc = sh(["bash", "-c", f"{BIN}/python scripts/bundles.py make --out b train@normal; echo rc=$?"], cwd=origin)
    assert "rc=2" in proc.stdout and "train@normal: not trained or not up to date here" in proc.stderr
    assert not (origin / "b").exists()


def test_make_names_every_stage_that_is_not_one_in_one_line(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    proc = sh(["bash", "-c", f"{BIN}/python scripts/bundles.py make --out b nope train@normal train@nope; echo rc=$?"],
              cwd=origin)  # fmt: skip
    assert "rc=2" in proc.stdout and "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert "nope, train@nope: not a stage of this checkout's dvc.yaml" in proc.stderr
    assert not (origin / "b").exists()


def test_worker_rejects_unknown_configs(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    proc = _worker(origin, ["normal", "nope"], tmp_path / "shared")
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 2 and "'nope'" in out and "Traceback" not in out
    assert not (tmp_path / "shared").exists()  # refused before anything trained or was bundled


def test_what_is_not_a_bundle_is_named_in_one_line(tmp_path, mini_params_file):
    origin = pipeline_copy(tmp_path / "origin", mini_params_file)
    empty_md5 = "d41d8cd98f00b204e9800998ecf8427e"  # of files/x below
    cases = {
        "nothing": (None, "no readable lock.yaml"),
        "broken_yaml": ("train@normal: [1\n", "no readable lock.yaml"),
        "escaping_path": ("train@normal:\n  outs:\n  - path: ../../x\n    md5: abc\n", "must hold one stage's entry"),
        "unknown_stage": (f"train@nope:\n  outs:\n  - path: x\n    md5: {empty_md5}\n", "train@nope is not in"),
    }
    for name, (lock, says) in cases.items():
        bundle = tmp_path / "bundles" / name
        bundle.mkdir(parents=True)
        if lock is not None:
            (bundle / "lock.yaml").write_text(lock)
            (bundle / "files").mkdir()
            (bundle / "files/x").write_text("")
        proc = _assemble(origin, bundle)
        assert proc.returncode == 2 and "Traceback" not in proc.stderr, (name, proc.stderr)
        assert len(proc.stderr.strip().splitlines()) == 1 and str(bundle) in proc.stderr, (name, proc.stderr)
        assert says in proc.stderr, (name, proc.stderr)
    assert not (origin / "x").exists() and not (tmp_path / "x").exists()
