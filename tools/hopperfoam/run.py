# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Run a case: restore 0/, set the fill, run the solver with progress and a steady stop.

The solver runs in the background with its output in log.twoPhaseEulerFoam.
Every few seconds the monitor reads the log (simulated time, time step) and the
outlet flux written by the case's function objects; it prints a progress line
(simulated / end time, ETA) and, once the steady-window rule of
:mod:`hopperfoam.analysis` is met with the requested precision, asks the solver
to write and stop (``stopAt writeNow``, picked up through runTimeModifiable).
"""

from __future__ import annotations

import json
import math
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path

from . import faults, fill, foam, mesh, monitor, series, stop
from .analysis import stop_window
from .case import apply_edits, refuse_edits
from .folder import has_mesh, read_run, read_scene, time_dirs
from .layout import (
    ALPHA_RANGE,
    CORRUPT_DIR,
    DISCARDED_DIR,
    FIELD_MIN_MAX_DAT,
    KEPT_LOGS,
    MESH_MSH,
    ORIG_DIR,
    POST_PROCESSING_DIR,
    PREVIOUS_DIR,
    RESULTS_JSON,
    RUN_JSON,
    RUN_OUTPUT_DIRS,
    RUN_OUTPUTS,
    SOLIDS_OUTLET,
    SOLVER_LOG,
    SYSTEM_DIR,
    VTK_DIR,
)
from .mesh import PROFILE_PATCH_TYPES
from .records import read_json, write_json
from .shape import shape_of


class RunError(RuntimeError):
    """The solver failed or stopped without a usable result."""


@dataclass
class RunRecord:
    status: str  # "steady", "endTime", "failed" or "interrupted" (a stop signal)
    reason: str
    solver: str
    build: str  # "native" (the project's corrected build) or "stock"
    wall_time_s: float
    sim_time_s: float
    time_steps: int
    retries: list = field(default_factory=list)
    """Restarts after a crash: crash time, reason, restart time, calmed Courant limit."""
    resumed_from_s: list = field(default_factory=list)
    """Times from which `hopperfoam run --resume` continued the run."""
    cpu_time_s: float = 0.0
    """Solver CPU time (OpenFOAM's ExecutionTime, x cores), summed over attempts:
    the cost measure that other jobs on the machine do not inflate."""
    allocator: str = "glibc"
    """The allocator the solver ran with (foam.allocator_name)."""
    fault: str = ""
    """What ended a failed run, one of faults.KINDS (empty if it did not fail)."""

    def write(self, case: Path) -> None:
        write_json(Path(case) / RUN_JSON, asdict(self))


_STOP_AT = re.compile(r"^stopAt\s+\w+;", re.M)


def set_stop_at(case: Path, value: str) -> None:
    """Set controlDict's stopAt (read by the running solver: runTimeModifiable).

    A plain substitution in our own template's line; foamDictionary -set would
    expand the #include of sceneDict into the file.  Written to a temporary
    file and renamed, so the solver never reads half a file.
    """
    _edit_entries(Path(case) / SYSTEM_DIR / "controlDict",
                  [("stopAt", _STOP_AT, f"stopAt          {value};")])


def _edit_entries(path: Path, edits) -> None:
    """Replace one line per (name, pattern, replacement) in an OpenFOAM file the
    solver may be reading: written to a temporary file and renamed, so it never
    reads half a file.  A missing entry is an error naming it."""
    text = path.read_text()
    for name, pattern, replacement in edits:
        text, n = pattern.subn(replacement, text, count=1)
        if n != 1:
            raise RunError(f"no '{name}' entry in {path}")
    tmp = path.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def prepare(case: Path) -> None:
    """Fresh 0/ from 0.orig and the initial fill (hopperfoam.fill)."""
    case = Path(case)
    read_scene(case)  # refuses a directory that is not a hopperfoam case
    if (case / SOLVER_LOG).exists() or any(float(d.name) > 0 for d in time_dirs(case)):
        raise RunError(
            f"{case} has already been run (log or time directories present): "
            "run `hopperfoam clean DIR` first, or create a new case"
        )
    apply_edits(case)  # an edited scene.json: sceneDict (and the mesh) follow it
    scene = read_scene(case)
    if not has_mesh(case):
        raise RunError(f"{case} has no mesh (constant/polyMesh): its writing was cut short; "
                       "`hopperfoam case --force` (or `all --force`) writes it again")
    shutil.rmtree(case / "0", ignore_errors=True)
    shutil.copytree(case / ORIG_DIR, case / "0")
    fill.write_fields(case, scene)
    if scene.run.start_from:
        source, t_source = developed_source(scene)
        # same domain, same patch names, but gmsh may order the patches differently
        # from mesh to mesh, which -consistent refuses: map them by name (the wedge
        # planes are constraints, mapped with the cells)
        names = list(PROFILE_PATCH_TYPES)
        (case / SYSTEM_DIR / "mapFieldsDict").write_text(
            "FoamFile { version 2.0; format ascii; class dictionary; object mapFieldsDict; }\n"
            "// written by hopperfoam run.prepare (run.start_from): patches mapped by name\n"
            f"patchMap ( {' '.join(f'{n} {n}' for n in names)} );\ncuttingPatches ( );\n")
        foam.run_step(case, ["mapFields", str(source), "-sourceTime", t_source],
                      overwrite=True)
    if scene.run.n_procs > 1:
        foam.run_step(case, ["decomposePar", "-force"], overwrite=True)


def developed_source(scene) -> tuple[Path, str]:
    """The case ``run.start_from`` names, checked (a hopperfoam case of the same
    geometry with a time directory past 0), and which of its times to map: the
    first written time of its steady window if it was analysed, else its latest.
    The window's first time, not the last: a developed start from a developed
    start does not drain the silo further, generation after generation."""
    source = Path(scene.run.start_from).resolve()
    try:
        other = read_scene(source)
    except (FileNotFoundError, ValueError, KeyError) as err:
        raise RunError(f"run.start_from = {scene.run.start_from!r}: not a hopperfoam case "
                       f"({err}); give a finished case folder") from None
    if other.geometry != scene.geometry:
        raise RunError(f"run.start_from = {scene.run.start_from!r}: its geometry differs from "
                       "this scene's (the mapping needs the same domain): start from "
                       "a case of the same angle and sizes")
    changed = model_changes(other, scene)
    if changed and not scene.run.start_from_other_model:
        raise RunError(f"run.start_from = {scene.run.start_from!r}: its model differs from this "
                       f"scene's ({', '.join(changed)}), and a flow keeps the old model's "
                       "stagnant zones (see RunControl.start_from_other_model): start from "
                       "the fill (no run.start_from), or from a case of the same parameters")
    times = [d for d in time_dirs(source) if float(d.name) > 0]
    if not times:
        raise RunError(f"run.start_from = {scene.run.start_from!r}: it has no time past 0 to "
                       "start from: run it first")
    return source, developed_time(source, times)


def model_changes(a, b) -> list[str]:
    """The material and granular parameters in which scenes ``a`` and ``b`` differ
    (GROUP.FIELD names): what a developed start must not carry over."""
    out = []
    for group in ("material", "granular"):
        x, y = getattr(a, group), getattr(b, group)
        out += [f"{group}.{f.name}" for f in fields(x)
                if getattr(x, f.name) != getattr(y, f.name)]
    return [name for name in out if name != "granular.phi_0"]  # the fill: not mapped




def keep_previous(case: Path, scene):
    """Before a case folder is replaced: if it holds a finished, steady run of the
    same geometry and model (material, granular), move it to <parent>/previous/<name>
    (replacing an older one there) and return ``scene`` with run.start_from set to it, a developed start;
    otherwise return ``scene`` unchanged and leave the folder alone."""
    case = Path(case)
    try:
        finished = json.loads((case / RESULTS_JSON).read_text()).get("steady") is True
        other = read_scene(case)
        same = other.geometry == scene.geometry and not model_changes(other, scene)
    except (FileNotFoundError, ValueError, KeyError, TypeError, AttributeError):
        return scene
    if not (finished and same):
        return scene
    kept = case.parent / PREVIOUS_DIR / case.name
    shutil.rmtree(kept, ignore_errors=True)
    kept.parent.mkdir(parents=True, exist_ok=True)
    case.replace(kept)
    return scene.with_overrides(run={"start_from": str(kept.resolve())})


def developed_time(source: Path, times: list[Path]) -> str:
    """The first of ``times`` (the written times past 0 of ``source``) inside its
    steady window; the latest if it has no analysed window."""
    try:
        t0 = float(json.loads((source / RESULTS_JSON).read_text())["steady_window_s"][0])
    except (FileNotFoundError, ValueError, KeyError, TypeError, IndexError):
        return "latestTime"
    inside = [d for d in times if float(d.name) >= t0 - 1e-9]
    return inside[0].name if inside else "latestTime"


def solve(case: Path, solver: str = "twoPhaseEulerFoam", poll_s: float = 2.0,
          report_s: float = 15.0, out=sys.stdout) -> RunRecord:
    """Run the solver to endTime or a steady W.  A crash restarts it from the
    latest complete time directory with the Courant limits lowered for a while
    (``run.crash_retries``, ``retry_co_factor``, ``retry_calm_s``); each restart
    is recorded in run.json.  Raises RunError when the last attempt fails."""
    case = Path(case)
    scene = read_scene(case)
    rc = scene.run
    env = foam.foam_env(case)
    exe = foam.require(solver, env)
    command = [exe]
    if rc.n_procs > 1:
        command = [foam.require("mpirun", env), "-np", str(rc.n_procs), exe, "-parallel"]
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    log = case / SOLVER_LOG
    to_full = shape_of(scene.geometry, scene.numerics.mesh_3d).to_full
    co = (scene.numerics.max_co, scene.numerics.max_alpha_co)

    t_wall0 = time.monotonic()
    retries: list[dict] = []
    steps_done = 0
    cpu_done = 0.0
    calm_until = None
    limits = monitor.Limits(phi_max=scene.granular.phi_max)
    fault_kind = ""
    while True:
        mon = monitor.Monitor(limits)
        try:
            status, reason, summary = _attempt(case, command, env, rc, to_full, t_wall0, poll_s,
                                               report_s, out, co, calm_until, mon)
        except stop.Stopped as signalled:  # the solver has ended: say where the run stands
            summary = series.log_summary(log.read_text(errors="replace"))
            RunRecord("interrupted", f"{signalled} at t = {summary.sim_time_s:g} s", exe,
                      foam.build_name(), time.monotonic() - t_wall0, summary.sim_time_s,
                      steps_done + summary.time_steps, retries,
                      cpu_time_s=cpu_done + summary.execution_time_s * rc.n_procs,
                      allocator=foam.allocator_name()).write(case)
            set_courant(case, *co)
            raise
        if status != "failed":
            break
        fault = faults.classify(log.read_text(errors="replace"), reason, case)
        fault_kind = fault.kind
        if not fault.retry:  # a smaller step cannot cure it: stop with the cause
            reason = fault.reason
            break
        if len(retries) >= rc.crash_retries:
            break
        if fault.kind == "corrupt" and fault.file is not None:
            set_aside = _set_aside_time(case, fault.file)
            restart = latest_complete_time(case, parallel=rc.n_procs > 1) or case / "0"
            discard_output_from(case, float(restart.name), f"attempt{len(retries) + 1}")
            steps_done += summary.time_steps
            cpu_done += summary.execution_time_s * rc.n_procs
            kept = log.with_name(f"{log.name}.attempt{len(retries) + 1}")
            log.replace(kept)
            # a solver that failed reading its start time logged no step: it crashed there
            crash_s = summary.sim_time_s if summary.time_steps else float(Path(set_aside).name)
            retries.append({"crash_s": crash_s, "reason": fault.reason,
                            "restart_s": float(restart.name), "fault": "corrupt",
                            "set_aside": set_aside, "log": kept.name})
            print(f"[hopperfoam] {fault.reason}: that time is set aside in {set_aside}; "
                  f"restarting from t = {restart.name} s with the scene's Courant limits "
                  f"(retry {len(retries)} of {rc.crash_retries})", file=out, flush=True)
            continue
        # the latest complete write, or the initial state if the crash came before one
        restart = latest_complete_time(case, parallel=rc.n_procs > 1) or case / "0"
        previous = retries[-1]["restart_s"] if retries else -1.0
        if float(restart.name) <= previous:
            reason += f"; it crashed again after the restart from t = {restart.name} s"
            break
        discard_output_from(case, float(restart.name), f"attempt{len(retries) + 1}")
        steps_done += summary.time_steps
        cpu_done += summary.execution_time_s * rc.n_procs
        kept = log.with_name(f"{log.name}.attempt{len(retries) + 1}")
        log.replace(kept)
        calm_until = summary.sim_time_s + rc.retry_calm_s
        set_courant(case, co[0] * rc.retry_co_factor, co[1] * rc.retry_co_factor)
        retries.append({"crash_s": summary.sim_time_s, "reason": reason,
                        "restart_s": float(restart.name), "calm_until_s": calm_until,
                        "max_co": co[0] * rc.retry_co_factor, "log": kept.name})
        print(f"[hopperfoam] {reason} at t = {summary.sim_time_s:g} s: restarting from "
              f"t = {restart.name} s with the Courant limits x {rc.retry_co_factor:g} until "
              f"t = {calm_until:g} s (retry {len(retries)} of {rc.crash_retries}; "
              f"log of the crash: {kept.name})", file=out, flush=True)
    wall = time.monotonic() - t_wall0
    if summary.time_steps == 0:  # it stopped at once: it stands where it started
        start = latest_complete_time(case, parallel=rc.n_procs > 1)
        summary.sim_time_s = float(start.name) if start is not None else 0.0
    record = RunRecord(status, reason, exe, foam.build_name(), wall, summary.sim_time_s,
                       steps_done + summary.time_steps, retries,
                       cpu_time_s=cpu_done + summary.execution_time_s * rc.n_procs,
                       allocator=foam.allocator_name(), fault=fault_kind if status == "failed" else "")
    verdict = _verdict(case, status, reason, mon, retries, rc.n_procs > 1)
    try:
        set_courant(case, *co)
        record.write(case)
        verdict.write(case)
    except OSError as err:  # a full disk: say why the run ended, not only that it cannot write
        raise RunError(f"{reason} at t = {summary.sim_time_s:g} s; the case's records could not "
                       f"be written ({err.strerror}): free space on the disk of {case}, then "
                       "`hopperfoam run --resume`") from None
    if status == "failed":
        # the time the fault was seen (verdict.json's), and where the solver stopped
        seen = verdict.time_s if math.isfinite(verdict.time_s) else summary.sim_time_s
        stopped = (f" (the solver stopped at t = {summary.sim_time_s:g} s)"
                   if abs(seen - summary.sim_time_s) > 1e-12 else "")
        if fault_kind in ("no_space", "launch", "missing"):  # the cause is in the line
            raise RunError(f"{reason} (at t = {seen:g} s; the solver's log: {log})")
        raise RunError(f"{reason} at t = {seen:g} s{stopped}; last lines of {log}:\n"
                       f"{foam.tail(log)}")
    if rc.n_procs > 1:  # every written time as a serial case (ParaView, field readers)
        foam.run_step(case, ["reconstructPar"], overwrite=True)  # every time: the interval means
    print(f"[hopperfoam] solver done: {reason}; {record.time_steps} steps, "
          f"t = {summary.sim_time_s:.4g} s, wall {wall:.0f} s"
          f"{f', {len(retries)} restart(s) after a crash' if retries else ''}",
          file=out, flush=True)
    return record


STALL_S = 10.0
"""A solver whose log has not grown for this long on a full disk is stopped."""


def _attempt(case, command, env, rc, to_full, t_wall0, poll_s, report_s, out, co, calm_until,
             mon: monitor.Monitor):
    """One solver process from the latest time: (status, reason, log summary).
    ``mon`` watches it; a divergence stops the solver (status "failed")."""
    log = case / SOLVER_LOG
    with open(log, "w") as fh:
        proc = subprocess.Popen(command, cwd=case, env=env, stdout=fh,
                                stderr=subprocess.STDOUT, preexec_fn=stop.preexec)
    status, reason = "endTime", f"reached endTime = {rc.end_time_s:g} s"
    last_report = last_balance = 0.0
    stop_requested = False
    log_tail, minmax_tail = monitor.Tail(log), None
    diverged = None
    log_size, log_grew = 0, time.monotonic()
    try:
        while proc.poll() is None:
            time.sleep(poll_s)
            now = time.monotonic() - t_wall0
            size = log.stat().st_size
            if size != log_size:
                log_size, log_grew = size, time.monotonic()
            elif time.monotonic() - log_grew > STALL_S and faults.disk_full(case):
                # a solver that dies writing to a full disk can hang for minutes
                # in its stack-trace handler: no output, no exit
                proc.kill()
                proc.wait()
                return ("failed", f"{Path(command[0]).name} stopped writing with the disk full",
                        series.log_summary(log.read_text(errors="replace")))
            minmax_tail = _min_max_tail(case, minmax_tail)
            diverged = (mon.feed_log(log_tail.new_lines())
                        or (minmax_tail and mon.feed_min_max(minmax_tail.new_lines())))
            if not diverged and now - last_balance >= 10 * poll_s:
                last_balance = now
                diverged = _mass_drift(case, mon)
            if diverged:
                proc.terminate()
                proc.wait()
                break
            if calm_until is not None and mon.time_s > calm_until:
                set_courant(case, *co)  # past the crash: the scene's limits again
                print(f"[hopperfoam] past t = {calm_until:g} s: Courant limits restored",
                      file=out, flush=True)
                calm_until = None
            if now - last_report >= report_s:
                last_report = now
                _progress(log, case, rc.end_time_s, now, to_full, out)
            # every poll: the check costs ~4 ms, and every 5 polls (10 s) it cost a
            # short run (30-50 s of CPU after a developed start) 5 s on average
            if rc.stop_when_steady and not stop_requested:
                w, accepted = _steady(case, rc, to_full)
                if accepted:
                    set_stop_at(case, "writeNow")
                    stop_requested = True
                    status = "steady"
                    reason = (f"W steady over {w.t_start_s:.3f}-{w.t_end_s:.3f} s: "
                              f"{1e3 * w.W_kg_s:.2f} +- {1e3 * w.W_err_kg_s:.2f} g/s")
                    print(f"[hopperfoam] {reason}: stopping the solver", file=out, flush=True)
    except BaseException:  # a stop signal (stop.Stopped), Ctrl-C, a bug: the solver ends too
        stop.end(proc)
        raise
    summary = series.log_summary(log.read_text(errors="replace"))
    solver = Path(command[-2] if command[-1] == "-parallel" else command[0]).name
    if not diverged:  # what the log says up to the end (a crash's last lines)
        diverged = mon.feed_log(log_tail.new_lines())
    if diverged and status != "steady" and proc.returncode in (-signal.SIGTERM, 0):
        return "failed", f"diverged: {diverged.reason}", summary
    if proc.returncode < 0:
        sig = signal.Signals(-proc.returncode).name
        hint = " (floating-point exception)" if sig == "SIGFPE" else ""
        status, reason = "failed", f"{solver} killed by {sig}{hint}"
    elif proc.returncode != 0:
        status, reason = "failed", f"{solver} exited with {proc.returncode}"
    return status, reason, summary


def _verdict(case: Path, status: str, reason: str, mon: monitor.Monitor, retries: list,
             parallel: bool) -> monitor.Verdict:
    """verdict.json: stable, or diverged / crashed with the field, time, place and
    the last good time directory."""
    if status != "failed":
        note = f"; {len(retries)} restart(s) after a crash on the way" if retries else ""
        return monitor.Verdict("stable", reason + note, checks=asdict(mon.limits))
    v = mon.verdict or monitor.Verdict("crashed", reason, time_s=mon.time_s,
                                       checks=asdict(mon.limits))
    if not reason.startswith("diverged"):
        v.verdict = "crashed"
        v.reason = f"{reason}; {v.reason}" if mon.verdict else reason
    good = latest_complete_time(case, parallel=parallel)
    v.last_good_time_s = float(good.name) if good is not None else None
    return v


def _min_max_tail(case: Path, current):
    """A Tail on the newest fieldMinMax.dat (a restart opens a new start-time folder)."""
    root = case / POST_PROCESSING_DIR / ALPHA_RANGE
    if not root.is_dir():
        return current
    starts = sorted((d for d in root.iterdir() if d.is_dir()), key=lambda d: float(d.name))
    path = starts[-1] / FIELD_MIN_MAX_DAT if starts else None
    if path is None or (current is not None and current.path == path):
        return current
    return monitor.Tail(path)


def _mass_drift(case: Path, mon: monitor.Monitor):
    try:
        balance = series.case_mass_balance(case)
    except (FileNotFoundError, ValueError, IndexError):
        return None
    return mon.mass_drift(balance.error)


_COURANT = {name: re.compile(rf"^{name}(\s+)[^;]+;", re.M) for name in ("maxCo", "maxAlphaCo")}


def set_courant(case: Path, max_co: float, max_alpha_co: float) -> None:
    """Set the Courant limits in system/controlDict (its maxCo and maxAlphaCo
    entries, ``$maxCo`` from sceneDict until then), which the running solver
    re-reads (runTimeModifiable).  Not in constant/sceneDict: every dictionary
    includes that file, and an edit of it made the solver re-read
    turbulenceProperties at every later step.  sceneDict keeps the scene's values."""
    _edit_entries(Path(case) / SYSTEM_DIR / "controlDict",
                  [(name, _COURANT[name], lambda m, v=value, k=name: f"{k}{m.group(1)}{v:g};")
                   for name, value in (("maxCo", max_co), ("maxAlphaCo", max_alpha_co))])


def discard_output_from(case: Path, t_s: float, tag: str) -> None:
    """Move the function-object output that starts at or after ``t_s`` aside
    (postProcessing.discarded/<tag>/...): a restart from ``t_s`` writes its own,
    and OpenFOAM would otherwise open a second file beside the old one."""
    root = Path(case) / POST_PROCESSING_DIR
    if not root.is_dir():
        return
    for fo in root.iterdir():
        for start in [d for d in fo.iterdir() if d.is_dir()]:
            try:
                late = float(start.name) >= t_s - 1e-12
            except ValueError:
                continue
            if late:
                dest = Path(case) / DISCARDED_DIR / tag / fo.name / start.name
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(str(start), str(dest))




def _set_aside_time(case: Path, bad_file: Path) -> str:
    """Set aside the time directory holding ``bad_file`` (set_aside_time); the
    moved path, relative to the case."""
    case = Path(case).resolve()
    rel = bad_file.resolve().relative_to(case).parts
    time_name = rel[1] if rel[0].startswith("processor") else rel[0]
    set_aside_time(case, time_name)
    return f"{CORRUPT_DIR}/{time_name}"


def set_aside_time(case: Path, time_name: str) -> None:
    """Move the time directory ``time_name`` of the case and of every processor
    directory to <case>/corrupt/[processorN/]: set aside, not deleted, the
    evidence of what happened."""
    case = Path(case)
    for root in [case, *sorted(case.glob("processor*"))]:
        if (root / time_name).is_dir():
            target = case / CORRUPT_DIR / (root.name if root != case else "") / time_name
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.rmtree(target, ignore_errors=True)
            (root / time_name).replace(target)


_TRAILER = b"// ****"
"""OpenFOAM ends every file it writes with a '// ****...**** //' line."""


def written_whole(time_dir: Path) -> bool:
    """Every field file of ``time_dir`` ends with OpenFOAM's closing line: a file
    cut short by a kill or a full disk does not (the solver may never read it
    again, but the profiles do)."""
    for f in time_dir.iterdir():
        if not f.is_file():
            continue
        with open(f, "rb") as fh:
            fh.seek(max(0, f.stat().st_size - 200))
            tail = fh.read().rstrip()
        if not (tail.splitlines() or [b""])[-1].startswith(_TRAILER):
            return False
    return True


def set_aside_cut_times(case: Path) -> list[str]:
    """Every time directory > 0 of the case with a file not written whole (a run
    killed while writing it), set aside in <case>/corrupt/ (set_aside_time), as a
    resumed run does; the names of the times moved."""
    cut = [d.name for d in time_dirs(case) if float(d.name) > 0 and not written_whole(d)]
    for name in cut:
        set_aside_time(case, name)
    return cut


def latest_complete_time(case: Path, parallel: bool = False) -> Path | None:
    """The latest time directory > 0 that holds every file the one before it holds,
    each written whole (a directory cut short by a crash, a kill or a full disk is
    never restarted from; it is set aside in <case>/corrupt/).  For a decomposed
    case, processor0's times decide and an incomplete time is set aside from every
    processor."""
    roots = sorted(Path(case).glob("processor*")) if parallel else [Path(case)]
    times = [d for d in time_dirs(roots[0]) if float(d.name) > 0]
    while times:
        last = times[-1]
        ref = times[-2] if len(times) > 1 else None
        need = ({f.name for f in ref.iterdir()} if ref is not None
                else {f.name for f in (roots[0] / "0").iterdir()})
        if need <= {f.name for f in last.iterdir()} and all(
                written_whole(root / last.name) for root in roots):
            return Path(case) / last.name
        set_aside_time(case, last.name)
        times.pop()
    return None


def _steady(case: Path, rc, to_full: float):
    """(the window so far, whether the stop rule ends the run on it)."""
    try:
        t, flux = series.patch_flux(case, SOLIDS_OUTLET)
    except (FileNotFoundError, ValueError):
        return None, False
    return stop_window(t, flux * to_full, rc.stop_rule)


def _progress(log: Path, case: Path, end_time: float, wall: float, to_full: float, out) -> None:
    s = series.log_summary(log.read_text(errors="replace"))
    if s.sim_time_s <= 0:
        return
    eta = wall * (end_time - s.sim_time_s) / s.sim_time_s
    try:
        _, flux = series.patch_flux(case, SOLIDS_OUTLET)
        w = f"W = {1e3 * flux[-1] * to_full:7.1f} g/s"
    except (FileNotFoundError, ValueError, IndexError):
        w = ""
    print(f"[hopperfoam] t = {s.sim_time_s:.4f} / {end_time:g} s "
          f"({100 * s.sim_time_s / end_time:5.1f} %)  dt = {s.last_dt_s:.2e} s  {w}  "
          f"wall {wall:5.0f} s  ETA <= {hms(eta)}", file=out, flush=True)


def hms(seconds: float) -> str:
    """'1h02m03s' or '2m03s' (the status lines' ETA, which batch.whole_eta reads)."""
    seconds = int(max(seconds, 0))
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}h{m:02d}m{s:02d}s" if h else f"{m}m{s:02d}s"


