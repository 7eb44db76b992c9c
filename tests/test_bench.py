"""The benchmark's drives (the benchmark itself is measured, never asserted)."""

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
