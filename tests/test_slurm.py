# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Sweeps as Slurm job arrays: the batch script, and a two-angle smoke sweep through
a real Slurm (Debian's slurm-wlm and munge, started on this machine by the test;
no mock of sbatch).  CI installs Slurm and sets HOPPERFOAM_REQUIRE_SLURM=1, so
there a missing Slurm fails instead of skipping."""

import csv
import json
import os
import subprocess
import time

import pytest
from conftest import needs_openfoam, steady_exit
from local_slurm import LocalSlurm, missing

from hopperfoam import batch, slurm
from hopperfoam.cli import main

SHORT = ["--set", "run.end_time_s=0.3", "--set", "run.write_interval_s=0.1",
         "--set", "run.stop_when_steady=false", "--set", "run.steady_min_window_s=0.1"]


def test_the_batch_script_runs_one_job_a_task(tmp_path):
    text = slurm.script(tmp_path / "jobs.txt", 9, 2, slurm.Slurm(
        partition="short", time_limit="02:00:00", account="proj", max_running=4),
        tmp_path / "slurm", tmp_path, python="/x/.venv/bin/python")
    lines = text.splitlines()
    assert lines[0] == "#!/bin/bash"
    for option in ("--array=0-8%4", "--cpus-per-task=2", "--ntasks=1", "--partition=short",
                   "--time=02:00:00", "--account=proj", f"--chdir={tmp_path}"):
        assert f"#SBATCH {option}" in lines, option
    assert f"#SBATCH --output={tmp_path / 'slurm'}/%A_%a.out" in lines
    assert any("SLURM_ARRAY_TASK_ID + 1" in ln and "jobs.txt" in ln for ln in lines)
    assert any(ln.startswith("/x/.venv/bin/python -m hopperfoam.pipeline") for ln in lines)
    assert 'echo $rc > "$case.exit"' in lines
    assert "--partition" not in slurm.script(tmp_path / "j", 1, 1, slurm.Slurm(), tmp_path, tmp_path)


def test_without_slurm_the_sweep_says_what_is_missing(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", str(tmp_path))  # no sbatch on it
    assert main(["sweep", "--scheduler", "slurm", "--alpha", "90", "--level", "smoke",
                 "--work", str(tmp_path / "w"), "--csv", str(tmp_path / "W.csv")]) == 2
    err = capsys.readouterr().err
    assert "sbatch not found" in err and "--scheduler slurm" in err


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    absent = missing()
    if absent:
        if os.environ.get("HOPPERFOAM_REQUIRE_SLURM") == "1":
            pytest.fail(f"Slurm is required here but {', '.join(absent)} are missing "
                        "(apt-get install slurm-wlm munge)")
        pytest.skip(f"no Slurm on this machine ({', '.join(absent)} missing)")
    c = LocalSlurm(tmp_path_factory.mktemp("slurm"))
    c.start()
    yield c
    c.stop()


@needs_openfoam
@pytest.mark.solver
def test_a_two_angle_sweep_through_a_real_slurm(cluster, tmp_path, monkeypatch, capsys):
    monkeypatch.setenv("SLURM_CONF", str(cluster.conf))
    work, table = tmp_path / "work", tmp_path / "W_alpha.csv"
    code = main(["sweep", "--scheduler", "slurm", "--alpha", "30", "90", "--level", "smoke",
                 "--work", str(work), "--csv", str(table), *SHORT])
    assert code == steady_exit(work)
    out = capsys.readouterr().out
    assert "Slurm job " in out and "2 task(s) of 1 CPU(s)" in out and "2/2 cases done" in out
    rows = {float(r["alpha_deg"]): r for r in csv.DictReader(open(table))}
    assert set(rows) == {30.0, 90.0} and all(r["status"] == "done" for r in rows.values())
    for name in ("alpha30_smoke", "alpha90_smoke"):
        results = json.loads((work / name / "results.json").read_text())
        assert results["W_kg_s"] > 0 and results["level"] == "smoke"
        assert (work / f"{name}.exit").read_text().strip() == "0"
        assert "Slurm job" in (work / f"{name}.log").read_text().splitlines()[0]
    assert list((work / "slurm").glob("*_0.out")) and list((work / "slurm").glob("array-*.sh"))
    # the report reads what the tasks wrote, as it does for a local sweep
    assert main(["report", str(work), "--csv", str(tmp_path / "again.csv")]) == steady_exit(work)
    # --resume keeps the finished cases without submitting anything
    assert main(["sweep", "--scheduler", "slurm", "--resume", "--alpha", "30", "90", "--level",
                 "smoke", "--work", str(work), "--csv", str(table), *SHORT]) == steady_exit(work)
    again = capsys.readouterr().out
    assert again.count("a finished run of this scene: kept") == 2 and "Slurm job" not in again


@needs_openfoam
@pytest.mark.solver
def test_an_array_not_waited_for_is_gathered_by_report(cluster, tmp_path, monkeypatch, capsys):
    """--no-wait returns the job id at once; a 2-rank case runs its mpirun inside the
    task's two CPUs; `hopperfoam report` gathers the table once squeue is empty."""
    monkeypatch.setenv("SLURM_CONF", str(cluster.conf))
    work = tmp_path / "work"
    assert main(["sweep", "--scheduler", "slurm", "--no-wait", "--alpha", "90", "--level",
                 "smoke", "--np", "2", "--work", str(work), "--csv", str(tmp_path / "W.csv"),
                 *SHORT]) == 0
    out = capsys.readouterr().out
    job_id = out.split("Slurm job ")[1].split()[0].rstrip(":")
    assert "1 task(s) of 2 CPU(s)" in out and "hopperfoam report" in out
    t0 = time.monotonic()
    while slurm.pending(job_id) and time.monotonic() - t0 < 600:
        time.sleep(2)
    assert not slurm.pending(job_id)
    assert (work / "alpha90_smoke.exit").read_text().strip() == "0", \
        (work / "alpha90_smoke.log").read_text()[-3000:]
    assert json.loads((work / "alpha90_smoke" / "run.json").read_text())["status"] == "endTime"
    assert list((work / "alpha90_smoke").glob("processor1"))  # it ran on two ranks
    assert main(["report", str(work), "--csv", str(tmp_path / "W_alpha.csv")]) == steady_exit(work)
    squeue = subprocess.run(["squeue", "-h"], capture_output=True, text=True,
                            env=cluster.env())
    assert squeue.returncode == 0 and not squeue.stdout.strip()


