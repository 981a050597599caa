"""Re-certify the committed grids after a change to their train stages' code dependencies.

    python scripts/recertify.py --before 412d6da          # the last commit the lock was true for

A train stage's outputs (its episodes and policies) are in git, but an edit to a module it imports
makes its lock entry stale, and a fresh clone's `dvc repro` would retrain the grids (a day). A plain
`dvc commit` would record the new code beside the old outputs without evidence that the code still
produces them. When the edit keeps the defaults' behaviour, this script shows that and only then
records it, for every grid of src/maddpgx/grids.py (port: params.yaml, train@; maddpg:
params.maddpg.yaml, train_maddpg@) the extra blocks (train_extra@), the games grid (train_games@) and
issue #62's runs (train_paper@):

1. hashes short runs of every configuration of each grid (scripts/certify_logs.py: the reward log,
   the episode summary and the policies each stage would write) in a worktree of ``--before`` and
   in this tree, each at its own params file; the warm-up is at most one minibatch, so that the
   short runs update (the maddpg grid's own warm-up is 1,024 episodes); and the same for
   params.extra.yaml's own configurations (``extra_configs``, #43's history runs), each on its
   grid's params with the configuration added, as their blocks train, and for the games grid's
   trained configurations (train_games@, #51, and their extensions, train_games_extension@), each on its
   game's params file, and for #62's runs (train_paper@), each on its game and setup's params file;
2. if any file differs, stops with exit status 1 and leaves dvc.lock alone;
3. if all are byte-identical, records the new dependency and params hashes of every train stage
   that dvc.lock holds, with its committed outputs' hashes (DVC's own save: what `dvc commit` writes);
4. then the downstream stages (every other stage whose only change is its code deps, in dependency
   order, two at a time): each one's command runs with this tree's code; outputs equal to git's are
   recorded as they are. Outputs that differ are the CPU's or the change's: greedy play and float32
   sums part across vector widths (AVX2 against AVX-512), so the same command runs with ``--before``'s
   code on this CPU, and where both trees' outputs are byte-identical the change kept the behaviour:
   git's outputs (another CPU's sample of the same code) are restored and recorded. Any other stage
   keeps git's outputs and its old lock entry, and the script exits with status 1 naming it, after
   recording the rest, so that `dvc repro` reruns only it and what reads it
   (``--steps train`` or ``--steps downstream`` runs one half).
"""

from __future__ import annotations

import argparse
import filecmp
import os
import re
import subprocess
import sys
import tempfile
from collections.abc import Iterable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from threading import Lock
from typing import TYPE_CHECKING

from ruamel.yaml import YAML

from maddpgx.config import load_params
from maddpgx.games_params import GAMES_DIR
from maddpgx.grids import GRIDS
from maddpgx.paper_params import PAPER_DIR

if TYPE_CHECKING:
    from dvc.stage import Stage

ROOT = Path(__file__).resolve().parents[1]
CERTIFY = ROOT / "scripts" / "certify_logs.py"
GAMES_PREFIX = "train_games@"  # the games grid's stages, train_games@<game>-<config> (issue #51)
# More seeds of a trained games configuration: train_games_extension@<game>-<config>-seeds<a>-<b>.
EXTENSION_PREFIX = "train_games_extension@"
PAPER_PREFIX = "train_paper@"  # issue #62's runs, train_paper@<game>-<setup>-<config>, each on <game>-<setup>.yaml
# More seeds of a paper run: train_paper_extension@<game>-<setup>-<config>-seeds<a>-<b> (the same code, other seeds).
PAPER_EXTENSION_PREFIX = "train_paper_extension@"


def stage_prefixes() -> tuple[str, ...]:
    """The addresses' prefixes of every grid's train stages, and of the extra blocks' (their lock entries
    are certified). A block runs the same script on its grid's params with other seeds
    (src/maddpgx/extra_runs.py), so the grid's short runs certify it too."""
    return (*(f"train{g.stage_suffix}@" for g in GRIDS), "train_extra@", GAMES_PREFIX, EXTENSION_PREFIX, PAPER_PREFIX,
            PAPER_EXTENSION_PREFIX)


