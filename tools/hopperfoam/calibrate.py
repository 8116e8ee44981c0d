# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Calibration on the flat silo, then every hopper angle blind (seed 002's protocol).

Only parameters the literature leaves open for this material and model are
calibrated, each within a stated range (PARAMETERS), once, on the flat silo
(alpha = 90 deg, R = 10 mm), against seed 002's flat-silo measurements
(hopperfoam.reference): the discharge rate W90 +- its error and the bulk solid
fraction phi_b +- its error.  The objective minimised is

    J = ((W90 - W90_measured)/W90_error)^2 + w ((phi_b - phi_b_measured)/phi_b_error)^2

(each term in units of the measurement's own uncertainty; w = PHI_BULK_WEIGHT,
0 since issue 16: W90 is fitted, phi_b is reported as a check).  The design is small
and deliberate, not a grid:

1. screening, at ``screen_level`` (a cheaper mesh may do: it only has to rank
   the parameters): the central set, each parameter at both ends of its range,
   and each two-valued choice asked for (SWITCHES: air drag off) at the centre
   (1 + 2N runs, plus one per switch);
2. a surrogate: the sum of the one-parameter responses, piecewise linear in
   each parameter through its three screened points; its J is minimised on a
   grid over the ranges (a range end that does not run is not searched);
3. the centre is run at the calibration level (when the screening used another):
   the offset from the surrogate, the coarser level's mesh error, is added to
   it; its minimum is run at the calibration level, the offset measured there
   (now also the interactions the sum leaves out) replaces the last, and the
   new minimum is run, until it stops moving (at most MAX_CORRECTIONS more
   runs).  The run with the lowest J is the calibrated set;
4. a check, not a fit: the chosen set at R = 6, 8, 12 and 15 mm, against
   Beverloo (k of order 1-2 d) and gamma(R) (seed 002: ~1.2);