@needs_openfoam
@pytest.mark.solver
def test_the_stability_suite_through_a_real_slurm(cluster, tmp_path, monkeypatch):
    """stability.suite hands its passes to Slurm the same way (one case here)."""
    from hopperfoam import stability

    monkeypatch.setenv("SLURM_CONF", str(cluster.conf))
    rows = stability.suite("smoke", 0.2, tmp_path / "work", 2, ["alpha90"],
                           tmp_path / "stability.csv", "test", out=open(os.devnull, "w"),
                           slurm=slurm.Slurm(poll_s=1.0))
    assert rows[0]["outcome"] == "stable with the defaults", rows[0]
    assert (tmp_path / "work" / "defaults" / "alpha90_smoke_alpha90.exit").read_text().strip() == "0"


def test_calibrate_sends_every_stage_to_slurm_and_waits(monkeypatch, tmp_path):
    """calibrate's stages need each other: its runner is run_cases on Slurm, waited for."""
    from hopperfoam import calibrate

    seen = {}

    def fake(work, level, names, jobs, **kw):
        seen.update(kw)
        raise calibrate.CalibrationError("stop here")

    monkeypatch.setattr(calibrate, "calibrate", fake)
    assert calibrate.command(tmp_path, "fine", ["Fr0_Pa"], 1, "coarse", (), (), tmp_path / "c.toml",
                             "test", out=open(os.devnull, "w"),
                             slurm=slurm.Slurm(wait=False, partition="p")) == 1
    runner = seen["runner"]
    assert runner.func is batch.run_cases
    assert runner.keywords["slurm"] == slurm.Slurm(wait=True, partition="p")


def test_a_failing_task_is_told_apart_in_one_line(cluster, tmp_path, monkeypatch):
    """A case that fails inside its task (a folder that is not a case, no --force)
    shows its one-line error, as the local runner does; its exit code is kept."""
    from hopperfoam.pipeline import Job
    from hopperfoam.scene import compose

    monkeypatch.setenv("SLURM_CONF", str(cluster.conf))
    scene, parameters = compose(options={"numerics": {"level": "smoke"}})
    c = batch.case_of(tmp_path, "c", scene, parameters)
    c.path.mkdir()
    (c.path / "something").write_text("not a case")
    c.job = Job(scene, c.path, parameters, force=False)
    batch.run_cases([c], out=open(os.devnull, "w"), slurm=slurm.Slurm(poll_s=0.5))
    assert c.status == "failed" and c.reason.startswith("hopperfoam all: error: "), c.reason
    assert (tmp_path / "c.exit").read_text().strip() == "2"
