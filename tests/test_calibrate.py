# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The calibration design (tools/hopperfoam/calibrate.py) on a stand-in for the
solver: a smooth synthetic response W(params), phi_b(params)."""

import json
import math
import sys
import tomllib

import pytest

from hopperfoam import calibrate
from hopperfoam.results import RESULTS_JSON
from hopperfoam.scene import Scene, SceneError


def test_parameter_scales_round_trip():
    for p in calibrate.PARAMETERS.values():
        for u in (0.0, 0.3, 1.0):
            assert p.u_of(p.at(u)) == pytest.approx(u)
        assert p.at(0.0) == pytest.approx(p.lo) and p.at(1.0) == pytest.approx(p.hi)
    fr = calibrate.PARAMETERS["Fr0_Pa"]
    assert fr.log and fr.at(0.5) == pytest.approx(math.sqrt(fr.lo * fr.hi))


def test_every_default_lies_in_its_range():
    g = Scene().granular
    for p in calibrate.PARAMETERS.values():
        assert p.lo <= getattr(g, p.name) <= p.hi, p.name


DRAG_SHIFT = 3.0
LEVEL_SHIFT = {"medium": 0.0, "fine": -4.0}
"""W of the stand-in at each level: the finer mesh drains 4 g/s slower."""


def response(values, level="medium"):
    """phi_b rises with phi_min and falls with log Fr0; W rises with specularity's
    log and falls with phi_min; e_wall does nothing."""
    g = Scene().granular
    values = {"phi_min": g.phi_min, "Fr0_Pa": g.Fr0_Pa, "specularity": g.specularity, **values}
    phi_b = 0.58 + 1.2 * (values["phi_min"] - 0.52) - 0.01 * math.log10(values["Fr0_Pa"] / 0.1)
    W = 150.0 - 200.0 * (values["phi_min"] - 0.52) + 6.0 * math.log10(values["specularity"] / 0.1)
    if values.get("drag") == "none":
        W += DRAG_SHIFT
    return W + LEVEL_SHIFT.get(level, 0.0), phi_b


def _values(case):
    """The granular values a case's scene was given (its options layer)."""
    return {k.removeprefix("granular."): e["value"] for k, e in case.job.parameters.items()
            if k.startswith("granular.") and e["source"] == "option"}


def fake_runner(cases, jobs, out=None, resume=False):
    for c in cases:
        level = c.job.scene.numerics.level
        W, phi_b = response(_values(c), level)
        if c.R_m is not None:  # Beverloo with C = 0.6, k = 1.5 d, scaled to W(10 mm)
            def bev(R):
                return (2 * R - 1.5e-3) ** 2.5
            W *= bev(c.R_m) / bev(0.010)
        c.path.mkdir(parents=True, exist_ok=True)
        (c.path / "scene.json").write_text(json.dumps(c.job.scene.to_dict()))  # as a run does
        (c.path / RESULTS_JSON).write_text(json.dumps(
            {"W_g_s": W, "W_err_g_s": 0.3, "phi_bulk": phi_b, "gamma_integral": 1.1,
             "cpu_time_s": 1.0}))
        fake_runner.count = getattr(fake_runner, "count", 0) + 1
        fake_runner.levels = getattr(fake_runner, "levels", []) + [level]


def test_the_surrogate_passes_through_the_screening_and_is_linear_between():
    params = [calibrate.PARAMETERS["phi_min"], calibrate.PARAMETERS["specularity"]]
    centre = {"phi_min": 0.52, "specularity": 0.1}
    def row(stage, W, phi):
        return {"stage": stage, "status": "done", "W_g_s": W, "phi_bulk": phi}
    screen = [row("screen centre", 134.0, 0.585), row("screen phi_min lo", 135.0, 0.58),
              row("screen phi_min hi", 130.0, 0.60), row("screen specularity lo", 133.0, 0.585),
              {"stage": "screen specularity hi", "status": "failed"},
              row("screen drag", 140.0, 0.585)]
    sur = calibrate.surrogate(screen, params, centre, ("drag",))
    uc = params[0].u_of(0.52)
    assert sur({"phi_min": 1.0, "specularity": sur.centre["specularity"]})["W_g_s"] == \
        pytest.approx(130.0)
    mid = sur({"phi_min": 0.5 * (uc + 1.0), "specularity": 0.0})
    assert mid["W_g_s"] == pytest.approx(134.0 - 2.0 - 1.0)  # halfway to 130, and spec lo
    assert mid["phi_bulk"] == pytest.approx(0.5925)
    assert sur(dict(sur.centre), ("drag",))["W_g_s"] == pytest.approx(140.0)
    # the end that did not run bounds the search at the centre
    assert sur.bounds("specularity") == (0.0, pytest.approx(sur.centre["specularity"]))
    u, switched, J = calibrate.minimise(sur)
    assert u["specularity"] <= sur.centre["specularity"] + 1e-12


