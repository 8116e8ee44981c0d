# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Failures told apart from the end of the solver's log."""

from pathlib import Path

import pytest

from hopperfoam.faults import classify

IO_ERROR = """Time = 1.10048

--> FOAM FATAL IO ERROR:
Expected a ')' while reading List, found on line 3762 the word 'x'

file: {case}/1.1/alpha.particles.internalField at line 3762.

    From function Foam::Istream& Foam::UList<T>::readList(Foam::Istream&)
    in file lnInclude/UListIO.C at line 100.

FOAM exiting
"""


def test_a_truncated_field_in_a_time_directory_is_corrupt_input(tmp_path):
    (tmp_path / "1.1").mkdir()
    (tmp_path / "1.1" / "alpha.particles").write_text("truncated")
    f = classify(IO_ERROR.format(case=tmp_path), "twoPhaseEulerFoam exited with 1", tmp_path)
    assert f.kind == "corrupt" and f.retry
    assert f.file == (tmp_path / "1.1" / "alpha.particles").resolve()
    assert "1.1/alpha.particles cannot be read" in f.reason


def test_an_io_error_outside_the_time_directories_is_not_a_corrupt_time(tmp_path):
    text = IO_ERROR.format(case=tmp_path).replace("/1.1/alpha.particles", "/system/fvSolution")
    assert classify(text, "exited with 1", tmp_path).kind == "numerical"


@pytest.mark.parametrize("line, kind", [
    ("[2] Write error: No space left on device", "no_space"),
    ("There are not enough slots available in the system to satisfy the 3", "launch"),
    ("twoPhaseEulerFoam: error while loading shared libraries: libfoo.so", "launch"),
    ("sigFpe : Enabling floating point exception trapping", "numerical"),
])
def test_other_faults_by_their_words(tmp_path, line, kind):
    f = classify(f"Time = 0.1\n{line}\n", "exited with 1", tmp_path)
    assert f.kind == kind
    assert f.retry == (kind == "numerical")
    if kind == "launch":
        assert line.strip()[:40] in f.reason  # MPI's own line, not cut away


# --- fault injection on real runs (OpenFOAM) ---------------------------------

import re  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402

from conftest import needs_openfoam  # noqa: E402


def _wait_for(predicate, timeout_s: float, what: str):
    t0 = time.monotonic()
    while not predicate():
        assert time.monotonic() - t0 < timeout_s, f"timed out waiting for {what}"
        time.sleep(0.2)


@needs_openfoam
def test_run_control_edits_seconds_apart_are_all_read_by_the_solver(tmp_path, smoke_scene):
    """The Courant limits lowered and restored within a few seconds, then the
    steady stop: the solver re-reads controlDict each time (OpenFOAM's 10 s
    fileModificationSkew hid the second edit) and the Courant number follows."""
    from hopperfoam import case, foam, run

    scene = smoke_scene.with_overrides(run={"end_time_s": 5.0, "stop_when_steady": False})
    path = tmp_path / "c"
    case.write(scene, path)
    run.prepare(path)
    env = foam.foam_env(path)
    log = path / "log.solver"
    with open(log, "w") as fh:
        proc = subprocess.Popen([foam.require("twoPhaseEulerFoam", env)], cwd=path, env=env,
                                stdout=fh, stderr=subprocess.STDOUT)
    def rereads():
        return log.read_text(errors="replace").count("Re-reading object controlDict")
    try:
        _wait_for(lambda: log.read_text(errors="replace").count("\nTime = ") > 30, 60, "steps")
        run.set_courant(path, 0.05, 0.05)
        _wait_for(lambda: rereads() >= 1, 30, "the first re-read")
        run.set_courant(path, scene.numerics.max_co, scene.numerics.max_alpha_co)  # at once
        _wait_for(lambda: rereads() >= 2, 30, "the second re-read, seconds after the first")
        mark = len(log.read_text(errors="replace"))
        _wait_for(lambda: log.read_text(errors="replace")[mark:].count("\nTime = ") > 30, 60,
                  "steps after the restore")
        run.set_stop_at(path, "writeNow")
        proc.wait(timeout=60)
    finally:
        proc.kill()
        proc.wait()
    assert proc.returncode == 0
    assert "Re-reading object turbulenceProperties" not in log.read_text()  # only controlDict
    cos = [float(x) for x in re.findall(r"Courant Number mean: \S+ max: (\S+)",
                                                      log.read_text()[mark:])]
    # above the calm limit of 0.05 again (the flow may still be too slow for 0.3:
    # maxDeltaT caps the step first)
    assert max(cos[-10:]) > 0.06, "the restored Courant limit was not applied"


@needs_openfoam
def test_a_damaged_latest_field_is_set_aside_and_the_run_resumes_before_it(tmp_path,
                                                                           smoke_scene):
    from hopperfoam import case, run

    scene = smoke_scene.with_overrides(run={"end_time_s": 0.2, "write_interval_s": 0.1,
                                            "stop_when_steady": False})
    path = tmp_path / "c"
    case.write(scene, path)
    run.run(path)
    (path / "run.json").unlink()  # as if killed at t = 0.2 s, before its record
    field = path / "0.2" / "alpha.particles"  # damaged inside, its closing line intact
    text = field.read_text()
    field.write_text(text.replace("internalField   nonuniform List<scalar>",
                                  "internalField   nonuniform List<scalar> garbage", 1))
    run._edit_entries(path / "constant" / "sceneDict",
                      [("endTime", re.compile(r"^endTime(\s+)[^;]+;", re.M),
                        lambda m: f"endTime{m.group(1)}0.3;")])
    record = run.resume(path)
    assert record.status == "endTime" and record.fault == ""
    assert record.retries[-1]["fault"] == "corrupt"
    assert record.retries[-1]["restart_s"] == pytest.approx(0.1)
    assert record.retries[-1]["crash_s"] == pytest.approx(0.2)  # where it failed to read
    assert (path / "corrupt" / "0.2" / "alpha.particles").exists()
    assert (path / "0.3" / "alpha.particles").exists()
    assert (path / "0.2").is_dir()  # written again by the resumed run