def run(case: Path, out=sys.stdout) -> RunRecord:
    prepare(case)
    return solve(case, out=out)


def has_finished(case: Path) -> bool:
    """The solver's run of ``case`` ended at a steady W or at endTime (run.json)."""
    path = Path(case) / RUN_JSON
    return path.exists() and read_json(path, "run the case again").get("status") in (
        "steady", "endTime")


def resume(case: Path, out=sys.stdout) -> RunRecord:
    """Continue a stopped, killed or crashed run from its latest complete time
    directory (one cut short is removed first).  The earlier logs are kept
    (log.twoPhaseEulerFoam.resumedN), the time series join over the restart,
    and the run record adds up steps, wall time and restarts."""
    case = Path(case)
    scene = read_scene(case)
    refuse_edits(case, "`run --resume`")
    parallel = scene.run.n_procs > 1
    start = latest_complete_time(case, parallel=parallel)
    if start is None:  # stopped before its first write: nothing to go on from
        print(f"[hopperfoam] {case}: no complete time after 0 to continue from: running it "
              "again from the fill", file=out, flush=True)
        clean(case)
        return run(case, out=out)
    previous = (read_run(case, "delete it to resume from the solver's log")
                if (case / RUN_JSON).exists() else {})
    if has_finished(case):
        raise RunError(f"{case} has finished ({previous.get('reason', previous['status'])}, "
                       f"t = {previous.get('sim_time_s', float('nan')):g} s): nothing to resume; "
                       "`hopperfoam analyze` reads it again, `hopperfoam clean` and `run` start over")
    if not has_mesh(case):  # e.g. constant/polyMesh deleted by hand
        print(f"[hopperfoam] {case}: constant/polyMesh is missing: written again from "
              f"{MESH_MSH}", file=out, flush=True)
        mesh.poly_mesh_again(scene, case)
    log = case / SOLVER_LOG
    steps_before = previous.get("time_steps", 0)
    if log.exists():
        if not previous:  # killed with its driver: what the log says it did
            killed = series.log_summary(log.read_text(errors="replace"))
            steps_before = killed.time_steps
            previous = {"wall_time_s": killed.clock_time_s,
                        "cpu_time_s": killed.execution_time_s * scene.run.n_procs}
        n = 1 + len(list(case.glob(f"{log.name}.resumed*")))
        log.replace(log.with_name(f"{log.name}.resumed{n}"))
    set_stop_at(case, "endTime")
    discard_output_from(case, float(start.name),
                        f"resumed{1 + len(previous.get('resumed_from_s', []))}")
    print(f"[hopperfoam] resuming {case} from t = {start.name} s", file=out, flush=True)
    try:
        solve(case, out=out)
    finally:  # the record of the whole run, also when the resumed part fails
        record = RunRecord(**read_run(case))
        record.time_steps += steps_before
        record.wall_time_s += previous.get("wall_time_s", 0.0)
        record.cpu_time_s += previous.get("cpu_time_s", 0.0)
        record.retries = previous.get("retries", []) + record.retries
        record.resumed_from_s = [*previous.get("resumed_from_s", []), float(start.name)]
        record.write(case)
    return record


