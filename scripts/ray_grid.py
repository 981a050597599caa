"""Train the train stages DVC would run on a Ray cluster, then assemble them here (issue #63).

    pip install -e '.[ray]'                                   # on every node, in the same environment
    python scripts/ray_grid.py --address HEAD:6379            # every train stage `dvc status` lists
    python scripts/ray_grid.py --address HEAD:6379 train_paper@simple_tag-openai-ddpg ...
    dvc repro                                                 # the downstream stages; it trains nothing

Run it on a node of the cluster (the head, usually), in a clean checkout: every task trains *this commit*.
The driver packs ``git archive HEAD`` (without other stages' outputs: code, params and dvc files) into Ray's
object store; each stage is one task of ``--cpus`` CPUs (1: a stage's process is one thread) that unpacks
the archive in a scratch folder on its node, runs ``dvc repro -s STAGE`` there with that tree's code (DVC
without git, ``core.no_scm``), bundles the stage in scripts/bundles.py's format with a ``machine.json``
(the node, its CPU and vector capability: runs are exact per CPU kind) and returns the bundle. The driver
writes each bundle into ``--bundles`` the moment it arrives (under a temporary name, then renamed), its log
to ``--logs``/<stage>.log (``@`` written ``+``), and at the end assembles them as ``make assemble`` does, so that DVC
plans none of those stages.

Faults: a node that dies mid-task has its task rerun elsewhere by Ray (``--retries``, the outputs are a
function of the commit and the stage alone); a stage that fails (bad params, a bug) is one line naming it,
the other stages go on and are assembled, and the exit status is 1; a rerun after the driver was killed
takes the bundles already in ``--bundles`` and trains only the rest; an ``--address`` with no Ray cluster
behind it is one line and exit status 2.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import platform
import shutil
import socket
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Iterable
from pathlib import Path

from tqdm import tqdm

from maddpgx.errors import ParamsError

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bundles
from recertify import stage_prefixes

ROOT = Path(__file__).resolve().parents[1]
CONNECT_TIMEOUT_S = 5.0


class StageFailed(Exception):
    """A stage's command failed on its node: not retried (the same commit fails the same way)."""

    def __init__(self, stage: str, line: str, log: str) -> None:
        super().__init__(f"{stage}: {line}")
        self.stage, self.line, self.log = stage, line, log

    def __reduce__(self):  # so that Ray can carry it back to the driver
        return (StageFailed, (self.stage, self.line, self.log))


def parse_address(address: str) -> tuple[str, int]:
    """``HOST:PORT`` of the cluster's head (its GCS port, 6379 by default)."""
    host, sep, port = address.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ParamsError(f"--address {address!r}: expected HOST:PORT of a Ray head, such as 127.0.0.1:6379")
    return host, int(port)


def check_reachable(address: str, timeout: float = CONNECT_TIMEOUT_S) -> None:
    """One line, before Ray's own connection attempts (which retry for a minute), if nothing listens there."""
    host, port = parse_address(address)
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as err:
        raise ParamsError(f"--address {address}: no Ray cluster reachable there ({err.strerror or err})") from None


def _run(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)


def stale_train_stages(requested: Iterable[str] = (), cwd: Path = ROOT) -> list[str]:
    """The train stages ``dvc status`` lists (DVC would run them), in its order; of ``requested`` only, if
    given (each must be a train stage of this checkout)."""
    requested = list(requested)
    from dvc.exceptions import DvcException

    try:
        listed = bundles.dvc_status(requested, cwd, lambda s: s.startswith(stage_prefixes()), "a train stage")
    except DvcException as err:
        raise ParamsError(f"dvc status failed: {err}") from None
    return [s for s in listed if s.startswith(stage_prefixes()) and (not requested or s in requested)]


def check_committed(cwd: Path = ROOT) -> str:
    """This checkout's commit; an error if a tracked file differs from it (the tasks train the commit)."""
    dirty = _run(["git", "status", "--porcelain", "--untracked-files=no"], cwd).stdout.split("\n")[0]
    if dirty:
        raise ParamsError(f"uncommitted change ({dirty.strip()}): the tasks train the commit HEAD; commit first")
    return _run(["git", "rev-parse", "HEAD"], cwd).stdout.strip()


def tree_archive(stages: list[str], cwd: Path = ROOT) -> bytes:
    """``git archive HEAD`` less every stage output that none of ``stages`` depends on: what a task needs."""
    from dvc.repo import Repo

    with Repo(str(cwd)) as repo:
        deps = {Path(d.def_path) for s in stages for d in repo.stage.collect(s)[0].deps}
        outs = {Path(o.def_path) for stage in repo.index.stages for o in stage.outs}
    excluded = sorted(o for o in outs if not any(d == o or o in d.parents for d in deps))
    cmd = ["git", "archive", "--format=tar", "HEAD", "--", ".", *(f":(exclude){o}" for o in excluded)]
    return subprocess.run(cmd, cwd=cwd, capture_output=True, check=True).stdout


