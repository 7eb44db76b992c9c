"""The benchmark's drives and the checks of a scaling line (speed is measured, never asserted)."""

import numpy as np

from nwnbook.pipeline.bench import OPERATING_POINTS, VN_WARMUP_INPUTS, bench_drive, vn_substep_drive


def test_vn_substep_drive_holds_each_input_value_for_its_substeps():
    drive, dt, warmup = vn_substep_drive(100)
    assert dt == 0.05 / 20
    assert warmup == VN_WARMUP_INPUTS * 20
    assert drive.shape == (warmup + 100, 25)
    blocks = drive[: warmup // 20 * 20].reshape(-1, 20, 25)
    np.testing.assert_array_equal(blocks, np.repeat(blocks[:, :1], 20, axis=1))
    assert np.unique(blocks[:, 0, 0]).size > 1


def test_bench_drive_scales_with_its_amplitude():
    np.testing.assert_allclose(
        bench_drive(50, 0.2, seed=1, dt=0.05), 2 * bench_drive(50, 0.1, seed=1, dt=0.05)
    )


def test_operating_points_include_the_protocols_vn_substeps():
    assert [p.vn_substeps for p in OPERATING_POINTS].count(True) == 1


def test_a_scaling_line_checks_kirchhoff_and_reports_its_peak_memory(monkeypatch):
    from nwnbook.pipeline import bench

    rec = bench._size_worker((60, 0, 0.05, 40, 20, 0, "auto", None))
    assert rec["nodes"] == 60 and rec["steps_per_s"] > 0
    assert rec["kcl_rel_residual"] <= 1e-9 and rec["max_rel_diff"] <= 1e-6
    assert rec["peak_memory_bytes"] > 10 * 2**20 and rec["network_build_s"] >= 0
    monkeypatch.setattr(bench, "DENSE_LIMIT", 50)  # above it: no dense comparison
    again = bench._size_worker((60, 0, 0.05, 40, 20, 0, "auto", None))
    assert again["max_rel_diff"] is None


def test_scaling_lines_of_other_solvers_reuse_the_first_lines_amplitude():
    from nwnbook.pipeline import bench

    rec = bench._size_worker((400, 0, 0.05, 30, 20, 0, "amg", 0.01234))
    assert rec["preconditioner"] == "amg" and rec["amplitude_V"] == 0.01234
    assert rec["kcl_rel_residual"] <= 1e-9 and rec["max_rel_diff"] <= 1e-8
