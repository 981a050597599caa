"""The grid on a Ray cluster (issue #63, scripts/ray_grid.py): a real cluster of two nodes on this machine.

A head (`ray start --head --num-cpus 1`) and a second node (`ray start --address 127.0.0.1:PORT --num-cpus 1`),
both on loopback, started and stopped by the test, on the mini profile's four train stages (both grids, two
configurations): a stage that fails is one line naming it while the others are assembled; a driver killed
mid-grid keeps its finished bundles when rerun; a node killed mid-task has its task rerun elsewhere; the
assembled stages are byte-identical to the same stages trained locally (the mini pipeline, this CPU) and DVC
plans none of them.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
from collections.abc import Iterator
from contextlib import suppress
from pathlib import Path

import pytest
import yaml

from .conftest import BIN, ROOT, load_script, pipeline_copy, sh

SCRIPT = "scripts/ray_grid.py"
STAGES = ["train@normal", "train@pred", "train_maddpg@normal", "train_maddpg@pred"]


def _env() -> dict[str, str]:
    return {**os.environ, "PATH": f"{BIN}{os.pathsep}{os.environ['PATH']}", "DVC_NO_ANALYTICS": "1",
            "RAY_USAGE_STATS_ENABLED": "0"}  # fmt: skip


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _driver(repo: Path, address: str, *stages: str, log: Path) -> subprocess.Popen[str]:
    out = log.open("w")
    return subprocess.Popen([str(BIN / "python"), SCRIPT, "--address", address, *stages], cwd=repo, env=_env(),
                            stdout=out, stderr=subprocess.STDOUT, text=True)  # fmt: skip


def _processes() -> dict[int, tuple[int, str]]:
    """pid -> (parent pid, command line) of every process."""
    found = {}
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            ppid = int(stat.read_text().rsplit(")", 1)[1].split()[1])
            cmdline = (stat.parent / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except (OSError, IndexError, ValueError):
            continue
        found[int(stat.parent.name)] = (ppid, cmdline)
    return found


def _descendants(root: int, procs: dict[int, tuple[int, str]]) -> list[int]:
    tree, frontier = [], [root]
    while frontier:
        pid = frontier.pop()
        tree.append(pid)
        frontier += [p for p, (ppid, _) in procs.items() if ppid == pid]
    return tree


class Cluster:
    def __init__(self, temp_dir: Path) -> None:
        self.temp_dir, self.port = temp_dir, _free_port()
        self.address = f"127.0.0.1:{self.port}"
        self.node_raylet = 0
        # Every process `ray start` spawns inherits this: stop() finds them all by it (some rename themselves).
        # The GCS checks nodes' health every 0.5 s, so that a killed node is seen dead within seconds. The
        # tasks' scratch trees go under temp_dir too: a task killed with its node (or by stop()) leaves its
        # tree behind, and the fixture's rmtree takes it (it was three of them in /tmp a run).
        scratch = temp_dir / "scratch"
        scratch.mkdir()
        self.env = {**_env(), "MADDPGX_RAY_TEST": str(temp_dir), "TMPDIR": str(scratch),
                    "RAY_health_check_period_ms": "500", "RAY_health_check_timeout_ms": "500",
                    "RAY_health_check_failure_threshold": "3"}  # fmt: skip

    def _raylets(self) -> set[int]:
        return {pid for pid, (_, cmd) in _processes().items() if "/raylet/raylet " in cmd and str(self.temp_dir) in cmd}

    def start(self) -> None:
        common = ["--num-cpus", "1", "--object-store-memory", str(200 * 2**20), "--disable-usage-stats"]
        for cmd in ([str(BIN / "ray"), "start", "--head", "--port", str(self.port), "--temp-dir", str(self.temp_dir),
                     "--include-dashboard=false", *common], [str(BIN / "ray"), "start", "--address", self.address,
                     *common]):  # fmt: skip
            head = self._raylets()
            proc = subprocess.run(cmd, cwd=ROOT, env=self.env, capture_output=True, text=True, timeout=120)
            assert proc.returncode == 0, proc.stdout + proc.stderr
        (self.node_raylet,) = self._raylets() - head

    def kill_node_when_it_trains(self, timeout: float = 240) -> None:
        """SIGKILL the second node (its raylet and every process under it) once a stage trains on it."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            procs = _processes()
            tree = _descendants(self.node_raylet, procs)
            if any("stages/train.py" in procs[p][1] for p in tree if p in procs):
                for pid in tree:
                    with suppress(ProcessLookupError, PermissionError, FileNotFoundError):
                        os.kill(pid, signal.SIGKILL)
                return
            time.sleep(0.2)
        raise AssertionError("no stage trained on the second node")

    def stop(self) -> None:
        marker = f"MADDPGX_RAY_TEST={self.temp_dir}".encode()
        for environ in Path("/proc").glob("[0-9]*/environ"):
            with suppress(ProcessLookupError, PermissionError, FileNotFoundError):
                if marker in environ.read_bytes() and int(environ.parent.name) != os.getpid():
                    os.kill(int(environ.parent.name), signal.SIGKILL)


