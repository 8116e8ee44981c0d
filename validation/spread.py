# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""What the blind prediction is worth (issue 8): W(alpha)/W90 at every angle, the
calibrated set at fine (the prediction), the same set at medium (its level change)
and, at medium, the wall at the other end of its specularity range (the spread the
flat silo leaves: `hopperfoam calibrate`'s probe finds it cannot tell the two walls
apart, validation/prediction/calibrated.toml [probe.specularity]).

The band is the fine prediction plus the wall's spread measured at medium (each
angle's smooth-wall ratio minus the calibrated one, both at medium): it assumes the
spread, not the ratio, carries over from medium to fine.  Writes
validation/archive/W_alpha_spread.{csv,md,png} from the three sweep tables:

    hopperfoam sweep --resume                                      (W_alpha.csv, fine)
    hopperfoam sweep --level medium --resume --csv validation/archive/W_alpha_medium.csv
    hopperfoam sweep --level medium --resume --work runs/sweep_smooth \\
        --set granular.specularity=0.01 --csv validation/archive/W_alpha_smooth_medium.csv
    hopperfoam sweep --alpha 30 90 --resume --work runs/sweep_smooth \
        --set granular.specularity=0.01 --csv validation/archive/W_alpha_smooth_fine.csv  (optional)
    .venv/bin/python validation/spread.py
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from pathlib import Path

from hopperfoam import records

HERE = Path(__file__).resolve().parent
FIELDS = ["alpha_deg", "fine", "fine_err", "medium", "medium_err", "level_change",
          "smooth_medium", "smooth_medium_err", "wall_spread", "band_lo", "band_hi",
          "smooth_fine", "smooth_fine_err",
          "brown_richards_ratio", "flow_regime_fine", "flow_regime_smooth"]


def read(path: Path) -> dict[float, dict]:
    """alpha -> row of a sweep table (finished cases only)."""
    with open(path) as f:
        return {float(r["alpha_deg"]): r for r in csv.DictReader(f) if r["status"] == "done"}


def spread(fine: dict[float, dict], medium: dict[float, dict],
           smooth: dict[float, dict], smooth_fine: dict[float, dict] | None = None) -> list[dict]:
    """One row per angle of the fine table: the ratios, the level change, the wall's
    spread and the band (nan where a table lacks the angle); ``smooth_fine``, the
    smooth wall at fine where it was run, tests the band's assumption."""
    smooth_fine = smooth_fine or {}
    def ratio(t: dict, a: float, key: str = "W_over_W90") -> float:
        return float(t[a][key]) if a in t else math.nan

    rows = []
    for a in sorted(fine):
        f, m, s = ratio(fine, a), ratio(medium, a), ratio(smooth, a)
        d = s - m
        rows.append({"alpha_deg": a, "fine": f, "fine_err": ratio(fine, a, "W_over_W90_err"),
                     "medium": m, "medium_err": ratio(medium, a, "W_over_W90_err"),
                     "level_change": f - m, "smooth_medium": s,
                     "smooth_medium_err": ratio(smooth, a, "W_over_W90_err"), "wall_spread": d,
                     "band_lo": f + min(d, 0.0) if not math.isnan(d) else math.nan,
                     "band_hi": f + max(d, 0.0) if not math.isnan(d) else math.nan,
                     "smooth_fine": ratio(smooth_fine, a),
                     "smooth_fine_err": ratio(smooth_fine, a, "W_over_W90_err"),
                     "brown_richards_ratio": ratio(fine, a, "brown_richards_ratio"),
                     "flow_regime_fine": fine[a].get("flow_regime", ""),
                     "flow_regime_smooth": smooth[a].get("flow_regime", "") if a in smooth else ""})
    return rows


