"""The sweep's points are valid scenes and cover the study's axes."""

from __future__ import annotations

import pytest

from seawall.studies import tradeoff as T


@pytest.mark.parametrize("size", ["quick", "full"])
def test_every_sweep_point_is_a_valid_scene(size):
    points = T.sweep_points(size)
    assert len(set(points)) == len(points)
    for p in points:
        s = T.point_scene(p)
        assert s.resolution.dx == pytest.approx(s.geometry.ds / p.H_over_dx)
        assert (s.resolution.h_over_dx, s.resolution.kernel, s.time.cfl, s.fluid.mach) == \
            (p.h_over_dx, p.kernel, p.cfl, p.mach)
        assert s.run.ranks == 1 and s.output.snapshot_interval == 0.0


def test_full_sweep_covers_the_axes():
    pts = T.sweep_points("full")
    front = [p for p in pts if p.case == "front"]
    assert {p.H_over_dx for p in front} == {20, 40, 80, 160}
    assert {p.h_over_dx for p in front} == {1.0, 1.3, 1.6}
    assert {p.kernel for p in pts} == set(T.KERNELS)
    assert {p.cfl for p in front} >= {0.05, 0.1} and {p.mach for p in front} == {0.05, 0.1, 0.2}
    assert {p.case for p in pts} == set(T.CASES)
    with pytest.raises(ValueError, match="'quick' or 'full'"):
        T.sweep_points("huge")
