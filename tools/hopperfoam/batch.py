# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The batch runner: a list of prepared cases, each run by pipeline.run_case in a
process of its own (pipeline.start: a crash of one cannot take the others or the
driver down), here at most ``jobs`` at once within a budget of cores, or as one
Slurm job array (hopperfoam.slurm); a status line per case, its results.json
read back when it is done.  sweep, calibrate, stability and the validation
scripts all run their cases through :func:`run_cases`.  A stop signal ends every
case process before the driver exits (hopperfoam.stop).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from . import slurm, stop
from .folder import read_results, read_scene
from .layout import LOG_SUFFIX, RESULTS_JSON, SLURM_DIR
from .pipeline import Job, finished, start, write_job
from .run import hms
from .scene import Scene, SceneError
from .slurm import Slurm


@dataclass
class Case:
    alpha_deg: float
    path: Path
    log: Path
    job: Job | None = None
    """What to run (None: a finished case read back by :func:`collect`)."""
    proc: subprocess.Popen | None = None
    status: str = "queued"  # queued, running, done, failed
    reason: str = ""
    t_start: float = 0.0
    wall_s: float = 0.0
    results: dict = field(default_factory=dict)
    R_m: float | None = None
    """Orifice radius of this case (None: the scene's default)."""
    env: dict[str, str] = field(default_factory=dict)
    """Environment variables of this case's process (on top of the driver's)."""


def case_of(work: Path, name: str, scene: Scene, parameters: dict | None = None,
            from_fill: bool = False, env: dict[str, str] | None = None) -> Case:
    """The case ``<work>/<name>`` of ``scene`` (its log ``<work>/<name>.log``), ready
    for :func:`run_cases`; ``parameters``: each field's source (scene.compose)."""
    path = Path(work) / name
    job = Job(scene, path, parameters or {}, force=True, from_fill=from_fill)
    return Case(scene.geometry.alpha_deg, path, path.with_name(name + LOG_SUFFIX), job,
                R_m=scene.geometry.R_m, env=dict(env or {}))


def unfinished(cases: list[Case]) -> list[Case]:
    """What a resumable driver still has to run: the cases without a results.json of
    their own scene.  Identity is the folder's scene.json against the job's scene
    (read back, so a field added since takes its default), not the folder's name:
    a finished case of another scene under the same name (another level, another
    value) is run again, not reused."""
    return [c for c in cases if not _done_as(c)]


def _done_as(c: Case) -> bool:
    if not (c.path / RESULTS_JSON).exists():
        return False
    if c.job is None:  # a case read back from its folder: its own scene
        return True
    try:
        return read_scene(c.path) == c.job.scene
    except (FileNotFoundError, ValueError, KeyError, TypeError):
        return False


