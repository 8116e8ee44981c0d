# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The ``hopperfoam`` command line: parsing only.  Each subcommand's options become
the arguments of one module function (pipeline.run_case, sweep.run, calibrate.command,
stability.suite, ...); a scene's options become scene.Layers."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import batch, box, calibrate, foam, pipeline, stability, stop, sweep, tables
from . import case as case_mod
from . import run as run_mod
from .lock import owned
from .scene import (
    HOPPER_SHAPES,
    LEVELS,
    MESHERS,
    Geometry,
    Layers,
    Numerics,
    load_parameter_set,
    parse_sets,
)
from .slurm import Slurm


def positive_number(text: str) -> float:
    """An option's value that must be a positive finite number (argparse names the
    option in its message): 'nan', 'inf', 0 and -1 are refused."""
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: give a positive finite number")
    return value


EPILOG = """examples:
  hopperfoam case --alpha 90 --level coarse --out runs/flat
  hopperfoam run runs/flat && hopperfoam analyze runs/flat
  hopperfoam all --alpha 90 --level smoke --out runs/smoke     # about a minute, until W is steady
  hopperfoam all --alpha 30 --level smoke --out runs/look --set run.end_time_s=0.5 \
      --set run.stop_when_steady=false --set run.steady_min_window_s=0.2  # a 0.5 s look
"""
LEVEL_HELP = ("mesh resolution: cell size at the orifice in particle diameters d = "
              + ", ".join(f"{k} {v:.3g} d" for k, v in LEVELS.items())
              + f" (default {Numerics().level}; the ladder steps by sqrt 2)")
MESHER_HELP = ("profile mesh: structured (quad blocks, every cell scaled by the level; the "
               "default) or quads (unstructured quad-dominant; the 3D mesh's)")
SHAPE_HELP = (f"hopper shape (default {Geometry().shape}): cone (axisymmetric, circular orifice "
              "of radius --R), wedge (plane wedge, slot of half-width --R, depth "
              "geometry.depth_m; --set geometry.front_back_walls=true for walls), pyramid "
              "(rectangular orifice --R x geometry.R_y_m, half-angles --alpha and "
              "geometry.alpha_y_deg; a 3D quarter)")
RESUMABLE = ("run", "all", "sweep")  # a stopped one is continued by the same line with --resume


def utf8_mode_or_reexec() -> None:
    """Run in Python's UTF-8 mode: under LC_ALL=POSIX with PYTHONUTF8=0 the text
    encoding is ASCII, and a case path with a non-ASCII letter was a UnicodeDecodeError
    (issue 42).  Re-executes this command once with -X utf8 (PYTHONUTF8=1 for the
    processes it starts) where the locale's encoding is not UTF-8."""
    import locale
    import os

    if sys.flags.utf8_mode or locale.getpreferredencoding(False).lower().replace("-", "") \
            == "utf8":
        return
    os.environ["PYTHONUTF8"] = "1"
    os.execv(sys.executable, [sys.executable, "-X", "utf8", *sys.argv])


def main(argv: list[str] | None = None) -> int:
    if argv is None:
        utf8_mode_or_reexec()
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser().parse_args(argv)
    where = getattr(args, "out", None) or getattr(args, "case", None)
    return pipeline.guarded(args.command, lambda: args.func(args), where,
                            stop.hint_resume(argv) if args.command in RESUMABLE else "")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hopperfoam", description="Granular silo/hopper discharge with OpenFOAM "
        "(twoPhaseEulerFoam, kinetic theory).", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    for add in (_add_one_case_commands, _add_sweep, _add_suites, _add_calibrate):
        add(sub)
    return parser


