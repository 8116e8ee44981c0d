# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The OpenFOAM environment: which build and which allocator the commands run with."""

import filecmp

import pytest
from conftest import needs_openfoam

from hopperfoam import case, foam, run


def test_tcmalloc_is_preloaded_by_default_where_installed(monkeypatch):
    monkeypatch.delenv("HOPPERFOAM_ALLOCATOR", raising=False)
    monkeypatch.setattr(foam, "tcmalloc_installed", lambda: True)
    assert foam.allocator_name() == "tcmalloc"
    assert foam.TCMALLOC in foam.foam_env()["LD_PRELOAD"].split()
    assert f"export LD_PRELOAD={foam.TCMALLOC}" in foam.shell_exports()


def test_glibc_when_asked_or_when_tcmalloc_is_missing(monkeypatch):
    monkeypatch.delenv("LD_PRELOAD", raising=False)
    monkeypatch.setenv("HOPPERFOAM_ALLOCATOR", "glibc")
    assert foam.allocator_name() == "glibc"
    assert "LD_PRELOAD" not in foam.foam_env()
    monkeypatch.delenv("HOPPERFOAM_ALLOCATOR")
    monkeypatch.setattr(foam, "tcmalloc_installed", lambda: False)
    assert foam.allocator_name() == "glibc"
    assert "LD_PRELOAD" not in foam.shell_exports()


def test_a_user_preload_is_kept(monkeypatch):
    monkeypatch.delenv("HOPPERFOAM_ALLOCATOR", raising=False)
    monkeypatch.setattr(foam, "tcmalloc_installed", lambda: True)
    monkeypatch.setenv("LD_PRELOAD", "libmine.so")
    assert foam.foam_env()["LD_PRELOAD"].split() == [foam.TCMALLOC, "libmine.so"]


def test_unknown_or_missing_allocator_is_refused(monkeypatch):
    monkeypatch.setenv("HOPPERFOAM_ALLOCATOR", "jemalloc")
    with pytest.raises(foam.FoamError, match="HOPPERFOAM_ALLOCATOR='jemalloc'"):
        foam.allocator_name()
    monkeypatch.setenv("HOPPERFOAM_ALLOCATOR", "tcmalloc")
    monkeypatch.setattr(foam, "tcmalloc_installed", lambda: False)
    with pytest.raises(foam.FoamError, match="libtcmalloc-minimal4"):
        foam.allocator_name()


@needs_openfoam
def test_the_allocator_changes_the_cost_not_the_fields(tmp_path, smoke_scene, monkeypatch):
    """The same smoke run under glibc's malloc and under tcmalloc: every field of
    the last time bit for bit the same, and run.json says which ran."""
    scene = smoke_scene.with_overrides(run={"end_time_s": 0.02, "write_interval_s": 0.02,
                                            "stop_when_steady": False})
    last = {}
    for name in ("glibc", "tcmalloc"):
        monkeypatch.setenv("HOPPERFOAM_ALLOCATOR", name)
        path = tmp_path / name
        case.write(scene, path)
        record = run.run(path)
        assert record.allocator == name
        last[name] = path / "0.02"
    fields = sorted(p.name for p in last["glibc"].iterdir() if p.is_file())
    assert {"alpha.particles", "U.particles", "U.air", "p"} <= set(fields)
    match, mismatch, errors = filecmp.cmpfiles(last["glibc"], last["tcmalloc"], fields,
                                               shallow=False)
    assert not mismatch and not errors, f"fields differ: {mismatch + errors}"


def test_an_executable_off_path_is_named_where_it_is(tmp_path):
    # issue 28 item 6: a PATH without /usr/bin was reported as "openfoam not installed"
    from hopperfoam.foam import FoamError, require

    with pytest.raises(FoamError, match=r"'sh' is installed in /(usr/)?bin, which is not on PATH"):
        require("sh", {"PATH": str(tmp_path)})
    with pytest.raises(FoamError, match="not found on PATH"):
        require("no-such-program-anywhere", {"PATH": str(tmp_path)})


@needs_openfoam
def test_a_step_ends_with_the_process_that_started_it(tmp_path):
    # a mesh tool (gmshToFoam, checkMesh, writeCellCentres) outlived a driver killed
    # with SIGKILL: run_step's child now gets SIGTERM from the kernel (stop.preexec)
    import os
    import signal
    import subprocess
    import sys
    import time

    code = ("import sys; from hopperfoam import foam; "
            f"foam.run_step({str(tmp_path)!r}, ['sleep', '60'])")
    parent = subprocess.Popen([sys.executable, "-c", code])
    deadline = time.monotonic() + 30
    child = None
    while child is None and time.monotonic() < deadline:
        for p in os.listdir("/proc"):
            if p.isdigit():
                try:
                    stat = open(f"/proc/{p}/stat").read().split()
                except OSError:
                    continue
                if stat[1] == "(sleep)" and int(stat[3]) == parent.pid:
                    child = int(p)
        time.sleep(0.1)
    assert child is not None, "run_step did not start its child"
    os.kill(parent.pid, signal.SIGKILL)
    parent.wait()
    deadline = time.monotonic() + 10
    while os.path.exists(f"/proc/{child}") and time.monotonic() < deadline:
        try:
            if open(f"/proc/{child}/stat").read().split()[2] == "Z":
                break
        except OSError:
            break
        time.sleep(0.1)
    state = ""
    try:
        state = open(f"/proc/{child}/stat").read().split()[2]
    except OSError:
        pass
    assert state in ("", "Z"), f"the step's child {child} outlived its parent (state {state})"
