"""The ``hopperfoam`` command: mesh, case, run, analyze, all (the four in a row), sweep,
report, vtk, env, clean."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import shutil
import sys
import time
from pathlib import Path

from . import REPO, foam, report
from . import case as case_mod
from . import mesh as mesh_mod
from . import run as run_mod
from . import sweep as sweep_mod
from .foam import FoamError
from .layout import PARAMETERS_JSON
from .lock import CaseBusy, owned
from .records import CorruptRecord, read_json, write_json
from .reference import W90_ERR_G_S, measured_W_g_s
from .run import RunError
from .scene import LEVELS, MESHERS, Numerics, Scene, SceneError, compose, load_parameter_set

EPILOG = """examples:
  hopperfoam case --alpha 90 --level coarse --out runs/flat
  hopperfoam run runs/flat && hopperfoam analyze runs/flat
  hopperfoam all --alpha 90 --level smoke --out runs/smoke     # about a minute, until W is steady
  hopperfoam all --alpha 30 --level smoke --out runs/look --set run.end_time_s=0.5 \
      --set run.stop_when_steady=false --set run.steady_min_window_s=0.2  # a 0.5 s look
"""


def _scene_args(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("scene (defaults: seed 002, see tools/hopperfoam/scene.py)")
    g.add_argument("--alpha", type=float, default=90.0, metavar="DEG",
                   help="hopper half-angle from the vertical, 10..90 deg (90 = flat bottom; default 90)")
    g.add_argument("--level", choices=list(LEVELS), default=Numerics().level,
                   help="mesh resolution: cell size at the orifice in particle diameters d = "
                        + ", ".join(f"{k} {v:g} d" for k, v in LEVELS.items())
                        + f" (default {Numerics().level}; cells below 1 d are outside the "
                        "continuum model: subgrain needs --set numerics.allow_subgrain_cells=true; "
                        "validation/error_vs_runtime.md)")
    g.add_argument("--mesher", choices=list(MESHERS), default=None,
                   help="profile mesh: quads (unstructured quad-dominant, any angle 10..90; the "
                        "default) or blocks (transfinite, orthogonal at 90 deg, fails checkMesh "
                        "on steep cones)")
    g.add_argument("--3d", dest="mesh_3d", action="store_true",
                   help="full 3D mesh (quad profile revolved around an O-grid core) "
                        "instead of the 5 deg wedge; implies --mesher quads")
    g.add_argument("--R", type=float, default=None, metavar="M",
                   help="orifice radius in m (default 0.010)")
    g.add_argument("--np", type=int, default=None, metavar="N",
                   help="cores for the solver (decomposePar + mpirun; default 1)")
    g.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                   help="override any scene field, e.g. --set granular.drag=none "
                        "--set run.end_time_s=1.5 (repeatable)")
    _calibration_arg(g)


def _calibration_arg(p) -> None:
    p.add_argument("--calibration", default=None, metavar="FILE|none",
                   help="calibrated parameter set, applied before --set (default "
                        "validation/calibrated.toml when it exists; none: the literature "
                        "defaults of tools/hopperfoam/scene.py)")


def calibration_path(arg: str | None) -> Path | None:
    """The calibration file an option names (None: the literature defaults)."""
    from . import calibrate

    if arg is None:
        return calibrate.default_path()
    return None if arg == "none" else Path(arg)


def _out_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, default=None,
                   help="case directory to create (default runs/<scene name>)")
    p.add_argument("--force", action="store_true",
                   help="replace --out if it already holds a hopperfoam case")


def _from_fill_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--from-fill", action="store_true",
                   help="start from the fill at rest even where --force replaces a finished "
                        "run of the same geometry (by default that run is kept in "
                        "<folder>/../previous/ and its developed fields start the new one)")


def scene_from_args(args: argparse.Namespace) -> Scene:
    return composed_from_args(args)[0]


def composed_from_args(args: argparse.Namespace) -> tuple[Scene, dict[str, dict]]:
    """The scene of the options, layered by scene.compose: the defaults, the
    parameter set (--calibration), the options, --set; and each field's source."""
    options: dict[str, dict] = {"geometry": {"alpha_deg": args.alpha},
                                "numerics": {"level": args.level}}
    if args.R is not None:
        options["geometry"]["R_m"] = args.R
    if args.mesher is not None:
        options["numerics"]["mesher"] = args.mesher
    if args.np is not None:
        options["run"] = {"n_procs": args.np}
    if args.mesh_3d:
        options["numerics"].update(mesh_3d=True, mesher="quads")
    path = calibration_path(args.calibration)
    base = Scene()
    sets: dict[str, dict] = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        group, _, name = key.partition(".")
        if not sep or not name or not hasattr(base, group):
            raise SceneError(f"--set {item!r}: expected GROUP.FIELD=VALUE, GROUP one of "
                             "geometry, material, granular, numerics, run")
        fields = {f.name: f for f in dataclasses.fields(getattr(base, group))}
        if name not in fields:
            raise SceneError(f"--set {item!r}: {group} has no field {name!r}; "
                             f"fields: {', '.join(fields)}")
        sets.setdefault(group, {})[name] = _parse_value(value)
    return compose(load_parameter_set(path), str(path) if path else "", options, sets)