def test_calibration_corrects_the_level_offset_and_resumes(monkeypatch, tmp_path):
    """Screened at medium, calibrated at fine, where W is 4 g/s lower: the first run
    at fine misses, the corrected surrogate's minimum hits both targets."""
    monkeypatch.setattr(calibrate, "PHI_BULK_WEIGHT", 1.0)  # issue 8's two-target J
    fake_runner.count, fake_runner.levels = 0, []
    names = ["phi_min", "Fr0_Pa", "specularity", "e_wall"]
    early = []
    rec = calibrate.calibrate(tmp_path, "fine", names, runner=fake_runner,
                              out=open("/dev/null", "w"), screen_level="medium",
                              switches=("drag",), on_chosen=lambda r: early.append(dict(r)),
                              probed=("specularity",))
    first = fake_runner.count
    # the chosen set was handed out before the check over R ran
    assert len(early) == 1 and early[0]["check"] == {} and early[0]["chosen"] == rec["chosen"]
    assert fake_runner.levels.count("medium") == 2 + 2 * len(names)
    # the centre, then 1 + at most MAX_CORRECTIONS minima; 1: the probe; 4: the check over R
    assert 2 <= fake_runner.levels.count("fine") - 1 - 4 <= 2 + calibrate.MAX_CORRECTIONS
    assert rec["final"]["phi_bulk"] == pytest.approx(0.62, abs=0.01)
    assert rec["final"]["W_g_s"] == pytest.approx(142.33, abs=0.6)
    assert rec["J"] < 2 and rec["level"] == "fine" and rec["screen_level"] == "medium"
    # the final run is a fine run: its W is the stand-in's fine response at the chosen set
    W_fine, _ = response(rec["chosen"], "fine")
    assert rec["final"]["W_g_s"] == pytest.approx(W_fine)
    assert any("centre at fine" in n and "offset from medium -4.00 g/s" in n for n in rec["notes"])
    # the check over R (at fine) recovers the stand-in's Beverloo k = 1.5 d
    assert rec["check"]["beverloo_k_over_d"] == pytest.approx(1.5, abs=0.05)
    assert rec["check"]["R_mm"] == [6, 8, 10, 12, 15]
    # the stand-in's gamma is 1.1 at every R and k 1.5 d: the check passes, and says so
    assert rec["check"]["beverloo_k_ok"] and rec["check"]["gamma_ok"]
    assert any(n.startswith("check over R passed") for n in rec["notes"])
    assert rec["switches"]["drag"]["W_g_s"] == pytest.approx(DRAG_SHIFT)
    # a second call reuses every finished run
    calibrate.calibrate(tmp_path, "fine", names, runner=fake_runner, out=open("/dev/null", "w"),
                        screen_level="medium", switches=("drag",), probed=("specularity",))
    assert fake_runner.count == first


def test_an_unreachable_target_leaves_the_parameter_at_its_end_and_says_so(tmp_path, monkeypatch):
    """W90 far above anything the stand-in reaches: phi_min to its low end (W up),
    and a note."""
    monkeypatch.setattr(calibrate, "W90_G_S", 200.0)
    rec = calibrate.calibrate(tmp_path, "medium", ["phi_min", "e_wall"], runner=fake_runner,
                              out=open("/dev/null", "w"), switches=(), radii_m=())
    assert rec["chosen"]["phi_min"] == pytest.approx(0.50)
    assert any(n.startswith("phi_min = 0.5 lies within 10% of its range") for n in rec["notes"])
    # a value at a bound is not calibrated: the literature centre stays in effect
    assert not rec["calibrated"] and "phi_min" in rec["at_bound"]
    assert rec["in_effect"]["phi_min"] == Scene().granular.phi_min
    path = tmp_path / "calibrated.toml"
    calibrate.write_toml(rec, path, "hopperfoam calibrate", "abc123")
    data = tomllib.loads(path.read_text())
    assert data["calibration"]["calibrated"] is False
    assert data["rejected"]["phi_min"] == pytest.approx(0.50)
    assert calibrate.load(path) == {}
    calibrate.write_markdown(rec, tmp_path / "calibrated.md", "hopperfoam calibrate")
    assert "**Not calibrated**: phi_min" in (tmp_path / "calibrated.md").read_text()


