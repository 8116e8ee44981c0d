"""Calibration on the flat silo, then every hopper angle blind (seed 002's protocol).

Only parameters the literature leaves open for this material and model are
calibrated, each within a stated range (PARAMETERS), once, on the flat silo
(alpha = 90 deg, R = 10 mm), against seed 002's flat-silo measurements:

    W90     = 142.33 +- 0.47 g/s
    phi_b   = 0.62 +- 0.02        (bulk solid fraction in the silo)

The design is small and deliberate, not a grid:

1. screening: the central set, and each parameter at both ends of its range
   (1 + 2N runs): how strongly phi_b and W90 hang on each;
2. phi_b -> 0.62: a bracketed 1-D root find (Illinois) on the parameter phi_b
   depends on most;
3. W90 -> 142.33 g/s: the same on the parameter W90 depends on most among
   the others, the first one fixed;
4. each two-valued choice (SWITCHES: air drag on or off) is tried once on
   that set and kept if it lowers the objective;
5. a check, not a fit: the chosen set at R = 6, 8, 12 and 15 mm, against
   Beverloo (k of order 1-2 d) and gamma(R) (seed 002: ~1.2);
6. the chosen set, the objective and every run behind them go to
   ``validation/calibrated.toml``; ``hopperfoam sweep`` (and case/run/all)
   apply it by default (``--calibration none`` for the literature defaults).

The objective reported is J = ((W90 - 142.33)/0.47)^2 + ((phi_b - 0.62)/0.02)^2,
minimised one term and one parameter at a time.  Each run is a flat-silo
case under ``work`` named after its parameter values: a second call reuses the
finished ones (resumable), and the progress goes to stdout.
"""

from __future__ import annotations

import dataclasses
import json
import math
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from . import REPO, sweep
from .report import RESULTS_JSON
from .scene import Scene, SceneError

DEFAULT_TOML = REPO / "validation" / "calibrated.toml"

W90_G_S, W90_ERR_G_S = 142.33, 0.47
"""Seed 002, flat silo at R = 10 mm: three runs 142.16, 142.86, 141.97 g/s."""
PHI_BULK, PHI_BULK_ERR = 0.62, 0.02
"""Seed 002: measured bulk solid fraction of the glass beads."""


@dataclass(frozen=True)
class Parameter:
    name: str
    """A field of scene.Granular."""
    lo: float
    hi: float
    log: bool
    """Search and interpolate in log(value) (ranges spanning decades)."""
    source: str

    def at(self, u: float) -> float:
        """The value a fraction u of the way through the range."""
        if self.log:
            return math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
        return self.lo + u * (self.hi - self.lo)

    def u_of(self, value: float) -> float:
        if self.log:
            return (math.log(value) - math.log(self.lo)) / (math.log(self.hi) - math.log(self.lo))
        return (value - self.lo) / (self.hi - self.lo)


PARAMETERS: dict[str, Parameter] = {p.name: p for p in (
    Parameter("phi_min", 0.50, 0.57, False,
              "frictional onset: seed 002 uses 0.52 (Table 2) and 0.57 (its alternative set); "
              "Johnson & Jackson (1987) 0.50"),
    Parameter("Fr0_Pa", 0.005, 0.5, True,
              "Fr = Fr0 phi: seed 002 0.1 Pa (Eq. 9); Johnson & Jackson (1987) Fr = 0.05 "
              "dyn/cm2 = 0.005 Pa; values up to 0.5 Pa are in use"),
    Parameter("specularity", 0.01, 0.5, True,
              "Johnson-Jackson specularity: seed 002 0.1 (Table 2) and 0.2 (alternative set); "
              "0.0001-0.5 in the literature (e.g. Li & Benyahia 2012)"),
    Parameter("e_wall", 0.70, 0.95, False,
              "particle-wall restitution: seed 002 gives none; glass on perspex or steel "
              "0.7-0.95"),
)}
"""What may be calibrated, with its physically defensible range and where that comes from."""

SWITCHES: dict[str, tuple[str, str]] = {
    "drag": ("GidaspowErgunWenYu", "none"),
}
"""Two-valued choices (default, alternative): "whether air drag is on" (seed 002
decoupled the phases; the default keeps Gidaspow's drag).  Tried once on the
calibrated set; the alternative is kept if it lowers J."""

CHECK_RADII_M = (0.006, 0.008, 0.012, 0.015)
"""Orifice radii of the check (with the 10 mm runs): Beverloo's k and gamma(R)."""

STAGES = (("phi_bulk", PHI_BULK, PHI_BULK_ERR / 4), ("W_g_s", W90_G_S, None))
"""(observable, target, tolerance) in order; None: the run's own error, at least 0.5 %."""


