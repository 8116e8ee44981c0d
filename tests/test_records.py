# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Record files read with the file's name in the error, written strict."""

import json
import math

import pytest

from hopperfoam.records import CorruptRecord, read_json, read_toml, strict, write_json


@pytest.mark.parametrize("text", ['{"W_g_s": 1', "", "[1, 2]", "\xff\xfe"])
def test_a_damaged_json_record_is_named_with_the_fix(tmp_path, text):
    path = tmp_path / "results.json"
    path.write_bytes(text.encode("latin-1"))
    with pytest.raises(CorruptRecord, match=r"results.json: .*analyse it again"):
        read_json(path, "analyse it again")


def test_a_directory_where_a_record_belongs(tmp_path):
    (tmp_path / "run.json").mkdir()
    with pytest.raises(CorruptRecord, match="run.json: a directory"):
        read_json(tmp_path / "run.json")


def test_a_damaged_toml_is_named(tmp_path):
    path = tmp_path / "cal.toml"
    path.write_text("[granular\nFr0_Pa = ")
    with pytest.raises(CorruptRecord, match=r"--calibration .*cal.toml: not valid TOML"):
        read_toml(path, "--calibration")


def test_records_are_strict_json_without_nan(tmp_path):
    path = tmp_path / "verdict.json"
    write_json(path, {"time_s": math.nan, "nested": [1.0, math.inf, {"x": -math.inf}]})
    data = json.loads(path.read_text(), parse_constant=lambda c: pytest.fail(f"bare {c}"))
    assert data == {"time_s": None, "nested": [1.0, None, {"x": None}]}
    assert strict({"a": 1}) == {"a": 1}
    assert not list(tmp_path.glob("*.tmp"))  # written through a temporary file
