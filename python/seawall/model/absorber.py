"""What fix wave/paddle's absorber reads of a wave: its two bands' extrapolation to the face.

The absorbing paddle (lammps_plugins/doc/fix_wave_paddle.rst, *absorb*) measures the
elevation at its face from the fluid volume of two soft-edged bands in front of it and
extrapolates their elevations linearly to the face:

    eta_k = (1/w) int W_k(s) eta(s) ds,   eta_m = eta_1 - c1 (eta_2 - eta_1) / (c2 - c1)

(s the distance from the face, w the band width, W_k the bands' weights with linear edges
of width e = w/4, c1 = w/2 + e^2 / (24 w), c2 = 3w/2).  For a wave leaving the paddle,
eta = Re{a e^(i(omega t - k s))}, that reading is Re{a e^(i omega t) G(k)} with

    G(k) = B_1(k) - c1 (B_2(k) - B_1(k)) / (c2 - c1),   B_k(k) = (1/w) int W_k(s) e^(-iks) ds

G = 1 + k^2 c1 c2 / 2 + ... : the linear extrapolation of the wave's curvature reads it
high, by 6 % for the peak of seawall_jonswap (kw = 0.45) and more for shorter waves.  An
absorber that compares this reading with the true elevation at the face takes the excess
for a reflected wave and absorbs part of the wave it makes; compared with the target as
the bands read it (:func:`band_reading`, the table's third column) it answers only to
what differs from the target.  The evanescent near field of the piston (in quadrature
with the progressive wave, so second order in the generated height) is left out.

SI units: k [1/m], w [m], t [s], eta [m], depth [m], g [m/s^2].
"""

from __future__ import annotations

import numpy as np

from seawall.model import waves
from seawall.model.physics import STANDARD_GRAVITY

__all__ = ["EDGE_FRAC", "band_weights", "centroids", "face_reading", "band_reading"]

EDGE_FRAC = 0.25
"""The bands' soft-edge width / w (fix wave/paddle's edge_frac)."""
_NODES = 48  # Gauss-Legendre nodes per piece of the weights (exact to round-off for kw < 20)


def band_weights(s, w: float) -> tuple[np.ndarray, np.ndarray]:
    """(W_1, W_2) [-] of the two bands at the distances s [m] from the face, width w [m]:
    1 inside, linear ramps at the outer edges (over w +- e/2 for the first band, 2w +- e/2
    for the second; e = EDGE_FRAC w); 0 at s <= 0 and W_1 + W_2 = 1 on (0, 2w - e/2)."""
    s = np.asarray(s, dtype=float)
    e = EDGE_FRAC * w

    def step(a):
        return np.clip((a + 0.5 * e - s) / e, 0.0, 1.0) * (s > 0.0)

    near = step(w)
    return near, step(2.0 * w) - near


def centroids(w: float) -> tuple[float, float]:
    """(c1, c2) [m]: where the two bands' elevations stand (their weights' centroids)."""
    e = EDGE_FRAC * w
    return 0.5 * w + e * e / (24.0 * w), 1.5 * w


def _nodes(w: float) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre nodes and weights on each piece between the weights' kinks (0,
    w -+ e/2, 2w -+ e/2): exact for the linear pieces times e^(-iks) to round-off."""
    e = EDGE_FRAC * w
    kinks = [0.0, w - 0.5 * e, w + 0.5 * e, 2.0 * w - 0.5 * e, 2.0 * w + 0.5 * e]
    x, q = np.polynomial.legendre.leggauss(_NODES)
    nodes = [0.5 * (b - a) * x + 0.5 * (a + b) for a, b in zip(kinks, kinks[1:])]
    weights = [0.5 * (b - a) * q for a, b in zip(kinks, kinks[1:])]
    return np.concatenate(nodes), np.concatenate(weights)


def face_reading(k, w: float) -> np.ndarray:
    """G(k) [-, complex]: what the bands' extrapolation reads of a unit wave e^(-iks) leaving
    the face, for the wavenumbers k [1/m] (array in, array out); G(0) = 1."""
    k = np.atleast_1d(np.asarray(k, dtype=float))
    s, q = _nodes(w)
    w1, w2 = band_weights(s, w)
    phase = np.exp(-1j * np.outer(k, s)) * q
    b1 = phase @ w1 / w
    b2 = phase @ w2 / w
    c1, c2 = centroids(w)
    return b1 - c1 * (b2 - b1) / (c2 - c1)


def band_reading(t, eta, *, w: float, depth: float, g: float = STANDARD_GRAVITY) -> np.ndarray:
    """The elevation record eta [m] at the face on the uniform times t [s] as the absorber's
    bands read it, if it is made of waves leaving the paddle: each Fourier component times
    G(k) at its wavenumber (the dispersion relation at the depth [m]), the record zero-padded
    to twice its length so that its end does not wrap onto its start."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    n = eta.size
    if n < 2:
        return eta.copy()
    dt = float(t[1] - t[0])
    if not np.allclose(np.diff(t), dt, rtol=1e-9, atol=0.0):
        raise ValueError("band_reading needs uniform times")
    m = 2 * n
    c = np.fft.rfft(eta, m)
    f = np.fft.rfftfreq(m, dt)
    k = np.zeros_like(f)
    k[1:] = [waves.wavenumber(1.0 / fi, depth, g) for fi in f[1:]]
    return np.fft.irfft(c * _reading_or_one(k, w), m)[:n]


def _reading_or_one(k: np.ndarray, w: float) -> np.ndarray:
    """G(k), computed in chunks (memory), 1 at k = 0."""
    out = np.ones(k.size, dtype=complex)
    for i in range(1, k.size, 512):
        out[i:i + 512] = face_reading(k[i:i + 512], w)
    return out
