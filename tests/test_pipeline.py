# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""pipeline: one case from its scene to its results, in-process or in a process of its own."""

import json
from pathlib import Path

import pytest
from conftest import needs_openfoam

from hopperfoam import batch
from hopperfoam.cli import main

TRAILER = "x\n// " + "*" * 73 + " //\n"
"""A field file's closing line (what run.written_whole looks for)."""


def test_all_resumes_only_an_unfinished_run_of_the_same_scene(tmp_path):
    import json

    from hopperfoam.case import SCENE_JSON
    from hopperfoam.pipeline import resumable as _resumable
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "c"
    assert not _resumable(case, scene)  # nothing there
    (case / "0").mkdir(parents=True)
    (case / "0" / "U.particles").write_text(TRAILER)
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    assert not _resumable(case, scene)  # no time after 0 yet
    (case / "0.1").mkdir()
    (case / "0.1" / "U.particles").write_text(TRAILER)
    assert _resumable(case, scene)
    other = scene.with_overrides(granular={"specularity": 0.2})
    assert not _resumable(case, other)  # another scene: start again


def test_all_resume_keeps_a_finished_run_of_the_same_scene_only(tmp_path, capsys):
    import json

    from hopperfoam.case import SCENE_JSON
    from hopperfoam.pipeline import finished as _finished
    from hopperfoam.results import RESULTS_JSON
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "c"
    case.mkdir()
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    assert not _finished(case, scene)  # not analysed yet
    for damaged in ("{}", '{"W_g_s": 1', "not json"):  # no W, cut short, garbage
        (case / RESULTS_JSON).write_text(damaged)
        assert not _finished(case, scene), damaged
    (case / RESULTS_JSON).write_text('{"W_g_s": 138.6}')
    assert _finished(case, scene)
    assert not _finished(case, scene.with_overrides(granular={"specularity": 0.2}))
    # the sweep's --resume passes through `all --resume`: nothing is run again
    assert main(["all", "--level", "smoke", "--calibration", "none", "--resume",
                 "--out", str(case)]) == 0
    assert "finished run of this scene: kept" in capsys.readouterr().out


@pytest.mark.parametrize("from_fill", [False, True])
def test_all_force_starts_from_the_run_it_replaces_unless_from_fill(tmp_path, monkeypatch,
                                                                    capsys, from_fill):
    import json

    from hopperfoam import pipeline, run
    from hopperfoam.case import SCENE_JSON
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"})
    case = tmp_path / "sweep" / "c"
    case.mkdir(parents=True)
    (case / SCENE_JSON).write_text(json.dumps(scene.to_dict()))
    (case / "results.json").write_text('{"steady": true}')
    written = {}

    class Rep:
        cells = 1

    def fake_write(s, out):
        written["scene"] = s
        Path(out).mkdir(parents=True)
        return Rep()

    monkeypatch.setattr(pipeline.case_mod, "write", fake_write)
    monkeypatch.setattr(run, "run", lambda case, **kw: None)
    monkeypatch.setattr(pipeline, "analyze", lambda case, wall, out=None: None)
    assert main(["all", "--level", "smoke", "--calibration", "none", "--force",
                 "--out", str(case), *(["--from-fill"] if from_fill else [])]) == 0
    kept = tmp_path / "sweep" / "previous" / "c"
    if from_fill:
        assert written["scene"].run.start_from == "" and not kept.exists()
    else:
        assert written["scene"].run.start_from == str(kept.resolve())
        assert (kept / "results.json").exists()
        assert "a developed start" in capsys.readouterr().out


def test_a_job_round_trips_through_its_json(tmp_path):
    import json

    from hopperfoam.pipeline import Job
    from hopperfoam.scene import compose

    scene, parameters = compose(options={"geometry": {"alpha_deg": 30.0}},
                                sets={"granular": {"Fr0_Pa": 0.05}})
    job = Job(scene, tmp_path / "c", parameters, force=True, from_fill=True)
    again = Job.from_dict(json.loads(json.dumps(job.to_dict())))
    assert again == job and again.scene.granular.Fr0_Pa == 0.05


def test_a_case_process_that_fails_says_why_in_one_line(tmp_path):
    """A case's own process (python -m hopperfoam.pipeline JOB) ends a failure in one
    line the sweep shows: here a folder that is not a case, without force."""
    from hopperfoam.pipeline import Job, job_path
    from hopperfoam.scene import compose

    scene, parameters = compose(options={"numerics": {"level": "smoke"}})
    c = batch.case_of(tmp_path, "c", scene, parameters)
    c.path.mkdir()
    (c.path / "something").write_text("not a case")
    c.job = Job(scene, c.path, parameters, force=False)
    batch.run_cases([c], out=open("/dev/null", "w"))
    assert c.status == "failed" and c.proc.returncode == 2
    assert c.reason.startswith("hopperfoam all: error: ") and "exists" in c.reason
    assert Job.from_dict(__import__("json").loads(job_path(c.path).read_text())).scene == scene
    assert (c.path / "something").exists()  # nothing of it removed


def test_a_scene_written_through_the_python_api_records_its_sources(tmp_path, monkeypatch):
    """run_case's callers without a table: the fields that differ from Scene() count
    as options."""
    import json

    from hopperfoam import pipeline
    from hopperfoam.pipeline import Job
    from hopperfoam.scene import Scene

    class Rep:
        cells = 1

    monkeypatch.setattr(pipeline.case_mod, "write", lambda scene, out: (Path(out).mkdir(), Rep())[1])
    scene = Scene().with_overrides(geometry={"alpha_deg": 45.0})
    pipeline.write_case(Job(scene, tmp_path / "c"), out=open("/dev/null", "w"))
    table = json.loads((tmp_path / "c" / "parameters.json").read_text())
    assert table["geometry.alpha_deg"] == {"value": 45.0, "source": "option"}
    assert table["geometry.R_m"]["source"] == "default"


@needs_openfoam
@pytest.mark.solver
def test_all_resume_runs_a_case_stopped_before_its_first_write_from_the_fill(tmp_path, capsys):
    # issue 28: a stop during the fill left a written case with no time past 0, and
    # `all --resume` (the line the stop printed) refused it as "a case of this scene"
    from hopperfoam import case as case_mod
    from hopperfoam.pipeline import Job, run_case
    from hopperfoam.scene import Scene

    scene = Scene().with_overrides(numerics={"level": "smoke"}, run={
        "end_time_s": 0.1, "write_interval_s": 0.05, "stop_when_steady": False,
        "steady_min_window_s": 0.05})
    folder = tmp_path / "c"
    case_mod.write(scene, folder)
    results = run_case(Job(scene, folder, resume=True))
    assert "written, but no time past 0 to go on from: running it from the fill" in \
        capsys.readouterr().out
    assert results["W_g_s"] > 0 and json.loads((folder / "run.json").read_text())["status"] == "endTime"
