# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""One case from its scene to its results: write the case, run it, analyse it.

:func:`run_case` is what ``hopperfoam all`` does in-process, and what sweep,
calibrate, stability and the validation scripts do for each of their cases in a
process of its own (:func:`start`), so that a crash of one case cannot take the
driver or the other cases down.  The case's :class:`Job` (its Scene, the source
of each parameter and the restart choices) is serialised once, to
``<folder>.job.json`` (layout.JOB_SUFFIX) beside the case folder, and ``python -m hopperfoam.pipeline
JOB`` runs it: no CLI strings in between.

Each call holds the case folder's lock (hopperfoam.lock) while it works.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from . import case as case_mod
from . import mesh, results, stop
from . import run as run_mod
from .foam import FoamError
from .folder import has_mesh, read_results
from .layout import JOB_SUFFIX, PARAMETERS_JSON, RESULTS_JSON, SCENE_JSON, W_CSV, W_PNG
from .lock import CaseBusy, owned
from .records import CorruptRecord, read_json, write_json
from .reference import W90_ERR_G_S, W90_SHAPE, measured_W_g_s
from .run import RunError
from .scene import Scene, SceneError, compose, layers_line
from .slurm import SlurmError

EXPECTED_ERRORS = (SceneError, FoamError, RunError, CaseBusy, CorruptRecord, SlurmError,
                   FileExistsError, FileNotFoundError)
"""What a wrong input, a missing tool or a failed run raises: told in one line."""


@dataclass(frozen=True)
class Job:
    """One case to make: a scene, the folder, and how to treat a folder that exists."""

    scene: Scene
    out: Path
    parameters: dict[str, dict] = field(default_factory=dict)
    """Each scene field's value and source (scene.compose's table); empty: all
    fields counted as the scene's own ('default' where it equals Scene())."""
    force: bool = False
    """Replace a folder that holds a hopperfoam case."""
    resume: bool = False
    """Keep a finished run of the same scene, continue one cut short."""
    from_fill: bool = False
    """Start from the fill at rest even where ``force`` replaces a finished run of the
    same geometry and model (else that run starts this one: run.keep_previous)."""

    def to_dict(self) -> dict:
        return {"scene": self.scene.to_dict(), "out": str(self.out), "parameters": self.parameters,
                "force": self.force, "resume": self.resume, "from_fill": self.from_fill}

    @classmethod
    def from_dict(cls, data: dict) -> Job:
        return cls(Scene.from_dict(data["scene"]), Path(data["out"]), data.get("parameters", {}),
                   bool(data.get("force")), bool(data.get("resume")), bool(data.get("from_fill")))


def job_path(out: Path) -> Path:
    """Where a case's job is written for its own process: beside the folder."""
    return Path(out).with_name(Path(out).name + JOB_SUFFIX)


def write_mesh(scene: Scene, folder: Path, out=None) -> None:
    """The mesh of ``scene`` alone (``hopperfoam mesh``) in a new folder, with its checks."""
    out = out or sys.stdout
    folder = Path(folder)
    if folder.exists() and any(folder.iterdir()):
        raise FileExistsError(f"{folder} exists and is not empty")
    rep = mesh.build(scene, folder)
    print(f"mesh {folder}: {rep.cells} cells, max non-orthogonality "
          f"{rep.max_non_orthogonality_deg:.1f} deg, max skewness {rep.max_skewness:.2f}, "
          f"volume error {100 * rep.volume_error:.3f} %", file=out)