MAX_NARROWING = 3
"""Bisections for the last value that runs, when one end of a range does not."""


class CalibrationError(RuntimeError):
    pass


def _failed(case: Path) -> bool:
    """The run monitor stopped this case (diverged or crashed); a run that was only
    interrupted (killed with its monitor, a session's end) has no such verdict."""
    v = case / "verdict.json"
    return v.exists() and json.loads(v.read_text()).get("verdict") in ("diverged", "crashed")


def _why(case: Path) -> str:
    """The run monitor's verdict of a failed case, in a few words."""
    v = case / "verdict.json"
    if not v.exists():
        return "no verdict"
    d = json.loads(v.read_text())
    return f"{d.get('verdict', '?')} at t = {d.get('time_s', math.nan):.3g} s: {d.get('reason', '')[:120]}"


# --- runs ---------------------------------------------------------------------

def _fmt(v) -> str:
    return v if isinstance(v, str) else f"{v:.6g}"


def run_name(values: dict) -> str:
    return "flat_" + "_".join(f"{k}{_fmt(values[k])}" for k in sorted(values))


@dataclass
class Evaluator:
    """Runs flat-silo cases for parameter sets (at most ``jobs`` at once) and
    remembers every result; finished cases under ``work`` are reused."""

    work: Path
    level: str
    jobs: int = 1
    runner: Callable = sweep.run_cases
    """runs a list of sweep.Case (tests pass a stand-in)."""
    out: object = sys.stdout
    log: list[dict] = dataclasses.field(default_factory=list)

    def __call__(self, sets: list[dict[str, float]], stage: str) -> list[dict]:
        self._run([self._case(values) for values in sets], stage)
        rows = []
        for values in sets:
            r = _read(self._case(values).path)
            row = {"stage": stage, "name": run_name(values), **values,
                   "W_g_s": r.get("W_g_s", math.nan), "W_err_g_s": r.get("W_err_g_s", math.nan),
                   "phi_bulk": r.get("phi_bulk", math.nan),
                   "gamma_integral": r.get("gamma_integral", math.nan),
                   "cpu_time_s": r.get("cpu_time_s", math.nan),
                   "status": "done" if r else "failed"}
            self.log.append(row)
            rows.append(row)
        return rows

    def radii(self, values: dict, radii_m: tuple[float, ...]) -> list[sweep.Case]:
        """The flat silo with ``values`` at other orifice radii (finished ones reused)."""
        cases = [self._case(values, R) for R in radii_m]
        self._run(cases, "check over R")
        for c in cases:
            c.results = _read(c.path)
            c.status = "done" if c.results else "failed"
        return cases

    def _run(self, cases: list[sweep.Case], stage: str) -> None:
        """Run the cases not yet finished; one that failed for a physical reason
        (the monitor's verdict) is not run again, one cut short (a session's end,
        a kill) goes on from its last complete time."""
        todo = [c for c in sweep.unfinished(cases) if not _failed(c.path)]
        if todo:
            print(f"[calibrate] {stage}: {len(todo)} run(s) at {self.level}: "
                  + ", ".join(c.path.name for c in todo), file=self.out, flush=True)
            self.runner(todo, self.level, self.jobs, out=self.out, resume=True)

    def _case(self, values: dict[str, float], R_m: float | None = None) -> sweep.Case:
        name = run_name(values) if R_m is None else f"R{R_m * 1e3:g}mm_{run_name(values)}"
        extra = ["--calibration", "none", *sweep.set_args("granular", values)]
        return sweep.Case(90.0, self.work / name, self.work / f"{name}.log", R_m=R_m, extra=extra)


def _read(case: Path) -> dict:
    p = case / RESULTS_JSON
    return json.loads(p.read_text()) if p.exists() else {}


# --- the search ---------------------------------------------------------------

def illinois(f: Callable[[float], float], a: float, fa: float, b: float, fb: float,
             tol: Callable[[float], bool], max_iter: int = 4) -> tuple[float, float, int]:
    """Root of f in [a, b] (f(a), f(b) of opposite sign given) by the Illinois
    variant of regula falsi: (x, f(x), evaluations).  Stops when tol(f(x))."""
    if fa * fb > 0:
        raise ValueError("the root is not bracketed")
    side = 0
    x, fx = (a, fa) if abs(fa) < abs(fb) else (b, fb)
    for n in range(1, max_iter + 1):
        x = (a * fb - b * fa) / (fb - fa)
        fx = f(x)
        if tol(fx):
            return x, fx, n
        if fx * fb > 0:
            b, fb = x, fx
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = x, fx
            if side == 1:
                fb /= 2
            side = 1
    return x, fx, max_iter


