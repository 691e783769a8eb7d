"""Kernels: normalisation, derivatives, compact support, and the LAMMPS constants."""

import math

import numpy as np
import pytest
from scipy import integrate

from seawall.model import kernels

H = 0.026  # smoothing length [m]; support 2h = 0.052 m
CASES = [(name, dim) for name in kernels.KERNEL_NAMES for dim in (2, 3)]


def _w(name, r, dim):
    return kernels.kernel_w(name, r, H, dim)


@pytest.mark.parametrize("name,dim", CASES)
def test_kernel_integrates_to_one(name, dim):
    support = kernels.support_radius(H)
    shell = (lambda r: 2.0 * math.pi * r) if dim == 2 else (lambda r: 4.0 * math.pi * r * r)
    total, err = integrate.quad(lambda r: float(_w(name, r, dim)) * shell(r), 0.0, support,
                                points=[H], epsabs=1e-12, epsrel=1e-12, limit=200)
    assert abs(total - 1.0) < 1e-6, total


def test_kernel_integrates_to_one_on_a_2d_grid():
    # Independent of the radial formula: a brute-force midpoint sum over the plane.
    n = 1201
    edge = kernels.support_radius(H)
    c = (np.arange(n) + 0.5) / n * 2 * edge - edge
    xx, yy = np.meshgrid(c, c)
    cell = (2 * edge / n) ** 2
    for name in kernels.KERNEL_NAMES:
        total = _w(name, np.hypot(xx, yy), 2).sum() * cell
        assert abs(total - 1.0) < 1e-4, (name, total)


@pytest.mark.parametrize("name,dim", CASES)
def test_derivative_matches_finite_differences(name, dim):
    support = kernels.support_radius(H)
    r = np.linspace(0.003, 0.997, 331) * support
    eps = 1e-7 * support
    fd = (_w(name, r + eps, dim) - _w(name, r - eps, dim)) / (2 * eps)
    dw = kernels.kernel_dr(name, r, H, dim)
    scale = np.max(np.abs(dw))
    assert np.max(np.abs(fd - dw)) < 1e-6 * scale
    assert np.all(dw <= 0.0)


@pytest.mark.parametrize("name,dim", CASES)
def test_compact_support(name, dim):
    support = kernels.support_radius(H)
    outside = np.array([support, support * (1 + 1e-12), 1.5 * support, 10 * support])
    assert np.all(_w(name, outside, dim) == 0.0)
    assert np.all(kernels.kernel_dr(name, outside, H, dim) == 0.0)
    inside = np.linspace(0.0, 0.999, 50) * support
    assert np.all(_w(name, inside, dim) > 0.0)
    # monotone decreasing inside the support
    assert np.all(np.diff(_w(name, inside, dim)) < 0.0)


def test_lucy_matches_lammps_constants():
    """pair_sph_taitwater.cpp: wfd = -19.0986... (hc-r)^2/hc^6 (2D), -25.0669.../hc^7 (3D)."""
    hc = 0.052
    r = np.linspace(1e-4, hc * 0.999, 97)
    wfd2 = -kernels.LAMMPS_LUCY_WFD_2D * (hc - r) ** 2 / hc ** 6
    wfd3 = -kernels.LAMMPS_LUCY_WFD_3D * (hc - r) ** 2 / hc ** 7
    np.testing.assert_allclose(kernels.lucy_dr(r, hc, 2) / r, wfd2, rtol=1e-11)
    np.testing.assert_allclose(kernels.lucy_dr(r, hc, 3) / r, wfd3, rtol=1e-11)
    assert kernels.LAMMPS_LUCY_WFD_2D == pytest.approx(60.0 / math.pi, rel=1e-15)
    assert kernels.LAMMPS_LUCY_WFD_3D == pytest.approx(315.0 / (4 * math.pi), rel=1e-15)
    # self-contribution used by LAMMPS' density summation: W(0) = 5/(pi hc^2) in 2D
    assert kernels.lucy(0.0, hc, 2) == pytest.approx(1.5915494309189533577 / hc ** 2, rel=1e-15)
    # kernel_w('lucy', ., h) uses support 2h
    np.testing.assert_array_equal(kernels.kernel_w("lucy", r, hc / 2), kernels.lucy(r, hc))


def test_cubic_is_continuous_and_smooth_at_q1():
    a = kernels.cubic_spline(H * (1 - 1e-12), H)
    b = kernels.cubic_spline(H * (1 + 1e-12), H)
    assert a == pytest.approx(b, rel=1e-9)
    da = kernels.cubic_spline_dr(H * (1 - 1e-12), H)
    db = kernels.cubic_spline_dr(H * (1 + 1e-12), H)
    assert da == pytest.approx(db, rel=1e-9)
    # the textbook M4 form with 10/(7 pi h^2) is the same function
    q = np.linspace(0, 2, 41)
    m4 = 10 / (7 * math.pi * H ** 2) * np.where(q < 1, 1 - 1.5 * q ** 2 + 0.75 * q ** 3,
                                                0.25 * (2 - q) ** 3)
    np.testing.assert_allclose(kernels.cubic_spline(q * H, H), m4, rtol=1e-13, atol=1e-9)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_lengths_rejected(bad):
    with pytest.raises(ValueError, match="must be a finite length"):
        kernels.kernel_w("lucy", 0.1, bad)
    with pytest.raises(ValueError, match="must be a finite length"):
        kernels.cubic_spline(0.1, bad)


def test_bad_names_and_dims_rejected():
    with pytest.raises(ValueError, match="kernel must be one of"):
        kernels.kernel_w("gaussian", 0.1, H)
    with pytest.raises(ValueError, match="dim must be 2 or 3"):
        kernels.lucy(0.1, 0.05, dim=1)
