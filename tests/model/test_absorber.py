"""seawall.model.absorber: what fix wave/paddle's two bands read of a wave leaving the paddle,
against the plugin's weights and a particle sum done the plugin's way."""

from __future__ import annotations

import re

import numpy as np
import pytest

from seawall.model import absorber, waves
from testkit import ROOT

W = 2.0  # m, seawall_jonswap's band (half its 4 m depth)


def test_the_weights_are_the_plugins():
    src = (ROOT / "lammps_plugins" / "fix_wave_paddle.cpp").read_text()
    assert float(re.search(r"edge_frac = ([0-9.]+);", src).group(1)) == absorber.EDGE_FRAC
    s = np.linspace(-0.5, 5.0, 55001)
    s = s[s != 0.0]  # the weights step from 0 to 1 at the face
    w1, w2 = absorber.band_weights(s, W)
    e = absorber.EDGE_FRAC * W
    inner = (s > 0) & (s < 2 * W - e / 2)
    assert np.all(w1[inner] + w2[inner] == 1.0) and np.all(w1[s <= 0] + w2[s <= 0] == 0.0)
    for wk, c in zip((w1, w2), absorber.centroids(W)):
        assert np.trapezoid(wk, s) == pytest.approx(W, rel=1e-4)  # eta_k = volume / w
        assert np.trapezoid(wk * s, s) / np.trapezoid(wk, s) == pytest.approx(c, rel=1e-4)


def test_a_still_or_very_long_wave_is_read_as_it_is():
    assert absorber.face_reading(0.0, W)[0] == pytest.approx(1.0, abs=1e-12)
    g = absorber.face_reading(1e-3, W)[0]
    assert abs(g - 1.0) < 1e-5


@pytest.mark.parametrize("period", [5.0, 3.3, 2.5])
def test_the_reading_is_the_particle_sum_of_the_plugin(period):
    """A wave a cos(omega t - k s) on particles dx apart (dx << w), summed with the plugin's
    weights band by band and extrapolated with its centroids, is Re{a e^(i omega t) G(k)}."""
    k = waves.wavenumber(period, 4.0, 9.81)
    dx, a = 1e-4, 0.4
    s = np.arange(dx / 2, 2 * W + W, dx)  # particle centres from the face
    w1, w2 = absorber.band_weights(s, W)
    c1, c2 = absorber.centroids(W)
    g = absorber.face_reading(k, W)[0]
    for wt in np.linspace(0.0, 2 * np.pi, 7):
        eta = a * np.cos(wt - k * s)
        e1, e2 = (np.sum(wk * eta) * dx / W for wk in (w1, w2))
        read = e1 - c1 * (e2 - e1) / (c2 - c1)
        assert read == pytest.approx(np.real(a * np.exp(1j * wt) * g), abs=1e-6 * a)


def test_the_peak_of_seawall_jonswap_reads_high():
    """The linear extrapolation of a wave's curvature: + about k^2 c1 c2 / 2 less the bands'
    averaging; 6 % at the peak of seawall_jonswap (Tp 5 s, 4 m), more for shorter waves."""
    gains = [abs(absorber.face_reading(waves.wavenumber(T, 4.0, 9.81), W)[0])
             for T in (5.0, 3.3)]
    assert 1.04 < gains[0] < 1.08 and gains[1] > gains[0]


def test_band_reading_filters_each_component_and_keeps_the_mean():
    period, depth = 5.0, 4.0
    k = waves.wavenumber(period, depth, 9.81)
    t = np.linspace(0.0, 400.0, 4001)
    eta = 0.05 + 0.3 * np.cos(2 * np.pi * t / period) * (t > 0)  # mean + one component
    read = absorber.band_reading(t, eta, w=W, depth=depth, g=9.81)
    g = absorber.face_reading(k, W)[0]
    mid = (t > 100) & (t < 300)  # away from the record's ends
    expected = 0.05 + np.real(0.3 * np.exp(2j * np.pi * t / period) * g)
    np.testing.assert_allclose(read[mid], expected[mid], rtol=0, atol=2e-3)
    with pytest.raises(ValueError, match="uniform"):
        absorber.band_reading(t ** 1.01, eta, w=W, depth=depth)