5. the chosen set, the objective and every run behind them go to
   ``<work>/calibrated.toml`` (``--out validation/prediction/calibrated.toml``: the project's), a
   named parameter set: ``hopperfoam sweep`` (and case/all) apply it when given
   ``--calibration FILE``;
   without it they run the defaults of scene.py (scene.compose: one layering).

Each run is a flat-silo
case under ``work`` named after its parameter values: a second call reuses the
finished ones (resumable), and the progress goes to stdout.
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, TextIO, TypeVar

import numpy as np

from . import batch
from .folder import read_verdict
from .layout import LOG_SUFFIX, REPO, RESULTS_JSON
from .reference import PHI_BULK, PHI_BULK_ERR, W90_ERR_G_S, W90_G_S
from .scene import Scene, SceneError, case_name, compose, load_parameter_set, six_digits
from .slurm import Slurm

Numbers = TypeVar("Numbers", float, np.ndarray)
"""A number, or an array of them (the surrogate's grid)."""

DEFAULT_TOML = REPO / "validation" / "prediction" / "calibrated.toml"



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
"""What the calibration engine can fix, with its physically defensible range and where
that comes from (DEFAULT_PARAMETERS: what it fixes unless told otherwise)."""

DEFAULT_PARAMETERS: tuple[str, ...] = ("Fr0_Pa",)
"""Only what the flat silo identifies (issue 16): one number, W90 at R = 10 mm
(PHI_BULK_WEIGHT), fixes one parameter, the frictional-pressure prefactor Fr0
(the largest lever on W90: +10.8 g/s from 0.1 to 0.005 Pa at coarse); phi_min
stays at seed 002's 0.52 (Table 2).  Not the wall: the
specularity stays at seed 002's 0.1 (Table 2), since the flat silo cannot tell
0.01 from 0.5 (issue 8's probe: W90 130.04 +- 0.17 against 129.95 +- 0.25 g/s)
and with the Coulomb wall its collisional part is a small share of the wall
stress; the angle of wall friction is a material property measured in a shear
cell (scene.WALL_FRICTION_BAND_DEG), never fitted to W; e_wall enters only the
JohnsonJacksonBalance wall, no longer the default."""

SWITCHES: dict[str, tuple[str, str]] = {
    "drag": ("GidaspowErgunWenYu", "none"),
}
"""Two-valued choices (default, alternative) that ``--switches`` screens at the
centre; the surrogate adds the measured shift when the alternative is chosen.
"Whether air drag is on" (seed 002 decoupled the phases) is not screened by
default: at the centre, medium, drag off drains at 198-218 g/s over t = 0.25-0.65 s
(40-50 % above W90, so J > 1e4 against ~3e2 with drag), the air running away
(-12 m/s through the orifice), with a time step 10x smaller (1.0e-5 s): over two
hours of a core for one run (runs/drag,
`hopperfoam all --alpha 90 --level medium --calibration none --set granular.drag=none`)."""

CHECK_RADII_M = (0.006, 0.008, 0.012, 0.015)
"""Orifice radii of the check (with the 10 mm runs): Beverloo's k and gamma(R)."""

BEVERLOO_K_RANGE_D = (1.0, 2.0)
"""What the check over R expects of Beverloo's k, in particle diameters (issue 8:
"of order 1-2 particle diameters"; seed 002: ~1.5)."""

GAMMA_EXPECTED, GAMMA_TOL = 1.2, 0.2
"""Seed 002: gamma ~ 1.2 at every R.  The check passes where every radius's gamma
lies within GAMMA_TOL of it (this project's tolerance: the flat silo's gamma moved
by 0.1-0.3 between model sets and levels, validation/archive/models.md)."""

GRID_POINTS = 21
"""Values per parameter (over its runnable range) where the surrogate's J is evaluated."""

SWITCH_MARGIN = 1.0
"""A switch's alternative is chosen only if it lowers the surrogate's J by more
than this (one unit: one standard error squared); otherwise the default stays."""

PROBED: tuple[str, ...] = ()
"""Calibrated parameters the hopper angles hang on (validation/archive/sensitivity.md: a
smooth wall, specularity 0.01, moves W30/W90 by +0.27 at medium) while the flat
silo may hardly feel them: the chosen set is run again at the calibration level
with each at the other end of its range.  Where W90 and phi_b do not move beyond
their errors, the flat silo does not identify the parameter, and the record says so:
its value is then a choice, and the blind prediction carries its spread."""

PROBE_PHI_TOL = PHI_BULK_ERR / 4
"""A change of phi_b below this (a quarter of the measurement's uncertainty) is no
change."""

MAX_CORRECTIONS = 2
"""Runs at the calibration level after the first, each at the surrogate's minimum
corrected by the offset the previous one measured."""


class CalibrationError(RuntimeError):
    pass


def _failed(case: Path) -> bool:
    """The run monitor stopped this case (diverged or crashed); a run that was only
    interrupted (killed with its monitor, a session's end) has no such verdict."""
    v = read_verdict(case)
    return v is not None and v.get("verdict") in ("diverged", "crashed")


def _why(case: Path) -> str:
    """The run monitor's verdict of a failed case, in a few words."""
    d = read_verdict(case)
    if d is None:
        return "no verdict"
    return (f"{d.get('verdict', '?')} at t = {d.get('time_s', math.nan):.3g} s: "
            f"{d.get('reason', '')[:120]}")


# --- runs ---------------------------------------------------------------------

def _fmt(v) -> str:
    return v if isinstance(v, str) else f"{v:.6g}"


def values_label(values: dict) -> str:
    """A parameter set as a case name's label: ``Fr0_Pa0.1_mu_s0.5``."""
    return "_".join(f"{k}{_fmt(values[k])}" for k in sorted(values))


def run_name(values: dict, level: str, R_m: float | None = None) -> str:
    """The flat silo's case name (scene.case_name) labelled by the parameter values."""
    return case_name(90.0, level, R_m, label=values_label(values))


@dataclass
class Evaluator:
    """Runs flat-silo cases for parameter sets (at most ``jobs`` at once) and
    remembers every result; finished cases under ``work`` are reused."""

    work: Path
    level: str
    jobs: int = 1
    runner: Callable = batch.run_cases
    """runs a list of batch.Case (tests pass a stand-in)."""
    out: TextIO = sys.stdout
    log: list[dict] = dataclasses.field(default_factory=list)

    def __call__(self, sets: list[dict[str, float]], stage: str) -> list[dict]:
        self._run([self._case(values) for values in sets], stage)
        rows = []
        for values in sets:
            r = _read(self._case(values).path)
            row = {"stage": stage, "level": self.level, "name": run_name(values, self.level),
                   **values,
                   "W_g_s": r.get("W_g_s", math.nan), "W_err_g_s": r.get("W_err_g_s", math.nan),
                   "phi_bulk": r.get("phi_bulk", math.nan),
                   "gamma_integral": r.get("gamma_integral", math.nan),
                   "cpu_time_s": r.get("cpu_time_s", math.nan),
                   "status": "done" if r else "failed"}
            self.log.append(row)
            rows.append(row)
        return rows

    def radii(self, values: dict, radii_m: tuple[float, ...]) -> list[batch.Case]:
        """The flat silo with ``values`` at other orifice radii (finished ones reused)."""
        cases = [self._case(values, R) for R in radii_m]
        self._run(cases, "check over R")
        for c in cases:
            c.results = _read(c.path)
            c.status = "done" if c.results else "failed"
        return cases

    def _run(self, cases: list[batch.Case], stage: str) -> None:
        """Run the cases not yet finished; one that failed for a physical reason
        (the monitor's verdict) is not run again, one cut short (a session's end,
        a kill) goes on from its last complete time."""
        todo = [c for c in batch.unfinished(cases) if not _failed(c.path) and c.job]
        if todo:
            print(f"[calibrate] {stage}: {len(todo)} run(s) at {self.level}: "
                  + ", ".join(c.path.name for c in todo), file=self.out, flush=True)
            self.runner(todo, self.jobs, out=self.out, resume=True)

    def _case(self, values: dict[str, float], R_m: float | None = None) -> batch.Case:
        """The flat silo with the literature defaults and ``values`` (6 significant
        digits: a run's name holds them, and a rerun must find its scene again)."""
        name = run_name(values, self.level, R_m)
        geometry = {"alpha_deg": 90.0} if R_m is None else {"alpha_deg": 90.0, "R_m": R_m}
        try:
            scene, parameters = compose(options={
                "geometry": geometry, "numerics": {"level": self.level},
                "granular": six_digits(values)})
        except SceneError as err:  # e.g. a small orifice at a coarse level: no case
            return batch.Case(90.0, self.work / name, self.work / f"{name}{LOG_SUFFIX}", R_m=R_m,
                              status="failed", reason=str(err))
        return batch.case_of(self.work, name, scene, parameters, from_fill=True)


def _read(case: Path) -> dict:
    p = case / RESULTS_JSON
    return json.loads(p.read_text()) if p.exists() else {}


# --- the search ---------------------------------------------------------------

@dataclass
class Surrogate:
    """W90 and phi_b as a sum of one-parameter responses, piecewise linear in each
    parameter's u (its fraction of the range) through the screening runs: the centre
    and the two range ends.  A range end that did not run limits that side of the
    range to the centre.  Each switch adds its screened shift."""

    centre: dict[str, float]
    """u of each parameter at the centre."""
    at_centre: dict[str, float]
    """observable -> value of the centre run."""
    ends: dict[str, dict[float, dict[str, float]]]
    """parameter -> {u of a range end that ran: {observable: value}}."""
    shifts: dict[str, dict[str, float]]
    """switch -> {observable: change with its alternative}."""

    def bounds(self, name: str) -> tuple[float, float]:
        us = [self.centre[name], *self.ends[name]]
        return min(us), max(us)

    def __call__(self, u: dict[str, float], switched: tuple[str, ...] = ()) -> dict[str, float]:
        out = {}
        for obs, c in self.at_centre.items():
            v = c
            for name, uc in self.centre.items():
                x = u[name]
                # the range end on x's side of the centre (only ends that ran exist)
                side = [(ue, row[obs]) for ue, row in self.ends[name].items()
                        if (ue - uc) * (x - uc) > 0]
                if side:
                    ue, ve = side[0]
                    v += (ve - c) * (x - uc) / (ue - uc)
            out[obs] = v + sum(self.shifts[s][obs] for s in switched)
        return out


def surrogate(screen: list[dict], params: list[Parameter], centre: dict[str, float],
              switches: tuple[str, ...]) -> Surrogate:
    rows = {r["stage"]: r for r in screen if r["status"] == "done"}
    c = rows.get("screen centre")
    if c is None:
        raise CalibrationError("the centre run of the screening failed: nothing to calibrate from")
    obs = ("W_g_s", "phi_bulk")
    ends = {p.name: {u: {o: rows[f"screen {p.name} {e}"][o] for o in obs}
                     for e, u in (("lo", 0.0), ("hi", 1.0)) if f"screen {p.name} {e}" in rows}
            for p in params}
    shifts = {s: {o: rows[f"screen {s}"][o] - c[o] for o in obs}
              for s in switches if f"screen {s}" in rows}
    return Surrogate({p.name: p.u_of(centre[p.name]) for p in params}, {o: c[o] for o in obs},
                     ends, shifts)


def minimise(sur: Surrogate, offset: dict[str, float] | None = None,
             points: int = GRID_POINTS) -> tuple[dict[str, float], tuple[str, ...], float]:
    """(u, switches, J) of the smallest J of the surrogate (plus a measured offset)
    on a grid of ``points`` values per parameter over its runnable range (and the
    centre), every combination of the screened switches.  The surrogate is a sum,
    so the grid is the outer sum of each parameter's own responses."""
    offset = offset or {"W_g_s": 0.0, "phi_bulk": 0.0}
    names = list(sur.centre)
    axes = []
    for n in names:
        lo, hi = sur.bounds(n)
        axes.append(np.unique(np.append(np.linspace(lo, hi, points), sur.centre[n])))
    # each parameter's own response along its axis, shaped to broadcast over the grid
    base = sur(dict(sur.centre))
    own = {o: [np.array([sur({**sur.centre, n: x})[o] - base[o] for x in ax]).reshape(
                   [-1 if j == i else 1 for j in range(len(names))])
               for i, (n, ax) in enumerate(zip(names, axes))] for o in offset}
    best: tuple[dict[str, float], tuple[str, ...], float] = (dict(sur.centre), (), math.inf)
    for k in range(len(sur.shifts) + 1):
        for switched in itertools.combinations(sur.shifts, k):
            at_centre = sur(dict(sur.centre), switched)
            total = {o: np.asarray(at_centre[o] + offset[o] + sum(own[o])) for o in offset}
            J = objective(total["W_g_s"], total["phi_bulk"])
            k_min = np.unravel_index(np.argmin(J), J.shape)
            # parsimony: a switch away from the default has to earn its place
            if J[k_min] < best[2] - (SWITCH_MARGIN if switched else 1e-12):
                best = ({n: float(axes[i][k_min[i]]) for i, n in enumerate(names)}, switched,
                        float(J[k_min]))
    return best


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
            assert end is not None
            out[name] = {obs: (end[obs] - c[obs]) / du for obs in ("phi_bulk", "W_g_s")}
    return out


PHI_BULK_WEIGHT = 0.0
"""Weight of the bulk solid fraction's term in J.  0 (issue 16): fit W90 alone,
the one flat-silo number at R = 10 mm the calibrated parameter is identified by,
and report phi_b as a check.  With phi_b in J (weight 1, issue 8's objective) the
issue-16 model is pulled to Fr0 = 0.005 Pa and phi_min = 0.50, both bounds: its
phi_b tops out near 0.60 (coarse, Fr0 0.005) against the measured 0.62 +- 0.02,
so that term asks the model for what it cannot give."""


def objective(W_g_s: Numbers, phi_bulk: Numbers) -> Numbers:
    """J: the misfit of W90 (and phi_b, weighted) in squared standard errors, of
    numbers or of arrays (the surrogate's grid)."""
    return (((W_g_s - W90_G_S) / W90_ERR_G_S) ** 2
            + PHI_BULK_WEIGHT * ((phi_bulk - PHI_BULK) / PHI_BULK_ERR) ** 2)


def _values(params: list[Parameter], u: dict[str, float], switched: tuple[str, ...]) -> dict:
    """The scene values of a point of the search (rounded: they name the runs)."""
    return {**{p.name: float(f"{p.at(u[p.name]):.4g}") for p in params},
            **{s: SWITCHES[s][1] for s in switched}}


def calibrate(work: Path, level: str, names: list[str], jobs: int = 1,
              out=None, runner: Callable = batch.run_cases,
              switches: tuple[str, ...] = (),
              radii_m: tuple[float, ...] = CHECK_RADII_M,
              screen_level: str | None = None,
              probed: tuple[str, ...] = PROBED,
              on_chosen: Callable[[dict], None] | None = None) -> dict:
    """The whole design; returns the record written to the TOML file.  ``on_chosen``
    gets the record once the set is chosen, before the check over R."""
    out = out or sys.stdout
    params = [PARAMETERS[n] for n in names]
    base = Scene().granular
    centre = {p.name: getattr(base, p.name) for p in params}
    for p in params:
        if not p.lo <= centre[p.name] <= p.hi:
            raise CalibrationError(f"the default {p.name} = {centre[p.name]} lies outside its "
                                   f"range [{p.lo}, {p.hi}]")
    screen_level = screen_level or level
    screen_ev = Evaluator(Path(work), screen_level, jobs, runner, out)
    ev = screen_ev if screen_level == level else Evaluator(Path(work) / level, level, jobs,
                                                           runner, out, screen_ev.log)
    # 1. screening: the centre, each parameter at both ends, each switch at the centre
    sets, stages = [dict(centre)], ["screen centre"]
    for p in params:
        sets += [{**centre, p.name: p.lo}, {**centre, p.name: p.hi}]
        stages += [f"screen {p.name} lo", f"screen {p.name} hi"]
    for s in switches:
        sets.append({**centre, s: SWITCHES[s][1]})
        stages.append(f"screen {s}")
    rows = screen_ev(sets, f"screening at {screen_level}")
    for row, stage in zip(rows, stages):
        row["stage"] = stage
    notes = [f"{r['stage'].removeprefix('screen ')} does not run at {screen_level} "
             f"({_why(screen_ev.work / r['name'])}): that side of its range is not searched"
             for r in rows if r["status"] != "done"]
    sens = sensitivities(rows, centre)
    sur = surrogate(rows, params, centre, switches)

    # 2. the surrogate's minimum of J, run at the calibration level; the measured
    # offset from the surrogate (the level's own error, the interactions) corrects
    # it, and the corrected minimum is run again until it stops moving
    offset, tried, level_runs = None, [], []
    if ev is not screen_ev:  # the centre at the level: the level's own offset, measured
        r = ev([dict(centre)], f"centre at {level}")[0]
        if r["status"] == "done":
            offset = {o: r[o] - sur.at_centre[o] for o in sur.at_centre}
            level_runs.append((dict(centre), r))
            tried.append(dict(centre))
            notes.append(f"centre at {level}: W90 = {r['W_g_s']:.2f} g/s, phi_b = "
                         f"{r['phi_bulk']:.4f}; offset from {screen_level} "
                         f"{offset['W_g_s']:+.2f} g/s, {offset['phi_bulk']:+.4f}")
            print(f"[calibrate] {notes[-1]}", file=out, flush=True)
    for it in range(MAX_CORRECTIONS + 1):
        u, switched, J_sur = minimise(sur, offset)
        values = _values(params, u, switched)
        if values in tried:
            break
        tried.append(values)
        r = ev([values], f"surrogate minimum {it + 1} at {level}")[0]
        # a combination that does not run: halfway back to the centre, up to twice
        back = 0
        while r["status"] != "done" and back < 2:
            back += 1
            notes.append(f"{run_name(values, ev.level)} does not run ({_why(ev.work / r['name'])}); "
                         "halfway back to the centre")
            u = {n: 0.5 * (u[n] + sur.centre[n]) for n in u}
            values = _values(params, u, switched)
            tried.append(values)
            r = ev([values], f"back toward the centre at {level}")[0]
        if r["status"] != "done":
            break
        level_runs.append((values, r))
        pred = sur(u, switched)
        offset = {o: r[o] - pred[o] for o in pred}
        notes.append(f"surrogate minimum {it + 1}: J = {J_sur:.3g} predicted, run at {level}: "
                     f"W90 = {r['W_g_s']:.2f} g/s, phi_b = {r['phi_bulk']:.4f}, J = "
                     f"{objective(r['W_g_s'], r['phi_bulk']):.3g}; offset from the surrogate "
                     f"{offset['W_g_s']:+.2f} g/s, {offset['phi_bulk']:+.4f}")
        print(f"[calibrate] {notes[-1]}", file=out, flush=True)
    if not level_runs:
        raise CalibrationError(f"no run with a chosen set finished at {level}: see {ev.work}")
    chosen, final = min(level_runs, key=lambda vr: objective(vr[1]["W_g_s"], vr[1]["phi_bulk"]))
    at_bound = [p.name for p in params if p.name in chosen and near_bound(p, chosen[p.name])]
    for n in at_bound:
        p = PARAMETERS[n]
        notes.append(f"{n} = {chosen[n]:g} lies within {BOUND_MARGIN:.0%} of its range "
                     f"[{p.lo:g}, {p.hi:g}] from an end: the objective pulls to the end of what "
                     "the literature supports, so the model, not the parameter, is off; not "
                     f"calibrated, the literature value {centre[n]:g} stays in effect")
        print(f"[calibrate] {notes[-1]}", file=out, flush=True)
    final = {**final, "stage": "final"}
    # the set a user gets: the chosen one, or the literature centre if any value is at a bound
    centre_rows = [(dict(centre), rows[0])] if ev is screen_ev and rows[0]["status"] == "done" else []
    in_effect, in_effect_run = ((chosen, final) if not at_bound
                                else _centre_run(level_runs + centre_rows, centre))
    record: dict[str, Any] = {"level": level, "screen_level": screen_level, "parameters": names,
              "chosen": chosen, "final": final, "sensitivities": sens,
              "calibrated": not at_bound, "at_bound": at_bound, "in_effect": in_effect,
              "in_effect_run": in_effect_run,
              "switches": {s: sur.shifts[s] for s in sur.shifts}, "check": {},
              "notes": notes, "runs": ev.log, "J": objective(final["W_g_s"], final["phi_bulk"])}
    if on_chosen is not None:  # the set is known: the sweep may start before the check ends
        on_chosen(record)
    record["probe"] = probe(ev, chosen, final, [n for n in probed if n in chosen])
    notes += [p["note"] for p in record["probe"].values()]
    for p in record["probe"].values():
        print(f"[calibrate] {p['note']}", file=out, flush=True)
    if radii_m and in_effect_run is None:
        notes.append(f"check over R: not run (the literature centre did not run at {level})")
    elif radii_m and in_effect_run is not None:
        record["check"] = check_radii(ev, in_effect, in_effect_run, radii_m)
        notes.append(check_verdict(record["check"]))
        print(f"[calibrate] {notes[-1]}", file=out, flush=True)
    return record


BOUND_MARGIN = 0.1
"""A chosen value closer than this share of its range (in the range's own scale, log
or linear) to an end counts as at the bound: not calibrated (the brief's rule: a
fitted value at a bound means the model is wrong)."""


def near_bound(p: Parameter, value: float) -> bool:
    u = p.u_of(value)
    return min(u, 1.0 - u) < BOUND_MARGIN


def _centre_run(level_runs: list[tuple[dict, dict]], centre: dict) -> tuple[dict, dict | None]:
    """The literature centre and its run at the calibration level (None if it did not run)."""
    for values, run in level_runs:
        if all(values.get(k) == v for k, v in centre.items()):
            return dict(centre), run
    return dict(centre), None


def probe(ev: Evaluator, chosen: dict, final: dict, names: list[str]) -> dict[str, dict]:
    """Each of ``names`` moved to the far end of its range from the chosen value, the
    rest as chosen, at the calibration level: does the flat silo tell the two apart?
    J's own noise is its slope in W90 times the two runs' combined error of W."""
    out = {}
    for n in names:
        p = PARAMETERS[n]
        other = p.lo if p.u_of(chosen[n]) >= 0.5 else p.hi
        r = ev([{**chosen, n: other}], f"probe {n}")[0]
        if r["status"] != "done":
            out[n] = {"value": other, "identified": False, "status": "failed",
                      "note": f"probe {n} = {other:g} does not run ({_why(ev.work / r['name'])})"}
            continue
        dW = r["W_g_s"] - final["W_g_s"]
        err_W = math.hypot(r["W_err_g_s"], final["W_err_g_s"])
        dphi = r["phi_bulk"] - final["phi_bulk"]
        J, J_final = objective(r["W_g_s"], r["phi_bulk"]), objective(final["W_g_s"], final["phi_bulk"])
        J_noise = abs(2 * (final["W_g_s"] - W90_G_S) / W90_ERR_G_S ** 2) * err_W
        identified = abs(dW) > 2 * err_W or abs(dphi) > PROBE_PHI_TOL
        verdict = (f"the flat silo tells {n} apart" if identified else
                   f"the flat silo does not identify {n} (dW within 2 errors, dphi_b within "
                   f"{PROBE_PHI_TOL:g}): its value is a choice and the hopper angles carry its spread")
        out[n] = {"value": other, "W_g_s": r["W_g_s"], "W_err_g_s": r["W_err_g_s"],
                  "phi_bulk": r["phi_bulk"], "gamma": r["gamma_integral"], "J": J,
                  "dJ": J - J_final, "J_noise": J_noise, "identified": identified, "status": "done",
                  "note": f"probe {n} = {other:g} (chosen {chosen[n]:g}) at {ev.level}: W90 = "
                          f"{r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} g/s ({dW:+.2f} +- {err_W:.2f}), "
                          f"phi_b = {r['phi_bulk']:.4f} ({dphi:+.4f}), J = {J:.4g} ({J - J_final:+.3g}, "
                          f"noise +- {J_noise:.2g}): {verdict}"}
    return out


def check_radii(ev: Evaluator, chosen: dict, final: dict, radii_m: tuple[float, ...]) -> dict:
    """Not fitted, checked: W(R) of the calibrated flat silo against Beverloo (k of
    order 1-2 d) and gamma(R) (seed 002: ~1.2 at every R)."""
    from . import orifice
    from .scene import Material

    cases = ev.radii(chosen, radii_m)
    at_10mm = batch.Case(90.0, ev.work / final["name"], ev.work / f"{final['name']}{LOG_SUFFIX}",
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
                                   "error") if k in fit},
            "beverloo_k_ok": BEVERLOO_K_RANGE_D[0] <= fit.get("beverloo_k", math.nan)
                             <= BEVERLOO_K_RANGE_D[1],
            "gamma_ok": bool(rows) and all(abs(r["gamma_integral"] - GAMMA_EXPECTED) <= GAMMA_TOL
                                           for r in rows if r["status"] == "done")}


