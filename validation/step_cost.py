# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Where a time step's CPU goes (issue 29): the default case's step with one part
switched off or swapped at a time, beside OpenFOAM's own fluidisedBed tutorial.

Each variant is a copy of a finished default case restarted from its developed
state (time ``--from-time``) for ``--sim`` simulated seconds, with one edit of its
dictionaries (or its starting fields), run by the project's corrected build on
one core.  The cost is the solver's ExecutionTime over the steps after the
first ``SKIP`` (the start-up: reading, the first matrix set-up) per cell and step.
Most variants change the answer (a slip wall is another model): they measure
what a part costs, not whether it may go; the levers on W are judged elsewhere
(validation/paired_levers.py, validation/levers.py).  The tutorial
(multiphase/twoPhaseEulerFoam/RAS/fluidisedBed: transported Theta,
Johnson-Jackson friction, k-epsilon air, 6000 orthogonal cells) runs its own
first 500 steps with nOuter 2, and with faceMomentum as well.

    .venv/bin/python validation/step_cost.py [--case runs/grid/alpha90_fine]
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from hopperfoam import batch, foam, records, stop
from hopperfoam.folder import read_mesh, read_scene, time_dirs
from hopperfoam.layout import CONSTANT_DIR, SCENE_DICT, SYSTEM_DIR

HERE = Path(__file__).resolve().parent
SKIP = 20
"""Steps left out of the cost (the start-up)."""
TUTORIAL = "tutorials/multiphase/twoPhaseEulerFoam/RAS/fluidisedBed"


def _sub(path: Path, pattern: str, repl: str, count: int = 0) -> None:
    text = path.read_text()
    new, n = re.subn(pattern, repl, text, count=count, flags=re.M)
    if not n:
        raise ValueError(f"{path}: no {pattern!r} to edit")
    path.write_text(new)


def scene_entry(name: str, value: str) -> Callable[[Path], None]:
    return lambda case: _sub(case / CONSTANT_DIR / SCENE_DICT, rf"^({name}\s+)[^;]*;",
                             rf"\g<1>{value};")


def control(name: str, value: str) -> Callable[[Path], None]:
    return lambda case: _sub(case / SYSTEM_DIR / "controlDict", rf"^({name}\s+)[^;]*;",
                             rf"\g<1>{value};")


def no_function_objects(case: Path) -> None:
    p = case / SYSTEM_DIR / "controlDict"
    text = p.read_text()
    p.write_text(text[:text.index("\nfunctions")] + "\nfunctions {}\n")


def slip_wall(case: Path) -> None:
    start = next(d for d in time_dirs(case) if float(d.name) > 0)
    _sub(start / "U.particles", r"type\s+JohnsonJacksonWallSlip;[^}]*", "type slip;\n")


def schemes(block: str, value: str) -> Callable[[Path], None]:
    """The default of an fvSchemes block (written out, old case or new template)."""
    return lambda case: _sub(case / SYSTEM_DIR / "fvSchemes",
                             rf"^({block}\s*\{{\s*default\s+)[^;]+;", rf"\g<1>{value};")


def theta_tolerances(case: Path) -> None:
    path = case / SYSTEM_DIR / "fvSolution"
    _sub(path, r'("Theta\.\*"\s*\{[^}]*?tolerance\s+)[^;]+;', r"\g<1>1e-08;")
    _sub(path, r'("Theta\.\*"\s*\{[^}]*?relTol\s+)[^;]+;', r"\g<1>0.01;")


GAUSS = schemes("gradSchemes", "Gauss linear")
UNCORRECTED = (schemes("laplacianSchemes", "Gauss linear uncorrected"),
               schemes("snGradSchemes", "uncorrected"))


@dataclass(frozen=True)
class Variant:
    name: str
    what: str
    edits: tuple[Callable[[Path], None], ...] = ()


VARIANTS = (
    Variant("default", "the default case as it is"),
    Variant("gauss", "Gauss linear gradients instead of least squares", (GAUSS,)),
    Variant("uncorrected", "no non-orthogonal correction (exact on this orthogonal mesh)",
            UNCORRECTED),
    Variant("theta_tol", "the Theta conduction solve to 1e-8 and 1 % relative, not 1e-10",
            (theta_tolerances,)),
    Variant("no_functions", "no function objects (W, the top flux, the inventory)",
            (no_function_objects,)),
    Variant("slip_wall", "a slip wall instead of Johnson-Jackson (another model: the "
            "wall condition's cost and the flow it changes)", (slip_wall,)),
    Variant("subcycles1", "one alpha sub-cycle instead of two",
            (scene_entry("nAlphaSubCycles", "1"),)),
    Variant("outer1", "one PIMPLE outer corrector instead of two",
            (scene_entry("nOuter", "1"),)),
    Variant("co045", "Courant limits 0.45 instead of 0.3 (fewer, equally dear steps)",
            (control("maxCo", "0.45"), control("maxAlphaCo", "0.45"))),
    Variant("all_three", "gauss, uncorrected and theta_tol together",
            (GAUSS, *UNCORRECTED, theta_tolerances)),
)


