# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
"""The run monitor on synthetic solver logs and fieldMinMax rows."""

import math

from hopperfoam.monitor import Limits, Monitor, Tail

LIMITS = Limits(phi_max=0.63)


def step(t, dt, amin=0.0, amax=0.6, residual="1e-5"):
    return ["Courant Number mean: 0.01 max: 0.3", f"deltaT = {dt:g}", f"Time = {t:.8g}", "",
            "PIMPLE: iteration 1",
            f"smoothSolver:  Solving for alpha.particles, Initial residual = {residual}, "
            "Final residual = 1e-10, No Iterations 2",
            f"alpha.particles volume fraction = 0.5  Min(alpha.particles) = {amin:g}  "
            f"Max(alpha.particles) = {amax:g}",
            "ExecutionTime = 1.2 s  ClockTime = 1 s"]


def healthy_log(n=300, dt=2e-4):
    lines, t = [], 0.0
    for _ in range(n):
        t += dt
        lines += step(t, dt)
    return lines, t


def test_a_healthy_log_gives_no_verdict():
    m = Monitor(LIMITS)
    lines, t = healthy_log()
    assert m.feed_log(lines) is None
    assert abs(m.time_s - t) < 1e-9 and m.verdict is None


def test_alpha_outside_its_bounds_diverges_with_time_and_field():
    m = Monitor(LIMITS)
    lines, t = healthy_log(50)
    lines += step(t + 2e-4, 2e-4, amin=-48.04, amax=237.2)
    v = m.feed_log(lines)
    assert v.verdict == "diverged" and v.field_name == "alpha.particles"
    assert abs(v.time_s - (t + 2e-4)) < 1e-9
    assert "-48.04" in v.reason and "237.2" in v.reason


def test_slightly_above_phi_max_is_tolerated():
    m = Monitor(LIMITS)
    assert m.feed_log(step(1e-4, 1e-4, amax=0.635)) is None
    assert m.feed_log(step(2e-4, 1e-4, amax=0.645)) is not None


def test_nan_in_a_residual_diverges_and_names_the_field():
    m = Monitor(LIMITS)
    lines, t = healthy_log(30)
    lines += step(t + 2e-4, 2e-4, residual="nan")
    v = m.feed_log(lines)
    assert v and "NaN/Inf" in v.reason and v.field_name == "alpha.particles"
    # "Info" or "Initial" are not infinities
    assert Monitor(LIMITS).feed_log(["Info: Initial residual = 0.1"]) is None


def test_collapsing_time_step():
    m = Monitor(LIMITS)
    lines, t = healthy_log(100, dt=2e-4)
    assert m.feed_log(lines) is None
    v = m.feed_log(step(t + 1e-8, 1e-8))
    assert v and v.field_name == "deltaT" and "collapsed" in v.reason
    # a gentle reduction is not a collapse
    m2 = Monitor(LIMITS)
    m2.feed_log(lines)
    assert m2.feed_log(step(t + 5e-5, 5e-5)) is None


def test_exploding_velocity_in_field_min_max_with_location():
    m = Monitor(LIMITS)
    rows = ["# Field minima and maxima",
            "0.1\talpha.particles \t0.0\t(0 0 0)\t0.6\t(0.01 0 0.02)",
            "0.1\tmag(U.particles)\t0.0\t(0 0 0)\t2.5\t(0.005 0 -0.01)",
            "0.1002\tmag(U.particles)\t0.0\t(0 0 0)\t1.6e4\t(0.004 0 -0.015)"]
    v = m.feed_min_max(rows)
    assert v and v.field_name == "mag(U.particles)" and v.time_s == 0.1002
    assert v.location == "(0.004 0 -0.015)"
    assert m.worst["mag(U.particles)"][0] == 1.6e4


def test_theta_and_mass_drift():
    m = Monitor(LIMITS)
    assert m.feed_min_max(["0.2\tTheta.particles\t0\t(0 0 0)\t12.9\t(0.06 0 0.79)"]) is None
    assert m.feed_min_max(["0.3\tTheta.particles\t0\t(0 0 0)\t5e3\t(0.06 0 0.79)"]).field_name \
        == "Theta.particles"
    m2 = Monitor(LIMITS)
    assert m2.mass_drift(2e-6) is None
    assert "mass balance" in m2.mass_drift(5e-3).reason


def test_tail_holds_back_a_partial_line(tmp_path):
    f = tmp_path / "log"
    f.write_text("Time = 0.1\ndeltaT = 1e-")
    tail = Tail(f)
    assert tail.new_lines() == ["Time = 0.1"]
    with open(f, "a") as fh:
        fh.write("4\nTime = 0.2\n")
    assert tail.new_lines() == ["deltaT = 1e-4", "Time = 0.2"]
    assert Tail(tmp_path / "missing").new_lines() == []


def test_verdict_json(tmp_path):
    m = Monitor(LIMITS)
    v = m.feed_log(step(0.1, 1e-4, amax=math.inf))
    v.write(tmp_path)
    assert '"verdict": "diverged"' in (tmp_path / "verdict.json").read_text()
