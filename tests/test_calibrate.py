"""The calibration design (tools/hopperfoam/calibrate.py) on a stand-in for the
solver: a smooth synthetic response W(params), phi_b(params)."""

import json
import math
import tomllib

import pytest

from hopperfoam import calibrate
from hopperfoam.report import RESULTS_JSON
from hopperfoam.scene import Scene, SceneError


def test_illinois_finds_a_bracketed_root_in_few_evaluations():
    calls = []

    def f(x):
        calls.append(x)
        return math.exp(3 * x) - 5.0

    x, fx, n = calibrate.illinois(f, 0.0, f(0.0), 1.0, f(1.0), lambda v: abs(v) < 1e-3,
                                  max_iter=12)
    assert x == pytest.approx(math.log(5) / 3, abs=1e-3) and n <= 8
    with pytest.raises(ValueError, match="not bracketed"):
        calibrate.illinois(f, 0.0, 1.0, 1.0, 2.0, lambda v: True)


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


def response(values):
    """phi_b rises with phi_min and falls with log Fr0; W rises with specularity's
    log and falls with phi_min; e_wall does nothing."""
    g = Scene().granular
    values = {"phi_min": g.phi_min, "Fr0_Pa": g.Fr0_Pa, "specularity": g.specularity, **values}
    phi_b = 0.58 + 1.2 * (values["phi_min"] - 0.52) - 0.01 * math.log10(values["Fr0_Pa"] / 0.1)
    W = 150.0 - 200.0 * (values["phi_min"] - 0.52) + 6.0 * math.log10(values["specularity"] / 0.1)
    if values.get("drag") == "none":
        W += DRAG_SHIFT  # +3: off the target once the set is calibrated, drag stays on
    return W, phi_b


def fake_runner(cases, level, jobs, out=None, resume=False):
    for c in cases:
        values = {}
        it = iter(c.extra)
        for a in it:
            if a == "--set":
                k, v = next(it).split("=")
                values[k.removeprefix("granular.")] = v if k == "granular.drag" else float(v)
        W, phi_b = response(values)
        if c.R_m is not None:  # Beverloo with C = 0.6, k = 1.5 d, scaled to W(10 mm)
            bev = lambda R: (2 * R - 1.5e-3) ** 2.5
            W *= bev(c.R_m) / bev(0.010)
        c.path.mkdir(parents=True, exist_ok=True)
        (c.path / RESULTS_JSON).write_text(json.dumps(
            {"W_g_s": W, "W_err_g_s": 0.3, "phi_bulk": phi_b, "gamma_integral": 1.1,
             "cpu_time_s": 1.0}))
        fake_runner.count = getattr(fake_runner, "count", 0) + 1


def test_calibration_hits_both_targets_and_resumes(tmp_path):
    fake_runner.count = 0
    names = ["phi_min", "Fr0_Pa", "specularity", "e_wall"]
    rec = calibrate.calibrate(tmp_path, "coarse", names, runner=fake_runner, out=open("/dev/null", "w"))
    first = fake_runner.count
    assert first >= 1 + 2 * len(names)
    # phi_b hangs most on phi_min (0.084 over its range, against 0.02 for Fr0), then W,
    # phi_min fixed, most on specularity
    assert rec["final"]["phi_bulk"] == pytest.approx(0.62, abs=0.005)
    assert rec["final"]["W_g_s"] == pytest.approx(142.33, abs=0.75)
    assert rec["chosen"]["e_wall"] == Scene().granular.e_wall
    assert rec["chosen"]["Fr0_Pa"] == Scene().granular.Fr0_Pa
    assert rec["J"] < 3
    # the check over R recovers the stand-in's Beverloo k = 1.5 d
    assert rec["check"]["beverloo_k_over_d"] == pytest.approx(1.5, abs=0.05)
    assert rec["check"]["R_mm"] == [6, 8, 10, 12, 15]
    # the drag switch was tried on the calibrated set and rejected (W 3 g/s off)
    assert rec["switches"]["drag"]["W_g_s"] == pytest.approx(3.0)
    assert "drag" not in rec["chosen"] and any("drag = none" in n for n in rec["notes"])
    # a second call reuses every finished run
    calibrate.calibrate(tmp_path, "coarse", names, runner=fake_runner, out=open("/dev/null", "w"))
    assert fake_runner.count == first


def test_an_unreachable_target_takes_the_nearer_end_and_says_so(tmp_path, monkeypatch):
    monkeypatch.setattr(calibrate, "STAGES", (("phi_bulk", 0.70, 0.005),))
    rec = calibrate.calibrate(tmp_path, "coarse", ["phi_min", "e_wall"], runner=fake_runner,
                              out=open("/dev/null", "w"))
    assert rec["chosen"]["phi_min"] == pytest.approx(0.57)
    assert "out of reach" in rec["notes"][0]