def write(rows: list[dict], out: Path, command: str) -> None:
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    lines = ["# The blind prediction's band: the wall the flat silo cannot identify", "",
             f"Made by `{command}` from the sweep tables named in its docstring.  W(alpha)/W90, "
             "each ratio from its own flat silo.  *level change* = fine - medium (the calibrated "
             "set); *wall spread* = smooth wall (specularity 0.01) - calibrated (0.5), both at "
             "medium; the band is the fine ratio plus the spread.  *smooth wall, fine*: where "
             "it was run, the check of that band.", "",
             "| alpha (deg) | fine (prediction) | medium | level change | smooth wall, medium "
             "| wall spread | band | smooth wall, fine | Brown-Richards | regime fine / smooth |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    def cell(fmt: str, *v: float) -> str:
        return "no run" if any(math.isnan(x) for x in v) else fmt.format(*v)

    for r in rows:
        lines.append(" | ".join([
            f"| {r['alpha_deg']:g}", cell("{:.3f} +- {:.3f}", r["fine"], r["fine_err"]),
            cell("{:.3f}", r["medium"]), cell("{:+.3f}", r["level_change"]),
            cell("{:.3f} +- {:.3f}", r["smooth_medium"], r["smooth_medium_err"]),
            cell("{:+.3f}", r["wall_spread"]), cell("{:.3f} - {:.3f}", r["band_lo"], r["band_hi"]),
            cell("{:.3f} +- {:.3f}", r["smooth_fine"], r["smooth_fine_err"]),
            cell("{:.3f}", r["brown_richards_ratio"]),
            f"{r['flow_regime_fine']} / {r['flow_regime_smooth'] or '-'} |"]))
    lines += ["", "*no run*: the table lacks that angle or its run failed (the sweep's own "
              "table names the reason)."]
    out.with_suffix(".md").write_text("\n".join(lines) + "\n")


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = [r["alpha_deg"] for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.fill_between(a, [r["band_lo"] for r in rows], [r["band_hi"] for r in rows],
                    color="C0", alpha=0.2, label="band: specularity 0.01-0.5 (spread at medium)")
    ax.errorbar(a, [r["fine"] for r in rows], yerr=[r["fine_err"] for r in rows], fmt="o-",
                color="C0", label="prediction, fine (specularity 0.5)")
    ax.plot(a, [r["medium"] for r in rows], "s--", color="C0", mfc="none", label="same, medium")
    ax.errorbar(a, [r["smooth_medium"] for r in rows],
                yerr=[r["smooth_medium_err"] for r in rows], fmt="^:", color="C1",
                label="smooth wall (0.01), medium")
    sf = [r for r in rows if not math.isnan(r["smooth_fine"])]
    if sf:
        ax.errorbar([r["alpha_deg"] for r in sf], [r["smooth_fine"] for r in sf],
                    yerr=[r["smooth_fine_err"] for r in sf], fmt="^", color="C1", ms=8,
                    label="smooth wall (0.01), fine")
    ax.plot(a, [r["brown_richards_ratio"] for r in rows], "k-", lw=1, label="Brown-Richards")
    ax.set_xlabel("hopper half-angle alpha (deg)")
    ax.set_ylabel("W(alpha) / W(90)")
    ax.set_ylim(0.6, 2.0)
    ax.set_title("Blind prediction and the wall the flat silo cannot identify", fontsize=10)
    ax.legend(fontsize=8)
    records.save_figure(fig, path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fine", type=Path, default=HERE / "prediction" / "W_alpha.csv")
    ap.add_argument("--medium", type=Path, default=HERE / "archive" / "W_alpha_medium.csv")
    ap.add_argument("--smooth", type=Path, default=HERE / "archive" / "W_alpha_smooth_medium.csv")
    ap.add_argument("--smooth-fine", type=Path, default=HERE / "archive" / "W_alpha_smooth_fine.csv",
                    help="the smooth wall at fine, where run (optional; default %(default)s)")
    ap.add_argument("--out", type=Path, default=HERE / "archive" / "W_alpha_spread.csv")
    args = ap.parse_args()
    for p in (args.fine, args.medium, args.smooth):
        if not p.exists():
            sys.exit(f"spread.py: {p} missing: make it with the sweep command in this "
                     "script's docstring")
    rows = spread(read(args.fine), read(args.medium), read(args.smooth),
                  read(args.smooth_fine) if args.smooth_fine.exists() else None)
    write(rows, args.out, ".venv/bin/python validation/spread.py " + " ".join(sys.argv[1:]))
    plot(rows, args.out.with_suffix(".png"))
    print(args.out.with_suffix(".md").read_text())
    return 0


if __name__ == "__main__":
    sys.exit(main())