def check_verdict(check: dict) -> str:
    """The check over R in one sentence: passed, or which expectation it misses."""
    if "error" in check:
        return f"check over R: no fit ({check['error']})"
    k, k_err = check["beverloo_k_over_d"], check["beverloo_k_over_d_err"]
    lo, hi = BEVERLOO_K_RANGE_D
    g = [(R, gm) for R, gm, st in zip(check["R_mm"], check["gamma"], check["status"]) if st == "done"]
    off = [f"{gm:.2f} at R = {R:g} mm" for R, gm in g if abs(gm - GAMMA_EXPECTED) > GAMMA_TOL]
    parts = [f"Beverloo k = {k:.2f} +- {k_err:.2f} d "
             + ("within" if check["beverloo_k_ok"] else "outside") + f" [{lo:g}, {hi:g}] d",
             f"gamma {min(gm for _, gm in g):.2f}-{max(gm for _, gm in g):.2f} "
             + (f"within {GAMMA_TOL:g} of {GAMMA_EXPECTED:g} at every R" if check["gamma_ok"] else
                f"not within {GAMMA_TOL:g} of {GAMMA_EXPECTED:g} ({', '.join(off)})")]
    ok = check["beverloo_k_ok"] and check["gamma_ok"]
    return ("check over R passed: " if ok else "check over R FAILED: ") + "; ".join(parts) + \
        ("" if ok else ": W90 and phi_b at R = 10 mm do not fix the trend with the orifice size")


