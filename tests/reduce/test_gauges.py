"""Wave gauges: the kernel-sum surface on a gauge line and the wave heights of a record, on
synthetic lattices and records (no LAMMPS)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seawall.reduce.gauges import gauge_elevation, surface_on_line, wave_heights
from testkit.dumps import PARAMS, write_dump

DX, H = PARAMS["dx"], PARAMS["h"]


def surface_lattice(eta_of_x, *, dx=DX, x0=0.0, n_columns=80, depth=0.3, rho=1000.0):
    """Columns at x0 + k dx whose top particle volume ends at y = depth + eta(x): rows every dx
    from dx/2 up, the top row moved so its volume ends at the surface (a smooth wave)."""
    xs, ys = [], []
    for x in x0 + dx * np.arange(n_columns):
        top = depth + eta_of_x(x)
        n = int(math.floor(top / dx))
        col = dx * (np.arange(n) + 0.5)
        col = col * (top / (n * dx))  # stretch the column so its volumes tile [0, top]
        xs.append(np.full(n, x))
        ys.append(col)
    x, y = np.concatenate(xs), np.concatenate(ys)
    return {"x": x, "y": y, "rho": np.full(x.size, rho), "type": np.ones(x.size)}


@pytest.mark.parametrize("kernel", ["lucy", "cubic"])
def test_a_flat_lattice_has_its_surface_on_top_of_the_top_row(kernel):
    a = surface_lattice(lambda x: 0.0)
    for xg in (0.6, 0.605, 0.61):
        y = surface_on_line(xg, a["x"], a["y"], np.full(a["x"].size, DX * DX), H, kernel, DX / 20)
        # the top row at 0.29, its volume ends at 0.3: the kernel sum is 1/2 there
        assert y == pytest.approx(0.3, abs=0.02 * DX)


def test_the_surface_follows_a_smooth_wave_within_a_tenth_of_dx():
    k = 2 * math.pi / 1.0
    wave = lambda x: 0.04 * math.cos(k * x)  # noqa: E731  H = 0.08 m = 4 dx
    a = surface_lattice(wave)
    volume = np.full(a["x"].size, DX * DX)
    for xg in np.linspace(0.5, 1.1, 13):
        y = surface_on_line(xg, a["x"], a["y"], volume, H, "lucy", DX / 20)
        assert y - 0.3 == pytest.approx(wave(xg), abs=0.1 * DX), xg


def test_a_dry_gauge_is_nan():
    a = surface_lattice(lambda x: 0.0)
    assert math.isnan(surface_on_line(5.0, a["x"], a["y"], np.ones(a["x"].size), H, "lucy",
                                      DX / 20))


def test_gauge_elevation_reads_a_dump_of_a_passing_wave(tmp_path):
    """Frames of a wave eta = a cos(k x - w t) over a flat lattice: the gauge records follow it."""
    k, w, amp, depth = 2 * math.pi / 1.0, 2 * math.pi / 0.8, 0.03, 0.3
    times = np.arange(12) * 0.05
    frames = [(int(round(t / PARAMS["dt"])), surface_lattice(
        lambda x, t=t: amp * math.cos(k * x - w * t), depth=depth)) for t in times]
    path = write_dump(tmp_path / "dump.gauge.lammpstrj", frames)
    out = gauge_elevation(path, [0.5, 0.75], h=H, mass=1000.0 * DX * DX, y_swl=depth,
                          dt=PARAMS["dt"], dx=DX)
    assert out["eta"].shape == (12, 2) and np.allclose(out["time"], times)
    expected = amp * np.cos(k * np.array([0.5, 0.75])[None, :] - w * times[:, None])
    assert np.max(np.abs(out["eta"] - expected)) < 0.1 * DX


def test_gauge_elevation_refuses_bad_arguments(tmp_path):
    with pytest.raises(ValueError, match="gauges must be a non-empty list"):
        gauge_elevation(tmp_path / "x", [], h=H, mass=1.0, y_swl=0.0, dt=1e-4)
    with pytest.raises(ValueError, match="h = -1 must be > 0"):
        gauge_elevation(tmp_path / "x", [1.0], h=-1, mass=1.0, y_swl=0.0, dt=1e-4)


def test_wave_heights_of_a_sinusoid_and_a_growing_record():
    t = np.arange(0, 20, 0.02)
    eta = 0.05 * np.sin(2 * math.pi * t / 1.6) + 0.01  # mean level is removed
    heights = wave_heights(t, eta, 2.0, 18.0)
    assert len(heights) >= 8
    assert np.allclose(heights, 0.1, rtol=2e-3)
    ramp = (1 - np.exp(-t / 3)) * 0.05 * np.sin(2 * math.pi * t / 1.6)
    h = wave_heights(t, ramp, 0.0, 20.0)
    assert np.all(np.diff(h) > 0)  # growing waves, one height each
    assert wave_heights(t, eta, 2.0, 2.5).size == 0  # no whole wave in the window
