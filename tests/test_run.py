# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Smoke run of the real solver: flat silo, smoke mesh, short physical time."""

import json
import math
import re

import pytest
from conftest import needs_openfoam

from hopperfoam import folder, run
from hopperfoam.run import RunError, set_stop_at

pytestmark = [needs_openfoam, pytest.mark.solver]


def test_run_reaches_end_time(smoke_run):
    path, record, _ = smoke_run
    assert record.status == "endTime"
    assert record.build == "native"
    assert record.sim_time_s == pytest.approx(0.3, abs=1e-6)
    assert record.time_steps > 50
    assert (path / "0.3").is_dir()


def test_flow_rate_finite_and_positive(smoke_run):
    _, _, res = smoke_run
    assert math.isfinite(res["W_kg_s"]) and res["W_kg_s"] > 0
    assert math.isfinite(res["W_err_kg_s"]) and res["W_err_kg_s"] >= 0
    # a silo with R = 10 mm discharges O(100 g/s), not mg/s or kg/s
    assert 0.03 < res["W_kg_s"] < 0.6


def test_solid_fraction_bounded(smoke_run):
    _, _, res = smoke_run
    assert res["alpha_min"] >= -1e-9
    assert res["alpha_max"] <= res["phi_max"] + 1e-9


def test_mass_balance(smoke_run):
    _, _, res = smoke_run
    assert abs(res["mass_balance_error"]) < 1e-3
    assert res["mass_discharged_kg"] > 0
    # the meshed fill matches the analytic fill mass (setFields by cell centres)
    assert abs(res["fill_mass_vs_analytic"]) < 0.02


def test_results_and_plots_written(smoke_run):
    path, _, res = smoke_run
    data = json.loads((path / "results.json").read_text())
    for key in ("W_kg_s", "W_err_kg_s", "steady_window_s", "mass_balance_error", "cells",
                "time_steps", "wall_time_s"):
        assert key in data
    assert (path / "W_t.csv").read_text().startswith("t_s,W_kg_s,discharged_kg")
    assert (path / "W_t.png").stat().st_size > 10_000
    assert (path / f"{path.name}.foam").exists()  # ParaView opens the case as it is


def test_outlet_analysis_of_the_smoke_run(smoke_run):
    """The issue-5 keys exist, are finite and physical; their CSVs and figures exist."""
    path, _, res = smoke_run
    assert "profiles_error" not in res, res.get("profiles_error")
    assert res["profile_intervals"] >= 1
    for key in ("a", "b", "phi_c", "v_c_m_s", "gamma_integral", "gamma_vc", "W_eq7_kg_s",
                "W_eq7_over_measured", "W_sampled_over_measured", "v_r_slope_1_s"):
        assert math.isfinite(res[key]), key
    assert 0.0 < res["phi_c"] < res["phi_max"]
    assert 0.05 < res["v_c_m_s"] < 3.0  # sqrt(2 g R) = 0.44 m/s
    assert 0.0 < res["gamma_vc"] < 5.0
    assert -0.5 < res["a"] < 2.0 and -0.5 < res["b"] < 2.0
    assert res["v_r_slope_1_s"] < 0  # the material converges on the axis
    # Eq. 7 with the fitted profiles closes on the measured W to the sampling error
    assert 0.7 < res["W_sampled_over_measured"] < 1.3
    assert res["flow_regime"] in ("mass flow", "funnel flow")
    for name in ("outlet_profile.csv", "centreline.csv", "bed_profiles.csv",
                 "outlet_profiles.png", "centreline.png", "flow_map.png"):
        assert (path / name).stat().st_size > 100, name


def test_vtk_of_the_last_time(smoke_run):
    from hopperfoam.cli import main

    path, _, _ = smoke_run
    assert main(["vtk", str(path)]) == 0
    assert list((path / "VTK").glob("*.vt*")), "foamToVTK wrote nothing"


