# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""hopperfoam.folder: the one reader of a case folder (issue 30)."""

import json

import pytest

from hopperfoam import folder
from hopperfoam.records import CorruptRecord
from hopperfoam.scene import Scene


def test_a_case_folder_read_back(tmp_path):
    scene = Scene().with_overrides(geometry={"alpha_deg": 30.0})
    (tmp_path / "scene.json").write_text(json.dumps(scene.to_dict()))
    for t in ("0.10", "0", "1e-1x", "0.05", "2"):
        (tmp_path / t).mkdir()
    (tmp_path / "0.orig").mkdir()
    assert folder.read_scene(tmp_path) == scene
    assert [d.name for d in folder.time_dirs(tmp_path)] == ["0", "0.05", "0.10", "2"]
    assert not folder.has_mesh(tmp_path)
    assert folder.read_verdict(tmp_path) is None
    (tmp_path / "run.json").write_text(json.dumps({"status": "endTime"}))
    with pytest.raises(CorruptRecord, match="no reason, solver, wall_time_s, sim_time_s, "
                                            "time_steps: not a run record"):
        folder.read_run(tmp_path)
    record = dict.fromkeys(folder.RUN_KEYS, 0) | {"status": "steady"}
    (tmp_path / "run.json").write_text(json.dumps(record))
    assert folder.read_run(tmp_path)["status"] == "steady"


def test_a_folder_that_is_no_case_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="is not a hopperfoam case"):
        folder.read_scene(tmp_path)
    (tmp_path / "scene.json").write_text(json.dumps({"geometry": {}}))
    with pytest.raises(CorruptRecord, match="no material, granular, numerics, run table"):
        folder.read_scene(tmp_path)


def test_folder_depends_on_no_module_that_reads_or_runs():
    import ast

    tree = ast.parse(open(folder.__file__).read())
    used = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level}
    assert used <= {"layout", "records", "scene"}, used
