# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Which knob the angle dependence hangs on (issue 8): W(alpha)/W90 at 30 and 60 deg
with each calibrated parameter moved to either end of its range.

For the calibrated set (validation/prediction/calibrated.toml) and for each parameter it
calibrated: the flat silo, 60 and 30 deg with that parameter at the low and at
the high end of its range (calibrate.PARAMETERS), the others as calibrated;
plus the calibrated set itself.  Per angle W/W90 (both from the same set) and
its change against the calibrated set.  Writes validation/archive/sensitivity.{csv,md,png}.
Resumable (finished runs are kept; cut-short ones go on).

    .venv/bin/python validation/sensitivity.py [--level fine] [-j 2] [--report-only]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

from hopperfoam import batch, calibrate, records, tables
from hopperfoam.layout import RESULTS_JSON
from hopperfoam.scene import Numerics, compose, six_digits

HERE = Path(__file__).resolve().parent
ANGLES = (90.0, 60.0, 30.0)
FIELDS = ["set", "parameter", "value", "alpha_deg", "W_g_s", "W_err_g_s", "W_over_W90",
          "W_over_W90_err", "change_vs_calibrated", "status"]


def sets_of(chosen: dict) -> dict[str, dict]:
    """'calibrated' and '<parameter> lo/hi' -> full granular values (an end the
    calibration chose is the calibrated set itself, not repeated)."""
    out = {"calibrated": dict(chosen)}
    for name in chosen:
        p = calibrate.PARAMETERS.get(name)
        if p is None:  # a switch (drag): its effect is in calibrated.toml [switch]
            continue
        for end, value in (("lo", p.lo), ("hi", p.hi)):
            if value != chosen[name]:
                out[f"{name} {end}"] = {**chosen, name: value}
    return out


def case_of(work: Path, label: str, values: dict, alpha: float, level: str,
            sweep_work: Path) -> batch.Case:
    """The case of a set at an angle: the defaults with ``values`` over them (no
    parameter set: the set's values are the case's own); the calibrated set's are
    the sweep's own (`hopperfoam sweep --resume` runs them once for both)."""
    scene, parameters = compose(options={"geometry": {"alpha_deg": alpha},
                                         "numerics": {"level": level}},
                                sets={"granular": six_digits(values)})
    if label == "calibrated":
        name, work = scene.case_name(), sweep_work
    else:
        # the level in the name: a run at another level is another case
        name = scene.case_name(label=calibrate.values_label(values))
    return batch.case_of(work, name, scene, parameters)


def rows_of(sets: dict[str, dict], work: Path, level: str, sweep_work: Path) -> list[dict]:
    """W/W90 per set and angle, and its change against the calibrated set."""
    res = {}
    for label, values in sets.items():
        for a in ANGLES:
            p = case_of(work, label, values, a, level, sweep_work).path / RESULTS_JSON
            res[label, a] = json.loads(p.read_text()) if p.exists() else {}
    rows = []
    for label, values in sets.items():
        W90 = res[label, 90.0].get("W_g_s", math.nan)
        e90 = res[label, 90.0].get("W_err_g_s", math.nan)
        for a in ANGLES:
            r = res[label, a]
            W, e = r.get("W_g_s", math.nan), r.get("W_err_g_s", math.nan)
            ratio = W / W90
            err = ratio * math.hypot(e / W, e90 / W90) if a != 90.0 else 0.0
            name, _, end = label.partition(" ")
            rows.append({"set": label, "parameter": name if end else "",
                         "value": values.get(name, math.nan) if end else math.nan,
                         "alpha_deg": a, "W_g_s": W, "W_err_g_s": e, "W_over_W90": ratio,
                         "W_over_W90_err": err, "status": "done" if r else "failed"})
    base = {r["alpha_deg"]: r["W_over_W90"] for r in rows if r["set"] == "calibrated"}
    for r in rows:
        r["change_vs_calibrated"] = r["W_over_W90"] - base[r["alpha_deg"]]
    return rows


def write(rows: list[dict], out: Path, command: str, level: str) -> None:
    tables.write_csv(rows, out, FIELDS)
    lines = ["# Sensitivity of W(alpha)/W90 to the calibrated parameters", "",
             f"Made by `{command}` at the {level} level; each parameter at the ends of its "
             "range (tools/hopperfoam/calibrate.py PARAMETERS), the others as calibrated "
             "(validation/prediction/calibrated.toml).", "",
             "| set | W30/W90 | change | W60/W90 | change |", "|---|---|---|---|---|"]
    by = {(r["set"], r["alpha_deg"]): r for r in rows}
    for label in dict.fromkeys(r["set"] for r in rows):
        cells = []
        for a in (30.0, 60.0):
            r = by[label, a]
            cells += [f"{r['W_over_W90']:.3f} +- {r['W_over_W90_err']:.3f}",
                      f"{r['change_vs_calibrated']:+.3f}"]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], path: Path, level: str) -> None:
    """The change of W30/W90 and W60/W90 per moved parameter, as bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    moved = [s for s in dict.fromkeys(r["set"] for r in rows) if s != "calibrated"]
    by = {(r["set"], r["alpha_deg"]): r for r in rows}
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, a in enumerate((30.0, 60.0)):
        x = [i + (k - 0.5) * 0.38 for i in range(len(moved))]
        ax.bar(x, [by[s, a]["change_vs_calibrated"] for s in moved], 0.36,
               yerr=[by[s, a]["W_over_W90_err"] for s in moved], capsize=3,
               label=f"alpha = {a:g} deg")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(range(len(moved)))
    ax.set_xticklabels([f"{s}\n({by[s, 30.0]['value']:g})" for s in moved], fontsize=8)
    ax.set_ylabel("change of W(alpha)/W90 against the calibrated set")
    ax.set_title(f"Which knob the angle dependence hangs on ({level})", fontsize=10)
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = batch.driver_parser(__doc__, work="runs/sensitivity", level=Numerics().level)
    ap.add_argument("--calibration", type=Path, default=calibrate.DEFAULT_TOML)
    ap.add_argument("--sweep-work", type=Path, default=Path("runs/sweep"),
                    help="the sweep's folder: the calibrated set's cases (default %(default)s)")
    ap.add_argument("--out", type=Path, default=HERE / "archive" / "sensitivity.csv")
    args = ap.parse_args()
    sets = sets_of(calibrate.load(args.calibration))
    if not args.report_only:
        cases = [case_of(args.work, label, values, a, args.level, args.sweep_work)
                 for label, values in sets.items() for a in ANGLES]
        batch.run_cases(batch.unfinished(cases), args.jobs, resume=True)
    rows = rows_of(sets, args.work, args.level, args.sweep_work)
    write(rows, args.out, ".venv/bin/python validation/sensitivity.py " + " ".join(sys.argv[1:]),
          args.level)
    plot(rows, args.out.with_suffix(".png"), args.level)
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