def write_case(job: Job, keep_previous: bool = False, out=None) -> Scene:
    """Write the case folder of ``job`` (template, scene, mesh, parameters.json);
    returns the scene written (with run.start_from set where ``keep_previous``
    keeps the folder's finished run to start from)."""
    out = out or sys.stdout
    scene, folder = job.scene, Path(job.out)
    parameters = job.parameters or compose(options=_as_options(scene))[1]
    if job.force and folder.is_symlink():
        raise FileExistsError(f"{folder} is a symbolic link (to {folder.resolve()}): --force "
                              "replaces a case folder, not a link: give the folder itself "
                              f"(--out {folder.resolve()}) or a new --out")
    if job.force and folder.is_dir() and any(folder.iterdir()) \
            and not (folder / SCENE_JSON).exists():
        raise FileExistsError(f"{folder} is not a hopperfoam case (no {SCENE_JSON}): --force "
                              "replaces only a case folder, never another one: choose a new "
                              "--out, or empty this one yourself")
    if job.force and (folder / SCENE_JSON).exists():
        if keep_previous and not job.from_fill and not scene.run.start_from:
            scene = run_mod.keep_previous(folder, scene)
            if scene.run.start_from:
                print(f"case {folder}: its finished run of the same geometry is kept in "
                      f"{scene.run.start_from} and starts this one (a developed start; "
                      "--from-fill for the fill at rest)", file=out)
        if folder.exists():
            shutil.rmtree(folder)
    rep = case_mod.write(scene, folder)
    write_json(folder / PARAMETERS_JSON, parameters)
    print(f"case {folder} ({scene.name}): {rep.cells} cells, "
          f"e_eff = {scene.material.e_eff:.4f}", file=out)
    print(f"case {folder}: parameters {layers_line(parameters)}", file=out)
    if scene.run.stop_when_steady and scene.run.end_time_s < scene.run.min_window_s:
        print(f"case {folder}: warning: run.end_time_s = {scene.run.end_time_s:g} s is "
              f"shorter than the steady window ({scene.run.min_window_s:g} s): the run will "
              "end before W can be measured; raise end_time_s, or set "
              "run.stop_when_steady=false and a shorter run.steady_min_window_s",
              file=sys.stderr)
    return scene


def _as_options(scene: Scene) -> dict[str, dict]:
    """The fields of ``scene`` that differ from the defaults, as a layer."""
    base, mine = Scene().to_dict(), scene.to_dict()
    return {g: {k: v for k, v in fields.items() if base[g][k] != v}
            for g, fields in mine.items()}


def run_case(job: Job, out=None) -> dict:
    """case + run + analysis of ``job`` in its folder, holding the folder's lock;
    returns the results (results.json).  A finished run of the same scene is kept
    under ``resume``, one cut short continues."""
    out = out or sys.stdout
    t0 = time.monotonic()
    folder = case_mod.check_folder(job.out)
    with owned(folder, "all"):
        if job.resume and finished(folder, job.scene):
            print(f"case {folder} ({job.scene.name}): a finished run of this scene: kept",
                  file=out)
            return read_results(folder)
        if job.resume and resumable(folder, job.scene):
            if run_mod.has_finished(folder):  # run, but not analysed
                print(f"case {folder} ({job.scene.name}): its run has finished: analysing it",
                      file=out)
            else:
                print(f"case {folder} ({job.scene.name}): resuming its unfinished run", file=out)
                run_mod.resume(folder, out=out)
            return analyze(folder, time.monotonic() - t0, out)
        if job.resume and same_scene(folder, job.scene) and has_mesh(folder):
            # written (a stop before its first write, or `case` alone): run.resume runs
            # a case with no time past 0 from the fill
            print(f"case {folder} ({job.scene.name}): written, but no time past 0 to go on "
                  "from: running it from the fill", file=out)
            run_mod.resume(folder, out=out)
            return analyze(folder, time.monotonic() - t0, out)
        write_case(job, keep_previous=True, out=out)
        run_mod.run(folder, out=out)
        return analyze(folder, time.monotonic() - t0, out)