def test_second_run_refused(smoke_run):
    path, _, _ = smoke_run
    with pytest.raises(RunError, match="already been run"):
        run.prepare(path)


def test_stop_at_edit_keeps_the_include(tmp_path, smoke_run):
    path, _, _ = smoke_run
    (tmp_path / "system").mkdir()
    dict_path = tmp_path / "system" / "controlDict"
    dict_path.write_text((path / "system" / "controlDict").read_text())
    set_stop_at(tmp_path, "writeNow")
    text = dict_path.read_text()
    assert "stopAt          writeNow;" in text
    assert '#include "$FOAM_CASE/constant/sceneDict"' in text


def test_steep_cone_smoke_run(tmp_path, smoke_scene):
    """A true 30 deg cone (sloped faces: needs the corrected build) runs and
    conserves mass."""
    from hopperfoam import case, results

    scene = smoke_scene.with_overrides(
        geometry={"alpha_deg": 30}, numerics={"mesher": "quads"},
        run={"end_time_s": 0.2, "write_interval_s": 0.1, "stop_when_steady": False,
             "steady_min_window_s": 0.1})
    path = tmp_path / "cone30"
    case.write(scene, path)
    record = run.run(path)
    res = results.analyze(path)
    assert record.status == "endTime" and record.build == "native"
    assert math.isfinite(res["W_kg_s"]) and 0.03 < res["W_kg_s"] < 0.6
    assert -1e-9 <= res["alpha_min"] and res["alpha_max"] <= res["phi_max"] + 1e-9
    assert abs(res["mass_balance_error"]) < 1e-3


def test_parallel_smoke_run(tmp_path, smoke_scene):
    """Two cores: decomposePar, mpirun, the same function objects, the last
    time reconstructed."""
    from hopperfoam import case, results

    scene = smoke_scene.with_overrides(
        run={"end_time_s": 0.1, "write_interval_s": 0.05, "stop_when_steady": False,
             "steady_min_window_s": 0.05, "n_procs": 2})
    path = tmp_path / "par"
    case.write(scene, path)
    run.run(path)
    res = results.analyze(path)
    assert (path / "processor1").is_dir() and (path / "0.1" / "U.particles").exists()
    assert "nProcs : 2" in (path / "log.twoPhaseEulerFoam").read_text()
    assert math.isfinite(res["W_kg_s"]) and res["W_kg_s"] > 0
    assert abs(res["mass_balance_error"]) < 1e-3
    assert res["alpha_max"] <= res["phi_max"] + 1e-9


TRAILER = "\n// ************************************************************************* //\n"


def _time_dir(root, name, files):
    d = root / name
    d.mkdir(parents=True)
    for f in files:
        (d / f).write_text("x" + TRAILER)
    return d


def test_a_field_cut_short_makes_its_time_incomplete(tmp_path):
    """All files there, one without OpenFOAM's closing line (killed while writing)."""
    fields = ["U.particles", "alpha.particles"]
    _time_dir(tmp_path, "0", fields)
    _time_dir(tmp_path, "0.1", fields)
    _time_dir(tmp_path, "0.2", fields)
    (tmp_path / "0.2" / "U.particles").write_text(
        "FoamFile { }\ninternalField nonuniform List<vector> 1000\n(\n(0 0")
    assert run.latest_complete_time(tmp_path).name == "0.1"
    assert (tmp_path / "corrupt" / "0.2" / "U.particles").exists()  # set aside, not lost


def test_latest_complete_time_skips_and_removes_a_cut_short_directory(tmp_path):
    fields = ["U.particles", "alpha.particles", "p"]
    _time_dir(tmp_path, "0", fields[:2])
    _time_dir(tmp_path, "0.1", fields)
    _time_dir(tmp_path, "0.2", fields)
    _time_dir(tmp_path, "0.3", fields[:1])  # a crash while writing
    assert run.latest_complete_time(tmp_path).name == "0.2"
    assert not (tmp_path / "0.3").exists() and (tmp_path / "corrupt" / "0.3").is_dir()
    empty = tmp_path / "fresh"
    _time_dir(empty, "0", fields)
    assert run.latest_complete_time(empty) is None


