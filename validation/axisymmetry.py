# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Full 3D against the wedge (issues 4 and 20): the same scene as a 5 deg wedge
(1 core) and in full 3D (2 cores), at 30, 60 and 90 deg, smoke level, 0.6 s of
discharge without the steady stop; plus the wedge at other wedge angles (2.5 and
10 deg), which shows how far the wedge's own W moves with its cells' shape.

W is compared over the same window (0.3-0.6 s, from W_t.csv) and by each run's
own steady-window rule; the outlet profiles (a, b, phi_c, v_c) and gamma are
recomputed over the same window for every run.  Writes validation/convergence/axisymmetry.csv
and the table between the markers of validation/convergence/axisymmetry.md.  Resumable:
finished runs are kept, cut-short ones go on.  The cases run one at a time (a 3D
case takes both cores).

    .venv/bin/python validation/axisymmetry.py [--alphas 30 60 90] [--report-only]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import shlex
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from hopperfoam import batch, outlet, sampling, tables
from hopperfoam.layout import ALPHA_MEAN, RESULTS_JSON, U_MEAN, W_CSV
from hopperfoam.scene import Scene, compose

HERE = Path(__file__).resolve().parent
ALPHAS = (30.0, 60.0, 90.0)
WEDGE_ANGLES = (2.5, 10.0)
"""Wedge angles besides the default 5 deg (the wedge's own sensitivity)."""
WINDOW_S = (0.3, 0.6)
"""The common window of W and of the profiles."""
SETS = {"run": {"end_time_s": 0.6, "stop_when_steady": False, "steady_min_window_s": 0.3}}
"""As issue 4: 0.6 s, no steady stop, a steady window of at least 0.3 s."""
MARK_BEGIN = "<!-- table: made by validation/axisymmetry.py -->"
MARK_END = "<!-- end of table -->"
FIELDS = ["alpha_deg", "mesh", "wedge_angle_deg", "cells", "W_window_g_s", "W_g_s", "W_err_g_s",
          "steady_window_s", "a", "b", "phi_c", "v_c_m_s", "gamma_integral", "cpu_s",
          "n_procs", "mass_balance_error", "verdict", "retries", "status"]


def scene_of(alpha: float, level: str, mesh: str, wedge_angle: float | None = None
             ) -> tuple[Scene, dict]:
    options: dict[str, dict] = {"geometry": {"alpha_deg": alpha}, "numerics": {"level": level}}
    if mesh == "3d":
        options["numerics"].update(mesh_3d=True, mesher="quads")
        options["run"] = {"n_procs": 2}
    sets = {k: dict(v) for k, v in SETS.items()}
    if wedge_angle is not None:
        sets["geometry"] = {"wedge_angle_deg": wedge_angle}
    return compose(options=options, sets=sets)


def name_of(alpha: float, level: str, mesh: str, wedge_angle: float | None = None) -> str:
    tail = "" if wedge_angle is None else f"{wedge_angle:g}"
    return f"alpha{alpha:g}_{level}_{mesh}{tail}"


def cases_of(work: Path, alphas, level: str, wedge_angles) -> list[tuple[dict, batch.Case]]:
    """(row key, case) of every run: wedge and 3D per angle, then the other wedges."""
    out = []
    for a in alphas:
        for mesh, angles in (("wedge", [None]), ("3d", [None]), ("wedge", list(wedge_angles))):
            for w in angles:
                scene, parameters = scene_of(a, level, mesh, w)
                key = {"alpha_deg": a, "mesh": mesh,
                       "wedge_angle_deg": "" if mesh == "3d" else scene.geometry.wedge_angle_deg}
                out.append((key, batch.case_of(work, name_of(a, level, mesh, w), scene,
                                               parameters)))
    return out


def window_W_g_s(case: Path, t0: float, t1: float) -> float:
    """Mean W over (t0, t1] from W_t.csv (each step's value holds over the step
    that ends at its time, as analysis.cumulative integrates it)."""
    with open(case / W_CSV) as fh:
        rows = list(csv.DictReader(fh))
    t = np.array([float(r["t_s"]) for r in rows])
    W = np.array([float(r["W_kg_s"]) for r in rows])
    dt = np.diff(t, prepend=0.0)
    m = (t > t0 + 1e-12) & (t <= t1 + 1e-12)
    return 1e3 * float((W[m] * dt[m]).sum() / dt[m].sum()) if m.any() else math.nan