def analyze(case: Path, total_wall_s: float | None = None, out=None) -> dict:
    """W, its window and error, the outlet analysis -> results.json; a summary printed."""
    out = out or sys.stdout
    res = results.analyze(case)
    print(f"{case}: {results.summary_line(res)}", file=out)
    ref = measured_W_g_s(res["alpha_deg"], res["R_m"], res.get("hopper_shape", W90_SHAPE))
    if ref is not None:
        print(f"  measured (seed 002, flat, R = 10 mm): {ref} +- {W90_ERR_G_S} g/s; "
              f"this run / measured = {res['W_g_s'] / ref:.3f}", file=out)
    if total_wall_s is not None:
        print(f"  total wall time (mesh + run + analysis): {total_wall_s:.0f} s", file=out)
    print(f"  wrote {case / RESULTS_JSON}, {case / W_CSV}, {case / W_PNG}", file=out)
    return res


def same_scene(case: Path, scene: Scene) -> bool:
    return (case / SCENE_JSON).exists() and \
        read_json(case / SCENE_JSON) == json.loads(json.dumps(scene.to_dict()))


def finished(case: Path, scene: Scene) -> bool:
    """``case`` holds a finished and analysed run of exactly ``scene`` (a results.json
    that reads and has W; a damaged one is not a finished run)."""
    path = case / RESULTS_JSON
    if not (path.exists() and same_scene(case, scene)):
        return False
    try:
        return "W_g_s" in read_json(path)
    except CorruptRecord:
        return False


def resumable(case: Path, scene: Scene) -> bool:
    """``case`` holds a run of exactly ``scene`` with a complete time to go on from."""
    return same_scene(case, scene) and \
        run_mod.latest_complete_time(case, scene.run.n_procs > 1) is not None


def write_job(job: Job) -> Path:
    """``job`` serialised for the case's own process; returns its file."""
    path = job_path(job.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_json(path, job.to_dict())
    return path


def start(job: Job, log: Path, env: dict[str, str] | None = None) -> subprocess.Popen:
    """:func:`run_case` of ``job`` in a process of its own, its output to ``log``."""
    path = write_job(job)
    cmd = [sys.executable, "-m", "hopperfoam.pipeline", str(path)]
    log.write_text(" ".join(cmd) + "\n")
    with open(log, "a") as fh:  # the child keeps its own descriptor
        return subprocess.Popen(cmd, stdout=fh, stderr=subprocess.STDOUT,
                                env={**os.environ, **env} if env else None,
                                preexec_fn=stop.preexec)


def guarded(command: str, action: Callable[[], object], where: Path | None = None,
            resume: str = "") -> int:
    """``action()``'s exit code (what it returns if an int, else 0); an expected
    failure told in one line on stderr (``hopperfoam COMMAND: error: ...``, exit 2)
    instead of a traceback; a stop signal (hopperfoam.stop) told with how to
    continue (``resume``, a command line), exit 128 + the signal."""
    stop.install()
    try:
        code = action()
        return code if isinstance(code, int) else 0
    except stop.Stopped as stopped:  # what it started has ended (stop.end on the way out)
        print(f"hopperfoam {command}: {stopped}; nothing it started is still running"
              f"{f'; `{resume}` continues' if resume else ''}", file=sys.stderr)
        return stopped.exit_code
    except EXPECTED_ERRORS as err:
        print(f"hopperfoam {command}: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # a read-only or full disk, a directory where a file belongs
        where = err.filename or where
        print(f"hopperfoam {command}: error: {err.strerror or err}"
              f"{f': {where}' if where else ''} (check the folder's "
              "permissions and free space)", file=sys.stderr)
        return 2


def main(argv: list[str] | None = None) -> int:
    """``python -m hopperfoam.pipeline JOB.json``: run the job a driver wrote."""
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m hopperfoam.pipeline JOB.json (written by pipeline.start)",
              file=sys.stderr)
        return 2

    def action() -> int:
        run_case(Job.from_dict(read_json(Path(args[0]), "start the case again from its driver")))
        return 0

    return guarded("all", action, Path(args[0]))  # its driver says how to continue


if __name__ == "__main__":
    sys.exit(main())
