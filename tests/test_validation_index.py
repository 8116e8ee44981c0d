# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/index.py: every file in validation/ belongs to a study of the
manifest, and INDEX.md is the manifest's (issue 30)."""

import importlib.util
import sys

from hopperfoam import REPO

spec = importlib.util.spec_from_file_location("validation_index", REPO / "validation" / "index.py")
index = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = index  # (its dataclass looks its module up)
spec.loader.exec_module(index)


def test_every_result_is_in_the_manifest_and_the_index_is_current():
    studies = index.load()
    assert index.problems(studies, index.results()) == []
    assert index.INDEX.read_text() == index.render(studies), "run validation/index.py"
    current = [s for s in studies if s.status == "current"]
    assert any("W_alpha.csv" in s.files for s in current)


def test_an_unlisted_file_and_a_dead_glob_are_named(tmp_path):
    (tmp_path / "new_study.csv").write_text("x\n")
    (tmp_path / "a.md").write_text("x\n")
    (tmp_path / "driver.py").write_text("")  # code, not a result
    studies = [index.Study(["a.md", "gone.*"], "q", "superseded", "cmd")]
    found = index.problems(studies, index.results(tmp_path))
    assert "new_study.csv: in no study of manifest.toml" in found
    assert any(p.startswith("gone.*: matches no file") for p in found)
    assert "a.md: superseded, but by what (superseded_by) is not said" in found
    assert not any("driver.py" in p for p in found)
