"""maddpgx.params_files: the YAML that the params stages write, and their folders' rewrites."""

from __future__ import annotations

import os

from maddpgx.config import read_yaml
from maddpgx.params_files import write_folder_of_yaml, write_if_changed, yaml_text


def test_yaml_text_keeps_the_key_order_and_block_style(tmp_path):
    raw = {"train": {"lr": 0.01, "seeds": [0, 1]}, "configs": {"zeta": {"a": 1}, "alpha": {"a": 2}}}
    text = yaml_text(raw)
    assert text.index("zeta") < text.index("alpha") and "{" not in text and "seeds:\n  - 0\n" in text
    (tmp_path / "p.yaml").write_text(text)
    assert read_yaml(tmp_path / "p.yaml") == raw


def test_unchanged_files_stay_untouched_and_stale_yaml_goes(tmp_path):
    write_folder_of_yaml(tmp_path, {"a.yaml": "a: 1\n", "b.yaml": "b: 1\n"})
    (tmp_path / "README.md").write_text("a note\n")
    os.utime(tmp_path / "a.yaml", (0, 0))  # so that a rewrite would show in the time
    write_folder_of_yaml(tmp_path, {"a.yaml": "a: 1\n", "c.yaml": "c: 2\n"})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["README.md", "a.yaml", "c.yaml"]
    assert (tmp_path / "a.yaml").stat().st_mtime == 0 and (tmp_path / "c.yaml").read_text() == "c: 2\n"
    write_if_changed(tmp_path / "a.yaml", "a: 2\n")
    assert (tmp_path / "a.yaml").read_text() == "a: 2\n" and (tmp_path / "a.yaml").stat().st_mtime > 0