def test_the_toml_round_trips_into_a_scene(tmp_path):
    names = ["phi_min", "specularity"]
    rec = calibrate.calibrate(tmp_path / "w", "coarse", names, runner=fake_runner,
                              out=open("/dev/null", "w"))
    path = tmp_path / "calibrated.toml"
    calibrate.write_toml(rec, path, "hopperfoam calibrate", "abc123")
    data = tomllib.loads(path.read_text())
    assert data["switch"]["drag"]["W_g_s"] == pytest.approx(3.0)
    assert data["calibration"]["level"] == "coarse" and len(data["runs"]) == len(rec["runs"])
    granular = calibrate.load(path)
    assert set(granular) == set(names)
    scene = Scene().with_overrides(granular=granular)
    assert scene.granular.phi_min == pytest.approx(rec["chosen"]["phi_min"])


def test_cli_applies_a_calibration_before_set(tmp_path):
    from hopperfoam.cli import build_parser, scene_from_args

    path = tmp_path / "c.toml"
    path.write_text("[granular]\nphi_min = 0.55\nspecularity = 0.2\n")
    args = build_parser().parse_args(["case", "--calibration", str(path),
                                      "--set", "granular.specularity=0.3"])
    g = scene_from_args(args).granular
    assert (g.phi_min, g.specularity) == (0.55, 0.3)
    g = scene_from_args(build_parser().parse_args(["case", "--calibration", "none"])).granular
    assert g.phi_min == Scene().granular.phi_min
    bad = tmp_path / "bad.toml"
    bad.write_text("[granular]\nphi_mn = 0.55\n")
    with pytest.raises(SceneError, match="unknown fields phi_mn"):
        scene_from_args(build_parser().parse_args(["case", "--calibration", str(bad)]))
    with pytest.raises(SceneError, match="no such file"):
        scene_from_args(build_parser().parse_args(["case", "--calibration", str(tmp_path / "x")]))


def test_a_range_end_that_does_not_run_narrows_the_bracket(tmp_path):
    """phi_min above 0.555 'crashes' (no results): phi_b -> 0.62 needs 0.5533, so the
    bracket is halved until its upper end runs, and the root is still found."""
    fake_runner.count = 0

    def runner(cases, level, jobs, out=None, resume=False):  # noqa: E306
        ok = []
        for c in cases:
            vals = dict(a.split("=") for a in c.extra if a.startswith("granular."))
            if float(vals.get("granular.phi_min", 0.52)) > 0.555:
                c.path.mkdir(parents=True, exist_ok=True)  # a crashed run: no results
                (c.path / "verdict.json").write_text(json.dumps(
                    {"verdict": "crashed", "time_s": 0.04, "reason": "alpha.particles > 0.64"}))
                runner.crashed += 1
                continue
            ok.append(c)
        fake_runner(ok, level, jobs)

    runner.crashed = 0
    rec = calibrate.calibrate(tmp_path, "coarse", ["phi_min", "specularity"], runner=runner,
                              out=open("/dev/null", "w"))
    assert any("does not run" in n and "limited to" in n for n in rec["notes"])
    assert "alpha.particles > 0.64" in " ".join(rec["notes"])
    crashed = runner.crashed
    calibrate.calibrate(tmp_path, "coarse", ["phi_min", "specularity"], runner=runner,
                        out=open("/dev/null", "w"))
    assert runner.crashed == crashed  # a run that failed for a reason is not run again
    assert rec["final"]["phi_bulk"] == pytest.approx(0.62, abs=0.005)
    assert rec["chosen"]["phi_min"] < 0.555


def test_the_drag_switch_is_kept_when_it_brings_the_set_closer(tmp_path, monkeypatch):
    """Only phi_b calibrated (phi_min 0.553): W is left at 143.3 g/s, 2 standard errors
    high; without drag it is 142.3 and J drops, so no drag is kept."""
    import sys

    monkeypatch.setattr(sys.modules[__name__], "DRAG_SHIFT", -1.0)
    monkeypatch.setattr(calibrate, "STAGES", (("phi_bulk", 0.62, 0.005),))
    fake_runner.count = 0
    rec = calibrate.calibrate(tmp_path, "coarse", ["phi_min", "Fr0_Pa"], runner=fake_runner,
                              out=open("/dev/null", "w"))
    assert rec["chosen"]["drag"] == "none" and "none kept" in rec["notes"][-1]
    assert rec["final"]["W_g_s"] == pytest.approx(rec["runs"][-2]["W_g_s"] - 1.0)
