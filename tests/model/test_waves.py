"""Linear waves and Goda against published check values (python/seawall/data/*.csv)."""

from __future__ import annotations

import csv
import math
from importlib import resources

import numpy as np
import pytest

from seawall.model import waves


def rows(name: str) -> list[dict[str, float]]:
    text = resources.files("seawall.data").joinpath(name).read_text()
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(lines)]


@pytest.mark.parametrize("row", rows("deltares_goda_wavelength_check.csv"), ids=str)
def test_wavelength_matches_goda_tables(row):
    L = waves.wavelength(row["T_s"], row["h_m"], row["g_m_s2"])
    assert L == pytest.approx(row["L_expected_m"], abs=0.01)  # tables give 2 decimals


def test_dispersion_relation_is_solved_not_approximated():
    for T, h in [(0.63, 4.0), (2.0, 0.05), (10.0, 1000.0), (8.0, 5.0)]:
        k = waves.wavenumber(T, h)
        omega = 2 * math.pi / T
        assert 9.81 * k * math.tanh(k * h) == pytest.approx(omega**2, rel=1e-12)


@pytest.mark.parametrize("row", rows("deltares_goda_p1_check.csv"), ids=str)
def test_goda_p1_matches_reference(row):
    # h_b at 5 H_1/3 seaward of the wall on the seabed slope (the CSV's consistency note)
    hb = row["h_s_m"] + 5 * row["Hsi_m"] / row["cota_seabed"]
    p = waves.goda(wave_height=row["HD_m"], period=row["Tmax_s"], depth=row["h_s_m"], d=row["d_m"],
                   depth_breaking=hb, beta_deg=row["beta_deg"], rho=row["rho_kg_m3"], g=9.81)
    assert p.p1 / 1000 == pytest.approx(row["p1_expected_kPa"], abs=0.1)


def test_biesel_limits():
    # shallow water: H/S -> kh; deep water: H/S -> 2
    assert waves.piston_height_to_stroke(1e-3, 1.0) == pytest.approx(1e-3, rel=1e-3)
    assert waves.piston_height_to_stroke(20.0, 1.0) == pytest.approx(2.0, rel=1e-6)
    S = waves.piston_stroke(0.1, 2.0, 0.5)
    k = waves.wavenumber(2.0, 0.5)
    assert 0.1 / S == pytest.approx(2 * (math.cosh(k) - 1) / (math.sinh(k) + k), rel=1e-12)


def test_goda_profile_shape():
    p = waves.goda(wave_height=2.0, period=8.0, depth=5.0, d=5.0, depth_breaking=5.5, rho=1000.0)
    z = np.array([p.eta_star + 0.1, p.eta_star, 0.0, -2.5, -5.0, -5.1])
    prof = waves.goda_profile(z, p, 5.0)
    np.testing.assert_allclose(prof, [0.0, 0.0, p.p1, 0.5 * (p.p1 + p.p2), p.p2, 0.0], rtol=1e-12)
    assert p.alpha3 == pytest.approx(1 / math.cosh(2 * math.pi * 5 / p.wavelength))  # h' = h


def test_group_velocity_limits_and_definition():
    """c_g = d omega / d k (numerically, along the dispersion relation); shallow: c_g -> sqrt(g h);
    deep: c_g -> c / 2."""
    from seawall.model.waves import group_velocity, wavenumber

    T, h = 1.6, 0.5
    dw = 1e-6
    w = 2 * math.pi / T
    k_plus, k_minus = wavenumber(2 * math.pi / (w + dw), h), wavenumber(2 * math.pi / (w - dw), h)
    assert group_velocity(T, h) == pytest.approx(2 * dw / (k_plus - k_minus), rel=1e-6)
    assert group_velocity(200.0, 0.5) == pytest.approx(math.sqrt(9.80665 * 0.5), rel=1e-3)
    k = wavenumber(1.0, 50.0)
    assert group_velocity(1.0, 50.0) == pytest.approx(0.5 * (2 * math.pi / 1.0) / k, rel=1e-9)


def test_viscous_decay_length_is_lamb_decay_at_the_group_velocity():
    T, h, nu = 1.6, 0.5, 0.01
    k = waves.wavenumber(T, h)
    ell = waves.viscous_decay_length(nu, T, h)
    # a(t) = exp(-2 nu k^2 t) after the train has travelled x = c_g t
    t = 3.0
    assert math.exp(-waves.group_velocity(T, h) * t / ell) == pytest.approx(
        math.exp(-2 * nu * k * k * t), rel=1e-12)
    assert waves.viscous_decay_length(2 * nu, T, h) == pytest.approx(ell / 2, rel=1e-12)
    with pytest.raises(ValueError, match="nu = 0"):
        waves.viscous_decay_length(0.0, T, h)


def test_artificial_viscosity_as_shear_viscosity():
    from seawall.model.physics import artificial_viscosity_nu

    # Monaghan (2005): nu = alpha c h / (2 (d + 2)): 1/8 in 2D, 1/10 in 3D
    assert artificial_viscosity_nu(0.1, 22.0, 0.08) == pytest.approx(0.1 * 22 * 0.08 / 8)
    assert artificial_viscosity_nu(0.1, 22.0, 0.08, dim=3) == pytest.approx(0.1 * 22 * 0.08 / 10)


def test_the_shallow_water_absorber_reflects_nothing_in_shallow_water_and_little_below_kh_2():
    from seawall.model.waves import shallow_absorber_reflection as kr

    assert kr(1e-3) < 1e-6  # beta -> 1: Biesel's F -> kh = omega sqrt(h/g)
    # by hand at kh = 0.6: F = 2 (cosh 1.2 - 1) / (sinh 1.2 + 1.2) = 0.59839,
    # sqrt(0.6 tanh 0.6) = 0.56765, beta = 1.05415, Kr = 0.05415 / 2.05415
    assert kr(0.6) == pytest.approx(0.05415 / 2.05415, rel=2e-4)
    assert max(kr(k) for k in np.linspace(0.01, 2.0, 200)) < 0.1