@pytest.fixture
def cluster() -> Iterator[Cluster]:
    # A short path: Ray's unix sockets live under it (108 bytes at most).
    temp_dir = Path(tempfile.mkdtemp(prefix="ray-", dir="/tmp"))
    c = Cluster(temp_dir)
    try:
        c.start()
        yield c
    finally:
        c.stop()
        shutil.rmtree(temp_dir, ignore_errors=True)


def _lock_outs(repo: Path, stage: str) -> list[str]:
    return [o["path"] for o in yaml.safe_load((repo / "dvc.lock").read_text())["stages"][stage]["outs"]]


def _stale_train_stages(repo: Path) -> list[str]:
    status = json.loads(sh([str(BIN / "dvc"), "status", "--json"], cwd=repo).stdout or "{}")
    return [s for s in status if s.startswith("train")]


def _commit(repo: Path, message: str) -> None:
    sh(["git", "-c", "user.email=t@localhost", "-c", "user.name=t", "commit", "-qam", message], cwd=repo)


def test_the_grid_on_a_two_node_cluster_survives_a_failed_stage_a_killed_driver_and_a_killed_node(
    request, tmp_path, cluster, mini_params_file
):
    # (The mini pipeline, trained locally, is asked for only at the end: the test runs beside its build.)
    # 1. A stage that fails: the maddpg grid's params file broken in a commit; the port grid's stage goes on.
    broken = pipeline_copy(tmp_path / "broken", mini_params_file)
    maddpg = broken / "params.maddpg.yaml"
    maddpg.write_text(maddpg.read_text().replace("lr: 0.01", "lr: -1.0", 1))
    _commit(broken, "a bad learning rate")
    proc = subprocess.run([str(BIN / "python"), SCRIPT, "--address", cluster.address, "train@normal",
                           "train_maddpg@normal"], cwd=broken, env=_env(), capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    assert proc.returncode == 1, proc.stdout + proc.stderr
    errors = [line for line in proc.stderr.splitlines() if line.startswith("error: ")]
    assert errors[0].startswith("error: train_maddpg@normal: ") and "lr" in errors[0], errors
    assert "Traceback" not in proc.stderr and "assembled train@normal" in proc.stdout
    assert "train_maddpg@normal" in _stale_train_stages(broken)  # nothing of it assembled
    assert "train@normal" not in _stale_train_stages(broken)
    assert "lr" in (broken / "logs/ray/train_maddpg+normal.log").read_text()

    # 2. The driver killed once its first bundle is in: a rerun takes it and trains only the rest.
    repo = pipeline_copy(tmp_path / "repo", mini_params_file)
    bundles = repo / "bundles/ray"
    first = _driver(repo, cluster.address, log=tmp_path / "first.log")
    deadline = time.monotonic() + 240
    while not any(p.is_dir() and not p.name.startswith(".") for p in bundles.glob("train*")):
        assert first.poll() is None and time.monotonic() < deadline, (tmp_path / "first.log").read_text()
        time.sleep(0.2)
    first.kill()
    first.wait()
    kept = sorted(p.name for p in bundles.glob("train*"))
    assert kept and all(not name.startswith(".") for name in kept)

    # 3. The rerun, its second node killed while it trains a stage: Ray reruns that task on the head.
    second = _driver(repo, cluster.address, log=tmp_path / "second.log")
    cluster.kill_node_when_it_trains()
    assert second.wait(timeout=300) == 0, (tmp_path / "second.log").read_text()
    log = (tmp_path / "second.log").read_text()
    assert f"{len(kept)} stage(s) already bundled" in log
    assert all(f"trained {s}" not in log for s in (n.replace("+", "@") for n in kept))
    assert _stale_train_stages(repo) == []  # DVC plans none of the assembled stages
    mini_pipeline = request.getfixturevalue("mini_pipeline")
    for stage in STAGES:  # byte-identical to the same stages trained locally on this CPU
        for out in _lock_outs(repo, stage):
            assert (repo / out).read_bytes() == (mini_pipeline.pristine / out).read_bytes(), out
        machine = json.loads((bundles / f"{stage.replace('@', '+')}" / "machine.json").read_text())
        assert {"cpu", "vector_capability", "host", "node"} <= set(machine)


def test_an_unreachable_address_is_one_line_and_exit_2():
    port = _free_port()  # nothing listens there
    for address, says in ((f"127.0.0.1:{port}", "no Ray cluster reachable there"), ("nohost", "expected HOST:PORT")):
        proc = subprocess.run([str(BIN / "python"), SCRIPT, "--address", address], cwd=ROOT, env=_env(),
                              capture_output=True, text=True, timeout=60)  # fmt: skip
        assert proc.returncode == 2 and proc.stderr.startswith("error: ") and says in proc.stderr, proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


def test_every_stage_that_is_no_train_stage_is_named_in_one_refusal():
    from maddpgx.errors import ParamsError

    ray_grid = load_script(ROOT / SCRIPT)
    with pytest.raises(ParamsError, match=r"^counts, train@nope: not a train stage of this checkout's dvc.yaml"):
        ray_grid.stale_train_stages(["train@normal", "counts", "train@nope"], cwd=ROOT)
