# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""Watch a running solver; stop it early when it diverges, and say why.

Every run (``hopperfoam run``) feeds the solver log and the fieldMinMax rows
of the case to a :class:`Monitor` as they grow.  It diverges, with the field,
the time and (where OpenFOAM writes one) the place, when

1. NaN or Inf appears in the log (a residual or a printed value);
2. alpha.particles leaves [-alpha_tol, phi_max + alpha_tol] (the MULES
   lines of every outer corrector, the fieldMinMax rows with their location);
3. the time step collapses: below ``dt_collapse`` x the median of the last
   200 steps, or below ``dt_min_s``;
4. the particle speed or the granular temperature explodes (fieldMinMax
   maxima above ``U_max_m_s`` / ``Theta_max_m2_s2``);
5. the solids mass balance drifts (checked by the caller with
   :func:`hopperfoam.analysis.mass_balance`; see :meth:`Monitor.mass_drift`).

The verdict is written to ``DIR/verdict.json``: "stable" for a normal end,
"diverged" (stopped by the monitor), or "crashed" (the solver died first; the
log's last values name the field), with the last good time directory.
Plain parsing over text, so every rule is tested on synthetic logs.
"""

from __future__ import annotations

import math
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .layout import ALPHA_FIELD, VERDICT_JSON
from .records import write_json


@dataclass(frozen=True)
class Limits:
    phi_max: float
    alpha_tol: float = 0.01
    dt_collapse: float = 1e-3
    dt_min_s: float = 1e-9
    U_max_m_s: float = 500.0
    """Well above any real particle speed here (free fall from the top ~5 m/s, the
    start-up eruption ~13 m/s) and above what an empty cell's meaningless velocity
    reaches in a first step; genuine blow-ups went to 1e4 m/s."""
    Theta_max_m2_s2: float = 1e3
    mass_tol: float = 1e-3


@dataclass
class Verdict:
    verdict: str  # "stable", "diverged", "crashed"
    reason: str = ""
    field_name: str = ""
    time_s: float = math.nan
    location: str = ""
    last_good_time_s: float | None = None
    checks: dict = field(default_factory=dict)

    def write(self, case: Path) -> None:
        write_json(Path(case) / VERDICT_JSON, asdict(self))


_TIME = re.compile(r"^Time = (\S+)\s*$")
_DT = re.compile(r"^deltaT = (\S+)\s*$")
_ALPHA = re.compile(r"Min\(alpha\.particles\) = (\S+)\s+Max\(alpha\.particles\) = (\S+)")
_NONFINITE = re.compile(r"(?<![A-Za-z])-?(nan|inf)(?![A-Za-z])", re.I)
_MINMAX = re.compile(r"^(\S+)\s+(\S+)\s+(\S+)\s+(\(.*?\))\s+(\S+)\s+(\(.*?\))")


class Monitor:
    """Incremental checks over the solver's log lines and fieldMinMax rows."""

    def __init__(self, limits: Limits):
        self.limits = limits
        self.time_s = 0.0
        self.dts: list[float] = []
        self.worst: dict[str, tuple[float, float, str]] = {}
        """field -> (value, time, location) of the largest excursion seen."""
        self.verdict: Verdict | None = None

    # -- the log -------------------------------------------------------------
    def feed_log(self, lines) -> Verdict | None:
        lim = self.limits
        for line in lines:
            m = _TIME.match(line)
            if m:
                self.time_s = float(m.group(1))
                continue
            if _NONFINITE.search(line) and "=" in line:
                return self._diverge(f"NaN/Inf in the solver output: '{line.strip()[:120]}'",
                                     _field_of(line))
            m = _DT.match(line)
            if m:
                dt = float(m.group(1))
                self.dts.append(dt)
                recent = self.dts[-200:]
                if dt < lim.dt_min_s:
                    return self._diverge(f"time step collapsed to {dt:.3g} s "
                                         f"(limit {lim.dt_min_s:g} s)", "deltaT")
                if len(recent) >= 20 and dt < lim.dt_collapse * float(np.median(recent)):
                    return self._diverge(f"time step collapsed to {dt:.3g} s, "
                                         f"{dt / float(np.median(recent)):.1e} of the recent median",
                                         "deltaT")
                continue
            m = _ALPHA.search(line)
            if m:
                lo, hi = float(m.group(1)), float(m.group(2))
                v = self._alpha_check(lo, hi, "")
                if v:
                    return v
        return None

    # -- fieldMinMax rows (with locations) -------------------------------------
    def feed_min_max(self, lines) -> Verdict | None:
        lim = self.limits
        for line in lines:
            m = _MINMAX.match(line)
            if not m or line.startswith("#"):
                continue
            t, name = float(m.group(1)), m.group(2)
            lo, hi, where_hi, where_lo = float(m.group(3)), float(m.group(5)), m.group(6), m.group(4)
            self.time_s = max(self.time_s, t)
            if name == ALPHA_FIELD:
                v = self._alpha_check(lo, hi, where_lo if lo < -lim.alpha_tol else where_hi)
            elif name == "mag(U.particles)":
                v = self._max_check(name, hi, lim.U_max_m_s, "m/s", where_hi)
            elif name == "Theta.particles":
                v = self._max_check(name, hi, lim.Theta_max_m2_s2, "m2/s2", where_hi)
            else:
                v = None
            if v:
                return v
        return None

    def mass_drift(self, error: float) -> Verdict | None:
        if abs(error) > self.limits.mass_tol:
            return self._diverge(f"solids mass balance off by {error:.2e} "
                                 f"(limit {self.limits.mass_tol:g})", ALPHA_FIELD)
        return None

    # -- rules ---------------------------------------------------------------
    def _alpha_check(self, lo: float, hi: float, where: str) -> Verdict | None:
        lim = self.limits
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return self._diverge("alpha.particles is NaN/Inf", ALPHA_FIELD, where)
        if lo < -lim.alpha_tol or hi > lim.phi_max + lim.alpha_tol:
            return self._diverge(
                f"alpha.particles left [{-lim.alpha_tol:g}, phi_max + {lim.alpha_tol:g} = "
                f"{lim.phi_max + lim.alpha_tol:g}]: min {lo:.4g}, max {hi:.4g}",
                ALPHA_FIELD, where)
        return None

    def _max_check(self, name: str, value: float, limit: float, unit: str,
                   where: str) -> Verdict | None:
        best = self.worst.get(name)
        if best is None or value > best[0]:
            self.worst[name] = (value, self.time_s, where)
        if not math.isfinite(value) or value > limit:
            return self._diverge(f"{name} reached {value:.4g} {unit} (limit {limit:g})",
                                 name, where)
        return None

    def _diverge(self, reason: str, field_name: str, where: str = "") -> Verdict:
        if self.verdict is None:
            self.verdict = Verdict("diverged", reason, field_name, self.time_s, where,
                                   checks=asdict(self.limits))
        return self.verdict


def _field_of(line: str) -> str:
    m = re.search(r"Solving for (\S+),", line) or re.search(r"(\S+) = \S*(nan|inf)", line, re.I)
    return m.group(1) if m else ""


class Tail:
    """The lines appended to a file since the last call (partial last lines held back)."""

    def __init__(self, path: Path):
        self.path = Path(path)
        self.offset = 0
        self.rest = ""

    def new_lines(self) -> list[str]:
        if not self.path.exists():
            return []
        with open(self.path, errors="replace") as fh:
            fh.seek(self.offset)
            chunk = fh.read()
            self.offset = fh.tell()
        text = self.rest + chunk
        lines = text.split("\n")
        self.rest = lines.pop()  # not yet terminated
        return lines