def layers_line(parameters: dict[str, dict]) -> str:
    """Which layers made the scene: 'defaults + parameter set X + option (2) + --set (1)'."""
    counts: dict[str, int] = {}
    for entry in parameters.values():
        if entry["source"] != "default":
            counts[entry["source"]] = counts.get(entry["source"], 0) + 1
    return " + ".join(["defaults (tools/hopperfoam/scene.py)",
                       *(f"{name} ({n} field{'s' if n > 1 else ''})" for name, n in counts.items())])


def _parse_value(text: str):
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        return text


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="hopperfoam", description="Granular silo/hopper discharge with OpenFOAM "
        "(twoPhaseEulerFoam, kinetic theory).", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("mesh", help="write and check the wedge mesh of a scene")
    _scene_args(p)
    p.add_argument("--out", type=Path, required=True, help="directory to write (new)")

    p = sub.add_parser("case", help="write a ready-to-run case (template + scene + mesh)")
    _scene_args(p)
    _out_args(p)

    p = sub.add_parser("run", help="set the fill and run the solver until W is steady")
    p.add_argument("case", type=Path, help="case directory made by `hopperfoam case`")
    p.add_argument("--resume", action="store_true",
                   help="continue a stopped, killed or crashed run from its latest complete "
                   "time directory (the analysis uses the whole history)")

    p = sub.add_parser("analyze", help="W, its steady window and error, mass balance -> results.json")
    p.add_argument("case", type=Path, help="a case that has run")

    p = sub.add_parser("clean", help="remove run output, keep mesh and scene")
    p.add_argument("case", type=Path, help="a hopperfoam case directory")

    p = sub.add_parser("vtk", help="write VTK of the last time for a quick look (foamToVTK)")
    p.add_argument("case", type=Path, help="a case that has run")

    p = sub.add_parser("sweep", help="one case per hopper angle (concurrently), then "
                       "W(alpha)/W90 against Brown-Richards -> CSV + PNG")
    p.add_argument("--alpha", type=float, nargs="+", default=list(sweep_mod.ANGLES_DEG),
                   metavar="DEG", help="angles (default: 90 80 ... 10)")
    p.add_argument("--level", choices=list(LEVELS), default=Numerics().level,
                   help=f"mesh resolution level of every case (default {Numerics().level})")
    p.add_argument("--mesher", choices=list(MESHERS), default="quads",
                   help="profile mesh for every angle (default quads: one method at all angles)")
    p.add_argument("--R", type=float, nargs="+", default=None, metavar="M",
                   help="orifice radii in m (several: the flat-silo Beverloo / Mankoc / "
                   "gamma(R) study, table validation/flat_R.csv by default)")
    p.add_argument("-j", "--jobs", type=int, default=None,
                   help="cases at once (default: cores / --np)")
    p.add_argument("--np", type=int, default=1, help="cores per case (jobs x np cores in all)")
    p.add_argument("--work", type=Path, default=Path("runs/sweep"), help="where the cases go")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                   help="scene override passed to every case")
    _calibration_arg(p)
    p.add_argument("--resume", action="store_true",
                   help="keep a case whose folder holds a finished run of the same scene, "
                        "continue one cut short (a session's end), run the others")
    _from_fill_arg(p)
    p.add_argument("--start-from", type=Path, default=None, metavar="DIR",
                   help="a sweep folder of finished cases (any level): each angle starts from "
                        "its case there (run.start_from, a developed start) instead of the "
                        "fill at rest; an angle without one starts from the fill")
    p.add_argument("--csv", type=Path, default=None,
                   help="table (default validation/W_alpha.csv, or validation/flat_R.csv "
                   "with several --R; a .md with the command is written beside it)")
    p.add_argument("--png", type=Path, default=None,
                   help="plot (default: the table's name with .png)")

    p = sub.add_parser("report", help="across-angle tables and figures of a sweep folder: "
                       "W(alpha)/W90, gamma, a, b, phi_c, Eq. 7 closure -> CSV + PNG")
    p.add_argument("work", type=Path, help="a sweep folder (cases with results.json)")
    p.add_argument("--by", choices=["alpha", "R"], default="alpha",
                   help="alpha: W(alpha) against Brown-Richards (default); R: the flat silo "
                   "against the orifice radius (Beverloo, Mankoc, gamma(R))")
    p.add_argument("--csv", type=Path, default=None,
                   help="table (default WORK/W_alpha.csv or WORK/flat_R.csv; a .md with the "
                   "command beside it)")

    p = sub.add_parser("stability", help="the stability suite: stiff and extreme cases with "
                       "their verdicts -> validation/stability.{csv,md}")
    p.add_argument("--level", choices=list(LEVELS), default="smoke")
    p.add_argument("--end-time", type=float, default=1.0, metavar="S",
                   help="simulated time per case (default 1 s)")
    p.add_argument("--cases", nargs="+", default=None, metavar="NAME",
                   help="some of the cases (default: all)")
    p.add_argument("-j", "--jobs", type=int, default=None, help="cases at once (default: cores)")
    p.add_argument("--work", type=Path, default=Path("runs/stability"))
    p.add_argument("--csv", type=Path, default=Path("validation/stability.csv"))

    p = sub.add_parser("box", help="check the kinetic-theory closures the solver computes "
                       "against their formulas, in a sheared box (every model set)")
    p.add_argument("--work", type=Path, default=Path("runs/box"))
    p.add_argument("--md", type=Path, default=Path("validation/models_box.md"))
    p.add_argument("--gamma-dot", type=float, default=10.0, metavar="1/S",
                   help="shear rate of the box (default 10 1/s)")

    p = sub.add_parser("calibrate", help="fix the open parameters on the flat silo (screening, "
                       "then the minimum of J on a screened surrogate, run and corrected at "
                       "--level) -> validation/calibrated.toml")
    p.add_argument("--level", choices=list(LEVELS), default=Numerics().level,
                   help="resolution of the calibrated runs and the check over R (default: "
                        "the sweep's level, %(default)s, from validation/error_vs_runtime.md)")
    p.add_argument("--screen-level", choices=list(LEVELS), default="coarse",
                   help="resolution of the screening runs, which only rank the parameters "
                        "and shape the surrogate (default %(default)s)")
    p.add_argument("--parameters", nargs="+", default=None, metavar="NAME",
                   help="parameters to fix (default: what the flat silo identifies, "
                        "tools/hopperfoam/calibrate.py DEFAULT_PARAMETERS; any of PARAMETERS)")
    p.add_argument("--check-R", type=float, nargs="*", default=None, metavar="M",
                   help="orifice radii in m of the check over R (default 0.006 0.008 0.012 "
                        "0.015; none given: skip it, e.g. to rewrite the files from finished runs)")
    p.add_argument("--switches", nargs="+", default=[], metavar="NAME",
                   help="two-valued choices to screen as well (of tools/hopperfoam/calibrate.py "
                        "SWITCHES: drag; default none, see there why)")
    p.add_argument("-j", "--jobs", type=int, default=None, help="runs at once (default: cores)")
    p.add_argument("--work", type=Path, default=Path("runs/calibrate"))
    p.add_argument("--out", type=Path, default=Path("validation/calibrated.toml"))

    p = sub.add_parser("env", help="print the shell exports under which twoPhaseEulerFoam is "
                       "the project's corrected build: eval \"$(hopperfoam env)\"")
    p.add_argument("--build", choices=foam.BUILDS, default="native",
                   help="native (default): the corrected build; stock: Debian's binaries")

    p = sub.add_parser("all", help="case + run + analyze in one go")
    _scene_args(p)
    _out_args(p)
    _from_fill_arg(p)
    p.add_argument("--resume", action="store_true",
                   help="if --out holds an unfinished run of the same scene, continue it "
                        "from its latest complete time instead of starting again")

    return parser


