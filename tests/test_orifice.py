# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The flat-silo orifice-size study on synthetic results with known fits."""

import math

import pytest

from hopperfoam import orifice
from hopperfoam.batch import Case


def synthetic_cases(tmp_path, C=0.55, k=1.8, d=1e-3, rho_p=2500.0):
    cases = []
    for R_mm in (6, 8, 10, 12, 15):
        D = 2e-3 * R_mm
        W = C * rho_p * orifice.PHI_BULK * math.sqrt(9.81) * (D - k * d) ** 2.5
        phi_c = 0.561 * (1 - 0.578 * math.exp(-0.358 * R_mm))
        res = {"W_g_s": 1e3 * W, "W_err_g_s": 0.1, "phi_c": phi_c, "phi_c_err": 1e-3,
               "gamma_integral": 1.2 + 0.01 * (R_mm - 10), "gamma_vc": 1.2, "a": 0.35, "b": 0.1,
               "W_eq7_over_measured": 1.0, "cells": 1000, "time_steps": 10, "wall_time_s": 5.0,
               "commit": "abc", "R_m": R_mm * 1e-3, "alpha_deg": 90.0}
        cases.append(Case(90.0, tmp_path / f"R{R_mm}", tmp_path / "log", status="done",
                          results=res, R_m=R_mm * 1e-3))
    cases.append(Case(90.0, tmp_path / "R20", tmp_path / "log", status="failed",
                      reason="diverged", R_m=0.02))
    return cases


def test_fits_recover_beverloo_and_mankoc(tmp_path):
    rows = orifice.table(synthetic_cases(tmp_path))
    fit = orifice.fits(rows, 1e-3, 2500.0)
    assert fit["n_radii"] == 5
    assert fit["beverloo_C"] == pytest.approx(0.55, rel=1e-4)
    assert fit["beverloo_k"] == pytest.approx(1.8, rel=1e-3)
    assert fit["mankoc_phi_inf"] == pytest.approx(0.561, rel=1e-3)
    assert fit["mankoc_alpha2_per_mm"] == pytest.approx(0.358, rel=1e-2)
    assert fit["gamma_mean"] == pytest.approx(1.2 + 0.01 * (10.2 - 10), abs=1e-9)
    ok = [r for r in rows if r["status"] == "done"]
    for r in ok:
        assert r["W_beverloo_fit_g_s"] == pytest.approx(r["W_g_s"], rel=1e-3)
    assert rows[-1]["status"] == "failed" and math.isnan(rows[-1]["W_g_s"])


def test_reports_written_and_too_few_radii_said(tmp_path):
    rows = orifice.table(synthetic_cases(tmp_path))
    fit = orifice.fits(rows, 1e-3, 2500.0)
    from hopperfoam.tables import write_csv

    write_csv(rows, tmp_path / "flat_R.csv", orifice.FIELDS)
    assert (tmp_path / "flat_R.csv").read_text().startswith("R_mm,status,W_g_s")
    orifice.write_markdown(rows, fit, tmp_path / "flat_R.md", "hopperfoam sweep --R ...")
    orifice.plot(rows, fit, tmp_path / "flat_R.png", 1e-3, 2500.0, "test")
    md = (tmp_path / "flat_R.md").read_text()
    assert "Beverloo: C = 0.550" in md and "Mankoc" in md
    assert (tmp_path / "flat_R.png").stat().st_size > 10_000
    few = orifice.fits(rows[:2], 1e-3, 2500.0)
    assert "at least 3" in few["error"]