def test_latest_complete_time_of_a_decomposed_case(tmp_path):
    fields = ["U.particles", "alpha.particles"]
    for proc in ("processor0", "processor1"):
        _time_dir(tmp_path / proc, "0", fields)
        _time_dir(tmp_path / proc, "0.5", fields)
    _time_dir(tmp_path / "processor0", "0.6", fields[:1])
    _time_dir(tmp_path / "processor1", "0.6", fields)
    assert run.latest_complete_time(tmp_path, parallel=True).name == "0.5"
    assert not (tmp_path / "processor1" / "0.6").exists()


def test_set_courant_edits_the_control_dict_not_the_scene_dict(tmp_path, smoke_scene):
    from hopperfoam.case import scene_dict_text
    from hopperfoam.layout import CASE_TEMPLATE

    (tmp_path / "constant").mkdir()
    (tmp_path / "system").mkdir()
    scene_dict = tmp_path / "constant" / "sceneDict"
    scene_dict.write_text(scene_dict_text(smoke_scene))
    before = scene_dict.read_text()
    ctrl = tmp_path / "system" / "controlDict"
    ctrl.write_text((CASE_TEMPLATE / "system" / "controlDict").read_text())
    run.set_courant(tmp_path, 0.15, 0.125)
    text = ctrl.read_text()
    assert re.search(r"^maxCo\s+0.15;", text, re.M)
    assert re.search(r"^maxAlphaCo\s+0.125;", text, re.M)
    assert "functions" in text  # the rest survives
    assert scene_dict.read_text() == before  # the scene's own values stay