def certified(addresses: Iterable[str], locked: Iterable[str]) -> list[str]:
    """The stages whose lock entries a certification renews: every train stage that dvc.lock already
    holds. A configuration not yet trained has no entry, and must not get one here."""
    locked = set(locked)
    return [a for a in addresses if a.startswith(stage_prefixes()) and a in locked]


def certify_warmup(params_file: Path) -> int:
    """The warm-up a short certifying run uses: the params' own, or one minibatch where that is longer."""
    train = load_params(params_file).train
    return min(train.warmup_steps, train.batch_size)


def _hash_file(tree: Path, params_file: Path, out: Path, episodes: int, seeds: list[str]) -> None:
    """Hash short runs of every configuration of ``params_file`` with ``tree``'s code. (An extra
    configuration whose keys the old code lacks fails there: --before must know them.)"""
    env = {**os.environ, "PYTHONPATH": str(tree / "src")}  # that tree's maddpgx, not the installed one
    cmd = [sys.executable, str(CERTIFY), "--params", str(params_file), "--out", str(out), "--episodes",
           str(episodes), "--seeds", *seeds, "--warmup-steps", str(certify_warmup(params_file))]  # fmt: skip
    subprocess.run(cmd, cwd=tree, env=env, check=True)


def extra_configs_params(tree: Path, out: Path) -> Path | None:
    """The grid's params file of ``tree`` with this tree's params.extra.yaml ``extra_configs`` as its
    configurations (None when there are none): the params their blocks train on, seeds aside."""
    extra = YAML(typ="safe").load((ROOT / "params.extra.yaml").read_text())
    configs = extra.get("extra_configs") or {}
    if not configs:
        return None
    grid = next(g for g in GRIDS if g.name == extra["grid"])
    raw = YAML(typ="safe").load((tree / grid.params_file).read_text())
    raw["configs"] = configs
    raw.pop("report", None)  # its tables name the grid's configurations
    yaml = YAML(typ="safe")
    with out.open("w") as f:
        yaml.dump(raw, f)
    return out


def locked_games(locked: Iterable[str]) -> dict[str, list[str]]:
    """The games grid's locked stages (``train_games@<game>-<config>``, and the extensions'
    ``train_games_extension@<game>-<config>-seeds<a>-<b>``: the same code on other seeds) as game ->
    configurations."""
    games: dict[str, list[str]] = {}
    for address in sorted(locked):
        if address.startswith(EXTENSION_PREFIX):
            key = re.sub(r"-seeds\d+-\d+$", "", address.removeprefix(EXTENSION_PREFIX))
        elif address.startswith(GAMES_PREFIX):
            key = address.removeprefix(GAMES_PREFIX)
        else:
            continue
        game, config = key.split("-", 1)
        if config not in games.get(game, []):
            games.setdefault(game, []).append(config)
    return games


def locked_paper(locked: Iterable[str]) -> dict[str, list[str]]:
    """Issue #62's locked runs (``train_paper@<game>-<setup>-<config>``, and their extensions'
    ``train_paper_extension@...-seeds<a>-<b>``) as params file (``<game>-<setup>``, data/paper/params) ->
    configurations."""
    files: dict[str, list[str]] = {}
    for address in sorted(locked):
        if address.startswith(PAPER_EXTENSION_PREFIX):  # certified with its run, whose configuration it is
            address = PAPER_PREFIX + re.sub(r"-seeds\d+-\d+$", "", address.removeprefix(PAPER_EXTENSION_PREFIX))
        if address.startswith(PAPER_PREFIX):
            stem, config = address.removeprefix(PAPER_PREFIX).rsplit("-", 1)
            if config not in files.setdefault(stem, []):
                files[stem].append(config)
    return {stem: sorted(configs) for stem, configs in files.items()}