# --- the file -----------------------------------------------------------------

def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return "nan" if isinstance(v, float) and math.isnan(v) else f"{v:.6g}"
    return json.dumps(str(v))


def write_toml(record: dict, path: Path, command: str, commit: str) -> None:
    lines = [
        "# The calibrated parameter set, written by `hopperfoam calibrate`:",
        "# fixed on the flat silo (alpha 90 deg, R 10 mm) against seed 002's W90 (the bulk",
        "# solid fraction as weighted in J), then used unchanged at every angle "
        "(`hopperfoam sweep",
        f"# --calibration {path}` applies [granular]; without it, the defaults).",
        "",
        "[calibration]",
        f"calibrated = {_toml_value(record.get('calibrated', True))}",
        f"command = {_toml_value(command)}",
        f"commit = {_toml_value(commit)}",
        f"level = {_toml_value(record['level'])}",
        "objective = " + _toml_value(
            f"J = ((W90 - {W90_G_S})/{W90_ERR_G_S})^2 + {PHI_BULK_WEIGHT:g} x "
            f"((phi_b - {PHI_BULK})/{PHI_BULK_ERR})^2, "
            "minimised on a screened surrogate, corrected by the runs at the level"),
        f"screen_level = {_toml_value(record['screen_level'])}",
        f"J = {_toml_value(record['J'])}",
        f"W90_g_s = {_toml_value(record['final']['W_g_s'])}",
        f"W90_err_g_s = {_toml_value(record['final']['W_err_g_s'])}",
        f"phi_bulk = {_toml_value(record['final']['phi_bulk'])}",
        f"gamma = {_toml_value(record['final']['gamma_integral'])}",
        "notes = [" + ", ".join(_toml_value(n) for n in record["notes"]) + "]",
        "",
    ]
    if record.get("calibrated", True):
        lines += ["[granular]", *(f"{k} = {_toml_value(v)}" for k, v in record["chosen"].items()), ""]
    else:
        lines += ["# NOT CALIBRATED: " + ", ".join(record["at_bound"]) + " went to a bound of its "
                  "range (see notes), so the model is off there; no override is applied and",
                  "# the literature defaults (tools/hopperfoam/scene.py) stay in effect.",
                  "[granular]", "",
                  "[rejected]", "# the objective's minimum, not applied",
                  *(f"{k} = {_toml_value(v)}" for k, v in record["chosen"].items()), ""]
    for name in record["parameters"]:
        p = PARAMETERS[name]
        lines += [f"[ranges.{name}]", f"lo = {_toml_value(p.lo)}", f"hi = {_toml_value(p.hi)}",
                  f"source = {_toml_value(p.source)}", ""]
    for name, s in record["sensitivities"].items():
        lines += [f"[sensitivity.{name}]", "# change from the low to the high end of the range",
                  f"phi_bulk = {_toml_value(s['phi_bulk'])}", f"W_g_s = {_toml_value(s['W_g_s'])}", ""]
    for name, pr in record.get("probe", {}).items():
        lines += [f"[probe.{name}]",
                  "# the chosen set with this parameter at the other end of its range",
                  *(f"{k} = {_toml_value(v)}" for k, v in pr.items() if k != "note"), ""]
    check = record.get("check", {})
    if not check:
        lines += ["# [check] over R: not run yet (hopperfoam calibrate writes it when it is)", ""]
    if check:
        lines += ["[check]", "# not fitted: the flat silo with the set in effect at other orifice radii"]
        for k, v in check.items():
            if isinstance(v, list):
                lines.append(f"{k} = [" + ", ".join(_toml_value(x) for x in v) + "]")
            else:
                lines.append(f"{k} = {_toml_value(v)}")
        lines.append("")
    for name, s in record.get("switches", {}).items():
        lines += [f"[switch.{name}]", f"# change when {name} = {SWITCHES[name][1]!r}",
                  f"phi_bulk = {_toml_value(s['phi_bulk'])}", f"W_g_s = {_toml_value(s['W_g_s'])}", ""]
    keys = ["stage", "level", "name", *record["parameters"], *SWITCHES,
            "W_g_s", "W_err_g_s", "phi_bulk",
            "gamma_integral", "cpu_time_s", "status"]
    for run in record["runs"]:
        lines += ["[[runs]]", *(f"{k} = {_toml_value(run[k])}" for k in keys if k in run), ""]
    Path(path).write_text("\n".join(lines))