def _tar(folder: Path) -> bytes:
    buffer = io.BytesIO()
    with tarfile.open(fileobj=buffer, mode="w") as tar:
        tar.add(folder, arcname=".")
    return buffer.getvalue()


def train_stage(stage: str, archive: bytes, progress: object | None = None) -> dict[str, object]:
    """On a node: ``stage`` trained in a scratch tree of ``archive``; returns its bundle (a tar) and its log."""
    import ray

    if progress is not None:
        progress.started.remote(stage, ray.get_runtime_context().get_node_id())  # type: ignore[attr-defined]
    with tempfile.TemporaryDirectory(prefix="maddpgx-ray-") as tmp:
        tree, out = Path(tmp) / "tree", Path(tmp) / "bundles"
        with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
            tar.extractall(tree, filter="data")
        bindir = str(Path(sys.executable).parent)  # this node's environment: its python and dvc
        env = {**os.environ, "PYTHONPATH": str(tree / "src"), "PATH": f"{bindir}{os.pathsep}{os.environ['PATH']}",
               "DVC_NO_ANALYTICS": "1"}  # fmt: skip
        from dvc.config import Config

        with Config(dvc_dir=str(tree / ".dvc")).edit("local") as local:  # `dvc config --local`, in this process
            local["core"]["no_scm"] = True
        log = []
        for cmd in (["dvc", "repro", "-s", stage], [sys.executable, "scripts/bundles.py", "make", "--out", str(out),
                    stage]):  # fmt: skip
            proc = _run(cmd, tree, env)
            log += [f"$ {' '.join(cmd)}", proc.stdout, proc.stderr]
            if proc.returncode != 0:  # the stage's own one line if it wrote one, else DVC's last
                lines = [line.strip() for line in proc.stderr.splitlines() if line.strip()]
                own = [line.removeprefix("error: ") for line in lines if line.startswith("error: ")]
                raise StageFailed(stage, (own or lines or [f"exit status {proc.returncode}"])[-1], "\n".join(log))
        machine = _run([sys.executable, "-c", "import json; from maddpgx.machine import describe; "
                        "print(json.dumps(describe()))"], tree, env)  # fmt: skip
        record = {**json.loads(machine.stdout), "host": platform.node(),
                  "node": ray.get_runtime_context().get_node_id()}  # fmt: skip
        bundle = out / stage.replace("@", "+")  # bundles.bundle_name (that module is not on a node's path)
        (bundle / "machine.json").write_text(json.dumps(record, indent=2) + "\n")
        return {"bundle": _tar(bundle), "log": "\n".join(log), "machine": record}


class Progress:
    """A Ray actor the tasks tell when they start (so the driver can say what runs, and where)."""

    def __init__(self) -> None:
        self.running: dict[str, str] = {}

    def started(self, stage: str, node: str) -> None:
        self.running[stage] = node

    def where(self) -> dict[str, str]:
        return dict(self.running)


def write_bundle(folder: Path, stage: str, result: dict[str, object]) -> Path:
    """A returned bundle into ``folder``, whole or not at all (a temporary name, then renamed)."""
    folder.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{bundles.bundle_name(stage)}.", dir=folder))
    with tarfile.open(fileobj=io.BytesIO(result["bundle"])) as tar:  # type: ignore[arg-type]
        tar.extractall(tmp, filter="data")
    final = folder / bundles.bundle_name(stage)
    if final.exists():
        shutil.rmtree(final)
    os.replace(tmp, final)
    return final


def finished_bundles(folder: Path, stages: list[str]) -> dict[str, Path]:
    """The whole bundles already in ``folder`` (a killed driver's) for ``stages``: not trained again."""
    found = {}
    for stage in stages:
        path = folder / bundles.bundle_name(stage)
        if path.is_dir():
            try:
                if bundles._read_bundle(path)[0] == stage:
                    found[stage] = path
            except ParamsError:
                pass  # damaged: trained again
    return found