def _add_one_case_commands(sub) -> None:
    p = sub.add_parser("mesh", help="write and check the mesh of a scene")
    _scene_args(p)
    p.add_argument("--out", type=Path, required=True, help="directory to write (new)")
    p.set_defaults(func=lambda a: pipeline.write_mesh(layers_from_args(a).compose()[0], a.out))
    for name, what in (("case", "write a ready-to-run case (template + scene + mesh)"),
                       ("all", "case + run + analyze in one go")):
        p = sub.add_parser(name, help=what)
        _scene_args(p)
        p.add_argument("--out", type=Path, default=None,
                       help="case directory to create (default runs/<scene name>)")
        p.add_argument("--force", action="store_true",
                       help="replace --out if it already holds a hopperfoam case")
        p.set_defaults(func=_case)
        if name == "all":
            _from_fill_arg(p)
            p.add_argument("--resume", action="store_true", help="keep a finished run of the "
                           "same scene in --out, continue an unfinished one")
    p = sub.add_parser("run", help="set the fill and run the solver until W is steady")
    p.add_argument("case", type=Path, help="case directory made by `hopperfoam case`")
    p.add_argument("--resume", action="store_true", help="continue a stopped, killed or "
                   "crashed run from its latest complete time (the analysis uses all of it)")
    p.set_defaults(func=lambda a: _owned(a, run_mod.resume if a.resume else run_mod.run))
    for name, what, func in (
            ("analyze", "W, its steady window and error, mass balance -> results.json",
             lambda a: _owned(a, pipeline.analyze)),
            ("clean", "remove run output, keep mesh and scene", lambda a: _owned(a, run_mod.clean)),
            ("vtk", "write VTK of the last time for a quick look (foamToVTK)",
             lambda a: run_mod.vtk(a.case))):
        p = sub.add_parser(name, help=what)
        p.add_argument("case", type=Path, help="a hopperfoam case directory")
        p.set_defaults(func=func)


def _scene_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("scene (defaults: tools/hopperfoam/scene.py)")
    g.add_argument("--alpha", type=float, default=90.0, metavar="DEG",
                   help="hopper half-angle from the vertical, 10..90 deg (90 = flat; default 90)")
    g.add_argument("--level", choices=list(LEVELS), default=Numerics().level, help=LEVEL_HELP)
    g.add_argument("--shape", choices=list(HOPPER_SHAPES), default=None, help=SHAPE_HELP)
    g.add_argument("--mesher", choices=list(MESHERS), default=None, help=MESHER_HELP)
    g.add_argument("--3d", dest="mesh_3d", action="store_true",
                   help="full 3D mesh (quad profile revolved around a paved core) instead of "
                        "the 5 deg wedge; implies --mesher quads")
    g.add_argument("--R", type=float, default=None, metavar="M", help="orifice radius in m (0.010)")
    g.add_argument("--np", type=int, default=None, metavar="N", help="cores for the solver (1)")
    _layer_args(g)


def _layer_args(p) -> None:
    p.add_argument("--calibration", default=None, metavar="FILE",
                   help="a parameter set (a calibration TOML, e.g. "
                        "validation/prediction/calibrated.toml) over the defaults, before --set "
                        "(default: none)")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                   help="override any scene field, e.g. --set granular.drag=none (repeatable)")


def _from_fill_arg(p) -> None:
    p.add_argument("--from-fill", action="store_true",
                   help="start from the fill at rest, not from the finished run of the same "
                        "geometry that --force replaces (kept in <folder>/../previous/)")


def layers_from_args(args: argparse.Namespace) -> Layers:
    """The options of a scene command as scene.Layers (scene.compose's order)."""
    options: dict[str, dict] = {"geometry": {}, "numerics": {"level": args.level}}
    if isinstance(args.alpha, float):
        options["geometry"]["alpha_deg"] = args.alpha
    if isinstance(args.R, float):
        options["geometry"]["R_m"] = args.R
    if getattr(args, "shape", None) is not None:
        options["geometry"]["shape"] = args.shape
    if args.mesher is not None:
        options["numerics"]["mesher"] = args.mesher
    if getattr(args, "mesh_3d", False):
        options["numerics"].update(mesh_3d=True, mesher="quads")
    if args.np is not None:
        options["run"] = {"n_procs": args.np}
    path = None if args.calibration in (None, "none") else Path(args.calibration)
    return Layers(load_parameter_set(path), str(path or ""), options, parse_sets(args.set))