class _SliverFreePlaneField(sampling.PlaneField):
    """sampling.PlaneField without the zero-area triangles Delaunay makes of the
    collinear points of a 3D core (one z, many r): matplotlib's TriFinder rejects
    them ("Triangulation is invalid").  Triangles of area <= 1e-12 m2 (cells are
    >= 1e-7 m2 in the plane) carry no interpolation; where there are none (every
    wedge) the field is the package's.  A stand-in until sampling.py masks them."""

    def __post_init__(self) -> None:
        import matplotlib.tri as mtri

        r = np.concatenate([self.r_m, -self.r_m[self.r_m > 0]])
        z = np.concatenate([self.z_m, self.z_m[self.r_m > 0]])
        tri = mtri.Triangulation(r, z)
        t = tri.triangles
        area = 0.5 * np.abs((r[t[:, 1]] - r[t[:, 0]]) * (z[t[:, 2]] - z[t[:, 0]])
                            - (r[t[:, 2]] - r[t[:, 0]]) * (z[t[:, 1]] - z[t[:, 0]]))
        mask = area <= 1e-12
        if self.inside is not None:
            mask |= ~self.inside(np.abs(r[t].mean(axis=1)), z[t].mean(axis=1))
        self._tri = mtri.Triangulation(r, z, t, mask=mask)
        self._interp = {}
        for name, v in self.values.items():
            mirror = -v[self.r_m > 0] if name in self.odd else v[self.r_m > 0]
            self._interp[name] = mtri.LinearTriInterpolator(self._tri, np.concatenate([v, mirror]))


@contextmanager
def _sliver_free():
    saved = sampling.PlaneField
    sampling.PlaneField = _SliverFreePlaneField  # type: ignore[misc]
    try:
        yield
    finally:
        sampling.PlaneField = saved  # type: ignore[misc]


def window_profiles(case: Path, scene: Scene, t0: float, t1: float, W_kg_s: float) -> dict:
    """a, b, phi_c, v_c and gamma of the window means over (t0, t1) (nothing written)."""
    means, _, _ = sampling.window_mean(case, t0, t1, interval_s=scene.run.write_interval_s)
    with _sliver_free():
        flow = outlet.analyze_fields(scene, sampling.cell_centres(case), means[ALPHA_MEAN],
                                     means[U_MEAN], W_kg_s)
    return flow.keys


def rows_of(cases: list[tuple[dict, batch.Case]]) -> list[dict]:
    rows = []
    for key, c in cases:
        row = {**key, "status": "missing"}
        p = c.path / RESULTS_JSON
        if p.exists():
            r = json.loads(p.read_text())
            scene = c.job.scene if c.job else Scene.from_dict(json.loads((c.path / "scene.json")
                                                                         .read_text()))
            Ww = window_W_g_s(c.path, *WINDOW_S)
            prof = window_profiles(c.path, scene, *WINDOW_S, 1e-3 * Ww)
            row.update(cells=r["cells"], W_window_g_s=Ww, W_g_s=r["W_g_s"],
                       W_err_g_s=r["W_err_g_s"],
                       steady_window_s="-".join(f"{x:.2f}" for x in r["steady_window_s"]),
                       a=prof.get("a"), b=prof.get("b"), phi_c=prof.get("phi_c"),
                       v_c_m_s=prof.get("v_c_m_s"), gamma_integral=prof.get("gamma_integral"),
                       cpu_s=r["cpu_time_s"], n_procs=scene.run.n_procs,
                       mass_balance_error=r["mass_balance_error"], verdict=r["verdict"],
                       retries=len(r.get("retries", [])), status="done")
        rows.append(row)
    return rows


def _f(v, fmt: str) -> str:
    return "" if v is None or v == "" or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)