def write_markdown(record: dict, path: Path, command: str) -> None:
    """The same record for a person: the chosen set, J, every run, the notes, the check."""
    names = record["parameters"]
    f = record["final"]
    lines = ["# Calibration on the flat silo", "",
             f"Made by `{command}`: screening at {record['screen_level']}, calibrated runs at "
             f"{record['level']}.  Objective J = ((W90 - {W90_G_S})/{W90_ERR_G_S})^2 + "
             f"{PHI_BULK_WEIGHT:g} x ((phi_b - {PHI_BULK})/{PHI_BULK_ERR})^2 (seed 002's flat silo, "
             "R = 10 mm; phi_b weighted 0: a check, not a target).", "",
             ("" if record.get("calibrated", True) else
              "**Not calibrated**: " + ", ".join(record["at_bound"]) + " went to a bound of its "
              "range, which says the model is off, not that the value is measured; the "
              "literature defaults stay in effect (" + ", ".join(
                  f"{k} = {_fmt(v)}" for k, v in record["in_effect"].items()) + ").  The "
              "check over R below is of that set" + (
                  f"; at {record['level']} it gives W90 = {record['in_effect_run']['W_g_s']:.2f} +- "
                  f"{record['in_effect_run']['W_err_g_s']:.2f} g/s "
                  f"({record['in_effect_run']['W_g_s'] / W90_G_S - 1:+.1%} from {W90_G_S})"
                  if record.get("in_effect_run") else "") + ".\n\n"),
             ("**Chosen**: " if record.get("calibrated", True)
              else "**Objective's minimum (rejected)**: ")
             + ", ".join(f"{k} = {_fmt(v)}" for k, v in record["chosen"].items())
             + f": W90 = {f['W_g_s']:.2f} +- {f['W_err_g_s']:.2f} g/s (measured {W90_G_S} +- "
             f"{W90_ERR_G_S}), phi_b = {f['phi_bulk']:.4f} (measured {PHI_BULK} +- {PHI_BULK_ERR}), "
             f"gamma = {f['gamma_integral']:.3f}, J = {record['J']:.4g}.", "",
             "| parameter | range | source |", "|---|---|---|",
             *(f"| {n} | {PARAMETERS[n].lo:g} - {PARAMETERS[n].hi:g}"
               f"{' (log)' if PARAMETERS[n].log else ''} | {PARAMETERS[n].source} |" for n in names),
             "", "| stage | level | " + " | ".join(names)
             + " | W90 (g/s) | phi_b | gamma | J | CPU (s) |",
             "|" + "---|" * (len(names) + 7)]
    for r in record["runs"]:
        J = objective(r["W_g_s"], r["phi_bulk"])
        lines.append(f"| {r['stage']} | {r['level']} | " + " | ".join(_fmt(r[n]) for n in names)
                     + f" | {r['W_g_s']:.2f} +- {r['W_err_g_s']:.2f} | {r['phi_bulk']:.4f} | "
                     f"{r['gamma_integral']:.3f} | {J:.4g} | {r['cpu_time_s']:.0f} |"
                     if r["status"] == "done" else
                     f"| {r['stage']} | {r['level']} | " + " | ".join(_fmt(r[n]) for n in names)
                     + " | failed | | | | |")
    lines += ["", "Notes:", "", *(f"- {n}" for n in record["notes"]), ""]
    c = record.get("check") or {}
    if c:
        lines += ["Check over R (not fitted; the set in effect at other orifice radii):", "",
                  "| R (mm) | W (g/s) | gamma | status |", "|---|---|---|---|",
                  *(f"| {R:g} | {W:.2f} | {g:.3f} | {st} |"
                    for R, W, g, st in zip(c["R_mm"], c["W_g_s"], c["gamma"], c["status"])),
                  "", f"Beverloo fit: C = {c.get('beverloo_C', math.nan):.3f} +- "
                  f"{c.get('beverloo_C_err', math.nan):.3f}, k = {c['beverloo_k_over_d']:.2f} +- "
                  f"{c['beverloo_k_over_d_err']:.2f} d (seed 002: C ~ 0.58, k ~ 1.5 d); gamma "
                  f"{c.get('gamma_mean', math.nan):.3f} +- {c.get('gamma_sd', math.nan):.3f} "
                  "(seed 002: ~1.2).", "", f"**{check_verdict(c)}**", ""]
    else:
        lines += ["Check over R: not run yet.", ""]
    Path(path).write_text("\n".join(lines))


