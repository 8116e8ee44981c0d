# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The stability suite: stiff and extreme cases, their verdicts, and what makes them run.

Each case is the default scene with a few fields changed.  It runs at the
suite's level for a short physical time, first with the defaults alone and the
crash restarts of ``hopperfoam run`` switched off (so the verdict is the
model's and the numerics' own), then, if that was not stable, with the
suite's recommendation (:data:`RECOMMENDED`: the crash restarts on and the
Courant limits halved).  Every run is watched by the run monitor
(:mod:`hopperfoam.monitor`); its ``verdict.json`` names the field, the time
and the place of a divergence.  ``hopperfoam stability`` runs it and writes
``<work>/stability.{csv,md}`` (``--csv validation/stability/stability.csv``: the project's).
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass, field
from pathlib import Path

from . import batch, records
from .layout import RESULTS_JSON
from .monitor import VERDICT_JSON
from .scene import compose, merged
from .slurm import Slurm


@dataclass(frozen=True)
class StiffCase:
    name: str
    description: str
    alpha_deg: float
    sets: dict = field(default_factory=dict)
    """Its scene's changes from the defaults, {GROUP: {FIELD: VALUE}}."""
    R_m: float | None = None
    level: str | None = None
    """Its own mesh level (None: the suite's), e.g. where the suite's cells would
    leave fewer than scene.MIN_ORIFICE_CELLS across a small orifice."""


STABLE = ("stable", "not steady")
"""Monitor verdicts of a run that neither crashed nor diverged ("not steady": it
ran through, but its W window is not steady: a statement about W, not stability)."""


def _set(**fields) -> dict[str, dict]:
    """GROUP__FIELD=VALUE keywords as {GROUP: {FIELD: VALUE}}."""
    out: dict[str, dict] = {}
    for key, value in fields.items():
        group, _, name = key.partition("__")
        out.setdefault(group, {})[name] = value
    return out



CASES = (
    StiffCase("alpha10", "steepest cone, alpha = 10 deg", 10),
    StiffCase("alpha90", "flat bottom, alpha = 90 deg", 90),
    StiffCase("phi0_062", "homogeneous initial fill phi_0 = 0.62, next to phi_max = 0.63 "
              "(60 deg)", 60, _set(granular__phi_0=0.62, run__fill="homogeneous")),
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


def common_sets(end_time_s: float) -> dict[str, dict]:
    """A short run, no steady stop, analysed over its last third (and always from
    the fill: a rerun tests the start-up from rest again)."""
    return _set(run__end_time_s=end_time_s, run__stop_when_steady=False,
                run__steady_min_window_s=end_time_s / 3, run__crash_retries=0)


def run(level: str, end_time_s: float, work: Path, jobs: int, names=NAMES,
        out=None, slurm: Slurm | None = None) -> list[dict]:
    """Both passes of the chosen cases; one row per case."""
    out = out or sys.stdout
    chosen = [c for c in CASES if c.name in names]
    first = _pass(chosen, level, end_time_s, Path(work) / "defaults", jobs, {}, out, slurm)
    again = [c for c in chosen if first[c.name]["verdict"] not in STABLE]
    second = _pass(again, level, end_time_s, Path(work) / "recommended", jobs, RECOMMENDED,
                   out, slurm) if again else {}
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


def scene_of(c: StiffCase, level: str, end_time_s: float, extra: dict[str, dict]):
    """The scene of case ``c`` in a pass (``extra``: the recommendation or nothing)
    and each field's source."""
    geometry = {"alpha_deg": c.alpha_deg, **({"R_m": c.R_m} if c.R_m is not None else {})}
    return compose(options={"geometry": geometry, "numerics": {"level": c.level or level}},
                   sets=merged(common_sets(end_time_s), c.sets, extra))


def _pass(cases, level, end_time_s, work, jobs, extra, out, slurm=None) -> dict[str, dict]:
    runs = []
    for c in cases:
        scene, parameters = scene_of(c, level, end_time_s, extra)
        name = scene.case_name(with_radius=c.R_m is not None, label=c.name)
        runs.append(batch.case_of(work, name, scene, parameters, from_fill=True))
    batch.run_cases(runs, jobs, out=out, slurm=slurm)
    return {c.name: _outcome(r) for c, r in zip(cases, runs)}


def _outcome(c: batch.Case) -> dict:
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


def suite(level: str, end_time_s: float, work: Path, jobs: int, names, csv_path: Path,
          command: str, out=None, slurm: Slurm | None = None) -> list[dict]:
    """``hopperfoam stability``: both passes, the table as CSV and markdown (the cases
    on this machine, or as Slurm job arrays with ``slurm``)."""
    out = out or sys.stdout
    rows = run(level, end_time_s, work, jobs, names, out=out, slurm=slurm)
    csv_path.parent.mkdir(parents=True, exist_ok=True)
    records.write_csv(rows, csv_path, FIELDS)
    write_markdown(rows, csv_path.with_suffix(".md"), command)
    for r in rows:
        print(f"  {r['case']:14s} {r['outcome']}", file=out)
    print(f"wrote {csv_path}, {csv_path.with_suffix('.md')}", file=out)
    return rows