def _case(args) -> None:
    scene, parameters = layers_from_args(args).compose()
    args.out = Path("runs") / scene.name if args.out is None else case_mod.check_folder(args.out)
    job = pipeline.Job(scene, args.out, parameters, args.force, getattr(args, "resume", False),
                       getattr(args, "from_fill", False))
    if args.command == "all":
        pipeline.run_case(job)
    else:
        with owned(args.out, "case"):
            pipeline.write_case(job)


def _owned(args, action) -> None:
    with owned(args.case, args.command):
        action(args.case)


def _add_sweep(sub) -> None:
    p = sub.add_parser("sweep", help="one case per hopper angle (concurrently), then "
                       "W(alpha)/W90 against Brown-Richards -> CSV + PNG")
    p.add_argument("--alpha", type=float, nargs="+", default=list(sweep.ANGLES_DEG),
                   metavar="DEG", help="angles (default: 90 80 ... 10)")
    p.add_argument("--level", choices=list(LEVELS), default=Numerics().level, help=LEVEL_HELP)
    p.add_argument("--mesher", choices=list(MESHERS), default=Numerics().mesher, help=MESHER_HELP)
    p.add_argument("--shape", choices=list(HOPPER_SHAPES), default=None, help=SHAPE_HELP)
    p.add_argument("--R", type=float, nargs="+", default=None, metavar="M",
                   help="orifice radii in m (several: the flat silo over R, Beverloo / Mankoc)")
    p.add_argument("-j", "--jobs", type=int, default=None, help="cases at once (cores / --np)")
    p.add_argument("--np", type=int, default=1, help="cores per case (jobs x np cores in all)")
    p.add_argument("--work", type=Path, default=Path("runs/sweep"), help="where the cases go")
    _layer_args(p)
    p.add_argument("--resume", action="store_true", help="keep finished runs, continue cut ones")
    _from_fill_arg(p)
    p.add_argument("--start-from", type=Path, default=None, metavar="DIR",
                   help="a sweep folder of finished cases (any level) each angle starts from")
    p.add_argument("--csv", type=Path, default=None, help="table (default WORK/W_alpha.csv, WORK/"
                   "flat_R.csv with several --R, a .md beside it; "
                   "validation/prediction/W_alpha.csv: ours)")
    p.add_argument("--png", type=Path, default=None, help="plot (default: the table's, .png)")
    _scheduler_args(p, can_return=True)
    p.set_defaults(func=lambda a: sweep.command(
        a.alpha, layers_from_args(a), a.work, batch.jobs_of(a.jobs, a.np), a.R, a.resume,
        a.start_from, a.from_fill, a.csv, a.png, _command(), slurm=_slurm(a)))


def _add_suites(sub) -> None:
    p = sub.add_parser("report", help="a sweep folder's W(alpha)/W90, gamma, a, b, Eq. 7 -> CSV + PNG")
    p.add_argument("work", type=Path, help="a sweep folder (cases with results.json)")
    p.add_argument("--by", choices=["alpha", "R"], default="alpha",
                   help="alpha: W(alpha) against Brown-Richards (default); R: the flat silo "
                        "against the orifice radius (Beverloo, Mankoc, gamma(R))")
    p.add_argument("--csv", type=Path, default=None, help="table (WORK/W_alpha.csv, WORK/flat_R.csv)")
    p.set_defaults(func=lambda a: tables.report_command(a.work, a.by, a.csv, _command()))
    p = sub.add_parser("stability", help="stiff and extreme cases, their verdicts -> stability.md")
    p.add_argument("--level", choices=list(LEVELS), default="smoke", help="mesh level (smoke)")
    p.add_argument("--end-time", type=positive_number, default=1.0, metavar="S",
                   help="per case (1 s)")
    p.add_argument("--cases", nargs="+", default=list(stability.NAMES), metavar="NAME",
                   choices=stability.NAMES, help="some of the cases (default: all)")
    p.add_argument("-j", "--jobs", type=int, default=None, help="cases at once (default: cores)")
    p.add_argument("--work", type=Path, default=Path("runs/stability"), help="where the cases go")
    p.add_argument("--csv", type=Path, default=None, help="the table (WORK/stability.csv)")
    _scheduler_args(p)
    p.set_defaults(func=lambda a: stability.suite(a.level, a.end_time, a.work, batch.jobs_of(
        a.jobs), a.cases, a.csv or a.work / "stability.csv", _command(), slurm=_slurm(a)))
    p = sub.add_parser("box", help="the solver's kinetic-theory closures against their formulas")
    p.add_argument("--work", type=Path, default=Path("runs/box"), help="where the boxes go")
    p.add_argument("--md", type=Path, default=None, help="the report (WORK/models_box.md)")
    p.add_argument("--gamma-dot", type=positive_number, default=10.0, metavar="1/S",
                   help="shear rate (10)")
    p.set_defaults(func=lambda a: box.command(a.work, a.md or a.work / "models_box.md", a.gamma_dot))
    p = sub.add_parser("env", help="print the shell exports under which twoPhaseEulerFoam is "
                       "the project's corrected build: eval \"$(hopperfoam env)\"")
    p.add_argument("--build", choices=foam.BUILDS, default="native", help="native (default): "
                   "the corrected build; stock: Debian's binaries")
    p.set_defaults(func=lambda a: print(foam.shell_exports(a.build), end=""))


