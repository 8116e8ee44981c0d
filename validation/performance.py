# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""What a case costs, and each lever on it, against the same baseline (issue 17).

Every lever is a scene variant run at the default level at 10, 30, 60 and 90 deg
next to the baseline (today's defaults), in one invocation on this machine; per
run: cells, time steps, simulated seconds, the solver's CPU seconds, us per
cell-step, W with its error, and W's change against the baseline in combined
errors.  The stop-rule lever needs no run of its own: the solver is
deterministic, so the rule is replayed on the baseline's own W(t) (the first
check time, every 0.05 s, at which it would have stopped; CPU scaled by the
share of the steps done by then).

    .venv/bin/python validation/performance.py [-j 2] [--work runs/perf]
        [--levers tube10mm ...] [--report-only]

Writes validation/cost/performance.{md,csv}.
"""

from __future__ import annotations

import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hopperfoam import batch, tables
from hopperfoam.analysis import steady_window
from hopperfoam.folder import read_scene
from hopperfoam.layout import RESULTS_JSON, W_CSV
from hopperfoam.scene import compose, parse_sets

HERE = Path(__file__).resolve().parent
ALPHAS = (10.0, 30.0, 60.0, 90.0)
LEVEL = "fine"


GLIBC = (("HOPPERFOAM_ALLOCATOR", "glibc"),)
TCMALLOC = (("HOPPERFOAM_ALLOCATOR", "tcmalloc"),)
COARSE = "runs/evr/alpha{alpha:g}_coarse_co0.3"
"""The finished coarse (2 d) cases of validation/convergence/error_vs_runtime.md."""
RERUN = "{work}/baseline/alpha{alpha:g}_fine"
"""The baseline's own finished cases."""
OTHER_MODEL = "runs/sweep_wall17.7_lit/alpha{alpha:g}_fine"
"""Finished fine cases of another model (wall friction angle 17.7 instead of 15.3 deg,
W 0.7-1.9 % lower: validation/prediction/W_alpha_wall17.7.md), the developed start of a model change."""


@dataclass(frozen=True)
class Lever:
    name: str
    what: str
    sets: tuple[str, ...] = ()
    """Scene overrides (GROUP.FIELD=VALUE) of the variant; none for the baseline."""
    alphas: tuple[float, ...] = ALPHAS
    start_from: str = ""
    """A finished case per angle ({alpha:g} in the pattern) whose fields start the run."""
    env: tuple[tuple[str, str], ...] = GLIBC
    """Environment of the run: the levers measured before tcmalloc ran with glibc's
    malloc, like the baseline."""


BASELINE = Lever("baseline", "the defaults before issue 17 (fine, 1 d cells, 2 cm free-fall "
                 "tube, 1.5 s minimum steady window, 2 % target error, glibc's malloc)")