def jobs_of(jobs: int | None, n_procs: int = 1) -> int:
    """-j checked (a positive count; default: the machine's cores over --np), and
    --np with it."""
    if n_procs < 1:
        raise SceneError(f"--np {n_procs}: the cores per case must be 1 or more")
    if jobs is None:
        return max(1, (os.cpu_count() or 1) // n_procs)
    if jobs < 1:
        raise SceneError(f"-j {jobs}: the cases at once must be 1 or more (default: the "
                         f"{os.cpu_count() or 1} cores over --np)")
    return jobs


def cores_of(c: Case) -> int:
    """The cores a case's solver takes (run.n_procs; 1 for a case read back)."""
    return c.job.scene.run.n_procs if c.job is not None else 1


def run_cases(cases: list[Case], jobs: int = 1, report_s: float = 30.0, out=None,
              resume: bool = False, slurm: Slurm | None = None,
              cores: int | None = None) -> list[Case]:
    """Run prepared cases (their jobs, pipeline.run_case each in its own process; at
    most ``jobs`` at once, and together on at most ``cores`` cores, the machine's
    by default: a case of more cores than that runs alone), a status line per
    case; never raises for a failed case.  ``resume``: a case whose folder holds
    a finished run of the same scene keeps it, one cut short continues.
    ``slurm``: the cases as one Slurm job array instead (hopperfoam.slurm; jobs
    and cores are then Slurm's business)."""
    out = out or sys.stdout
    if slurm is not None:
        return _run_on_slurm(cases, slurm, report_s, out, resume)
    if jobs < 1:  # no case would ever start
        raise SceneError(f"jobs = {jobs}: the cases at once must be 1 or more")
    budget = cores or os.cpu_count() or 1
    queue = list(cases)
    running: list[Case] = []
    t0 = time.monotonic()
    last_report = -math.inf
    held = False
    try:
        while queue or running:
            while queue and len(running) < jobs:
                used = sum(cores_of(r) for r in running)
                if running and used + cores_of(queue[0]) > budget:
                    if not held:  # say once why fewer than jobs run
                        print(f"[batch] {len(running)} case(s) on {used} of {budget} cores: the "
                              f"next waits (-j {jobs} x its {cores_of(queue[0])} core(s) would "
                              "oversubscribe the machine)", file=out, flush=True)
                        held = True
                    break
                c = queue.pop(0)
                if c.job is None:
                    raise ValueError(f"{c.path}: a case read back from its folder has no job to run")
                c.proc = start(dataclasses.replace(c.job, resume=resume), c.log, c.env)
                c.status, c.t_start = "running", time.monotonic()
                running.append(c)
            time.sleep(1.0)
            for c in list(running):
                if c.proc is None or c.proc.poll() is None:
                    continue
                running.remove(c)
                c.wall_s = time.monotonic() - c.t_start
                _finish(c, c.proc.returncode)
                _say_finished(c, out)
            if time.monotonic() - last_report >= report_s and running:
                last_report = time.monotonic()
                lines = {c.path.name: _last_progress(c.log) for c in running}
                for name, line in lines.items():
                    print(f"[sweep] {name}: {line}", file=out, flush=True)
                print("[sweep] " + whole_eta(cases, running, queue, lines, jobs,
                                             time.monotonic() - t0), file=out, flush=True)
    except (stop.Stopped, KeyboardInterrupt):  # every case process ends with the driver
        print(f"[sweep] stopping {len(running)} running case(s) and waiting for them",
              file=out, flush=True)
        stop.end(*(c.proc for c in running if c.proc is not None), grace_s=2 * stop.GRACE_S)
        for c in running:
            c.status, c.reason = "interrupted", "stopped with the sweep"
        raise
    done = sum(c.status == "done" for c in cases)
    print(f"[sweep] {done}/{len(cases)} cases done in {time.monotonic() - t0:.0f} s", file=out,
          flush=True)
    return cases


def _run_on_slurm(cases: list[Case], options: Slurm, report_s: float, out,
                  resume: bool) -> list[Case]:
    """The cases as one job array (one task a case); with ``options.wait``, polled
    until every task has ended, else left "submitted" with the job id as reason.
    Under ``resume`` a case whose folder holds a finished run of its scene is kept
    without a task."""
    if any(c.job is None for c in cases):
        raise ValueError("a case read back from its folder has no job to run")
    kept = [c for c in cases if resume and c.job is not None and finished(c.path, c.job.scene)]
    for c in kept:
        c.status, c.results = "done", read_results(c.path)
        print(f"[sweep] {c.path.name}: a finished run of this scene: kept", file=out, flush=True)
    todo = [c for c in cases if c not in kept]
    if not todo:
        return cases
    _submit_and_watch(todo, options, report_s, out, resume)
    return cases


def _submit_and_watch(cases: list[Case], options: Slurm, report_s: float, out,
                      resume: bool) -> None:
    jobs = [write_job(dataclasses.replace(c.job, resume=resume)) for c in cases if c.job]
    cpus = max(c.job.scene.run.n_procs for c in cases if c.job is not None)
    t0 = time.monotonic()
    job_id = slurm.submit(jobs, cpus, cases[0].path.parent, options)
    print(f"[sweep] Slurm job {job_id}{slurm.environment_note()}: {len(cases)} task(s) of "
          f"{cpus} CPU(s), one per case; task output in "
          f"{cases[0].path.parent / SLURM_DIR}", file=out, flush=True)
    for c in cases:
        c.status, c.reason, c.t_start = "submitted", f"Slurm job {job_id}", t0
    if not options.wait:
        return
    try:
        _watch(dict(enumerate(cases)), jobs, job_id, options, t0, report_s, out)
    except (stop.Stopped, KeyboardInterrupt):
        print(f"[sweep] the Slurm job {job_id} goes on without this driver: `scancel "
              f"{job_id}` stops it, `hopperfoam report {cases[0].path.parent}` gathers it",
              file=out, flush=True)
        raise
    done = sum(c.status == "done" for c in cases)
    print(f"[sweep] {done}/{len(cases)} cases done in {time.monotonic() - t0:.0f} s (Slurm job "
          f"{job_id})", file=out, flush=True)


def _watch(waiting: dict, jobs: list, job_id: str, options: Slurm, t0: float, report_s: float,
           out) -> None:
    last_report = -math.inf
    while waiting:
        time.sleep(options.poll_s)
        listed = slurm.pending(job_id)
        for index in [i for i in waiting if i not in listed]:
            c = waiting.pop(index)
            c.wall_s = time.monotonic() - t0
            code = slurm.exit_code(jobs[index])
            _finish(c, code)
            if code is None:
                c.reason = (f"the Slurm task {job_id}_{index} ended without an exit code "
                            f"(cancelled, out of time or its node lost): see "
                            f"{c.path.parent / SLURM_DIR}/{job_id}_{index}.out; "
                            "--resume continues it")
            _say_finished(c, out)
        if time.monotonic() - last_report >= report_s and waiting:
            last_report = time.monotonic()
            for index, c in waiting.items():
                state = listed.get(index, "?")
                print(f"[sweep] {c.path.name}: {state.lower()}"
                      f"{': ' + _last_progress(c.log) if state == 'RUNNING' else ''}",
                      file=out, flush=True)


def _say_finished(c: Case, out) -> None:
    print(f"[sweep] {c.path.name}: {c.status}"
          f"{'' if c.status == 'done' else ' - ' + c.reason}", file=out, flush=True)


def _finish(c: Case, returncode: int | None) -> None:
    """The case's status from its process's exit code and results.json."""
    res = c.path / RESULTS_JSON
    if returncode == 0 and res.exists():
        c.status, c.results = "done", read_results(c.path)
        return
    c.status = "failed"
    text = c.log.read_text(errors="replace") if c.log.exists() else ""
    lines = [ln for ln in text.splitlines() if ln.strip()]
    # the CLI's own one-line verdict ("hopperfoam all: error: ..."), else the last line
    verdicts = [ln for ln in lines if ln.startswith("hopperfoam ") and ": error: " in ln]
    c.reason = (verdicts or lines or ["no output"])[-1][:300] + f" (see {c.log})"


_WALL_ETA = re.compile(r"wall\s+(\d+) s\s+ETA <= (?:(\d+)h)?(\d+)m(\d+)s")


def whole_eta(cases: list[Case], running: list[Case], queue: list[Case],
              lines: dict[str, str], jobs: int, elapsed_s: float) -> str:
    """The sweep's status: cases done, running and waiting, and an ETA for all of
    them: each running case's own (its run's ETA, an upper bound from the end time),
    the waiting ones at the mean of the cases' whole walls (finished, or running
    ones' wall + ETA), shared over ``jobs``."""
    remaining: list[float] = []
    whole = [float((c.results or {}).get("wall_time_s", c.wall_s)) for c in cases
             if c.status in ("done", "failed")]  # a kept run: its own solver's wall
    whole = [w for w in whole if math.isfinite(w) and w > 0]
    for c in running:
        m = _WALL_ETA.search(lines.get(c.path.name, ""))
        if m:
            left = 3600 * int(m.group(2) or 0) + 60 * int(m.group(3)) + int(m.group(4))
            remaining.append(left)
            whole.append(int(m.group(1)) + left)
    done = sum(c.status in ("done", "failed") for c in cases)
    text = (f"{done}/{len(cases)} cases done, {len(running)} running, {len(queue)} waiting; "
            f"elapsed {hms(elapsed_s)}")
    if not whole:
        return text + "; ETA once a case reports"
    eta = (sum(remaining) + len(queue) * sum(whole) / len(whole)) / max(1, jobs)
    return text + f"; the whole sweep ETA <= {hms(eta)}"


def _last_progress(log: Path) -> str:
    for line in reversed(log.read_text(errors="replace").splitlines()):
        if line.startswith("[hopperfoam] t ="):
            return line.removeprefix("[hopperfoam] ")
    return "meshing / starting"


def driver_parser(doc: str, work: str | None = None, jobs: bool = True,
                  report_only: bool = True, alphas: list[float] | None = None,
                  level: str | None = None, levels: list[str] | None = None,
                  out: Path | None = None) -> argparse.ArgumentParser:
    """The command line every study driver (validation/*.py) shares: its docstring's
    first paragraph as the description, ``-j/--jobs`` (cases at once, default one
    per core), ``--work`` (its cases' folder under runs/) and ``--report-only``
    (tabulate what has run, run nothing); given their defaults, ``--alphas`` (deg),
    ``--level`` or ``--levels`` (scene.LEVELS) and ``--out`` (its table)."""
    from .scene import LEVELS

    ap = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    if alphas is not None:
        ap.add_argument("--alphas", type=float, nargs="+", default=list(alphas),
                        help=f"hopper half-angles, deg (default {' '.join(f'{a:g}' for a in alphas)})")
    if level is not None:
        ap.add_argument("--level", default=level, choices=list(LEVELS),
                        help=f"mesh level (default {level})")
    if levels is not None:
        ap.add_argument("--levels", nargs="+", default=list(levels), choices=list(LEVELS),
                        help=f"mesh levels (default {' '.join(levels)})")
    if out is not None:
        ap.add_argument("--out", type=Path, default=Path(out),
                        help="its table (.csv; the .md and .png beside it)")
    if jobs:
        ap.add_argument("-j", "--jobs", type=int, default=os.cpu_count() or 1,
                        help="cases at once (default: one per core)")
    if work is not None:
        ap.add_argument("--work", type=Path, default=Path(work), help=f"its cases (default {work})")
    if report_only:
        ap.add_argument("--report-only", action="store_true",
                        help="tabulate what has run; run nothing")
    return ap
