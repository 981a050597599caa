"""Bad params end a stage with exit status 2 and one line naming the key, before anything is written."""

from __future__ import annotations

import copy
import sys
from pathlib import Path
from typing import Any

import pytest
import torch
import yaml

from .conftest import load_stage, run_stage, run_stage_process

ROOT = Path(__file__).resolve().parents[1]
BASE = yaml.safe_load((ROOT / "params.yaml").read_text())


def _set(path: str, value: Any):
    def edit(raw: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node = raw
        for p in parents:
            node = node[int(p)] if isinstance(node, list) else node[p]
        node[last] = value

    return edit


def _drop(path: str):
    def edit(raw: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node = raw
        for p in parents:
            node = node[p]
        del node[last]

    return edit


CASES = [
    # (id, edit, words the message must contain)
    ("negative episodes", _set("train.episodes", -5), ["train.episodes", "greater than 0", "-5"]),
    ("episodes as text", _set("train.episodes", "100"), ["train.episodes", "integer"]),
    ("gamma above 1", _set("train.gamma", 1.5), ["train.gamma", "less than or equal to 1"]),
    ("tau zero", _set("train.tau", 0), ["train.tau"]),
    ("negative lr", _set("train.lr", -0.01), ["train.lr"]),
    ("batch size zero", _set("train.batch_size", 0), ["train.batch_size"]),
    ("batch above buffer", _set("train.batch_size", 10**7), ["batch_size", "buffer_size"]),
    (
        "dropout_p 1",
        _set("configs.pred_dropout_actor.predator.dropout_p", 1.0),
        ["configs.pred_dropout_actor.predator.dropout_p"],
    ),
    ("max_cycles zero", _set("env.max_cycles", 0), ["env.max_cycles"]),
    ("fractional predators", _set("env.num_predators", 1.5), ["env.num_predators"]),
    ("no prey", _set("env.num_prey", 0), ["env.num_prey"]),
    ("empty seeds", _set("train.seeds", []), ["train.seeds", "empty"]),
    ("repeated seeds", _set("train.seeds", [1, 1]), ["train.seeds", "distinct"]),
    ("unknown algo", _set("configs.pred.predator.algo", "maddpgz"), ["configs.pred.predator.algo", "'maddpgx'"]),
    ("unknown dropout", _set("configs.pred.predator.dropout", "actr"), ["configs.pred.predator.dropout", "'actor'"]),
    (
        "unknown approximator update",
        _set("configs.pred.predator.approximator", {"update": "offline"}),
        ["approximator.update", "'online'"],
    ),
    ("unknown track", _set("configs.pred.predator.approximator", {"track": "friends"}), ["approximator.track"]),
    ("missing section", _drop("env"), ["env is missing"]),
    ("typo in a key", _set("train.learning_rate", 0.1), ["train.learning_rate", "not a known key", "lr"]),
    ("typo in a section", _set("trian", {}), ["trian", "not a known key"]),
    ("bool as text", _set("env.shaped_reward", "yes"), ["env.shaped_reward"]),
    ("unknown device", _set("train.device", "tpu"), ["train.device", "'cuda'"]),
    ("table names no config", _set("report.tables.0.columns", ["pred", "prde"]), ["report.tables[0]", "'prde'"]),
    ("no configs", _set("configs", {}), ["configs", "empty"]),
    ("unknown reward form", _set("env.reward", "papr"), ["env.reward", "'paper'"]),
    ("unknown explore rule", _set("train.explore", "softmax"), ["train.explore", "'softmax_noise'"]),
    ("grad_clip zero", _set("train.grad_clip", 0), ["train.grad_clip"]),
    ("boundary as text", _set("env.prey_boundary_penalty", "no"), ["env.prey_boundary_penalty"]),
]


@pytest.mark.parametrize(("edit", "words"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_params(tmp_path, monkeypatch, capsys, edit, words):
    raw = copy.deepcopy(BASE)
    edit(raw)
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["train.py", "--config", "pred"])
    assert load_stage("train").main() == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("error: params.yaml: "), err
    for w in words:
        assert w in err, err
    assert not (tmp_path / "data").exists()


def test_yaml_syntax_error_names_file_and_line(tmp_path):
    (tmp_path / "params.yaml").write_text("env:\n  num_prey: 1\ntrain: {episodes: [1, 2}\n")
    # A real process: the interpreter's own exit status and stderr, as DVC sees them.
    proc = run_stage_process("train", tmp_path, "--config", "pred", timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith("error: params.yaml: line 3") and "YAML syntax error" in proc.stderr
    assert not (tmp_path / "data").exists()


@pytest.mark.parametrize("stage", ["counts", "tables", "claims", "plots", "report"])
def test_every_stage_validates_params_first(tmp_path, stage):
    raw = copy.deepcopy(BASE)
    raw["train"]["gamma"] = 2
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(raw))
    proc = run_stage(stage, tmp_path)
    assert proc.returncode == 2 and "train.gamma" in proc.stderr and "Traceback" not in proc.stderr
    assert list(tmp_path.iterdir()) == [tmp_path / "params.yaml"]


def test_a_params_file_that_is_not_text_is_one_line(tmp_path, monkeypatch, capsys):
    """`--params` pointed at a policies file (torch's zip) or an episodes file (Parquet)."""
    torch.save({"seeds": [0]}, tmp_path / "normal.pt")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["train.py", "--params", "normal.pt", "--config", "pred"])
    assert load_stage("train").main() == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error: normal.pt: not a YAML text file (not UTF-8 at byte ") and "\n" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["normal.pt"]