OWNED = {"case": "out", "all": "out", "run": "case", "analyze": "case", "clean": "case"}
"""The commands that write into one case folder (and the argument naming it): each
holds the folder's lock (hopperfoam.lock) while it works."""


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command in OWNED:
            if args.command in ("case", "all") and args.out is None:
                args.out = Path("runs") / scene_from_args(args).name
            with owned(getattr(args, OWNED[args.command]), args.command):
                return _dispatch(args)
        return _dispatch(args)
    except (SceneError, FoamError, RunError, CaseBusy, CorruptRecord, FileExistsError,
            FileNotFoundError) as err:
        print(f"hopperfoam {args.command}: error: {err}", file=sys.stderr)
        return 2
    except OSError as err:  # a read-only or full disk, a directory where a file belongs
        where = err.filename or getattr(args, OWNED.get(args.command, ""), None)
        print(f"hopperfoam {args.command}: error: {err.strerror or err}"
              f"{f': {where}' if where else ''} (check the folder's "
              "permissions and free space)", file=sys.stderr)
        return 2


def _dispatch(args: argparse.Namespace) -> int:
    t0 = time.monotonic()
    if args.command == "mesh":
        scene = scene_from_args(args)
        if args.out.exists() and any(args.out.iterdir()):
            raise FileExistsError(f"{args.out} exists and is not empty")
        rep = mesh_mod.build(scene, args.out)
        print(f"mesh {args.out}: {rep.cells} cells, max non-orthogonality "
              f"{rep.max_non_orthogonality_deg:.1f} deg, max skewness {rep.max_skewness:.2f}, "
              f"volume error {100 * rep.volume_error:.3f} %")
    elif args.command in ("case", "all"):
        scene, parameters = composed_from_args(args)
        if args.out is None:
            args.out = Path("runs") / scene.name
        if args.command == "all" and args.resume and _finished(args.out, scene):
            print(f"case {args.out} ({scene.name}): a finished run of this scene: kept")
            return 0
        if args.command == "all" and args.resume and _resumable(args.out, scene):
            if run_mod.has_finished(args.out):  # run, but not analysed
                print(f"case {args.out} ({scene.name}): its run has finished: analysing it")
                _analyze(args.out, time.monotonic() - t0)
                return 0
            print(f"case {args.out} ({scene.name}): resuming its unfinished run")
            run_mod.resume(args.out)
            _analyze(args.out, time.monotonic() - t0)
            return 0
        if args.force and (args.out / case_mod.SCENE_JSON).exists():
            if args.command == "all" and not args.from_fill and not scene.run.start_from:
                scene = run_mod.keep_previous(args.out, scene)
                if scene.run.start_from:
                    print(f"case {args.out}: its finished run of the same geometry is kept in "
                          f"{scene.run.start_from} and starts this one (a developed start; "
                          "--from-fill for the fill at rest)")
            if args.out.exists():
                shutil.rmtree(args.out)
        rep = case_mod.write(scene, args.out)
        write_json(args.out / PARAMETERS_JSON, parameters)
        print(f"case {args.out} ({scene.name}): {rep.cells} cells, "
              f"e_eff = {scene.material.e_eff:.4f}")
        print(f"case {args.out}: parameters {layers_line(parameters)}")
        if scene.run.stop_when_steady and scene.run.end_time_s < scene.run.min_window_s:
            print(f"case {args.out}: warning: run.end_time_s = {scene.run.end_time_s:g} s is "
                  f"shorter than the steady window ({scene.run.min_window_s:g} s): the run will "
                  "end before W can be measured; raise end_time_s, or set "
                  "run.stop_when_steady=false and a shorter run.steady_min_window_s",
                  file=sys.stderr)
        if args.command == "all":
            run_mod.run(args.out)
            _analyze(args.out, time.monotonic() - t0)
    elif args.command == "run":
        (run_mod.resume if args.resume else run_mod.run)(args.case)
    elif args.command == "analyze":
        _analyze(args.case, None)
    elif args.command == "clean":
        run_mod.clean(args.case)
    elif args.command == "vtk":
        case_mod.read_scene(args.case)  # a hopperfoam case
        log = foam.run_step(args.case, ["foamToVTK", "-latestTime"], overwrite=True)
        print(f"wrote {args.case / 'VTK'} (log: {log})")
    elif args.command == "sweep":
        extra = ["--mesher", args.mesher, "--np", str(args.np)]
        cal = calibration_path(args.calibration)
        extra += ["--calibration", str(cal.resolve()) if cal else "none"]
        from . import calibrate
        print(f"[sweep] calibration: {cal or calibrate.none_reason()}", flush=True)
        extra += [a for item in args.set for a in ("--set", item)]
        extra += ["--from-fill"] if args.from_fill else []
        t0 = time.monotonic()
        jobs = args.jobs or max(1, (os.cpu_count() or 1) // args.np)
        by_size = args.R is not None and len(args.R) > 1
        args.csv = args.csv or Path("validation/flat_R.csv" if by_size else "validation/W_alpha.csv")
        args.png = args.png or args.csv.with_suffix(".png")
        if args.start_from is not None and not args.start_from.is_dir():
            raise SceneError(f"--start-from {args.start_from}: no such folder (give a sweep "
                             "folder of finished cases, e.g. runs/sweep)")
        cases = sweep_mod.run(args.alpha, args.level, args.work, jobs, extra, radii_m=args.R,
                              resume=args.resume, start_from=args.start_from)
        if by_size:
            return _orifice_report(cases, args, f"flat silo, {args.level}")
        rows = sweep_mod.table(cases)
        cal_name = str(cal) if cal else "none (literature defaults)"
        _angle_report(rows, args.csv, args.png, time.monotonic() - t0,
                      f"{args.level}, {args.mesher}, calibration {cal.name if cal else 'none'}",
                      cal_name)
        for r in rows:
            print(f"  alpha {r['alpha_deg']:4g}: {r['status']:6s} W = {r['W_g_s']:7.1f} +- "
                  f"{r['W_err_g_s']:4.1f} g/s  W/W90 = {r['W_over_W90']:.3f}  "
                  f"Brown-Richards {r['brown_richards_ratio']:.3f}  solver wall "
                  f"{r['wall_time_s']:.0f} s, CPU {r['cpu_time_s']:.0f} s")
        return 0 if all(r["status"] == "done" for r in rows) else 1
    elif args.command == "report" and args.by == "R":
        args.csv = args.csv or args.work / "flat_R.csv"
        args.png = args.csv.with_suffix(".png")
        return _orifice_report(sweep_mod.collect(args.work), args, f"flat silo, {args.work}")
    elif args.command == "report":
        rows = sweep_mod.table(sweep_mod.collect(args.work))
        csv_path = args.csv or args.work / "W_alpha.csv"
        for r in rows:
            print(f"  alpha {r['alpha_deg']:4g}: W/W90 = {r['W_over_W90']:.3f}  a = {r['a']:.3f}  "
                  f"b = {r['b']:.3f}  phi_c = {r['phi_c']:.3f}  gamma = {r['gamma_integral']:.3f} "
                  f"/ {r['gamma_vc']:.3f}  Eq.7/W = {r['W_eq7_over_measured']:.3f}  {r['flow_regime']}")
        _angle_report(rows, csv_path, csv_path.with_suffix(".png"),
                      sum(r["case_wall_time_s"] for r in rows), str(args.work))
    elif args.command == "stability":
        from . import stability

        names = _known("--cases", args.cases, stability.NAMES)
        rows = stability.run(args.level, args.end_time, args.work,
                             args.jobs or (os.cpu_count() or 1), names)
        args.csv.parent.mkdir(parents=True, exist_ok=True)
        sweep_mod.write_csv(rows, args.csv, stability.FIELDS)
        stability.write_markdown(rows, args.csv.with_suffix(".md"),
                                 "hopperfoam " + " ".join(sys.argv[1:]))
        for r in rows:
            print(f"  {r['case']:14s} {r['outcome']}")
        print(f"wrote {args.csv}, {args.csv.with_suffix('.md')}")
    elif args.command == "box":
        from . import box

        ok = box.suite(args.work, args.md, args.gamma_dot)
        print(args.md.read_text())
        print(f"wrote {args.md}" + ("" if ok else ": SOME CHECKS FAILED"))
        return 0 if ok else 1
    elif args.command == "calibrate":
        from . import calibrate
        from .report import _commit

        names = _known("--parameters", args.parameters or list(calibrate.DEFAULT_PARAMETERS),
                       calibrate.PARAMETERS)
        command = "hopperfoam " + " ".join(sys.argv[1:])

        def write(record: dict) -> None:
            calibrate.write_toml(record, args.out, command, _commit())
            calibrate.write_markdown(record, args.out.with_suffix(".md"), command)
            print(f"[calibrate] wrote {args.out}, {args.out.with_suffix('.md')}"
                  + ("" if record["check"] else
                  " (the check over R still to come)"), flush=True)

        try:
            record = calibrate.calibrate(args.work, args.level, names,
                                         args.jobs or (os.cpu_count() or 1),
                                         screen_level=args.screen_level,
                                         switches=tuple(_known("--switches", args.switches,
                                                               calibrate.SWITCHES)
                                                        if args.switches else ()),
                                         on_chosen=write,
                                         radii_m=calibrate.CHECK_RADII_M if args.check_R is None
                                         else tuple(args.check_R))
        except calibrate.CalibrationError as err:
            print(f"hopperfoam calibrate: error: {err}", file=sys.stderr)
            return 1
        write(record)  # again: with the probe and the check over R
        if record.get("calibrated", True):
            print(f"[calibrate] chosen: {record['chosen']}; W90 = {record['final']['W_g_s']:.2f} g/s, "
                  f"phi_b = {record['final']['phi_bulk']:.3f}, J = {record['J']:.2f}")
        else:
            print(f"[calibrate] NOT calibrated: {', '.join(record['at_bound'])} at a bound of its "
                  f"range (objective's minimum {record['chosen']}, rejected); the literature "
                  f"defaults {record['in_effect']} stay in effect")
    elif args.command == "env":
        print(foam.shell_exports(args.build), end="")
    return 0


def _same_scene(case: Path, scene: Scene) -> bool:
    return (case / case_mod.SCENE_JSON).exists() and \
        read_json(case / case_mod.SCENE_JSON) == json.loads(json.dumps(scene.to_dict()))


def _finished(case: Path, scene: Scene) -> bool:
    """``case`` holds a finished and analysed run of exactly ``scene`` (a results.json
    that reads and has W; a damaged one is not a finished run)."""
    path = case / report.RESULTS_JSON
    if not (path.exists() and _same_scene(case, scene)):
        return False
    try:
        return "W_g_s" in read_json(path)
    except CorruptRecord:
        return False


def _resumable(case: Path, scene: Scene) -> bool:
    """``case`` holds a run of exactly ``scene`` with a complete time to go on from."""
    return _same_scene(case, scene) and \
        run_mod.latest_complete_time(case, scene.run.n_procs > 1) is not None


def _known(option: str, given: list[str] | None, choices) -> list[str]:
    """The names an option gives (all of ``choices`` when none), unknown ones refused."""
    names = given or list(choices)
    unknown = sorted(set(names) - set(choices))
    if unknown:
        raise SceneError(f"{option} {' '.join(unknown)}: unknown; choose from {', '.join(choices)}")
    return names


def _angle_report(rows: list[dict], csv_path: Path, png: Path, total_wall_s: float,
                  title: str, calibration: str | None = None) -> None:
    """W(alpha) table (CSV + markdown with the command) and the two figures."""
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    sweep_mod.write_csv(rows, csv_path)
    command = "hopperfoam " + " ".join(sys.argv[1:])
    if calibration is not None:
        shown = Path(calibration).resolve()
        shown = shown.relative_to(REPO) if shown.is_relative_to(REPO) else shown
        command += f"` with the calibration `{shown}"
    sweep_mod.write_markdown(rows, csv_path.with_suffix(".md"), command, total_wall_s)
    profiles_png = png.with_name(png.stem + "_profiles.png")
    sweep_mod.plot(rows, png, f"W(alpha)/W90, {title}")
    sweep_mod.plot_profiles(rows, profiles_png, f"outlet analysis, {title}")
    print(f"wrote {csv_path}, {csv_path.with_suffix('.md')}, {png}, {profiles_png}")


def _orifice_report(cases, args, title: str) -> int:
    from . import orifice
    from .scene import Material

    mat = Material()
    rows = orifice.table(cases)
    fit = orifice.fits(rows, mat.d_p_m, mat.rho_p_kg_m3)
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    sweep_mod.write_csv(rows, args.csv, orifice.FIELDS)
    orifice.write_markdown(rows, fit, args.csv.with_suffix(".md"),
                           "hopperfoam " + " ".join(sys.argv[1:]))
    orifice.plot(rows, fit, args.png, mat.d_p_m, mat.rho_p_kg_m3, title)
    print(args.csv.with_suffix(".md").read_text())
    return 0 if all(r["status"] == "done" for r in rows) else 1


def _analyze(case: Path, total_wall_s: float | None) -> None:
    res = report.analyze(case)
    print(f"{case}: {report.summary_line(res)}")
    ref = measured_W_g_s(res["alpha_deg"], res["R_m"])
    if ref is not None:
        print(f"  measured (seed 002, flat, R = 10 mm): {ref} +- {W90_ERR_G_S} g/s; "
              f"this run / measured = {res['W_g_s'] / ref:.3f}")
    if total_wall_s is not None:
        print(f"  total wall time (mesh + run + analysis): {total_wall_s:.0f} s")
    print(f"  wrote {case / report.RESULTS_JSON}, {case / report.W_CSV}, {case / report.W_PNG}")


if __name__ == "__main__":
    sys.exit(main())