def test_a_killed_run_resumes_from_its_last_complete_time(tmp_path, smoke_scene):
    """Kill `hopperfoam run` and its solver mid-way (SIGKILL: no clean-up), then
    `run --resume`: the run ends at endTime and the analysis spans the whole history."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    import numpy as np

    from hopperfoam import case, results

    scene = smoke_scene.with_overrides(run={"end_time_s": 0.3, "write_interval_s": 0.05,
                                            "stop_when_steady": False, "steady_min_window_s": 0.1})
    path = tmp_path / "killed"
    case.write(scene, path)
    exe = str(Path(sys.executable).with_name("hopperfoam"))
    proc = subprocess.Popen([exe, "run", str(path)], start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 240
    while not (path / "0.15" / "U.particles").exists():
        assert proc.poll() is None and time.monotonic() < deadline, "the run did not get going"
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = max(float(d.name) for d in folder.time_dirs(path))
    assert killed_at < 0.3
    from hopperfoam.layout import SOLVER_LOG
    from hopperfoam.series import log_summary
    killed = log_summary((path / SOLVER_LOG).read_text())
    assert killed.execution_time_s > 0  # (ClockTime is whole seconds: it may still read 0)

    record = run.resume(path)
    assert record.status == "endTime"
    resumed = log_summary((path / SOLVER_LOG).read_text())
    # the killed part's cost is not lost: it comes from its log
    assert record.cpu_time_s == pytest.approx(killed.execution_time_s + resumed.execution_time_s)
    assert record.wall_time_s >= killed.clock_time_s
    with pytest.raises(RunError, match="has finished .*nothing to resume"):
        run.resume(path)  # a finished run is not run again (it kept sim_time_s = 0.3)
    assert run.RunRecord(**json.loads((path / "run.json").read_text())).sim_time_s == \
        pytest.approx(0.3, abs=1e-6)
    assert record.sim_time_s == pytest.approx(0.3, abs=1e-6)
    assert 0.15 <= record.resumed_from_s[0] <= killed_at
    assert list(path.glob("log.twoPhaseEulerFoam.resumed1"))
    res = results.analyze(path)
    # 0.3 s of start-up: no crash, no divergence; its W window need not be steady
    assert res["verdict"] in ("stable", "not steady")
    t = np.loadtxt(path / "W_t.csv", delimiter=",", skiprows=1)[:, 0]
    assert t[0] < 1e-3 and t[-1] == pytest.approx(0.3, abs=1e-6)
    assert np.all(np.diff(t) > 0)  # one history, no overlap at the restart
    assert abs(res["mass_balance_error"]) < 1e-3


def test_discard_output_from_a_restart_time(tmp_path):
    for fo in ("solidsOutlet", "alphaRange"):
        for start in ("0", "0.5", "1.2"):
            d = tmp_path / "postProcessing" / fo / start
            d.mkdir(parents=True)
            (d / "x.dat").write_text("1")
    run.discard_output_from(tmp_path, 0.5, "attempt1")
    kept = sorted(p.name for p in (tmp_path / "postProcessing" / "solidsOutlet").iterdir())
    assert kept == ["0"]
    moved = tmp_path / "postProcessing.discarded" / "attempt1" / "alphaRange"
    assert sorted(p.name for p in moved.iterdir()) == ["0.5", "1.2"]


def test_a_deliberately_unstable_run_is_stopped_with_a_verdict(tmp_path, smoke_scene, monkeypatch):
    """Courant limits of 20 from a 1 ms first step, and floating-point traps off
    (the worst case: NaN would spread silently): the run must end within seconds
    with a verdict that names the field and the time, never as a result."""
    import time

    from hopperfoam import case
    from hopperfoam.monitor import VERDICT_JSON

    monkeypatch.setenv("FOAM_SIGFPE", "false")
    scene = smoke_scene.with_overrides(
        numerics={"max_co": 20.0, "max_alpha_co": 20.0, "initial_dt_s": 1e-3},
        run={"end_time_s": 0.3, "crash_retries": 0})
    path = tmp_path / "unstable"
    case.write(scene, path)
    t0 = time.monotonic()
    with pytest.raises(RunError) as err:
        run.run(path)
    assert time.monotonic() - t0 < 60
    v = json.loads((path / VERDICT_JSON).read_text(),  # strict JSON: no bare NaN
                   parse_constant=lambda c: pytest.fail(f"verdict.json holds a bare {c}"))
    # the message and verdict.json give the same time (the solver ran on a little)
    assert f"at t = {v['time_s']:g} s" in str(err.value).splitlines()[0]
    assert v["verdict"] in ("diverged", "crashed")
    assert v["field_name"] == "alpha.particles" and "left [" in v["reason"]
    assert v["time_s"] <= 0.01
    assert not (path / "results.json").exists()


def test_a_developed_start_maps_a_finished_case_and_refuses_what_cannot_be_mapped(
        tmp_path, smoke_run, smoke_scene):
    """run.start_from: the fields of a finished case of the same geometry replace
    the homogeneous fill at t = 0; another geometry, or a case never run, is refused
    with the parameter named."""
    from hopperfoam import case
    from hopperfoam.folder import time_dirs
    from hopperfoam.series import read_field

    source, _, results = smoke_run
    window_start = results["steady_window_s"][0]
    first = next(d.name for d in time_dirs(source) if float(d.name) >= max(window_start, 1e-9))
    scene = smoke_scene.with_overrides(run={"start_from": str(source)})
    path = tmp_path / "developed"
    case.write(scene, path)
    run.prepare(path)
    mapped = read_field(path, "0", "alpha.particles")
    assert mapped == pytest.approx(read_field(source, first, "alpha.particles"), abs=1e-9)
    assert (mapped < 0.5 * scene.granular.phi_0).any()  # the jet below the orifice: not the fill
    other = smoke_scene.with_overrides(geometry={"alpha_deg": 60.0},
                                       run={"start_from": str(source)})
    with pytest.raises(RunError, match="run.start_from .*geometry differs"):
        run.developed_source(other)
    other_model = smoke_scene.with_overrides(granular={"wall_friction_angle_deg": 17.7},
                                             run={"start_from": str(source)})
    with pytest.raises(RunError, match=r"model differs .*granular.wall_friction_angle_deg.*fill"):
        run.developed_source(other_model)
    assert run.developed_source(other_model.with_overrides(
        run={"start_from_other_model": True}))[0] == source.resolve()
    refill = smoke_scene.with_overrides(granular={"phi_0": 0.58}, run={"start_from": str(source)})
    assert run.developed_source(refill)[0] == source.resolve()  # the fill is not mapped
    fresh = tmp_path / "never_run"
    case.write(smoke_scene, fresh)
    with pytest.raises(RunError, match="no time past 0"):
        run.developed_source(smoke_scene.with_overrides(run={"start_from": str(fresh)}))
    with pytest.raises(RunError, match="not a hopperfoam case"):
        run.developed_source(smoke_scene.with_overrides(run={"start_from": str(tmp_path)}))


def test_a_developed_start_maps_the_first_time_of_the_source_window(tmp_path):
    """Not the latest: a chain of developed starts would drain the silo run by run."""
    for t in ("0", "0.1", "0.2", "0.3", "0.35"):
        (tmp_path / t).mkdir()
    times = [tmp_path / t for t in ("0.1", "0.2", "0.3", "0.35")]
    assert run.developed_time(tmp_path, times) == "latestTime"  # no analysed window
    (tmp_path / "results.json").write_text('{"steady_window_s": [0.15, 0.35]}')
    assert run.developed_time(tmp_path, times) == "0.2"
    (tmp_path / "results.json").write_text('{"steady_window_s": [0.2, 0.35]}')
    assert run.developed_time(tmp_path, times) == "0.2"
    (tmp_path / "results.json").write_text('{"steady_window_s": null}')
    assert run.developed_time(tmp_path, times) == "latestTime"


def _finished_case(path, scene, steady=True):
    from hopperfoam.case import SCENE_JSON

    path.mkdir(parents=True)
    (path / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    (path / "results.json").write_text(json.dumps({"steady": steady}))
    return path


def test_a_replaced_finished_run_is_kept_as_the_developed_start(tmp_path, smoke_scene):
    old = _finished_case(tmp_path / "sweep" / "alpha90_smoke", smoke_scene)
    (tmp_path / "sweep" / "previous" / "alpha90_smoke").mkdir(parents=True)  # an older one
    new = run.keep_previous(old, smoke_scene.with_overrides(numerics={"max_co": 0.2}))
    kept = tmp_path / "sweep" / "previous" / "alpha90_smoke"
    assert not old.exists() and (kept / "results.json").exists()
    assert new.run.start_from == str(kept.resolve())
    assert new.run.min_window_s == new.run.steady_min_window_developed_s
    assert new.numerics.max_co == 0.2


@pytest.mark.parametrize("why", ["other geometry", "other model", "not steady", "no results"])
def test_a_run_that_cannot_start_the_new_one_is_not_kept(tmp_path, smoke_scene, why):
    old = _finished_case(tmp_path / "c", smoke_scene, steady=why != "not steady")
    if why == "no results":
        (old / "results.json").unlink()
    scene = {"other geometry": smoke_scene.with_overrides(geometry={"alpha_deg": 60.0}),
             "other model": smoke_scene.with_overrides(material={"e_n": 0.9})}.get(why, smoke_scene)
    assert run.keep_previous(old, scene) is scene
    assert old.exists() and not (tmp_path / "previous").exists()


def _model_smoke_run(tmp_path, smoke_scene, name: str, granular: dict):
    """0.1 s of the smoke case with model switches, run and analysed: it ends at
    its end time on the project's build and conserves mass.  Its folder."""
    from hopperfoam import case, results

    scene = smoke_scene.with_overrides(
        granular=granular,
        run={"end_time_s": 0.1, "write_interval_s": 0.05, "stop_when_steady": False,
             "steady_min_window_s": 0.05})
    path = tmp_path / name
    case.write(scene, path)
    record = run.run(path)
    res = results.analyze(path)
    assert record.status == "endTime" and record.build == "native"
    assert abs(res["mass_balance_error"]) < 1e-3
    return path