def test_near_bound_in_the_range_own_scale():
    fr0 = calibrate.PARAMETERS["Fr0_Pa"]  # log range 0.005-0.5: 10 % is a factor 1.58
    assert calibrate.near_bound(fr0, 0.0063) and calibrate.near_bound(fr0, 0.4)
    assert not calibrate.near_bound(fr0, 0.1) and not calibrate.near_bound(fr0, 0.0085)


def test_the_drag_switch_is_chosen_when_it_brings_w90_to_the_target(tmp_path, monkeypatch):
    """W reachable only with the drag shift: at the centre W = 150 - 4 (fine) and only
    specularity (down) and phi_min move it; with +10 from drag off it is still
    reachable, so both choices compete on J; W90 = 156 needs drag off."""
    monkeypatch.setattr(sys.modules[__name__], "DRAG_SHIFT", 10.0)
    monkeypatch.setattr(calibrate, "W90_G_S", 157.0)
    rec = calibrate.calibrate(tmp_path, "medium", ["specularity"], runner=fake_runner,
                              out=open("/dev/null", "w"), radii_m=(), switches=("drag",))
    assert rec["chosen"]["drag"] == "none"
    assert rec["final"]["W_g_s"] == pytest.approx(157.0, abs=0.6)


def test_the_toml_round_trips_into_a_scene(tmp_path):
    names = ["phi_min", "specularity"]
    rec = calibrate.calibrate(tmp_path / "w", "coarse", names, runner=fake_runner,
                              out=open("/dev/null", "w"), switches=("drag",))
    path = tmp_path / "calibrated.toml"
    calibrate.write_toml(rec, path, "hopperfoam calibrate", "abc123")
    data = tomllib.loads(path.read_text())
    calibrate.write_markdown(rec, tmp_path / "calibrated.md", "hopperfoam calibrate")
    md = (tmp_path / "calibrated.md").read_text()
    assert "**Chosen**: phi_min = " in md and "| screen centre | coarse |" in md
    assert "Beverloo fit: C = " in md and f"J = {rec['J']:.4g}" in md
    assert data["switch"]["drag"]["W_g_s"] == pytest.approx(3.0)
    assert data["calibration"]["level"] == "coarse" and len(data["runs"]) == len(rec["runs"])
    granular = calibrate.load(path)
    assert set(granular) == set(names)
    scene = Scene().with_overrides(granular=granular)
    assert scene.granular.phi_min == pytest.approx(rec["chosen"]["phi_min"])


def test_cli_applies_a_calibration_before_set(tmp_path):
    from hopperfoam.cli import build_parser, layers_from_args

    def scene_from_args(args):
        return layers_from_args(args).compose()[0]

    path = tmp_path / "c.toml"
    path.write_text("[granular]\nphi_min = 0.55\nspecularity = 0.2\n")
    args = build_parser().parse_args(["case", "--calibration", str(path),
                                      "--set", "granular.specularity=0.3"])
    g = scene_from_args(args).granular
    assert (g.phi_min, g.specularity) == (0.55, 0.3)
    g = scene_from_args(build_parser().parse_args(["case"])).granular
    assert g.phi_min == Scene().granular.phi_min
    bad = tmp_path / "bad.toml"
    bad.write_text("[granular]\nphi_mn = 0.55\n")
    with pytest.raises(SceneError, match="unknown fields phi_mn"):
        scene_from_args(build_parser().parse_args(["case", "--calibration", str(bad)]))
    with pytest.raises(SceneError, match="no such file"):
        scene_from_args(build_parser().parse_args(["case", "--calibration", str(tmp_path / "x")]))


