# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import csv
import io
import math

import pytest
from conftest import needs_openfoam

from hopperfoam import batch, sweep, tables
from hopperfoam.scene import Layers

SHORT = {"run": {"end_time_s": 0.2, "write_interval_s": 0.1, "stop_when_steady": False,
                 "steady_min_window_s": 0.1}}


@needs_openfoam
@pytest.mark.solver
def test_sweep_continues_past_a_broken_case_and_reports_it(tmp_path):
    # the 30 deg case's process is handed a build that does not exist: a broken case
    out = io.StringIO()
    layers = Layers(options={"numerics": {"level": "smoke"}}, sets=SHORT)
    cases = []
    for a in (30, 90):
        scene, parameters = layers.compose(geometry={"alpha_deg": a})
        env = {"HOPPERFOAM_BUILD": "broken"} if a == 30 else {}
        cases.append(batch.case_of(tmp_path / "work", scene.case_name(), scene,
                                   parameters, env=env))
    cases = batch.run_cases(cases, jobs=2, report_s=1e9, out=out)
    by = {c.alpha_deg: c for c in cases}
    assert by[90].status == "done" and by[90].results["W_kg_s"] > 0
    assert by[30].status == "failed"
    assert "HOPPERFOAM_BUILD='broken'" in by[30].reason
    assert "alpha30_smoke: failed" in out.getvalue()
    assert "1/2 cases done" in out.getvalue()

    rows = tables.table(cases)
    path = tmp_path / "W_alpha.csv"
    tables.write_csv(rows, path)
    got = {float(r["alpha_deg"]): r for r in csv.DictReader(open(path))}
    assert got[90.0]["status"] == "done"
    if by[90].results["steady"]:
        assert float(got[90.0]["W_over_W90"]) == 1.0
    else:  # 0.2 s of start-up: W with the error of its wander (issue 41)
        assert float(got[90.0]["W_g_s"]) > 0 and "not steady" in got[90.0]["reason"]
        assert float(got[90.0]["W_err_g_s"]) >= by[90].results["W_err_g_s"]
    assert got[30.0]["status"] == "failed" and math.isnan(float(got[30.0]["W_g_s"]))
    assert float(got[30.0]["brown_richards_ratio"]) == pytest.approx(1.098, abs=1e-3)
    tables.write_markdown(rows, tmp_path / "W_alpha.md", "hopperfoam sweep", 1.0)
    md = (tmp_path / "W_alpha.md").read_text()
    row90 = next(line for line in md.splitlines() if line.startswith("| 90 | done |"))
    assert "| smoke |" in row90 and float(row90.split("|")[-2]) > 0  # the run's CPU seconds
    assert "alpha = 30 failed: " in md
    if not by[90].results["steady"]:
        assert "- alpha = 90 deg: not steady" in md
    assert "| 90 | 1.000 | 1.000 | 1.000 | 1.000 |" in md  # the Eq. 7 split
    tables.plot(rows, tmp_path / "W_alpha.png", "test")
    assert (tmp_path / "W_alpha.png").stat().st_size > 10_000


def test_a_case_of_a_scene_and_unfinished(tmp_path):
    from hopperfoam.layout import RESULTS_JSON
    from hopperfoam.scene import compose

    scene, parameters = compose(options={"geometry": {"alpha_deg": 30.0}})
    c = batch.case_of(tmp_path / "w", "alpha30_x0.3", scene, parameters, from_fill=True)
    assert (c.path, c.log) == (tmp_path / "w" / "alpha30_x0.3", tmp_path / "w" / "alpha30_x0.3.log")
    assert c.job.scene == scene and c.job.from_fill and c.job.force and c.alpha_deg == 30.0
    done, todo = (batch.Case(90.0, tmp_path / n, tmp_path / f"{n}.log") for n in ("a", "b"))
    done.path.mkdir()
    (done.path / RESULTS_JSON).write_text("{}")
    assert batch.unfinished([done, todo]) == [todo]


def test_eq7_factors_multiply_to_the_eq7_ratio_and_name_the_carrier():
    flat = {"v_c_m_s": 0.50, "phi_c": 0.50, "a": 0.50, "b": 0.02}
    cone = {"v_c_m_s": 0.45, "phi_c": 0.51, "a": 0.30, "b": 0.02}
    f = tables.eq7_factors(cone, flat)
    assert f["eq7_v_c_factor"] == pytest.approx(0.9)
    assert f["eq7_phi_c_factor"] == pytest.approx(1.02)
    assert f["eq7_profile_factor"] == pytest.approx(1.52 / 1.32)

    def eq7(d):  # W = pi rho phi_c v_c R^2 / (1 + a + b), rho and R cancel
        return d["phi_c"] * d["v_c_m_s"] / (1 + d["a"] + d["b"])
    assert math.prod(f.values()) == pytest.approx(eq7(cone) / eq7(flat))
    assert all(math.isnan(v) for v in tables.eq7_factors(cone, {}).values())