def test_transported_theta_smoke_run(tmp_path, smoke_scene):
    """Issue 27 (b): the granular temperature's transport equation with the
    Johnson-Jackson wall flux and the Srivastava-Sundaresan frictional strain rate
    runs, keeps Theta finite and non-negative, and conserves mass."""
    from hopperfoam import series

    path = _model_smoke_run(tmp_path, smoke_scene, "transport", {
        "theta_model": "transport", "theta_conduction": False,
        "wall_model": "JohnsonJacksonBalance", "frictional_strain_rate": "SrivastavaSundaresan"})
    log = (path / "log.twoPhaseEulerFoam").read_text()
    assert "Theta transported" in log and "Solving for Theta.particles" in log
    theta = series.read_field(path, "0.1", "Theta.particles")
    assert (theta >= 0).all() and theta.max() < 100 and theta.max() > 0


def test_nonlocal_fluidity_smoke_run(tmp_path, smoke_scene):
    """Issue 27 (a): the nonlocal fluidity runs in the hopper (wedge, walls, open
    outlet), writes a finite non-negative g and conserves mass."""
    from hopperfoam import series

    path = _model_smoke_run(tmp_path, smoke_scene, "fluidity", {"nonlocal_fluidity": True})
    assert "nonlocal fluidity with A = 0.48" in (path / "log.twoPhaseEulerFoam").read_text()
    g = series.read_field(path, "0.1", "fluidity.particles")
    assert (g >= 0).all() and g.max() > 0 and g.max() < 1e6