def test_a_set_that_does_not_run_steps_back_toward_the_centre(monkeypatch, tmp_path):
    """phi_min above 0.545 'crashes' at fine (no results, a verdict): the surrogate's
    minimum (phi_min ~0.553 for phi_b 0.62) fails, the set halfway back to the centre
    runs and is the calibrated one; a failed run is not run again."""
    def runner(cases, jobs, out=None, resume=False):  # noqa: E306
        ok = []
        for c in cases:
            level = c.job.scene.numerics.level
            if level == "fine" and _values(c).get("phi_min", 0.52) > 0.545:
                c.path.mkdir(parents=True, exist_ok=True)  # a crashed run: no results
                (c.path / "verdict.json").write_text(json.dumps(
                    {"verdict": "crashed", "time_s": 0.04, "reason": "alpha.particles > 0.64"}))
                runner.crashed += 1
                continue
            ok.append(c)
        fake_runner(ok, level, jobs)

    monkeypatch.setattr(calibrate, "PHI_BULK_WEIGHT", 1.0)  # phi_b drives phi_min up here
    runner.crashed = 0
    kw = dict(runner=runner, out=open("/dev/null", "w"), screen_level="medium", radii_m=(),
              switches=())
    rec = calibrate.calibrate(tmp_path, "fine", ["phi_min", "specularity"], **kw)
    assert any("does not run" in n and "halfway back" in n for n in rec["notes"])
    assert "alpha.particles > 0.64" in " ".join(rec["notes"])
    assert 0.52 < rec["chosen"]["phi_min"] <= 0.545
    crashed = runner.crashed
    calibrate.calibrate(tmp_path, "fine", ["phi_min", "specularity"], **kw)
    assert runner.crashed == crashed  # a run that failed for a reason is not run again


def test_the_probe_tells_a_felt_parameter_from_one_the_flat_silo_ignores(tmp_path):
    """The stand-in's W moves with log(specularity) and not at all with e_wall: the
    probe at the other end of each range says which one the flat silo identifies."""
    rec = calibrate.calibrate(tmp_path, "medium", ["phi_min", "specularity", "e_wall"],
                              runner=fake_runner, out=open("/dev/null", "w"), radii_m=(),
                              probed=("specularity", "e_wall"))
    spec, e = rec["probe"]["specularity"], rec["probe"]["e_wall"]
    lo, hi = calibrate.PARAMETERS["specularity"].lo, calibrate.PARAMETERS["specularity"].hi
    assert spec["value"] == (lo if rec["chosen"]["specularity"] > 0.07 else hi)
    assert spec["identified"] and abs(spec["W_g_s"] - rec["final"]["W_g_s"]) > 1.0
    assert not e["identified"] and e["dJ"] == pytest.approx(0.0)
    assert any("does not identify e_wall" in n for n in rec["notes"])
    assert any(r["stage"] == "probe e_wall" for r in rec["runs"])
    # the file carries it
    path = tmp_path / "c.toml"
    calibrate.write_toml(rec, path, "test", "abc")
    import tomllib
    t = tomllib.loads(path.read_text())
    assert t["probe"]["e_wall"]["identified"] is False
    assert t["probe"]["specularity"]["identified"] is True


def test_the_check_over_r_fails_loudly_on_a_large_k_and_a_gamma_trend():
    check = {"R_mm": [6, 10, 15], "gamma": [0.74, 1.26, 1.51], "status": ["done"] * 3,
             "beverloo_k_over_d": 2.71, "beverloo_k_over_d_err": 0.09,
             "beverloo_k_ok": False, "gamma_ok": False}
    v = calibrate.check_verdict(check)
    assert v.startswith("check over R FAILED")
    assert "k = 2.71 +- 0.09 d outside [1, 2] d" in v
    assert "0.74 at R = 6 mm" in v and "1.51 at R = 15 mm" in v and "1.26" not in v.split("(")[1]


def test_by_default_only_what_the_flat_silo_identifies_is_fixed():
    # issue 16: the wall (specularity, e_wall, wall friction) is not fitted to W90
    assert set(calibrate.DEFAULT_PARAMETERS) == {"Fr0_Pa"}
    assert calibrate.PHI_BULK_WEIGHT == 0  # W90 alone; phi_b is a check
    assert "wall_friction_angle_deg" not in calibrate.PARAMETERS
    assert calibrate.PROBED == ()
