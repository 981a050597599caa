"""Re-certify the committed grid after a change to its train@ / summary@ code dependencies.

    python scripts/recertify.py --before 412d6da          # the last commit the lock was true for

A committed grid's raw logs and models live only in the data/store of the machine that trained
them, so on another machine `dvc commit` cannot re-hash them, and a dependency edit would make a
fresh clone's `make repro` retrain the grid (about 3 hours). When the edit keeps the defaults'
behaviour, the lock's outputs are still what the new code produces. This script shows that and
only then records it:

1. hashes short runs of every configuration (scripts/certify_logs.py: the reward log, the episode
   summary and the policies each stage would write) in a worktree of ``--before`` and in this tree,
   each at its own params.yaml;
2. if any file differs, stops with exit status 1 and leaves dvc.lock alone;
3. if all are byte-identical, records the new dependency and params hashes of every train@ and
   summary@ stage in dvc.lock, keeping their output hashes -- what `dvc commit` would write were the
   outputs here (DVC's own save with allow_missing, without the run cache, which needs the files).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CERTIFY = ROOT / "scripts" / "certify_logs.py"


def _hash_tree(tree: Path, out: Path, episodes: int, seeds: list[str]) -> None:
    env = {**os.environ, "PYTHONPATH": str(tree / "src")}  # that tree's maddpgx, not the installed one
    cmd = [sys.executable, str(CERTIFY), "--params", str(tree / "params.yaml"), "--out", str(out),
           "--episodes", str(episodes), "--seeds", *seeds]  # fmt: skip
    subprocess.run(cmd, cwd=tree, env=env, check=True)


def recertified_stages(before: str, episodes: int, seeds: list[str]) -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        worktree, hashes = Path(tmp) / "before", Path(tmp)
        subprocess.run(["git", "worktree", "add", "--detach", str(worktree), before], cwd=ROOT, check=True,
                       capture_output=True)  # fmt: skip
        try:
            _hash_tree(worktree, hashes / "before.json", episodes, seeds)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, check=True)
        _hash_tree(ROOT, hashes / "after.json", episodes, seeds)
        compare = [sys.executable, str(CERTIFY), "--compare", str(hashes / "before.json"), str(hashes / "after.json")]
        if subprocess.run(compare, cwd=ROOT).returncode != 0:
            print("error: the defaults' behaviour changed: dvc.lock left as it was; retrain instead", file=sys.stderr)
            sys.exit(1)
    return commit_lock_entries()


def commit_lock_entries() -> list[str]:
    """Record the train@ and summary@ stages' current dependency and params hashes in dvc.lock."""
    from dvc.repo import Repo

    repo = Repo(str(ROOT))
    done = []
    with repo.lock:
        for stage in repo.index.stages:
            if not stage.addressing.startswith(("train@", "summary@")):
                continue
            stage.save(allow_missing=True, run_cache=False)
            stage.commit(allow_missing=True)
            stage.dvcfile.dump_stages([stage], update_pipeline=False)
            done.append(stage.addressing)
    return done


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before", required=True, help="the commit whose code produced the locked grid")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seeds", nargs="+", default=[str(s) for s in range(8)])
    args = parser.parse_args()
    stages = recertified_stages(args.before, args.episodes, args.seeds)
    print(f"re-certified {len(stages)} stages in dvc.lock: {', '.join(stages)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