def test_clean_removes_every_output_of_the_run_and_says_so(tmp_path, smoke_run, capsys):
    # issue 28 item 5: clean kept verdict.json, the profile CSVs and PNGs and
    # flow_map.png of the deleted run, and printed nothing
    import shutil

    from hopperfoam.cli import main
    from hopperfoam.layout import KEPT_LOGS, RUN_OUTPUT_DIRS, RUN_OUTPUTS, VTK_DIR

    path = tmp_path / "copy"
    shutil.copytree(smoke_run[0], path)
    assert main(["vtk", str(path)]) == 0
    left = [f for f in RUN_OUTPUTS if (path / f).exists()]
    assert {"verdict.json", "results.json", "flow_map.png", "outlet_profile.csv"} <= set(left)
    assert (path / VTK_DIR).is_dir()
    capsys.readouterr()
    assert main(["clean", str(path)]) == 0
    said = capsys.readouterr().out
    assert f"cleaned {path}: 4 time directories, " in said
    assert "the mesh, 0.orig and the scene kept" in said
    assert [f for f in RUN_OUTPUTS if (path / f).exists()] == []
    assert [d for d in RUN_OUTPUT_DIRS if (path / d).exists()] == []
    assert folder.time_dirs(path) == []
    assert sorted(f.name for f in path.glob("log.*")) == sorted(KEPT_LOGS)
    assert (path / "constant" / "polyMesh" / "owner").exists() and (path / "0.orig").is_dir()
    assert main(["clean", str(path)]) == 0
    assert "nothing of a run to clean" in capsys.readouterr().out
    # and vtk of a case with no time past 0 is refused, not "wrote VTK" of the bare mesh
    assert main(["vtk", str(path)]) == 2
    assert "has no time past 0 to show" in capsys.readouterr().err
    assert not (path / VTK_DIR).exists()
    # a case whose mesh is missing (its writing cut short) is refused by run at once
    shutil.rmtree(path / "constant" / "polyMesh")
    assert main(["run", str(path)]) == 2
    assert "has no mesh (constant/polyMesh): its writing was cut short" in capsys.readouterr().err