LEVERS = (
    Lever("tube10mm", "free-fall tube 1 cm instead of 2 cm: the fastest cells (the jet at "
          "the tube's bottom, particle Courant 0.36 against 0.22 at the orifice) set dt",
          ("geometry.tube_length_m=0.01",)),
    Lever("phi0_058", "fill at phi_0 = 0.58, the flowing bed's own bulk fraction (0.581 at "
          "90 deg), instead of 0.60: does the start-up relaxation of W shorten?",
          ("granular.phi_0=0.58",)),
    Lever("outer1", "one PIMPLE outer corrector instead of two (pre-issue-16 model: W +3.8 % "
          "at 90 deg coarse, validation/archive/profile.md)", ("numerics.n_outer=1",)),
    Lever("tube40mm", "free-fall tube 4 cm: is W independent of where the outlet is? (a "
          "domain check, since the 1 cm tube moved W)", ("geometry.tube_length_m=0.04",),
          (60.0, 90.0)),
    Lever("co045", "Courant limits 0.45 instead of 0.3 (maxCo = maxAlphaCo)",
          ("numerics.max_co=0.45", "numerics.max_alpha_co=0.45")),
    Lever("developed", "a developed start: each angle from the finished coarse (2 d) case of "
          "validation/convergence/error_vs_runtime.md (run.start_from, mapFields), the rest as "
          "the baseline",
          ("run.steady_min_window_developed_s=1.5",),
          start_from=COARSE),
    Lever("tcmalloc", "the baseline with tcmalloc (foam.allocator_name, now the default) instead "
          "of glibc's malloc: the same fields bit for bit, fewer page faults", env=TCMALLOC),
    Lever("model_change", "a developed start across a model change (refused unless "
          "run.start_from_other_model): tcmalloc, from the finished fine cases of another model "
          "(wall friction 17.7 deg), the steady window >= 0.5 s "
          "(steady_min_window_developed_s) and >= 10 correlation times",
          ("run.start_from_other_model=true",), start_from=OTHER_MODEL, env=TCMALLOC),
    Lever("from_coarse_05", "a finer mesh of the same scene: tcmalloc, a developed start "
          "from the finished coarse (2 d) case (as lever developed), the steady window >= 0.5 s "
          "and >= 10 correlation times", ("run.steady_min_window_developed_s=0.5",),
          start_from=COARSE, env=TCMALLOC),
    Lever("rerun_05", "a rerun of the same scene (`hopperfoam all --force` keeps the run it "
          "replaces in previous/ and starts from it): tcmalloc, from the baseline's own finished "
          "case, the steady window >= 0.5 s and >= 10 correlation times",
          ("run.steady_min_window_developed_s=0.5",), start_from=RERUN, env=TCMALLOC),
    Lever("from_coarse", "today's defaults for a finer mesh of the same scene: as from_coarse_05 "
          "with the default developed window, >= 1.0 s", start_from=COARSE, env=TCMALLOC),
    Lever("rerun", "today's defaults for a rerun of the same scene: as rerun_05 with the "
          "default developed window, >= 1.0 s", start_from=RERUN, env=TCMALLOC),
    Lever("growth107", "mesh growth ratio 1.07 instead of 1.08: the same cell size at the "
          "orifice and the same domain, another unstructured mesh -- how much does W owe to "
          "the mesh's pattern alone?", ("numerics.growth=1.07",), (60.0, 90.0)),
)
STOP_RULES = {
    "stop_1.0s": dict(min_window_s=1.0, window_taus=10.0, rel_err=0.01),
    "stop_0.5s": dict(min_window_s=0.5, window_taus=10.0, rel_err=0.01),
}
"""Replayed stop rules: the minimum window, the window in correlation times of W,
the target relative error of W."""

FIELDS = ["lever", "alpha_deg", "status", "cells", "time_steps", "sim_time_s", "cpu_time_s",
          "source_cpu_s",
          "wall_time_s", "us_per_cell_step", "W_g_s", "W_err_g_s", "dW_sigma", "cpu_ratio"]


def case_dir(work: Path, lever: str, alpha: float) -> Path:
    return work / lever / f"alpha{alpha:g}_{LEVEL}"


def case_of(work: Path, lever: Lever, alpha: float) -> batch.Case:
    """The lever's scene at ``alpha`` (the defaults, its overrides, its developed
    start) in its folder, with its environment."""
    sets = parse_sets(list(lever.sets))
    if lever.start_from:
        sets.setdefault("run", {})["start_from"] = \
            str(Path(lever.start_from.format(alpha=alpha, work=work)).resolve())
    scene, parameters = compose(options={"geometry": {"alpha_deg": alpha},
                                         "numerics": {"level": LEVEL}}, sets=sets)
    d = case_dir(work, lever.name, alpha)
    return batch.case_of(d.parent, d.name, scene, parameters, env=dict(lever.env))


def run(work: Path, levers: list[Lever], jobs: int) -> None:
    cases = [case_of(work, lever, a) for lever in levers for a in lever.alphas]
    batch.run_cases(batch.unfinished(cases), jobs, resume=True)


def _source_cpu(case: Path | None) -> float:
    """CPU of the case a developed start was mapped from (0 for the fill)."""
    src = read_scene(case).run.start_from if case else ""
    p = Path(src) / RESULTS_JSON if src else None
    return json.loads(p.read_text()).get("cpu_time_s", math.nan) if p and p.exists() else 0.0