def _add_calibrate(sub) -> None:
    p = sub.add_parser("calibrate", help="fix the open parameters on the flat silo (screening, a "
                       "surrogate's minimum, run and corrected at --level) -> calibrated.toml")
    p.add_argument("--level", choices=list(LEVELS), default=Numerics().level,
                   help="resolution of the calibrated runs and the check over R (%(default)s)")
    p.add_argument("--screen-level", choices=list(LEVELS), default="coarse",
                   help="resolution of the screening runs (rank and surrogate; %(default)s)")
    p.add_argument("--parameters", nargs="+", default=list(calibrate.DEFAULT_PARAMETERS),
                   choices=list(calibrate.PARAMETERS), metavar="NAME",
                   help="parameters to fix (default: what the flat silo identifies, %(default)s)")
    p.add_argument("--check-R", type=float, nargs="*", default=list(calibrate.CHECK_RADII_M),
                   metavar="M", help="radii in m of the check over R (none given: no check)")
    p.add_argument("--switches", nargs="+", default=[], metavar="NAME",
                   choices=list(calibrate.SWITCHES), help="two-valued choices to screen as well")
    p.add_argument("-j", "--jobs", type=int, default=None, help="runs at once (default: cores)")
    p.add_argument("--work", type=Path, default=Path("runs/calibrate"), help="where the runs go")
    p.add_argument("--out", type=Path, default=None, help="the set (WORK/calibrated.toml)")
    _scheduler_args(p)
    p.set_defaults(func=lambda a: calibrate.command(
        a.work, a.level, a.parameters, batch.jobs_of(a.jobs), a.screen_level, tuple(a.switches),
        tuple(a.check_R), a.out or a.work / "calibrated.toml", _command(), slurm=_slurm(a)))


def _scheduler_args(p, can_return: bool = False) -> None:
    g = p.add_argument_group("where the cases run (hopperfoam.slurm)")
    g.add_argument("--scheduler", choices=["local", "slurm"], default="local", help="local: "
                   "processes here, -j at once (default); slurm: one sbatch --array task a case")
    for name in ("partition", "time", "account"):
        g.add_argument(f"--{name}", default="", help=f"with slurm: sbatch --{name} (e.g. 2:00:00)"
                       if name == "time" else f"with slurm: sbatch --{name}")
    if can_return:
        g.add_argument("--no-wait", action="store_true", help="with slurm: print the job id, return")


def _slurm(args) -> Slurm | None:
    return None if args.scheduler == "local" else Slurm(
        args.partition, args.time, args.account, wait=not getattr(args, "no_wait", False))


def _command() -> str:
    return "hopperfoam " + " ".join(sys.argv[1:])


if __name__ == "__main__":
    sys.exit(main())
