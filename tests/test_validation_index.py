# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""validation/index.py: every file in validation/ belongs to a study of the
manifest, INDEX.md is the manifest's, results live in the folder of their
question (the superseded in archive/), and every relative link resolves (issue 30)."""

import importlib.util
import sys

from hopperfoam.layout import REPO

spec = importlib.util.spec_from_file_location("validation_index", REPO / "validation" / "index.py")
index = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = index  # (its dataclass looks its module up)
spec.loader.exec_module(index)


def test_every_result_is_in_the_manifest_and_the_index_is_current():
    studies = index.load()
    assert index.problems(studies, index.results()) == []
    assert index.INDEX.read_text() == index.render(studies), "run validation/index.py"
    current = [s for s in studies if s.status == "current"]
    assert any("prediction/W_alpha.csv" in s.files for s in current)


def test_results_live_in_question_folders_and_history_in_the_archive():
    assert not [n for n in index.results() if "/" not in n], "a result at validation/'s top"
    for s in index.load():
        assert (s.folder == "archive") == (s.status == "superseded"), s.files[0]
        if s.status == "superseded":
            assert s.commit, f"{s.files[0]}: the commit it describes"


def test_every_relative_link_a_newcomer_follows_resolves():
    assert index.broken_links(index.documents()) == []


def test_a_dead_link_and_a_missing_section_are_named(tmp_path, monkeypatch):
    monkeypatch.setattr(index, "REPO", tmp_path)
    (tmp_path / "a.md").write_text("# Top\n[x](gone.md) [y](a.md#top) [z](a.md#nowhere)\n")
    found = index.broken_links([tmp_path / "a.md"])
    assert found == ["a.md: link to gone.md: no such file",
                     "a.md: link to a.md#nowhere: no such section"]


def test_an_unlisted_file_and_a_dead_glob_are_named(tmp_path):
    (tmp_path / "model").mkdir()
    (tmp_path / "model" / "new_study.csv").write_text("x\n")
    (tmp_path / "model" / "a.md").write_text("x\n")
    (tmp_path / "model" / "README.md").write_text("x\n")  # prose, not a result
    (tmp_path / "driver.py").write_text("")  # code, not a result
    studies = [index.Study(["model/a.md", "model/gone.*"], "q", "superseded", "cmd")]
    found = index.problems(studies, index.results(tmp_path))
    assert "model/new_study.csv: in no study of manifest.toml" in found
    assert any(p.startswith("model/gone.*: matches no file") for p in found)
    assert "model/a.md: superseded, but by what (superseded_by) is not said" in found
    assert "model/a.md: superseded, but the commit it describes is not said" in found
    assert "model/a.md: a superseded study outside archive/" in found
    assert not any("driver.py" in p or "README" in p for p in found)
