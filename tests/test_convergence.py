# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import math

import pytest

from hopperfoam import convergence


def test_a_second_order_answer_gives_order_two_and_its_limit():
    """f = 10 + 3 h^2 on h = 1, 1.4, 2: p = 2, f_ext = 10, GCI = Fs |e21/f1|/(r^p - 1)."""
    h = (1.0, 1.4, 2.0)
    f = tuple(10.0 + 3.0 * x**2 for x in h)
    t = convergence.triplet(h, f)
    assert t.verdict == "converging" and 0 < t.ratio < 1
    assert t.order == pytest.approx(2.0, rel=1e-9)
    assert t.f_ext == pytest.approx(10.0, rel=1e-9)
    assert t.gci_fine == pytest.approx(1.25 * abs(f[0] - f[1]) / f[0] / (1.4**2 - 1))


def test_celik_example_unequal_ratios():
    """First-order data on unequal ratios still recovers p = 1 exactly."""
    h = (1.0, 1.3, 2.0)
    f = tuple(5.0 - 0.7 * x for x in h)
    t = convergence.triplet(h, f)
    assert t.order == pytest.approx(1.0, rel=1e-9)
    assert t.f_ext == pytest.approx(5.0, rel=1e-9)


def test_oscillating_and_diverging_ladders_have_no_order():
    osc = convergence.triplet((1.0, 1.4, 2.0), (10.0, 10.5, 10.2))
    assert osc.verdict == "oscillatory" and osc.ratio < 0 and math.isnan(osc.gci_fine)
    div = convergence.triplet((1.0, 1.4, 2.0), (10.0, 11.0, 11.5))
    assert div.verdict == "not converging" and div.ratio == pytest.approx(2.0)
    assert math.isnan(div.order)


def test_ladder_sorts_and_takes_consecutive_triplets():
    h = [2.0, 1.0, 1.4, 0.7]
    f = [10.0 + x**2 for x in h]
    ts = convergence.ladder(h, f)
    assert [t.h for t in ts] == [(0.7, 1.0, 1.4), (1.0, 1.4, 2.0)]
    assert all(t.order == pytest.approx(2.0, rel=1e-6) for t in ts)


def test_sizes_must_grow():
    with pytest.raises(ValueError, match="grow"):
        convergence.triplet((1.0, 1.0, 2.0), (1.0, 2.0, 3.0))