def games_params_files(tree: Path, games: dict[str, list[str]], out_dir: Path, label: str,
                       folder: str = GAMES_DIR) -> dict[str, Path]:  # fmt: skip
    """Per game (a params file's name in ``folder``: data/games/params, or data/paper/params' <game>-<setup>),
    ``tree``'s params file of that game with only ``games``' trained configurations: what their train
    stages ran, seeds aside."""
    files = {}
    for game, configs in games.items():
        source = tree / folder / f"{game}.yaml"
        raw = YAML(typ="safe").load(source.read_text()) if source.is_file() else None
        missing = [c for c in configs if raw is None or c not in raw["configs"]]
        if missing:
            sys.exit(f"error: {source}: lacks {', '.join(missing)}; --before must be a commit that has them")
        raw["configs"] = {c: raw["configs"][c] for c in configs}
        files[game] = out_dir / f"{Path(folder).parent.name}.{game}.{label}.yaml"
        with files[game].open("w") as f:
            YAML(typ="safe").dump(raw, f)
    return files


def _add_worktree(worktree: Path, before: str) -> None:
    subprocess.run(["git", "worktree", "add", "--detach", str(worktree), before], cwd=ROOT, check=True,
                   capture_output=True)  # fmt: skip


def recertified_stages(before: str, episodes: int, seeds: list[str], jobs: int = 2) -> list[str]:
    with tempfile.TemporaryDirectory() as tmp:
        worktree, hashes = Path(tmp) / "before", Path(tmp)
        _add_worktree(worktree, before)
        try:
            # Every (tree, params file, hashes) to run: both trees' grids and extra configurations.
            runs = []
            for g in GRIDS:
                if not (worktree / g.params_file).is_file():
                    sys.exit(f"error: {worktree / g.params_file}: missing; --before must be a commit that has the "
                             f"{g.name} grid")  # fmt: skip
                runs += [(worktree, worktree / g.params_file, hashes / f"before.{g.name}.json"),
                         (ROOT, ROOT / g.params_file, hashes / f"after.{g.name}.json")]  # fmt: skip
            extra_before = extra_configs_params(worktree, hashes / "extra.before.yaml")
            if extra_before is not None:
                extra_after = extra_configs_params(ROOT, hashes / "extra.after.yaml")
                runs += [(worktree, extra_before, hashes / "before.extra.json"),
                         (ROOT, extra_after, hashes / "after.extra.json")]  # fmt: skip
            games = locked_games(YAML(typ="safe").load((ROOT / "dvc.lock").read_text())["stages"])
            before_games = games_params_files(worktree, games, hashes, "before")
            after_games = games_params_files(ROOT, games, hashes, "after")
            for game in games:
                runs += [(worktree, before_games[game], hashes / f"before.games_{game}.json"),
                         (ROOT, after_games[game], hashes / f"after.games_{game}.json")]  # fmt: skip
            paper = locked_paper(YAML(typ="safe").load((ROOT / "dvc.lock").read_text())["stages"])
            before_paper = games_params_files(worktree, paper, hashes, "before", PAPER_DIR)
            after_paper = games_params_files(ROOT, paper, hashes, "after", PAPER_DIR)
            for stem in paper:
                runs += [(worktree, before_paper[stem], hashes / f"before.paper_{stem}.json"),
                         (ROOT, after_paper[stem], hashes / f"after.paper_{stem}.json")]  # fmt: skip
            # Each run is one process of one thread: ``jobs`` of them side by side (one per core).
            with ThreadPoolExecutor(jobs) as pool:
                list(pool.map(lambda run: _hash_file(run[0], run[1], run[2], episodes, seeds), runs))
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, check=True)
        names = [g.name for g in GRIDS] + ([] if extra_before is None else ["extra"]) + [f"games_{g}" for g in games]
        names += [f"paper_{stem}" for stem in paper]
        changed = []
        for name in names:
            print(f"grid {name}: ", end="", flush=True)
            compare = [sys.executable, str(CERTIFY), "--compare", *(str(hashes / f"{x}.{name}.json")
                                                                       for x in ("before", "after"))]  # fmt: skip
            if subprocess.run(compare, cwd=ROOT).returncode != 0:
                changed.append(name)
        if changed:
            print(f"error: the defaults' behaviour changed in grid {', '.join(changed)}: dvc.lock left as it was; "
                  "retrain instead", file=sys.stderr)  # fmt: skip
            sys.exit(1)
    return commit_lock_entries()


