# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Are the numbers of a tree the same as another tree's?  (issue 19: physics and
numbers must not change under a refactor.)

Runs the smoke and coarse cases of 10, 30, 60 and 90 deg with the CLI of the tree
given (its tools/ first on PYTHONPATH, its own cases/ template) to a fixed end time
(no steady stop, so both trees do the same steps), then records per case: W with
its error, the number of time steps, and a SHA-256 of every field file of the last
time directory and of W(t).  Two such CSVs compare with --compare.

    .venv/bin/python validation/refactor_identity.py --tree /path/to/tree --work runs/ident/base
    .venv/bin/python validation/refactor_identity.py --compare A.csv B.csv

Writes <work>/identity.csv.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from hopperfoam.folder import time_dirs

ALPHAS = (10.0, 30.0, 60.0, 90.0)
LEVELS = ("smoke", "coarse")
END_TIME_S = 0.6
SETS = (f"run.end_time_s={END_TIME_S}", "run.stop_when_steady=false",
        "run.steady_min_window_s=0.2")
FIELDS = ("alpha.particles", "U.particles", "U.air", "p", "Theta.particles")
COLUMNS = ("case", "W_g_s", "W_err_g_s", "steps", "fields_sha256")


def run_one(tree: Path, work: Path, alpha: float, level: str) -> dict[str, str]:
    name = f"alpha{alpha:g}_{level}"
    out = work / name
    env = dict(os.environ, PYTHONPATH=str(tree / "tools"))
    cmd = [sys.executable, "-c", "import sys; from hopperfoam.cli import main; sys.exit(main())",
           "all", "--alpha", f"{alpha:g}", "--level", level, "--out", str(out), "--force"]
    for s in SETS:
        cmd += ["--set", s]
    with open(work / f"{name}.log", "w") as log:
        subprocess.run(cmd, env=env, stdout=log, stderr=subprocess.STDOUT, check=False)
    row = {"case": name, "W_g_s": "", "W_err_g_s": "", "steps": "", "fields_sha256": ""}
    res = out / "results.json"
    if res.is_file():
        r = json.loads(res.read_text().replace("NaN", "null"))
        row["W_g_s"] = repr(r.get("W_g_s"))
        row["W_err_g_s"] = repr(r.get("W_err_g_s"))
    run_json = out / "run.json"
    if run_json.is_file():
        row["steps"] = str(json.loads(run_json.read_text()).get("time_steps", ""))
    times = [t for t in time_dirs(out) if float(t.name) > 0] if out.is_dir() else []
    if times:
        h = hashlib.sha256()
        for f in FIELDS:
            p = times[-1] / f
            if p.is_file():
                h.update(p.read_bytes())
        if (out / "W_t.csv").is_file():
            h.update((out / "W_t.csv").read_bytes())
        row["fields_sha256"] = f"{times[-1].name}:{h.hexdigest()[:16]}"
    return row


def compare(a: Path, b: Path) -> int:
    rows_a = {r["case"]: r for r in csv.DictReader(a.open())}
    rows_b = {r["case"]: r for r in csv.DictReader(b.open())}
    differ = 0
    for case in sorted(set(rows_a) | set(rows_b)):
        ra, rb = rows_a.get(case, {}), rows_b.get(case, {})
        same = all(ra.get(c) == rb.get(c) for c in COLUMNS[1:])
        differ += not same
        print(f"{case:18s} {'identical' if same else 'DIFFERENT'}  W {ra.get('W_g_s')} | "
              f"{rb.get('W_g_s')}  fields {ra.get('fields_sha256')} | {rb.get('fields_sha256')}")
    return 1 if differ else 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tree", type=Path, default=Path(__file__).resolve().parents[1])
    ap.add_argument("--work", type=Path, default=Path("runs/identity"))
    ap.add_argument("-j", type=int, default=2)
    ap.add_argument("--compare", nargs=2, type=Path)
    args = ap.parse_args()
    if args.compare:
        return compare(*args.compare)
    args.work.mkdir(parents=True, exist_ok=True)
    jobs = [(a, lv) for lv in LEVELS for a in ALPHAS]
    with ThreadPoolExecutor(args.j) as pool:
        rows = list(pool.map(lambda j: run_one(args.tree.resolve(), args.work, *j), jobs))
    with open(args.work / "identity.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