def _row(lever: str, alpha: float, r: dict, case: Path | None = None) -> dict:
    cells, steps = r.get("cells", 0), r.get("time_steps", 0)
    return {"lever": lever, "alpha_deg": alpha, "status": "done" if r else "failed",
            "source_cpu_s": _source_cpu(case) if r else math.nan,
            "cells": cells, "time_steps": steps, "sim_time_s": r.get("sim_time_s", math.nan),
            "cpu_time_s": r.get("cpu_time_s", math.nan),
            "wall_time_s": r.get("wall_time_s", math.nan),
            "us_per_cell_step": (1e6 * r["cpu_time_s"] / (cells * steps)
                                 if r and cells and steps else math.nan),
            "W_g_s": r.get("W_g_s", math.nan), "W_err_g_s": r.get("W_err_g_s", math.nan)}


def replay(case: Path, rule: dict) -> dict | None:
    """Where the stop rule would have stopped the case: its window's W and the
    share of the simulated time, steps and CPU used by then."""
    r = json.loads((case / RESULTS_JSON).read_text())
    t, W, _ = np.loadtxt(case / W_CSV, delimiter=",", skiprows=1, unpack=True)
    for t_end in np.arange(0.3, t[-1] + 1e-9, 0.05):
        sel = t <= t_end
        w = steady_window(t[sel], W[sel], rule["min_window_s"], drift_tol=0.01,
                          window_taus=rule["window_taus"])
        if w is not None and w.steady and w.W_err_kg_s < rule["rel_err"] * abs(w.W_kg_s):
            share = int(sel.sum()) / len(t)  # W_t has one row per time step
            return {"cells": r["cells"], "time_steps": int(sel.sum()),
                    "sim_time_s": float(t_end), "cpu_time_s": r["cpu_time_s"] * share,
                    "wall_time_s": r["wall_time_s"] * share,
                    "W_g_s": 1e3 * w.W_kg_s, "W_err_g_s": 1e3 * w.W_err_kg_s}
    return None


def rows_of(work: Path, levers: list[Lever]) -> list[dict]:
    rows = []
    base = {}
    for a in ALPHAS:
        p = case_dir(work, BASELINE.name, a) / RESULTS_JSON
        base[a] = json.loads(p.read_text()) if p.exists() else {}
        rows.append(_row(BASELINE.name, a, base[a]))
    for lever in levers:
        for a in lever.alphas:
            p = case_dir(work, lever.name, a) / RESULTS_JSON
            rows.append(_row(lever.name, a, json.loads(p.read_text()) if p.exists() else {},
                             p.parent))
    for name, rule in STOP_RULES.items():
        for a in ALPHAS:
            d = case_dir(work, BASELINE.name, a)
            got = replay(d, rule) if base[a] else None
            rows.append(_row(name, a, got or {}))
    for row in rows:
        b = base.get(row["alpha_deg"]) or {}
        if b and row["status"] == "done":
            row["dW_sigma"] = (row["W_g_s"] - b["W_g_s"]) / math.hypot(row["W_err_g_s"],
                                                                       b["W_err_g_s"])
            row["cpu_ratio"] = b["cpu_time_s"] / row["cpu_time_s"]
        else:
            row["dW_sigma"] = row["cpu_ratio"] = math.nan
    return rows