def sensitivities(screen: list[dict], centre: dict[str, float]) -> dict[str, dict[str, float]]:
    """Per parameter and observable: value at the range's high end minus the low end
    (where one end did not run: the other end against the centre, scaled to the range)."""
    def ok(stage: str) -> dict | None:
        rows = [r for r in screen if r["stage"] == stage and r["status"] == "done"]
        return rows[0] if rows else None

    out: dict[str, dict[str, float]] = {}
    c = ok("screen centre")
    for name in centre:
        lo, hi = ok(f"screen {name} lo"), ok(f"screen {name} hi")
        uc = PARAMETERS[name].u_of(centre[name])
        if lo and hi:
            out[name] = {obs: hi[obs] - lo[obs] for obs in ("phi_bulk", "W_g_s")}
        elif c and (lo or hi) and (uc > 0 if lo else uc < 1):
            end, du = (lo, -uc) if lo else (hi, 1 - uc)
            out[name] = {obs: (end[obs] - c[obs]) / du for obs in ("phi_bulk", "W_g_s")}
    return out


def pick(sens: dict[str, dict[str, float]], observable: str, exclude: set[str]) -> str:
    """The parameter the observable hangs on most (finite sensitivities only)."""
    options = {k: abs(v[observable]) for k, v in sens.items()
               if k not in exclude and math.isfinite(v[observable])}
    if not options:
        raise CalibrationError(f"no screened parameter moves {observable} (every run failed?)")
    return max(options, key=options.get)


def objective(W_g_s: float, phi_bulk: float) -> float:
    return ((W_g_s - W90_G_S) / W90_ERR_G_S) ** 2 + ((phi_bulk - PHI_BULK) / PHI_BULK_ERR) ** 2