def restart_copy(source: Path, dst: Path, t_from: float, sim_s: float) -> None:
    """``dst``: the dictionaries, mesh and the developed time of ``source`` at or
    before ``t_from``, set to run ``sim_s`` further and write nothing."""
    times = [d for d in time_dirs(source) if 0 < float(d.name) <= t_from + 1e-9]
    if not times:
        raise SystemExit(f"{source}: no written time in (0, {t_from:g}] s to restart from")
    start = times[-1]
    shutil.rmtree(dst, ignore_errors=True)
    dst.mkdir(parents=True)
    for part in (SYSTEM_DIR, CONSTANT_DIR, start.name):
        shutil.copytree(source / part, dst / part)
    control("endTime", f"{float(start.name) + sim_s:.9g}")(dst)
    control("stopAt", "endTime")(dst)
    control("writeControl", "timeStep")(dst)
    control("writeInterval", "1000000")(dst)


def cost_of(log: str, cells: int) -> dict:
    """Steps and the CPU per cell and step over the steps after the first SKIP."""
    cpu = [float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", log, re.M)]
    if len(cpu) <= SKIP + 1:
        raise RuntimeError(f"only {len(cpu)} steps: too few to time")
    steps = len(cpu)
    return {"steps": steps, "cpu_s": cpu[-1],
            "us_per_cell_step": 1e6 * (cpu[-1] - cpu[SKIP]) / ((steps - 1 - SKIP) * cells)}


def run_solver(case: Path, prefix: Path | None = None) -> str:
    """The solver in ``case``: the project's build, or the one installed at ``prefix``
    (a copy of an earlier native-<key> folder: bin/, lib/, lib-project/)."""
    env = foam.foam_env(case)
    if prefix is not None:
        env["PATH"] = f"{prefix / 'bin'}:{env['PATH']}"
        env["LD_LIBRARY_PATH"] = f"{prefix / 'lib'}:{prefix / 'lib-project'}:" \
                                 f"{env['LD_LIBRARY_PATH']}"
    proc = subprocess.run(["twoPhaseEulerFoam"], cwd=case, env=env, capture_output=True,
                          text=True, preexec_fn=stop.preexec)
    (case / "log.twoPhaseEulerFoam").write_text(proc.stdout + proc.stderr)
    if proc.returncode:
        raise RuntimeError(f"{case}: twoPhaseEulerFoam failed:\n{proc.stdout[-800:]}")
    return proc.stdout


def source_tree() -> Path:
    """Debian's v1912 source tree tools/build-native unpacked beside the build."""
    found = sorted((foam.native_prefix().parent / "src").glob("openfoam-*"))
    if not found:
        raise SystemExit("no OpenFOAM source tree beside the corrected build: run tools/bootstrap")
    return found[-1]


def tutorial(work: Path, face_momentum: bool) -> dict:
    src = source_tree() / TUTORIAL
    case = work / ("tutorial_faceMomentum" if face_momentum else "tutorial")
    shutil.rmtree(case, ignore_errors=True)
    shutil.copytree(src, case)
    control("endTime", "0.1")(case)                       # 500 steps of 2e-4 s
    control("writeInterval", "1")(case)
    _sub(case / SYSTEM_DIR / "fvSolution", r"nOuterCorrectors\s+3;", "nOuterCorrectors 2;")
    if face_momentum:
        _sub(case / SYSTEM_DIR / "fvSolution", r"(nCorrectors\s+1;)",
             r"\1\n    faceMomentum yes;")
    mesh_log = ""
    for tool in ("blockMesh", "setFields"):
        mesh_log += subprocess.run([tool], cwd=case, env=foam.foam_env(case),
                                   capture_output=True, text=True, check=True,
                                   preexec_fn=stop.preexec).stdout
    cells = int(re.search(r"nCells:\s*(\d+)", mesh_log).group(1))
    log = run_solver(case)
    name = "tutorial, faceMomentum" if face_momentum else "tutorial"
    return {"variant": name, "what": "OpenFOAM's fluidisedBed tutorial, nOuter 2"
            + (", faceMomentum yes" if face_momentum else ""), "cells": cells,
            **cost_of(log, cells)}


FIELDS = ["variant", "what", "cells", "steps", "cpu_s", "us_per_cell_step", "vs_default"]


def write(rows: list[dict], out: Path, command: str, source: Path, t_from: float,
          sim_s: float) -> None:
    base = next(r for r in rows if r["variant"] == "default")["us_per_cell_step"]
    for r in rows:
        r["vs_default"] = r["us_per_cell_step"] / base - 1
    records.write_csv(rows, out, FIELDS)
    lines = ["# Where a time step's CPU goes (issue 29)", "",
             f"Made by `{command}`: each variant a copy of `{source}` restarted from its "
             f"developed state at {t_from:g} s for {sim_s:g} s, one core, the project's "
             f"corrected build; CPU per cell and step over the steps after the first {SKIP} "
             "(the solver's ExecutionTime), the fastest of the rounds (`--repeat`: this "
             "machine's timings scatter by 10-30 % from run to run).  Change: against the "
             "default's cost per cell-step (the step count is in 'steps': co045 takes "
             "fewer).", "",
             "| variant | what | cells | steps | CPU (s) | us per cell-step | change |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['variant']} | {r['what']} | {r['cells']} | {r['steps']} | "
                     f"{r['cpu_s']:.1f} | {r['us_per_cell_step']:.1f} | "
                     f"{100 * r['vs_default']:+.0f} % |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/step_cost", jobs=False, report_only=False)
    ap.add_argument("--case", type=Path, default=Path("runs/grid/alpha90_fine"))
    ap.add_argument("--from-time", type=float, default=1.5)
    ap.add_argument("--sim", type=float, default=0.1, help="simulated s of every variant")
    ap.add_argument("--variants", nargs="+", default=[v.name for v in VARIANTS])
    ap.add_argument("--no-tutorial", action="store_true")
    ap.add_argument("--before-build", type=Path, default=None, metavar="PREFIX",
                    help="also the default variant with an earlier build (a native-<key> copy)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="rounds over the variants; each variant's fastest round is kept")
    ap.add_argument("--out", type=Path, default=HERE / "cost" / "step_cost.csv")
    args = ap.parse_args()
    stop.install()  # SIGTERM or Ctrl-C: the running solver ends with this script (each
    # variant is a fresh copy, so the same command starts over; nothing to resume)
    read_scene(args.case)  # a hopperfoam case, or a clear error
    cells = read_mesh(args.case)["cells"]
    timed: dict[str, list[dict]] = {}
    for rep in range(args.repeat):  # rounds over all variants: a slow spell hits one round
        for v in VARIANTS:
            if v.name not in args.variants:
                continue
            case = args.work / v.name
            restart_copy(args.case, case, args.from_time, args.sim)
            for edit in v.edits:
                edit(case)
            timed.setdefault(v.name, []).append(
                {"variant": v.name, "what": v.what, "cells": cells,
                 **cost_of(run_solver(case), cells)})
            if v.name == "default" and args.before_build:
                name = "default, build before"
                timed.setdefault(name, []).append(
                    {"variant": name, "what": f"the default with the build at "
                     f"{args.before_build} (every power by pow())", "cells": cells,
                     **cost_of(run_solver(case, args.before_build), cells)})
            print(f"[step_cost] round {rep + 1}: {v.name}: "
                  f"{timed[v.name][-1]['us_per_cell_step']:.1f} us per cell-step", flush=True)
        if not args.no_tutorial:
            for fm in (False, True):
                r = tutorial(args.work, fm)
                timed.setdefault(r["variant"], []).append(r)
                print(f"[step_cost] round {rep + 1}: {r['variant']}: "
                      f"{r['us_per_cell_step']:.1f} us", flush=True)
    # the least disturbed round of each: the machine's other work only ever adds
    rows = [min(runs, key=lambda r: r["us_per_cell_step"]) for runs in timed.values()]
    write(rows, args.out, ".venv/bin/python validation/step_cost.py " + shlex.join(
        sys.argv[1:]), args.case, args.from_time, args.sim)
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except stop.Stopped as err:  # the solver it ran has ended with it
        print(f"[step_cost] {err}: the running variant's solver ended too; run the same "
              "command again to start over", file=sys.stderr)
        sys.exit(err.exit_code)
