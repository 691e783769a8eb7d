"""Wall-pressure estimator variants on synthetic near-wall lattices (no LAMMPS)."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model.physics import tait_pressure
from seawall.reduce.estimators import estimator_series, wall_normal_fit, wide_shepard
from testkit.dumps import PARAMS, lattice, write_dump

P = PARAMS
H = P["h"]


def layered(factors):
    """The hydrostatic lattice with the pressure of wall column k multiplied by factors[k]
    (the LJ-wall layering), as (x, y, p, volume)."""
    a = lattice(n_columns=12)
    x, y = a["x"], a["y"]
    p = P["rho0"] * P["g"] * (P["y_swl"] - y)
    col = np.rint((P["x_wall"] - x) / P["dx"]).astype(int) - 1
    f = np.ones_like(p)
    for k, fk in enumerate(factors):
        f[col == k] = fk
    return x, y, p * f, np.full(x.size, P["dx"] ** 2)


Z = np.array([0.1, 0.2, 0.3])


def test_fit_recovers_a_linear_field_exactly_and_smooths_layers():
    x, y, p, _ = layered([])
    exact = P["rho0"] * P["g"] * (P["y_swl"] - Z)
    assert wall_normal_fit(x, y, p, P["x_wall"], Z, H, 4 * H) == pytest.approx(exact, rel=1e-9)
    assert wall_normal_fit(x, y, p, P["x_wall"], Z, H, 4 * H, order=0) == pytest.approx(exact)
    # alternating layers (the measured 1.47, 0.75, 1.14, 0.90, 1.09 over the 5 columns
    # within 4h): the line's lever arm amplifies the first layer (+25 %), the mean of the
    # layers is +7 %; the first layer alone would be +47 %
    x, y, p, _ = layered([1.47, 0.75, 1.14, 0.90, 1.09])
    line = wall_normal_fit(x, y, p, P["x_wall"], Z, H, 4 * H) / exact - 1
    mean = wall_normal_fit(x, y, p, P["x_wall"], Z, H, 4 * H, order=0) / exact - 1
    assert line == pytest.approx(0.253, abs=0.01)
    assert mean == pytest.approx(0.07, abs=0.005)
    with pytest.raises(ValueError, match="order = 2 must be 0"):
        wall_normal_fit(x, y, p, P["x_wall"], Z, H, 4 * H, order=2)


def test_wide_shepard_on_a_uniform_field_and_dry_probes():
    x, y, _, v = layered([])
    p = np.full(x.size, 5000.0)
    got = wide_shepard(x, y, p, v, P["x_wall"], np.array([0.2, 5.0]), H)
    assert got[0] == pytest.approx(5000.0, rel=1e-12) and np.isnan(got[1])


def test_fit_needs_particles():
    x, y, p, _ = layered([])
    assert np.isnan(wall_normal_fit(x, y, p, P["x_wall"], np.array([3.0]), H, 4 * H))[0]
    with pytest.raises(ValueError, match=r"depth = 0\.0 must be > 0"):
        wall_normal_fit(x, y, p, P["x_wall"], Z, H, 0.0)


def test_series_from_a_dump(tmp_path):
    a = lattice(n_columns=8)
    path = write_dump(tmp_path / "dump.wall.lammpstrj", [(0, a), (100, a)])
    out = estimator_series(path, x_wall=P["x_wall"], z=Z, h=H, mass=P["mass"], rho0=P["rho0"],
                           c0=P["c0"], gamma=P["gamma"], dt=P["dt"])
    assert out["wide"].shape == out["fit"].shape == out["mean"].shape == (2, 3)
    exact = tait_pressure(a["rho"], P["rho0"], P["c0"], P["gamma"])
    hydro = P["rho0"] * P["g"] * (P["y_swl"] - Z)
    assert np.allclose(out["fit"][0], hydro, rtol=2e-3)  # the lattice's Tait round trip
    assert np.all(np.abs(out["wide"][0] / hydro - 1) < 0.1) and exact.size == a["x"].size
