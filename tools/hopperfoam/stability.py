"""The stability suite: stiff and extreme cases, their verdicts, and what makes them run.

Each case is the default scene with a few fields changed.  It runs at the
suite's level for a short physical time, first with the defaults alone and the
crash restarts of ``hopperfoam run`` switched off (so the verdict is the
model's and the numerics' own), then, if that was not stable, with the
suite's recommendation (:data:`RECOMMENDED`: the crash restarts on and the
Courant limits halved).  Every run is watched by the run monitor
(:mod:`hopperfoam.monitor`); its ``verdict.json`` names the field, the time
and the place of a divergence.  ``hopperfoam stability`` runs it and writes
``validation/stability.{csv,md}``.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

from . import sweep
from .layout import RESULTS_JSON
from .monitor import VERDICT_JSON


@dataclass(frozen=True)
class StiffCase:
    name: str
    description: str
    alpha_deg: float
    options: tuple[str, ...] = ()
    R_m: float | None = None
    level: str | None = None
    """Its own mesh level (None: the suite's), e.g. where the suite's cells would
    leave fewer than scene.MIN_ORIFICE_CELLS across a small orifice."""


STABLE = ("stable", "not steady")
"""Monitor verdicts of a run that neither crashed nor diverged ("not steady": it
ran through, but its W window is not steady: a statement about W, not stability)."""


def _set(**fields) -> tuple[str, ...]:
    return tuple(a for k, v in fields.items() for a in ("--set", f"{k.replace('__', '.')}={v}"))


CASES = (
    StiffCase("alpha10", "steepest cone, alpha = 10 deg", 10),
    StiffCase("alpha90", "flat bottom, alpha = 90 deg", 90),
    StiffCase("phi0_062", "initial fill phi_0 = 0.62, next to phi_max = 0.63 (60 deg)", 60,
              _set(granular__phi_0=0.62)),
    StiffCase("deltamin_0005", "alphaDeltaMin = 0.005: the frictional pressure near "
              "packing (0.03/0.005)^5 ~ 8e3 times stiffer (60 deg)", 60,
              _set(granular__alpha_delta_min=0.005)),
    StiffCase("courant_x2", "twice the Courant limits, maxCo = maxAlphaCo = 0.6 (30 deg)", 30,
              _set(numerics__max_co=0.6, numerics__max_alpha_co=0.6)),
    StiffCase("R_5d", "small orifice R = 5 d = 5 mm (flat, 1 d cells)", 90, R_m=0.005,
              level="fine"),
    StiffCase("R_15mm", "large orifice R = 15 mm (flat; diverged at 0.09 s in the coarse "
              "orifice-size study)", 90, R_m=0.015),
    StiffCase("seed_alt_30", "seed 002's alternative set phi_min 0.57, phi_max 0.62, "
              "specularity 0.2 at 30 deg (unstable below 50 deg in the paper)", 30,
              _set(granular__phi_min=0.57, granular__phi_max=0.62, granular__specularity=0.2)),
    StiffCase("seed_alt_60", "the same alternative set at 60 deg", 60,
              _set(granular__phi_min=0.57, granular__phi_max=0.62, granular__specularity=0.2)),
    StiffCase("smooth_wall_20", "frictionless smooth wall (wall friction 0, specularity 0.01) "
              "at 20 deg: before the dilute limiter it crashed at t = 0.14 s (531 m/s below "
              "the orifice)", 20,
              _set(granular__wall_friction_angle_deg=0, granular__specularity=0.01)),
    StiffCase("rough_wall_10", "wall friction 17.7 deg (glass on aluminium, the band's rough "
              "end) at 10 deg", 10, _set(granular__wall_friction_angle_deg=17.7)),
    StiffCase("no_drag_30", "no air drag (seed 002's decoupled phases) at 30 deg", 30,
              _set(granular__drag="none")),
)
NAMES = tuple(c.name for c in CASES)

RECOMMENDED = _set(run__crash_retries=2, numerics__max_co=0.15, numerics__max_alpha_co=0.15)
RECOMMENDED_TEXT = ("Courant limits halved (maxCo = maxAlphaCo = 0.15) and the crash "
                    "restarts on (run.crash_retries = 2)")


def common_options(end_time_s: float) -> list[str]:
    """A short run, no steady stop, analysed over its last third."""
    return [*_set(run__end_time_s=end_time_s, run__stop_when_steady="false",
                  run__steady_min_window_s=end_time_s / 3, run__crash_retries=0),
            "--from-fill"]  # a rerun tests the start-up from rest again


def run(level: str, end_time_s: float, work: Path, jobs: int, names=NAMES,
        out=sys.stdout) -> list[dict]:
    """Both passes of the chosen cases; one row per case."""
    chosen = [c for c in CASES if c.name in names]
    first = _pass(chosen, level, end_time_s, Path(work) / "defaults", jobs, (), out)
    again = [c for c in chosen if first[c.name]["verdict"] not in STABLE]
    second = _pass(again, level, end_time_s, Path(work) / "recommended", jobs, RECOMMENDED,
                   out) if again else {}
    rows = []
    for c in chosen:
        d, r = first[c.name], second.get(c.name)
        if d["verdict"] in STABLE:
            outcome = "stable with the defaults"
        elif r and r["verdict"] in STABLE:
            outcome = f"stable with the recommendation ({RECOMMENDED_TEXT})"
        else:
            last = r or d
            outcome = (f"fails: {last['verdict']} ({last['field_name'] or 'solver'}) at "
                       f"t = {last['time_s']:.4g} s: {last['reason']}")
        rows.append({"case": c.name, "description": c.description, "level": level,
                     "end_time_s": end_time_s, "outcome": outcome,
                     **{f"default_{k}": v for k, v in d.items()},
                     **{f"recommended_{k}": v for k, v in (r or {}).items()}})
    return rows


def _pass(cases, level, end_time_s, work, jobs, extra, out) -> dict[str, dict]:
    runs = [sweep.Case(c.alpha_deg, work / c.name, work / f"{c.name}.log", R_m=c.R_m,
                       extra=[*c.options, *extra, *(["--level", c.level] if c.level else [])])
            for c in cases]
    sweep.run_cases(runs, level, jobs, common_options(end_time_s), out=out)
    return {c.name: _outcome(r) for c, r in zip(cases, runs)}


def _outcome(c: sweep.Case) -> dict:
    """The verdict of one run (verdict.json), its W and cost where it finished."""
    v = {"verdict": "failed", "reason": c.reason, "field_name": "", "time_s": math.nan,
         "location": "", "last_good_time_s": None}
    path = c.path / VERDICT_JSON
    if path.exists():
        v.update({k: val for k, val in json.loads(path.read_text()).items() if k in v})
    res = c.path / RESULTS_JSON
    r = json.loads(res.read_text()) if res.exists() else {}
    v.update(W_g_s=r.get("W_g_s", math.nan), wall_time_s=c.wall_s,
             retries=len(r.get("retries", [])))
    return v


FIELDS = ["case", "description", "level", "end_time_s", "outcome", "default_verdict",
          "default_reason", "default_field_name", "default_time_s", "default_location",
          "default_last_good_time_s", "default_W_g_s", "default_wall_time_s",
          "recommended_verdict", "recommended_reason", "recommended_time_s",
          "recommended_W_g_s", "recommended_wall_time_s", "recommended_retries"]


def write_markdown(rows: list[dict], path: Path, command: str) -> None:
    lines = ["# Stability on stiff and extreme cases", "",
             f"Made by `{command}`.  Each case runs first with the defaults (crash restarts "
             f"off), then, if not stable, with the recommendation: {RECOMMENDED_TEXT}.  "
             "Verdicts from the run monitor (`verdict.json` of each case).", "",
             "| case | what | defaults | W (g/s) | wall (s) | recommendation | outcome |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        d = r["default_verdict"] + (f": {r['default_reason']}" if r["default_verdict"] not in STABLE
                                    else "")
        rec = r.get("recommended_verdict", "-") or "-"
        if rec not in ("-", *STABLE):
            rec += f": {r.get('recommended_reason', '')}"
        w = r["recommended_W_g_s"] if r.get("recommended_verdict") in STABLE else r["default_W_g_s"]
        lines.append(f"| {r['case']} | {r['description']} | {d} | {w:.1f} | "
                     f"{r['default_wall_time_s']:.0f} | {rec} | {r['outcome']} |")
    path.write_text("\n".join(lines) + "\n")