def commit_lock_entries(renew: Iterable[str] | None = None) -> list[str]:
    """Record the current dependency, params and output hashes in dvc.lock of ``renew`` (default: every
    locked train stage)."""
    from dvc.repo import Repo

    repo = Repo(str(ROOT))
    done = []
    with repo.lock:
        stages = repo.index.stages
        if renew is None:
            locked = YAML(typ="safe").load((ROOT / "dvc.lock").read_text())["stages"]
            renew = certified((s.addressing for s in stages), locked)
        renew = set(renew)
        for stage in stages:
            if stage.addressing not in renew:
                continue
            stage.save(allow_missing=True, run_cache=False)
            stage.commit(allow_missing=True)
            stage.dvcfile.dump_stages([stage], update_pipeline=False)
            done.append(stage.addressing)
    return done


CODE_DEPS = ("src/", "stages/")  # a downstream stage is certified only where its code alone changed
# With --params-too, also where its params and the params files the pipeline generates changed (a new param at
# its default): each tree then runs the stage with its own params.
PARAMS_FOLDERS = ("params.maddpg.yaml", "data/extra/params", "data/games/params", "data/teams/params",
                  "data/paper/params")  # fmt: skip


def code_only(changes: list, params_too: bool = False) -> bool:
    """Whether a stage's ``dvc status`` entries change nothing but its code dependencies (and, with
    ``params_too``, its params and generated params files)."""

    def certifiable(path: str, change: object) -> bool:
        return path.startswith(CODE_DEPS) or (params_too and (isinstance(change, dict) or path in PARAMS_FOLDERS))

    return bool(changes) and all(
        isinstance(c, dict) and set(c) == {"changed deps"}
        and all(certifiable(p, v) for p, v in c["changed deps"].items())
        for c in changes
    )  # fmt: skip


def _out_files(tree: Path, outs: list[str]) -> dict[str, Path]:
    files = {}
    for out in outs:
        path = tree / out
        for f in sorted(path.rglob("*")) if path.is_dir() else [path] if path.exists() else []:
            if f.is_file():
                files[str(f.relative_to(tree))] = f
    return files


def same_outputs(a: Path, b: Path, outs: list[str]) -> bool:
    """Whether trees ``a`` and ``b`` hold byte-identical files under ``outs``."""
    fa, fb = _out_files(a, outs), _out_files(b, outs)
    return fa.keys() == fb.keys() and all(filecmp.cmp(fa[k], fb[k], shallow=False) for k in fa)


def downstream_verdict(after_is_git: bool, after_is_before: bool | None) -> str:
    """A downstream stage's certification: ``identical`` (this tree's code rewrote git's outputs),
    ``cpu`` (git's outputs differ from this CPU's, but both trees' code write the same here), or
    ``changed`` (the code's behaviour changed, or could not be told apart from the CPU's)."""
    if after_is_git:
        return "identical"
    return "cpu" if after_is_before else "changed"


class _Trees:
    """This tree and a worktree of ``--before``, with git's outputs restored one stage at a time."""

    def __init__(self, worktree: Path) -> None:
        self.worktree, self.git = worktree, Lock()  # git's index lock: one git command at a time
        self.env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}

    def run(self, tree: Path, cmd: str | list[str]) -> None:
        env = {**self.env, "PYTHONPATH": str(tree / "src")}  # that tree's maddpgx
        for line in cmd if isinstance(cmd, list) else [cmd]:
            subprocess.run(line, shell=True, cwd=tree, env=env, check=True, stdout=subprocess.DEVNULL)

    def is_git(self, tree: Path, outs: list[str]) -> bool:
        with self.git:
            status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all", "--", *outs],
                                    cwd=tree, check=True, capture_output=True, text=True).stdout  # fmt: skip
        return status == ""

    def restore(self, tree: Path, outs: list[str]) -> None:
        with self.git:
            subprocess.run(["git", "restore", "--source=HEAD", "--worktree", "--", *outs], cwd=tree, check=True)
            subprocess.run(["git", "clean", "-fdq", "--", *outs], cwd=tree, check=True)

    def certify(self, stage: Stage) -> str:
        outs = [o.def_path for o in stage.outs]
        self.run(ROOT, stage.cmd)
        if self.is_git(ROOT, outs):
            return downstream_verdict(True, None)
        self.run(self.worktree, stage.cmd)
        verdict = downstream_verdict(False, same_outputs(ROOT, self.worktree, outs))
        self.restore(ROOT, outs)
        self.restore(self.worktree, outs)
        return verdict