def test_a_developed_start_is_found_by_its_scene_not_its_name(tmp_path):
    # issue 30: the sweep parsed folder names back; now scene.json says what a case is
    import json

    from hopperfoam.layout import RESULTS_JSON, SCENE_JSON
    from hopperfoam.scene import Scene
    from hopperfoam.sweep import start_case

    def finished(name, finished=True, **over):
        scene = Scene().with_overrides(**over)
        (tmp_path / name).mkdir()
        (tmp_path / name / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
        if finished:
            (tmp_path / name / RESULTS_JSON).write_text("{}")

    finished("a", geometry={"alpha_deg": 30.0}, numerics={"level": "coarse"})
    finished("b", geometry={"alpha_deg": 30.0}, numerics={"level": "medium"})
    finished("c", geometry={"alpha_deg": 60.0}, numerics={"level": "fine"})
    finished("d", geometry={"alpha_deg": 60.0}, numerics={"level": "medium"}, finished=False)
    finished("e", geometry={"alpha_deg": 90.0, "R_m": 0.015})
    finished("f", geometry={"alpha_deg": 90.0}, numerics={"level": "smoke"})
    finished("g", geometry={"alpha_deg": 90.0}, numerics={"mesher": "quads", "mesh_3d": True})
    finished("h", geometry={"alpha_deg": 10.0}, granular={"specularity": 0.2})

    def of(**over):
        found = start_case(tmp_path, Scene().with_overrides(**over))
        return found.name if found else None

    assert of(geometry={"alpha_deg": 30.0}, numerics={"level": "coarse"}) == "a"
    assert of(geometry={"alpha_deg": 30.0}) == "b"  # no fine case: the finest there
    assert of(geometry={"alpha_deg": 60.0}, numerics={"level": "medium"}) == "c"
    assert of(geometry={"alpha_deg": 90.0}) == "f"  # not the R = 15 mm one, not the 3D one
    assert of(geometry={"alpha_deg": 90.0, "R_m": 0.015}) == "e"
    assert of(geometry={"alpha_deg": 90.0}, numerics={"mesher": "quads", "mesh_3d": True}) == "g"
    assert of(geometry={"alpha_deg": 10.0}) is None  # another model's flow is no start


def test_a_3d_and_a_wedge_case_have_names_of_their_own():
    from hopperfoam.scene import Scene

    wedge = Scene().with_overrides(geometry={"alpha_deg": 30.0})
    names = {wedge.case_name(),
             wedge.with_overrides(numerics={"mesher": "quads", "mesh_3d": True}).case_name(),
             wedge.with_overrides(numerics={"mesher": "quads"}).case_name()}
    assert names == {"alpha30_fine", "alpha30_fine_3d", "alpha30_fine_quads"}
    assert wedge.name == "alpha30_R10mm_fine"


@pytest.mark.parametrize("radii, name", [(None, "W_alpha.csv"), ([0.01, 0.015], "flat_R.csv")])
def test_a_sweep_table_goes_to_its_work_folder_not_validation(tmp_path, monkeypatch, radii, name):
    # issue 28 item 3: run from the project root, a smoke sweep to /tmp overwrote
    # the committed validation/prediction/W_alpha.*
    monkeypatch.chdir(tmp_path)
    (tmp_path / "validation").mkdir()
    written = []
    monkeypatch.setattr(sweep, "run", lambda *a, **k: [])
    monkeypatch.setattr(sweep, "write_angle_report", lambda rows, csv_path, *a, **k:
                        written.append(csv_path))
    monkeypatch.setattr(sweep.orifice, "write_report", lambda cases, csv_path, *a, **k:
                        written.append(csv_path) or True)
    work = tmp_path / "elsewhere"
    sweep.command([90.0], Layers(), work, 1, radii, False, None, False, None, None,
                  "hopperfoam sweep", out=io.StringIO())
    assert written == [work / name]
    assert list((tmp_path / "validation").iterdir()) == []


def _finished(work, name, alpha, R=0.01):
    import json

    (work / name).mkdir(parents=True)
    (work / name / "results.json").write_text(json.dumps(
        {"alpha_deg": alpha, "R_m": R, "W_g_s": 136.0, "W_err_g_s": 0.1, "steady": True}))


def test_report_of_a_results_file_with_text_for_a_number_names_the_entry(tmp_path, capsys):
    # issue 42 item 5: "alpha_deg": "ninety" gave a float traceback
    import json

    from hopperfoam.cli import main

    _finished(tmp_path / "w", "alpha90_fine", 90)
    _finished(tmp_path / "w", "alpha60_fine", 60)
    path = tmp_path / "w" / "alpha60_fine" / "results.json"
    path.write_text(json.dumps({**json.loads(path.read_text()), "alpha_deg": "ninety"}))
    assert main(["report", str(tmp_path / "w")]) == 2
    err = capsys.readouterr().err
    assert f"{path}: alpha_deg = 'ninety' is not a number: analyse the case again" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("cases, by, message", [
    ([("alpha90_R10mm_fine", 90, 0.01), ("alpha60_fine", 60, 0.01)], "R",
     "alpha60_fine not a flat silo"),
    ([("alpha90_R10mm_fine", 90, 0.01), ("alpha90_R10mm_coarse", 90, 0.01)], "R",
     "R = 0.01 m has 2 cases"),
    ([("alpha90_fine", 90, 0.01), ("alpha90_coarse", 90, 0.01)], "alpha",
     "alpha = 90 deg has 2 cases (alpha90_coarse, alpha90_fine"),
    ([("alpha90_fine", 90, 0.01), ("alpha90_R15mm_fine", 90, 0.015)], "alpha",
     "cases of 2 orifice radii"),
])
def test_report_refuses_a_folder_of_mixed_series(tmp_path, capsys, cases, by, message):
    # issue 28 item 5: `report --by R` of an angle sweep counted the 60 deg hopper
    # as a flat-silo radius and exited 0
    from hopperfoam.cli import main

    for name, alpha, R in cases:
        _finished(tmp_path / "w", name, alpha, R)
    assert main(["report", str(tmp_path / "w"), "--by", by]) == 2
    assert message in capsys.readouterr().err
    assert not list((tmp_path / "w").glob("*.csv"))


def test_a_case_whose_window_wanders_has_a_w_and_the_table_is_complete(tmp_path):
    # issue 41: at 70 deg W wandered (thirds 134.1 / 137.5 / 136.3 g/s) and the sweep
    # had an empty row and exit 1
    res = {"alpha_deg": 70.0, "R_m": 0.01, "W_g_s": 136.0, "W_err_g_s": 0.3, "steady": False,
           "steady_reason": "thirds 1 and 2 differ", "steady_thirds_kg_s": [0.1341, 0.1375, 0.1363]}
    cases = [batch.Case(70.0, tmp_path / "a70", tmp_path / "a70.log", status="done", results=res),
             batch.Case(90.0, tmp_path / "a90", tmp_path / "a90.log", status="done",
                        results={**res, "alpha_deg": 90.0, "steady": True})]
    rows = tables.table(cases)
    assert rows[0]["W_g_s"] == 136.0 and rows[0]["W_err_g_s"] == pytest.approx(1.87, abs=0.01)
    assert "covering the wander" in rows[0]["reason"]
    assert rows[1]["W_err_g_s"] == 0.3
    out = io.StringIO()
    assert tables.complete(rows, out) and not out.getvalue()


def test_a_table_with_a_case_without_w_is_not_complete():
    out = io.StringIO()
    rows = [{"alpha_deg": 90.0, "status": "done", "W_g_s": 136.0, "reason": ""},
            {"alpha_deg": 10.0, "status": "done", "W_g_s": math.nan, "reason": "not steady (x)"}]
    assert not tables.complete(rows, out)
    assert "alpha = 10 deg: no W (not steady (x))" in out.getvalue()
    assert tables.complete(rows[:1], out)


def test_a_finished_case_of_another_scene_under_the_same_name_is_not_reused(tmp_path):
    # issue 30: identity by scene.json, not by name (calibrate's names hold the
    # parameter values but not the level)
    import json

    from hopperfoam.layout import RESULTS_JSON, SCENE_JSON
    from hopperfoam.scene import Scene

    fine, coarse = Scene(), Scene().with_overrides(numerics={"level": "coarse"})
    c = batch.case_of(tmp_path, "flat_Fr0_Pa0.1", fine)
    c.path.mkdir()
    (c.path / RESULTS_JSON).write_text("{}")
    (c.path / SCENE_JSON).write_text(json.dumps(coarse.to_dict()))
    assert batch.unfinished([c]) == [c]
    data = fine.to_dict()
    del data["granular"]["nonlocal_fluidity"]  # a field added since: its default
    (c.path / SCENE_JSON).write_text(json.dumps(data))
    assert batch.unfinished([c]) == []


def test_a_sweep_starts_its_costliest_cases_first(tmp_path):
    # issue 41 item 3: the 50-90 deg meshes (3300-3800 cells) are most of the sweep's time
    from hopperfoam.scene import Layers

    cases = []
    for a in sweep.ANGLES_DEG:
        scene, parameters = Layers().compose(geometry={"alpha_deg": a})
        cases.append(batch.case_of(tmp_path, scene.case_name(), scene, parameters))
    order = [c.alpha_deg for c in sweep.costliest_first(cases)]
    assert order[:5] == [50.0, 60.0, 70.0, 80.0, 90.0] and sorted(order) == sorted(sweep.ANGLES_DEG)
