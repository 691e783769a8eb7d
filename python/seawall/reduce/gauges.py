"""Wave gauges: free-surface elevation eta(t) at fixed x from the gauge dump, and the wave
heights in a record.

The run dumps the fluid within 2h + dx of every gauge x (``dump.gauge.lammpstrj``, scene
``output.gauges``).  On the vertical line through a gauge the kernel sum
S(y) = sum_j (m_j / rho_j) W(|r_j - (x_g, y)|) is ~1 inside the water and falls to ~0.5 where
the line leaves it (half of the support is empty); the surface is the highest y with
S(y) = 0.5, linearly interpolated on a grid of dx/20.  Unlike the highest particle, this moves
smoothly as particles pass the gauge line, so the wave height is not quantised by dx.

:func:`wave_heights` cuts a record into waves at its zero down-crossings (about the window's
mean level) and gives each wave's height, crest to trough.
"""

from __future__ import annotations

import math

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.model.kernels import check_kernel_name, kernel_w
from seawall.scene.geometry import FLUID

SURFACE_LEVEL = 0.5  # kernel sum at the free surface (half of the support empty)


def surface_on_line(x_gauge: float, x, y, volume, h: float, kernel: str, dy: float) -> float:
    """Highest y [m] where the kernel sum on the line x = x_gauge crosses SURFACE_LEVEL; NaN
    if no particle is within the support or the sum never reaches it (a dry gauge)."""
    near = np.abs(x - x_gauge) < 2.0 * h
    if not np.any(near):
        return math.nan
    xn, yn, vn = x[near] - x_gauge, y[near], volume[near]
    top = float(yn.max())
    grid = np.arange(top + 2.0 * h, top - 6.0 * h, -dy)  # downward from above the water
    r = np.hypot(xn[None, :], grid[:, None] - yn[None, :])
    s = (kernel_w(kernel, r, h, 2) * vn[None, :]).sum(axis=1)
    wet = np.nonzero(s >= SURFACE_LEVEL)[0]
    if wet.size == 0 or wet[0] == 0:
        return math.nan
    i = wet[0]  # first grid point (from the top) inside the water; i - 1 is above it
    s_above, s_below = s[i - 1], s[i]
    return float(grid[i] + (grid[i - 1] - grid[i]) * (s_below - SURFACE_LEVEL)
                 / (s_below - s_above))


def gauge_elevation(dump, gauges, *, h: float, mass: float, y_swl: float, dt: float,
                    kernel: str = "lucy", dx: float | None = None) -> dict:
    """eta(t) [m] above the still-water level y_swl at each gauge x [m] from a gauge dump.

    dump: path or LammpsDump (columns type, x, y, c_rho); h [m] smoothing length; mass [kg/m]
    particle mass (2D, per unit depth); dt [s] time step; dx [m] sets the grid dy = dx / 20
    (default h / 26).  Returns dict(time [s], step, x [m], eta [m] shape [time, gauge],
    warnings).
    """
    check_kernel_name(kernel)
    gauges = np.asarray(gauges, dtype=float)
    if gauges.ndim != 1 or gauges.size == 0:
        raise ValueError(f"gauges must be a non-empty list of x [m], got {gauges!r}")
    for name, v in (("h", h), ("mass", mass), ("dt", dt)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name} = {v!r} must be > 0")
    dy = (dx if dx is not None else h / 1.3) / 20.0
    reader = dump if isinstance(dump, LammpsDump) else LammpsDump(dump, dt=dt)
    reader.set_columns(("type", "x", "y", "c_rho"))
    eta = np.full((reader.n_frames, gauges.size), np.nan)
    for fr in reader:
        fluid = fr["type"] == FLUID
        x, y = fr["x"][fluid], fr["y"][fluid]
        volume = mass / fr["c_rho"][fluid]
        for k, xg in enumerate(gauges):
            eta[fr.frame, k] = surface_on_line(xg, x, y, volume, h, kernel, dy) - y_swl
    out = {"time": reader.times.astype(float), "step": reader.steps.copy(), "x": gauges,
           "eta": eta, "warnings": list(reader.warnings)}
    reader.close()
    return out


def wave_heights(t, eta, t_from: float, t_to: float) -> np.ndarray:
    """Heights [m] of the whole waves of the record eta(t) in [t_from, t_to]: the record is
    cut at its zero down-crossings about the window's mean, each wave's height is its maximum
    minus its minimum.  Empty if fewer than two down-crossings."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    sel = (t >= t_from) & (t <= t_to) & np.isfinite(eta)
    e = eta[sel] - np.mean(eta[sel]) if np.any(sel) else np.zeros(0)
    down = np.nonzero((e[:-1] > 0.0) & (e[1:] <= 0.0))[0] + 1
    return np.array([e[a:b].max() - e[a:b].min() for a, b in zip(down[:-1], down[1:])])