@needs_openfoam
def test_more_ranks_than_cores_stops_at_once_with_mpis_reason(tmp_path, smoke_scene):
    """MPI refuses --np above the cores: told as a launch fault, not retried as a crash."""
    import os

    from hopperfoam import case, run

    n = (os.cpu_count() or 1) + 1
    scene = smoke_scene.with_overrides(run={"end_time_s": 0.05, "write_interval_s": 0.05,
                                            "stop_when_steady": False, "n_procs": n})
    path = tmp_path / "c"
    case.write(scene, path)
    t0 = time.monotonic()
    with pytest.raises(run.RunError, match=r"could not be started: .*not enough slots.*at most") as err:
        run.run(path)
    assert len(str(err.value).splitlines()) == 1  # the cause, not a page of MPI's advice
    assert time.monotonic() - t0 < 60
    record = run.RunRecord(**run.read_json(path / "run.json"))
    assert record.fault == "launch" and record.retries == []


def _tmpfs(path, options: str):
    """A tmpfs mounted at ``path`` (root only; the test is skipped elsewhere)."""
    path.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(path)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here (needs root)")
    yield path
    subprocess.run(["umount", str(path)], capture_output=True)


@pytest.fixture
def tiny_disk(tmp_path):
    """A 3 MB disk: a case on it fills it within a few writes."""
    yield from _tmpfs(tmp_path / "tiny", "size=3m")


@needs_openfoam
def test_a_full_disk_stops_the_run_with_that_cause_and_no_retry(tiny_disk, smoke_scene):
    """The solver dies writing (SIGSEGV, no word in its log) when the disk fills:
    told as no space, not retried as a crash or a corrupt time."""
    from hopperfoam import case, run

    scene = smoke_scene.with_overrides(run={"end_time_s": 1.0, "write_interval_s": 0.01,
                                            "stop_when_steady": False})
    path = tiny_disk / "c"
    case.write(scene, path)
    with pytest.raises(run.RunError, match="no space left on the device") as err:
        run.run(path)
    assert len(str(err.value).splitlines()) == 1 and "restarting" not in str(err.value)
    assert not list(path.glob("log.*.attempt*"))  # no retry


@pytest.fixture
def read_only_dir(tmp_path):
    yield from _tmpfs(tmp_path / "ro", "ro,size=1m")


def test_a_read_only_output_folder_is_one_line(read_only_dir, capsys):
    from hopperfoam.cli import main

    assert main(["case", "--level", "smoke", "--calibration", "none",
                 "--out", str(read_only_dir / "c")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Read-only file system" in err, err
    assert str(read_only_dir / "c") in err


@pytest.mark.parametrize("sig, kind", [("SIGKILL", "killed"), ("SIGTERM", "killed"),
                                       ("SIGFPE", "numerical"), ("SIGSEGV", "numerical")])
def test_a_solver_killed_from_outside_is_no_numerical_fault(tmp_path, sig, kind):
    # issue 42 item 12: an outside SIGKILL was 'numerical' (and retried) with no hint
    fault = classify("Time = 0.1\n", f"twoPhaseEulerFoam killed by {sig}", tmp_path)
    assert fault.kind == kind and fault.retry == (kind == "numerical")
    if kind == "killed":
        assert f"`hopperfoam run --resume {tmp_path}` continues" in fault.reason


@needs_openfoam
def test_an_outside_sigkill_of_the_solver_stops_the_run_with_the_resume_hint(tmp_path,
                                                                            smoke_scene):
    import json
    import os
    import signal
    import threading
    import time

    from hopperfoam import case, run

    scene = smoke_scene.with_overrides(run={"end_time_s": 0.3, "write_interval_s": 0.05,
                                            "stop_when_steady": False, "steady_min_window_s": 0.1})
    path = tmp_path / "c"
    case.write(scene, path)

    def kill_the_solver():
        deadline = time.monotonic() + 240
        while not (path / "0.1").exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        pid = next(int(p.name) for p in Path("/proc").iterdir() if p.name.isdigit()
                   and _cmdline(p).startswith("twoPhaseEulerFoam")
                   and str(path) in os.readlink(p / "cwd"))
        os.kill(pid, signal.SIGKILL)

    killer = threading.Thread(target=kill_the_solver)
    killer.start()
    with pytest.raises(run.RunError, match="killed by SIGKILL, from outside .*--resume"):
        run.run(path)
    killer.join()
    record = json.loads((path / "run.json").read_text())
    assert record["status"] == "failed" and record["fault"] == "killed" and not record["retries"]


def _cmdline(proc) -> str:
    try:
        return (proc / "cmdline").read_bytes().split(b"\0")[0].decode().rsplit("/", 1)[-1]
    except OSError:
        return ""