def write_log(folder: Path, stage: str, text: str) -> Path:
    path = folder / f"{bundles.bundle_name(stage)}.log"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def run_grid(address: str, stages: list[str], folder: Path, logs: Path, cpus: float, memory_gb: float,
             retries: int) -> tuple[list[str], list[str]]:  # fmt: skip
    """Train ``stages`` on the cluster at ``address``; returns (the stages whose bundles are in ``folder``,
    the failed ones, each with its one line already printed). Each task's log goes to ``logs``."""
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    done = finished_bundles(folder, stages)
    todo = [s for s in stages if s not in done]
    if done:
        print(f"{len(done)} stage(s) already bundled in {folder}: not trained again")
    failed: list[str] = []
    if not todo:
        return list(done), failed
    archive = tree_archive(todo)
    ray.init(address=address, log_to_driver=False, logging_level="ERROR")
    try:
        here = NodeAffinitySchedulingStrategy(ray.get_runtime_context().get_node_id(), soft=False)
        progress = ray.remote(Progress).options(num_cpus=0, scheduling_strategy=here).remote()
        archive_ref = ray.put(archive)
        task = ray.remote(train_stage)
        options = {"num_cpus": cpus, "memory": int(memory_gb * 2**30), "max_retries": retries,
                   "retry_exceptions": False}  # fmt: skip
        pending = {task.options(name=s, **options).remote(s, archive_ref, progress): s for s in todo}
        start = time.monotonic()
        with tqdm(total=len(stages), initial=len(done), unit="stage", dynamic_ncols=True) as bar:
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1, timeout=2.0)
                for ref in ready:
                    stage = pending.pop(ref)
                    try:
                        result = ray.get(ref)
                    except ray.exceptions.RayError as err:  # the stage failed, or its retries ran out
                        cause = getattr(err, "cause", None)
                        if isinstance(cause, StageFailed):
                            line, log = str(cause), cause.log
                        else:
                            line, log = f"{stage}: {type(err).__name__}: {str(err).strip().splitlines()[0]}", str(err)
                        write_log(logs, stage, log)
                        tqdm.write(f"error: {line}", file=sys.stderr)
                        failed.append(stage)
                    else:
                        done[stage] = write_bundle(folder, stage, result)
                        write_log(logs, stage, result["log"])  # type: ignore[arg-type]
                        m = result["machine"]
                        tqdm.write(f"trained {stage} on {m['host']} ({m['cpu']}, {m['vector_capability']})")  # type: ignore[index]
                    bar.update(1)
                running = [s for s in ray.get(progress.where.remote()) if s in pending.values()]
                bar.set_postfix_str(f"done {len(done)}, running {len(running)}, pending {len(pending) - len(running)}, "
                                    f"failed {len(failed)}, {time.monotonic() - start:.0f} s")  # fmt: skip
    finally:
        ray.shutdown()
    return [s for s in stages if s in done], failed


def assemble(paths: list[Path]) -> list[str]:
    """Each bundle into this checkout (scripts/bundles.py: whole, and only if DVC then sees it up to date)."""
    known = bundles._known_stages()
    return [bundles.assemble_one(path, known) for path in paths]


def main() -> int:
    try:
        return _main()
    except ParamsError as err:  # bad input: one line, exit 2
        print(f"error: {err}", file=sys.stderr)
        return 2


def _main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--address", required=True, help="HOST:PORT of the Ray head (ray start --head --port)")
    parser.add_argument("--bundles", type=Path, default=Path("bundles/ray"), help="where the bundles go")
    parser.add_argument("--logs", type=Path, default=Path("logs/ray"), help="each task's log, <stage>.log")
    parser.add_argument("--cpus", type=float, default=1.0, help="CPUs a task reserves (a stage is one thread)")
    parser.add_argument("--memory-gb", type=float, default=4.0,
                        help="memory a task reserves: a 25,000-episode stage peaks at about 3.6 GB, a 60,000-episode "
                             "one of #62's grid at 9.8 GB (give it 10)")  # fmt: skip
    parser.add_argument("--retries", type=int, default=3, help="reruns of a task whose node died")
    parser.add_argument("stages", nargs="*", help="train stages (default: every one dvc status lists)")
    args = parser.parse_args()
    if args.cpus <= 0 or args.memory_gb < 0 or args.retries < 0:
        raise ParamsError("--cpus must be above 0, --memory-gb and --retries at least 0")
    os.chdir(ROOT)
    check_reachable(args.address)
    commit = check_committed()
    stages = stale_train_stages(args.stages)
    if not stages:
        print("every train stage is up to date: nothing to train")
        return 0
    print(f"{len(stages)} train stage(s) of {commit[:10]} to the cluster at {args.address}")
    bundled, failed = run_grid(args.address, stages, args.bundles, args.logs, args.cpus, args.memory_gb,
                               args.retries)  # fmt: skip
    for stage in assemble([args.bundles / bundles.bundle_name(s) for s in bundled]):
        print(f"assembled {stage}")
    if failed:
        print(f"error: {len(failed)} stage(s) failed ({', '.join(failed)}); logs in {args.logs}",
              file=sys.stderr)  # fmt: skip
        return 1
    print("done: `dvc repro` runs the downstream stages")
    return 0


if __name__ == "__main__":
    sys.exit(main())
