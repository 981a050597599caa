"""Hash short runs of every configuration, to show a trainer change keeps the defaults' behaviour.

    python scripts/certify_logs.py --out /tmp/after.json          # this tree
    (in a worktree of the old commit)  python scripts/certify_logs.py --out /tmp/before.json
    python scripts/certify_logs.py --compare /tmp/before.json /tmp/after.json

Each configuration of params.yaml (or ``--params``) trains ``--episodes`` episodes over ``--seeds``
at its settings (long enough that update rounds run: params.yaml's warm-up is 1,024 transitions;
``--warmup-steps`` shortens a longer one, as the maddpg grid's 25,600), and what the train stage
writes is hashed -- its episode table and policies -- with the trainer's full reward log (every
agent's float64 reward) as Parquet bytes, a stricter check than the episodes alone. The functions
used exist in every commit since the grids were trained, so one script hashes old and new trees.
Equal hashes for every configuration are the evidence that a committed grid's lock entries stay
true after a change of their code dependencies.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import tempfile
from pathlib import Path

from maddpgx import summary
from maddpgx.cli import guarded
from maddpgx.config import load_params, parse_params
from maddpgx.errors import ParamsError
from maddpgx.logs import write_log

try:
    from maddpgx.rl.train import configure_process, train_config
except ModuleNotFoundError:  # a --before tree from before the wings (#52), whose trainer was maddpgx.train
    from maddpgx.train import configure_process, train_config  # type: ignore[no-redef]


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def hashes(
    params_path: str, episodes: int, seeds: list[int], warmup_steps: int | None = None
) -> dict[str, dict[str, str]]:
    base = load_params(params_path).model_dump(mode="json")
    base["train"] |= {"episodes": episodes, "seeds": seeds}
    if warmup_steps is not None:
        base["train"]["warmup_steps"] = warmup_steps
    params = parse_params(base, source=f"{params_path} (certify)")
    out: dict[str, dict[str, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in params.configs:
            result = train_config(params, name, progress=False)
            log, episodes_file, policies_file = (Path(tmp) / f"{name}.{x}" for x in ("log.parquet", "ep.parquet", "pt"))
            write_log(result.log, log)
            summary.write_episodes(summary.episode_table(result.log), episodes_file)
            models = {"seeds": seeds, "agents": result.models}
            summary.write_policies(summary.policies_only(models, name), policies_file)
            out[name] = {"log": _sha(log), "episodes": _sha(episodes_file), "policies": _sha(policies_file)}
            print(name, out[name]["log"][:16], file=sys.stderr)
    return out


@guarded
def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--params", default="params.yaml")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument(
        "--warmup-steps",
        type=int,
        help="instead of the params' own, so that a short run updates (the maddpg grid's is 1,024 episodes)",
    )
    parser.add_argument("--out", type=Path)
    parser.add_argument("--compare", type=Path, nargs=2, metavar=("BEFORE", "AFTER"))
    args = parser.parse_args()
    if args.compare:
        before, after = (json.loads(p.read_text()) for p in args.compare)
        if set(before) != set(after):
            raise ParamsError(f"the two files hash different configurations: {sorted(before)} vs {sorted(after)}")
        differ = [f"{name}.{kind}" for name, files in before.items() for kind in files
                  if files[kind] != after[name].get(kind)]  # fmt: skip
        print(
            f"{len(before)} configurations, {sum(map(len, before.values()))} files: "
            + ("all byte-identical" if not differ else f"differ: {', '.join(differ)}")
        )
        if differ:
            sys.exit(1)
        return
    if args.out is None:
        raise ParamsError("give --out FILE (to hash this tree) or --compare BEFORE AFTER")
    configure_process()
    result = hashes(args.params, args.episodes, args.seeds, args.warmup_steps)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    sys.exit(main())