def table_lines(rows: list[dict], command: str) -> list[str]:
    main = [r for r in rows if r["mesh"] == "3d" or r["wedge_angle_deg"] == 5.0]
    alphas = list(dict.fromkeys(r["alpha_deg"] for r in main))
    by = {(r["alpha_deg"], r["mesh"]): r for r in main}
    sets = " ".join(f"--set {g}.{k}={json.dumps(v)}" for g, d in SETS.items() for k, v in d.items())
    lines = [f"Made by `{command}` (every case with `{sets}`; W and the profiles over the "
             f"same window {WINDOW_S[0]:g}-{WINDOW_S[1]:g} s).", "",
             "| alpha | mesh | cells | W 0.3-0.6 s (g/s) | W, own steady window (g/s) | a | b "
             "| phi_c | v_c (m/s) | gamma (integral) | solver CPU (s) | mass balance | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for a in alphas:
        for mesh in ("wedge", "3d"):
            r = by.get((a, mesh))
            if not r or r["status"] != "done":
                lines.append(f"| {a:g} | {mesh} | missing |" + " |" * 10)
                continue
            restarts = f" ({r['retries']} restarts)" if r["retries"] else ""
            label = "wedge 5 deg" if mesh == "wedge" else "full 3D"
            lines.append(
                f"| {a:g} | {label} | {r['cells']} | {r['W_window_g_s']:.1f} | "
                f"{r['W_g_s']:.1f} +- {r['W_err_g_s']:.1f} ({r['steady_window_s']} s) | "
                f"{_f(r['a'], '.3f')} | {_f(r['b'], '.3f')} | {_f(r['phi_c'], '.3f')} | "
                f"{_f(r['v_c_m_s'], '.3f')} | {_f(r['gamma_integral'], '.3f')} | "
                f"{r['cpu_s']:.0f} ({r['n_procs']} core{'s' if r['n_procs'] > 1 else ''}) | "
                f"{r['mass_balance_error']:.1e} | {r['verdict']}{restarts} |")
    lines += ["", "3D / wedge:", "",
              "| alpha | W 0.3-0.6 s | W, own windows | a | phi_c | v_c | gamma | CPU |",
              "|---|---|---|---|---|---|---|---|"]
    def ratio(d: dict, w: dict, k: str) -> str:
        try:
            return f"{d[k] / w[k]:.3f}"
        except (TypeError, ZeroDivisionError):
            return ""

    for a in alphas:
        w, d = by.get((a, "wedge")), by.get((a, "3d"))
        if not (w and d and w["status"] == d["status"] == "done"):
            continue

        def q(k: str, d: dict = d, w: dict = w) -> str:
            return ratio(d, w, k)
        lines.append(f"| {a:g} | {q('W_window_g_s')} | {q('W_g_s')} | {q('a')} | {q('phi_c')} | "
                     f"{q('v_c_m_s')} | {q('gamma_integral')} | x {d['cpu_s'] / w['cpu_s']:.0f} |")
    others = [r for r in rows if r["mesh"] == "wedge"]
    angles = sorted(dict.fromkeys(r["wedge_angle_deg"] for r in others))
    if len(angles) > 1:
        wby = {(r["alpha_deg"], r["wedge_angle_deg"]): r for r in others}
        lines += ["", "The wedge's own W (g/s, 0.3-0.6 s) against its angle (the same profile "
                  "mesh; verdict in brackets where not stable):", "",
                  "| alpha | " + " | ".join(f"wedge {w:g} deg" for w in angles) + " | full 3D |",
                  "|---|" + "---|" * (len(angles) + 1)]
        for a in alphas:
            cells = []
            for w in angles:
                r = wby.get((a, w))
                if not r or r["status"] != "done":
                    cells.append("missing")
                    continue
                flag = "" if r["verdict"] == "stable" else f" ({r['verdict']})"
                cells.append(f"{r['W_window_g_s']:.1f}{flag}")
            d = by.get((a, "3d"))
            cells.append(f"{d['W_window_g_s']:.1f}" if d and d["status"] == "done" else "missing")
            lines.append(f"| {a:g} | " + " | ".join(cells) + " |")
    return lines


def write_md(path: Path, lines: list[str]) -> None:
    """Replace the table between the markers of ``path`` (append the markers if absent)."""
    block = "\n".join([MARK_BEGIN, *lines, MARK_END])
    text = path.read_text() if path.exists() else ""
    if MARK_BEGIN in text and MARK_END in text:
        head, rest = text.split(MARK_BEGIN, 1)
        text = head + block + rest.split(MARK_END, 1)[1]
    else:
        text = text + ("\n" if text else "") + block + "\n"
    path.write_text(text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--alphas", type=float, nargs="+", default=list(ALPHAS))
    ap.add_argument("--level", default="smoke")
    ap.add_argument("--wedge-angles", type=float, nargs="*", default=list(WEDGE_ANGLES))
    ap.add_argument("--work", type=Path, default=Path("runs/axisymmetry"))
    ap.add_argument("--out", type=Path, default=HERE / "convergence" / "axisymmetry.csv")
    ap.add_argument("--md", type=Path, default=HERE / "convergence" / "axisymmetry.md")
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    cases = cases_of(args.work, args.alphas, args.level, args.wedge_angles)
    if not args.report_only:
        batch.run_cases(batch.unfinished([c for _, c in cases]), jobs=1, resume=True)
    rows = rows_of(cases)
    tables.write_csv(rows, args.out, FIELDS)
    lines = table_lines(rows, ".venv/bin/python validation/axisymmetry.py "
                        + shlex.join(sys.argv[1:]))
    write_md(args.md, lines)
    print("\n".join(lines))
    return 0 if all(r["status"] == "done" for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