def recertified_downstream(before: str, jobs: int = 2, params_too: bool = False) -> list[str]:
    """Certify every stale downstream stage (step 4 of the docstring) and record them; exit 1 if any
    changed."""
    import networkx as nx
    from dvc.repo import Repo

    repo = Repo(str(ROOT))
    status = repo.status()
    train = stage_prefixes()
    stale = {s for s in repo.index.stages if s.addressing in status and not s.addressing.startswith(train)}
    blocked = sorted(s.addressing for s in stale if not code_only(status[s.addressing], params_too))
    if blocked:
        sys.exit(f"error: {', '.join(blocked)}: more than code deps changed (outputs, data or params); restore or "
                 "`dvc repro` them first (--params-too: a new param at its default)")  # fmt: skip
    outs = [o.def_path for s in stale for o in s.outs]
    unchanged = subprocess.run(["git", "diff", "--quiet", before, "HEAD", "--", *outs], cwd=ROOT).returncode == 0
    if not unchanged:
        sys.exit(f"error: the downstream stages' committed outputs differ between {before} and HEAD: "
                 "--before must be the commit whose lock they were recorded at")  # fmt: skip
    # repo.index.graph's edges run from a stage to the stages it reads: generations of the reverse.
    order = list(nx.topological_generations(repo.index.graph.reverse().subgraph(stale)))
    verdicts: dict[str, str] = {}
    with tempfile.TemporaryDirectory() as tmp:
        worktree = Path(tmp) / "before"
        _add_worktree(worktree, before)
        try:
            trees = _Trees(worktree)
            for generation in order:
                with ThreadPoolExecutor(jobs) as pool:
                    for stage, verdict in zip(generation, pool.map(trees.certify, generation), strict=True):
                        verdicts[stage.addressing] = verdict
                        print(f"{stage.addressing}: {verdict}", flush=True)
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(worktree)], cwd=ROOT, check=True)
    # The certified stages are recorded even where others changed, so that `dvc repro` reruns the
    # changed ones and what reads them, not every stale stage (the greedy stages alone take ~30 min).
    done = commit_lock_entries(certified_downstream(verdicts))
    changed = sorted(a for a, v in verdicts.items() if v == "changed")
    if changed:
        print(f"error: {', '.join(changed)}: outputs changed with the code on this CPU; git's outputs restored, "
              "their lock entries left as they were: `dvc repro` them", file=sys.stderr)  # fmt: skip
        sys.exit(1)
    return done


def certified_downstream(verdicts: dict[str, str]) -> list[str]:
    """The stages whose lock entries may be renewed: all but those whose outputs changed."""
    return [stage for stage, verdict in verdicts.items() if verdict != "changed"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before", required=True, help="the commit whose code produced the locked grid")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seeds", nargs="+", default=[str(s) for s in range(8)])
    parser.add_argument("--jobs", type=int, default=2, help="short runs side by side (one per core)")
    parser.add_argument("--steps", nargs="+", choices=["train", "downstream"], default=["train", "downstream"],
                        help="the train stages (short runs), the others (their commands), or both")  # fmt: skip
    parser.add_argument("--params-too", action="store_true",
                        help="certify downstream stages whose params changed too (a new param at its default)")
    args = parser.parse_args()
    if "train" in args.steps:
        stages = recertified_stages(args.before, args.episodes, args.seeds, args.jobs)
        print(f"re-certified {len(stages)} train stages in dvc.lock: {', '.join(stages)}")
    if "downstream" in args.steps:
        stages = recertified_downstream(args.before, args.jobs, args.params_too)
        print(f"re-certified {len(stages)} downstream stages in dvc.lock: {', '.join(stages)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