def test_an_edited_scene_is_applied_before_the_run_and_refused_after(tmp_path, smoke_scene, capsys):
    # issue 28 item 2: alpha_deg edited 90 -> 30 gave a results.json of 30 deg with the
    # flat silo's W; an edited rho_p broke the mass balance
    import json as json_
    import shutil

    from hopperfoam import case
    from hopperfoam.cli import main

    scene = smoke_scene.with_overrides(run={"end_time_s": 0.02, "write_interval_s": 0.01,
                                            "stop_when_steady": False,
                                            "steady_min_window_s": 0.01})
    path = tmp_path / "edited"
    case.write(scene, path)
    flat_cells = json_.loads((path / "mesh.json").read_text())["cells"]
    data = json_.loads((path / "scene.json").read_text())
    data["geometry"]["alpha_deg"] = 30.0
    data["material"]["rho_p_kg_m3"] = 2000.0
    (path / "scene.json").write_text(json_.dumps(data))
    assert main(["run", str(path)]) == 0
    said = capsys.readouterr().out
    assert "scene.json edited (geometry.alpha_deg: 90.0 -> 30.0; material.rho_p_kg_m3: " \
        "2500.0 -> 2000.0): applying it (mesh and constant/sceneDict written again)" in said
    assert json_.loads((path / "mesh.json").read_text())["cells"] != flat_cells
    assert re.search(r"^rho_p\s+2000;", (path / "constant" / "sceneDict").read_text(), re.M)
    from hopperfoam import results

    res = results.analyze(path)
    assert res["alpha_deg"] == 30.0
    assert abs(res["mass_balance_error"]) < 1e-3  # the edited density is the run's
    # after the run: an edit is refused by the analysis and by --resume, with the field
    data["granular"]["mu_s"] = 0.5
    (path / "scene.json").write_text(json_.dumps(data))
    assert main(["analyze", str(path)]) == 2
    assert "granular.mu_s: 0.365 -> 0.5" in capsys.readouterr().err
    shutil.rmtree(path / "0.02", ignore_errors=True)
    assert main(["run", "--resume", str(path)]) == 2
    assert "was edited after its run started (granular.mu_s" in capsys.readouterr().err
    # a bad value is refused with its field before anything is run
    data["granular"]["mu_s"] = 0.365
    data["geometry"]["alpha_deg"] = 95.0
    (path / "scene.json").write_text(json_.dumps(data))
    main(["clean", str(path)])
    assert main(["run", str(path)]) == 2
    assert "alpha_deg" in capsys.readouterr().err


def test_resume_writes_a_lost_poly_mesh_again_from_the_case_mesh_file(tmp_path, smoke_run):
    # issue 42 item 11: a lost constant/polyMesh, then `run --resume`: OpenFOAM's
    # "Cannot find file points" dump
    import shutil

    from hopperfoam.folder import has_mesh, time_dirs
    from hopperfoam.layout import RUN_JSON

    source, _, _ = smoke_run
    path = tmp_path / "c"
    shutil.copytree(source, path)
    points = (path / "constant" / "polyMesh" / "points").read_text()
    shutil.rmtree(time_dirs(path)[-1])  # cut short at the time before the last
    (path / RUN_JSON).unlink()
    shutil.rmtree(path / "constant" / "polyMesh")
    record = run.resume(path)
    assert has_mesh(path) and record.status == "endTime"
    assert (path / "constant" / "polyMesh" / "points").read_text() == points
    shutil.rmtree(path / "constant" / "polyMesh")
    (path / "silo.msh").unlink()
    (path / RUN_JSON).unlink()
    with pytest.raises(FileNotFoundError, match="`hopperfoam case --force` writes the case"):
        run.resume(path)