def calibrate(work: Path, level: str, names: list[str], jobs: int = 1,
              out=sys.stdout, runner: Callable = sweep.run_cases,
              switches: tuple[str, ...] = tuple(SWITCHES),
              radii_m: tuple[float, ...] = CHECK_RADII_M) -> dict:
    """The whole design; returns the record written to the TOML file."""
    params = [PARAMETERS[n] for n in names]
    base = Scene().granular
    centre = {p.name: getattr(base, p.name) for p in params}
    for p in params:
        if not p.lo <= centre[p.name] <= p.hi:
            raise CalibrationError(f"the default {p.name} = {centre[p.name]} lies outside its "
                                   f"range [{p.lo}, {p.hi}]")
    ev = Evaluator(Path(work), level, jobs, runner, out)
    sets = [dict(centre)]
    for p in params:
        sets += [{**centre, p.name: p.lo}, {**centre, p.name: p.hi}]
    stages = ["screen centre"] + [f"screen {p.name} {e}" for p in params for e in ("lo", "hi")]
    rows = ev(sets, "screening")
    for row, stage in zip(rows, stages):
        row["stage"] = stage
    sens = sensitivities(rows, centre)

    chosen, fixed, notes = dict(centre), set(), []
    for observable, target, tol in STAGES:
        name = pick(sens, observable, fixed)
        p = PARAMETERS[name]
        fixed.add(name)
        lo_row = next(r for r in rows if r["stage"] == f"screen {name} lo")
        hi_row = next(r for r in rows if r["stage"] == f"screen {name} hi")
        # the ends were screened with the earlier choices at their central values:
        # re-evaluate them with those choices when they differ
        if any(chosen[k] != centre[k] for k in chosen if k != name):
            lo_row, hi_row = ev([{**chosen, name: p.lo}, {**chosen, name: p.hi}],
                                f"bracket {name}")

        # a range end where the model does not run (e.g. too weak a frictional
        # pressure to hold the bed) limits the range: bisect for the last value
        # that runs between it and the other end
        ua, ub = 0.0, 1.0
        if lo_row["status"] != "done" and hi_row["status"] != "done":
            raise CalibrationError(f"{name}: neither end of its range runs: see {ev.work}")
        for which in ("lo", "hi"):
            row = lo_row if which == "lo" else hi_row
            if row["status"] == "done":
                continue
            bad, good, best = (ua, ub, None) if which == "lo" else (ub, ua, None)
            for _ in range(MAX_NARROWING):
                mid = 0.5 * (good + bad)
                r = ev([{**chosen, name: p.at(mid)}], f"narrow {name}")[0]
                if r["status"] == "done":
                    good, best = mid, r
                else:
                    bad = mid
            if best is None:
                raise CalibrationError(f"{name}: no value between {p.at(bad):.4g} and the other "
                                       f"end runs: see {ev.work}")
            if which == "lo":
                ua, lo_row = good, best
            else:
                ub, hi_row = good, best
            notes.append(f"{name} = {row[name]:.4g} does not run ({_why(ev.work / row['name'])}); "
                         f"after {MAX_NARROWING} bisections {name} is limited to "
                         f"[{p.at(ua):.4g}, {p.at(ub):.4g}] (the nearest value that failed: "
                         f"{p.at(bad):.4g})")
            print(f"[calibrate] {notes[-1]}", file=out, flush=True)

        def g(u: float, name=name, observable=observable, target=target) -> float:
            r = ev([{**chosen, name: p.at(u)}], f"root {name} -> {observable}")[0]
            if r["status"] != "done":
                raise CalibrationError(f"{name} = {p.at(u):.4g} inside the bracket does not run "
                                       f"({_why(ev.work / r['name'])})")
            return r[observable] - target

        def ok(fx: float, observable=observable, tol=tol) -> bool:
            last = ev.log[-1]
            t = tol if tol is not None else max(2 * last["W_err_g_s"], 0.005 * W90_G_S)
            return abs(fx) <= t

        fa, fb = lo_row[observable] - target, hi_row[observable] - target
        if not (math.isfinite(fa) and math.isfinite(fb)):
            raise CalibrationError(f"{name}: a bracketing run has no {observable} "
                                   f"({lo_row['status']}, {hi_row['status']}): see {ev.work}")
        if fa * fb > 0:  # not reachable inside the range: the nearer end, said so
            u = ua if abs(fa) < abs(fb) else ub
            notes.append(f"{observable} = {target:g} is out of reach of {name} in "
                         f"[{p.at(ua):.4g}, {p.at(ub):.4g}]: {name} = {p.at(u):.4g} (the nearer "
                         f"end), {observable} = {target + (fa if u == ua else fb):.4g}")
        else:
            u, fu, n = illinois(g, ua, fa, ub, fb, ok)
            notes.append(f"{observable} -> {target:g} on {name}: {name} = {p.at(u):.4g} after "
                         f"{n} run(s), {observable} - target = {fu:+.4g}")
        chosen[name] = float(f"{p.at(u):.4g}")
        print(f"[calibrate] {notes[-1]}", file=out, flush=True)

    final = ev([chosen], "final")[0]
    if final["status"] != "done":
        raise CalibrationError(f"the run with the chosen set failed: see {ev.work / final['name']}")
    switched = {}
    for sw in switches:
        default, alt = SWITCHES[sw]
        r = ev([{**chosen, sw: alt}], f"switch {sw}")[0]
        J0 = objective(final["W_g_s"], final["phi_bulk"])
        J1 = objective(r["W_g_s"], r["phi_bulk"]) if r["status"] == "done" else math.inf
        switched[sw] = {"W_g_s": r["W_g_s"] - final["W_g_s"],
                        "phi_bulk": r["phi_bulk"] - final["phi_bulk"]}
        keep = J1 < J0
        notes.append(f"{sw} = {alt} on the calibrated set: W90 = {r['W_g_s']:.4g} g/s, phi_b = "
                     f"{r['phi_bulk']:.4g}, J = {J1:.4g} against {J0:.4g} with {default}"
                     + (f": {alt} kept" if keep else f": {default} kept"))
        print(f"[calibrate] {notes[-1]}", file=out, flush=True)
        if keep:
            chosen, final = {**chosen, sw: alt}, r
    check = check_radii(ev, chosen, final, radii_m) if radii_m else {}
    return {"level": level, "parameters": names, "chosen": chosen, "final": final,
            "sensitivities": sens, "switches": switched, "check": check, "notes": notes,
            "runs": ev.log, "J": objective(final["W_g_s"], final["phi_bulk"])}


def check_radii(ev: Evaluator, chosen: dict, final: dict, radii_m: tuple[float, ...]) -> dict:
    """Not fitted, checked: W(R) of the calibrated flat silo against Beverloo (k of
    order 1-2 d) and gamma(R) (seed 002: ~1.2 at every R)."""
    from . import orifice
    from .scene import Material

    cases = ev.radii(chosen, radii_m)
    at_10mm = sweep.Case(90.0, ev.work / final["name"], ev.work / f"{final['name']}.log",
                         R_m=Scene().geometry.R_m, status="done",
                         results=_read(ev.work / final["name"]))
    rows = orifice.table([*cases, at_10mm])
    mat = Material()
    fit = orifice.fits(rows, mat.d_p_m, mat.rho_p_kg_m3)
    return {"R_mm": [r["R_mm"] for r in rows], "W_g_s": [r["W_g_s"] for r in rows],
            "gamma": [r["gamma_integral"] for r in rows],
            "status": [r["status"] for r in rows],
            # orifice.fits gives k in particle diameters
            "beverloo_k_over_d": fit.get("beverloo_k", math.nan),
            "beverloo_k_over_d_err": fit.get("beverloo_k_err", math.nan),
            **{k: fit[k] for k in ("beverloo_C", "beverloo_C_err", "gamma_mean", "gamma_sd",
                                   "error") if k in fit}}