def write(rows: list[dict], levers: list[Lever], out: Path, command: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    what = {BASELINE.name: BASELINE.what, **{lv.name: lv.what for lv in levers},
            **{n: (f"stop rule replayed on the baseline: window >= {r['min_window_s']:g} s and "
                   f">= {r['window_taus']:g} correlation times of W, error <= "
                   f"{100 * r['rel_err']:g} %") for n, r in STOP_RULES.items()}}
    lines = ["# What a case costs (issue 17)", "",
             f"Made by `{command}`.  Level {LEVEL} (1 d cells at the orifice), literature "
             "parameters; CPU = the solver's ExecutionTime (one core per run); dW = W minus the "
             "baseline's W in combined errors; CPU ratio = baseline CPU / lever CPU (the run "
             "alone; a developed start's source run is the '+ source' column, paid once per "
             "angle and level).", "",
             "| lever | what |", "|---|---|",
             *(f"| {n} | {w} |" for n, w in what.items()), "",
             "| lever | alpha | cells | steps | sim (s) | CPU (s) | + source CPU (s) | us/cell-step | "
             "W (g/s) | dW (errors) | CPU ratio |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "done":
            lines.append(f"| {r['lever']} | {r['alpha_deg']:g} | failed or not run | | | | | | | | |")
            continue
        lines.append(f"| {r['lever']} | {r['alpha_deg']:g} | {r['cells']} | {r['time_steps']} | "
                     f"{r['sim_time_s']:.2f} | {r['cpu_time_s']:.0f} | "
                     f"{r['source_cpu_s']:.0f} | {r['us_per_cell_step']:.1f} | "
                     f"{r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} | "
                     f"{r['dW_sigma']:+.1f} | {r['cpu_ratio']:.2f} |")
    for name in [BASELINE.name, *(lv.name for lv in levers), *STOP_RULES]:
        mine = [r for r in rows if r["lever"] == name and r["status"] == "done"]
        if mine:
            cpu = sum(r["cpu_time_s"] for r in mine)
            lines.append(f"\n- {name}: {cpu:.0f} s CPU over {len(mine)} angles"
                         + (f", worst |dW| {max(abs(r['dW_sigma']) for r in mine):.1f} errors"
                            if name != BASELINE.name else ""))
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def compare_sweeps(base: Path, new: Path, out: Path, command: str) -> list[dict]:
    """Angle by angle, a sweep folder against a baseline sweep folder: W, its change
    in combined errors, and the CPU."""
    base_of = {c.path.name: c.results for c in tables.collect(base)}
    rows = []
    for c in sorted(tables.collect(new), key=lambda c: -c.alpha_deg):
        b, r = base_of.get(c.path.name, {}), c.results
        row = _row(Path(new).name, c.alpha_deg, r, c.path)
        if b:
            row["dW_sigma"] = (r["W_g_s"] - b["W_g_s"]) / math.hypot(r["W_err_g_s"], b["W_err_g_s"])
            row["cpu_ratio"] = b["cpu_time_s"] / r["cpu_time_s"]
            row["base_W_g_s"], row["base_cpu_s"] = b["W_g_s"], b["cpu_time_s"]
        rows.append(row)
    tables.write_csv(rows, out, [*FIELDS, "base_W_g_s", "base_cpu_s"])
    lines = ["# A sweep against the baseline sweep", "", f"Made by `{command}`: {new} against "
             f"{base}, level {LEVEL}; dW in combined errors.", "",
             "| alpha | steps | sim (s) | CPU (s) | baseline CPU (s) | W (g/s) | baseline W | "
             "dW (errors) | CPU ratio |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "base_W_g_s" not in r:
            lines.append(f"| {r['alpha_deg']:g} | failed or not in both | | | | | | | |")
            continue
        lines.append(f"| {r['alpha_deg']:g} | {r['time_steps']} | {r['sim_time_s']:.2f} | "
                     f"{r['cpu_time_s']:.0f} | {r['base_cpu_s']:.0f} | {r['W_g_s']:.1f} +- "
                     f"{r['W_err_g_s']:.1f} | {r['base_W_g_s']:.1f} | {r['dW_sigma']:+.1f} | "
                     f"{r['cpu_ratio']:.2f} |")
    done = [r for r in rows if "base_W_g_s" in r]
    if done:
        cpu, base_cpu = sum(r["cpu_time_s"] for r in done), sum(r["base_cpu_s"] for r in done)
        lines += ["", f"Total CPU {cpu:.0f} s against {base_cpu:.0f} s ({base_cpu / cpu:.2f}x); "
                  f"worst |dW| {max(abs(r['dW_sigma']) for r in done):.1f} errors."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return rows


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/perf", out=HERE / "cost" / "performance.csv")
    ap.add_argument("--levers", nargs="+", default=[lv.name for lv in LEVERS],
                    choices=[lv.name for lv in LEVERS])
    ap.add_argument("--compare", type=Path, nargs=2, metavar=("BASE", "NEW"), default=None,
                    help="compare two sweep folders angle by angle instead (-> --out)")
    args = ap.parse_args()
    command = ".venv/bin/python validation/performance.py " + " ".join(sys.argv[1:])
    if args.compare:
        compare_sweeps(*args.compare, args.out, command)
        print(args.out.with_suffix(".md").read_text())
        return 0
    levers = [lv for lv in LEVERS if lv.name in args.levers]
    if not args.report_only:
        run(args.work, [BASELINE, *levers], args.jobs)
    rows = rows_of(args.work, levers)
    write(rows, levers, args.out,
          ".venv/bin/python validation/performance.py " + " ".join(sys.argv[1:]))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