def vtk(case: Path) -> None:
    """VTK of the latest time of a case (foamToVTK), for a quick look in ParaView."""
    read_scene(case)  # a hopperfoam case
    times = [d for d in time_dirs(case) if float(d.name) > 0]
    if not times:
        raise FileNotFoundError(f"{case} has no time past 0 to show (only the mesh and the "
                                "initial fields): run it first (`hopperfoam run`)")
    shown = next((d for d in reversed(times) if written_whole(d)), None)
    if shown is None:
        raise FileNotFoundError(f"{case}: no time past 0 is written whole (the latest, "
                                f"{times[-1].name}, was cut short): `hopperfoam run --resume` "
                                "sets it aside and continues")
    if shown != times[-1]:
        print(f"[hopperfoam] {times[-1]} has a file cut short (a run stopped while writing it): "
              f"VTK of t = {shown.name} s, the latest time written whole")
    try:
        log = foam.run_step(case, ["foamToVTK", "-time", shown.name], overwrite=True)
    except BaseException:
        shutil.rmtree(Path(case) / VTK_DIR, ignore_errors=True)  # no partial VTK left
        raise
    print(f"wrote {Path(case) / VTK_DIR} (t = {shown.name} s; log: {log})")


def clean(case: Path, out=None) -> None:
    """Remove everything a run and its analysis wrote (layout.RUN_OUTPUTS,
    RUN_OUTPUT_DIRS, time directories, processor folders, logs); keep the mesh,
    0.orig and the scene.  Says what it removed."""
    case, out = Path(case), out or sys.stdout
    read_scene(case)  # refuse to clean a directory that is not a hopperfoam case
    dirs = time_dirs(case) + list(case.glob("processor*"))
    dirs += [case / d for d in RUN_OUTPUT_DIRS if (case / d).is_dir()]
    files = [case / f for f in RUN_OUTPUTS if (case / f).exists()]
    files += [f for f in case.glob("log.*") if f.name not in KEPT_LOGS]
    for d in dirs:
        shutil.rmtree(d)
    for f in files:
        f.unlink()
    set_stop_at(case, "endTime")
    n_times = sum(1 for d in dirs if d.parent == case and d.name not in RUN_OUTPUT_DIRS
                  and not d.name.startswith("processor"))
    print(f"[hopperfoam] cleaned {case}: {n_times} time director{'y' if n_times == 1 else 'ies'}"
          f", {len(files)} file(s) and {len(dirs) - n_times} folder(s) of the run removed; "
          "the mesh, 0.orig and the scene kept" if dirs or files else
          f"[hopperfoam] {case}: nothing of a run to clean", file=out, flush=True)