def load(path: Path | None) -> dict[str, float]:
    """The [granular] overrides of a calibration file ({} for None)."""
    return load_parameter_set(path).get("granular", {})


def command(work: Path, level: str, names: list[str], jobs: int, screen_level: str,
            switches: tuple[str, ...], radii_m: tuple[float, ...], out_toml: Path,
            command_line: str, out=None, slurm: Slurm | None = None) -> int:
    """``hopperfoam calibrate``: the calibration, its TOML and markdown written as
    soon as a set is chosen and again at the end; exit code 1 if it failed.  Each
    stage's runs go to this machine, or with ``slurm`` as one job array a stage
    (waited for: a stage needs the one before)."""
    out = out or sys.stdout
    from .records import code_commit as _commit

    def write(record: dict) -> None:
        write_toml(record, out_toml, command_line, _commit())
        write_markdown(record, out_toml.with_suffix(".md"), command_line)
        print(f"[calibrate] wrote {out_toml}, {out_toml.with_suffix('.md')}"
              + ("" if record["check"] else " (the check over R still to come)"),
              file=out, flush=True)

    try:
        runner = batch.run_cases if slurm is None else functools.partial(
            batch.run_cases, slurm=dataclasses.replace(slurm, wait=True))
        record = calibrate(work, level, names, jobs, out=out, runner=runner,
                           screen_level=screen_level, switches=switches, on_chosen=write,
                           radii_m=radii_m)
    except CalibrationError as err:
        print(f"hopperfoam calibrate: error: {err}", file=sys.stderr)
        return 1
    write(record)  # again: with the probe and the check over R
    if record.get("calibrated", True):
        print(f"[calibrate] chosen: {record['chosen']}; W90 = {record['final']['W_g_s']:.2f} g/s, "
              f"phi_b = {record['final']['phi_bulk']:.3f}, J = {record['J']:.2f}", file=out)
    else:
        print(f"[calibrate] NOT calibrated: {', '.join(record['at_bound'])} at a bound of its "
              f"range (objective's minimum {record['chosen']}, rejected); the literature "
              f"defaults {record['in_effect']} stay in effect", file=out)
    return 0