# --- the file -----------------------------------------------------------------

def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return "nan" if isinstance(v, float) and math.isnan(v) else f"{v:.6g}"
    return json.dumps(str(v))


def write_toml(record: dict, path: Path, command: str, commit: str) -> None:
    lines = [
        "# The calibrated parameter set (issue 8), written by `hopperfoam calibrate`:",
        "# fixed on the flat silo (alpha 90 deg, R 10 mm) against seed 002's W90 and bulk",
        "# solid fraction, then used unchanged at every angle (`hopperfoam sweep` applies",
        "# [granular] by default; `--calibration none` for the literature defaults).",
        "",
        "[calibration]",
        f"command = {_toml_value(command)}",
        f"commit = {_toml_value(commit)}",
        f"level = {_toml_value(record['level'])}",
        f"objective = {_toml_value('J = ((W90 - 142.33)/0.47)^2 + ((phi_b - 0.62)/0.02)^2, one term per parameter (screening, then 1-D root finds)')}",
        f"J = {_toml_value(record['J'])}",
        f"W90_g_s = {_toml_value(record['final']['W_g_s'])}",
        f"W90_err_g_s = {_toml_value(record['final']['W_err_g_s'])}",
        f"phi_bulk = {_toml_value(record['final']['phi_bulk'])}",
        f"gamma = {_toml_value(record['final']['gamma_integral'])}",
        "notes = [" + ", ".join(_toml_value(n) for n in record["notes"]) + "]",
        "",
        "[granular]",
        *(f"{k} = {_toml_value(v)}" for k, v in record["chosen"].items()),
        "",
    ]
    for name in record["parameters"]:
        p = PARAMETERS[name]
        lines += [f"[ranges.{name}]", f"lo = {_toml_value(p.lo)}", f"hi = {_toml_value(p.hi)}",
                  f"source = {_toml_value(p.source)}", ""]
    for name, s in record["sensitivities"].items():
        lines += [f"[sensitivity.{name}]", "# change from the low to the high end of the range",
                  f"phi_bulk = {_toml_value(s['phi_bulk'])}", f"W_g_s = {_toml_value(s['W_g_s'])}", ""]
    check = record.get("check", {})
    if check:
        lines += ["[check]", "# not fitted: the calibrated flat silo at other orifice radii"]
        for k, v in check.items():
            if isinstance(v, list):
                lines.append(f"{k} = [" + ", ".join(_toml_value(x) for x in v) + "]")
            else:
                lines.append(f"{k} = {_toml_value(v)}")
        lines.append("")
    for name, s in record.get("switches", {}).items():
        lines += [f"[switch.{name}]", f"# change when {name} = {SWITCHES[name][1]!r}",
                  f"phi_bulk = {_toml_value(s['phi_bulk'])}", f"W_g_s = {_toml_value(s['W_g_s'])}", ""]
    keys = ["stage", "name", *record["parameters"], *record.get("switches", {}),
            "W_g_s", "W_err_g_s", "phi_bulk",
            "gamma_integral", "cpu_time_s", "status"]
    for run in record["runs"]:
        lines += ["[[runs]]", *(f"{k} = {_toml_value(run[k])}" for k in keys if k in run), ""]
    Path(path).write_text("\n".join(lines))


def load(path: Path | None) -> dict[str, float]:
    """The [granular] overrides of a calibration file ({} for None)."""
    if path is None:
        return {}
    path = Path(path)
    if not path.exists():
        raise SceneError(f"--calibration {path}: no such file (run `hopperfoam calibrate`, "
                         "or pass --calibration none)")
    with open(path, "rb") as fh:
        data = tomllib.load(fh)
    granular = data.get("granular", {})
    unknown = sorted(set(granular) - {f.name for f in dataclasses.fields(Scene().granular)})
    if unknown:
        raise SceneError(f"{path}: [granular] has unknown fields {', '.join(unknown)}")
    return dict(granular)


def default_path() -> Path | None:
    """validation/calibrated.toml when it exists, else None (literature defaults)."""
    return DEFAULT_TOML if DEFAULT_TOML.exists() else None
