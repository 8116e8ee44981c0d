# SPDX-License-Identifier: GPL-3.0-or-later
# Copyright (C) 2026 the hopperfoam authors
import numpy as np

from hopperfoam.series import field_min_max, log_summary, patch_flux


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)


def test_patch_flux_joins_restarts(tmp_path):
    write(tmp_path / "postProcessing/solidsOutlet/0/surfaceFieldValue.dat",
          "# Time sum(alphaRhoPhi.particles)\n0.1 1\n0.2 2\n0.3 3\n")
    write(tmp_path / "postProcessing/solidsOutlet/0.25/surfaceFieldValue.dat",
          "# Time sum\n0.3 30\n0.4 40\n")
    t, f = patch_flux(tmp_path, "solidsOutlet")
    assert np.allclose(t, [0.1, 0.2, 0.3, 0.4])
    assert np.allclose(f, [1, 2, 30, 40])


def test_field_min_max_parses_locations(tmp_path):
    write(tmp_path / "postProcessing/alphaRange/0/fieldMinMax.dat",
          "# Field minima and maxima\n# Time field min location(min) max location(max)\n"
          "0.01\talpha.particles \t0.00000000e+00\t(1 2 3)\t6.1e-01\t(4 5 6)\n"
          "0.01\tmag(U.particles)\t0.0\t(1 2 3)\t2.0\t(4 5 6)\n")
    mm = field_min_max(tmp_path, "alpha.particles")
    assert mm.max[0] == 0.61 and mm.min[0] == 0.0
    assert mm.max_location == ["(4 5 6)"]


def test_log_summary():
    text = ("Courant Number mean: 0 max: 0\ndeltaT = 1e-05\nTime = 1e-05\n\n...\n"
            "deltaT = 2e-05\nTime = 3e-05\n\nExecutionTime = 0.5 s  ClockTime = 1 s\n")
    s = log_summary(text)
    assert s.time_steps == 2
    assert s.sim_time_s == 3e-05
    assert s.execution_time_s == 0.5
    assert s.last_dt_s == 2e-05


def test_field_min_max_parallel_format(tmp_path):
    # parallel runs add the processor of each extreme
    write(tmp_path / "postProcessing/alphaRange/0/fieldMinMax.dat",
          "# Time field min location(min) processor max location(max) processor\n"
          "0.02\talpha.particles \t0.0\t(1 2 3)\t0\t5.9e-01\t(4 5 6)\t1\n")
    mm = field_min_max(tmp_path, "alpha.particles")
    assert mm.max[0] == 0.59 and mm.max_location == ["(4 5 6)"]


def test_a_restart_keeps_the_sample_at_its_own_time(tmp_path):
    """A restart from the write at t = 0.2 starts its output at the next step: the
    step that ended at 0.2 comes from the run before (it was dropped, and with it
    one step's discharge)."""
    write(tmp_path / "postProcessing/solidsOutlet/0/surfaceFieldValue.dat",
          "# Time sum\n0.1 1\n0.2 2\n0.25 99\n")  # 0.25: after the restart time, replaced
    write(tmp_path / "postProcessing/solidsOutlet/0.2/surfaceFieldValue.dat",
          "# Time sum\n0.3 3\n0.4 4\n")
    t, f = patch_flux(tmp_path, "solidsOutlet")
    assert np.allclose(t, [0.1, 0.2, 0.3, 0.4])
    assert np.allclose(f, [1, 2, 3, 4])
