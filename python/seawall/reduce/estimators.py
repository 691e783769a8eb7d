"""Wall-pressure estimator variants compared in the validation (issue 4), besides the two the
reducer writes (eq. 8 with alpha_cut, and Shepard, on the face or set back, seawall.reduce):

* ``wide``: Shepard with a wider probe kernel, smoothing length ``factor`` h (support
  2 factor h): it averages more of the near-wall particle layers whose pressure alternates
  with the paper's LJ walls.
* ``fit`` / ``mean``: a wall-normal fit: per probe height z, the fluid particles in the strip
  |y - z| < h within ``depth`` of the wall, their pressures fitted by weighted least squares
  as p = a + b (x_wall - x) (weights: the kernel of |y - z|) and extrapolated to the wall face
  (a), or (order 0, ``mean``) their weighted mean.  On the layered LJ-wall field the line's
  lever arm amplifies the first layer (+25 % on the issue's measured layering, 1.47, 0.75,
  1.14, 0.90, 1.09 x hydrostatic, over 4h); the mean of the same layers is +7 %.

Both read a near-wall dump wide enough for their reach (validation runs use a band of
4h + dx).  Output per frame and probe, NaN where too few particles (dry).
"""

from __future__ import annotations

import math

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.model.kernels import kernel_w
from seawall.model.physics import tait_pressure
from seawall.scene.geometry import FLUID

MIN_FIT_PARTICLES = 4  # a line through fewer is not a fit


def _check(name: str, value: float) -> float:
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} = {value!r} must be > 0")
    return float(value)


def wide_shepard(x, y, p, volume, x_wall: float, z, h: float, kernel: str = "lucy",
                 factor: float = 2.0, wet_threshold: float = 0.2) -> np.ndarray:
    """Shepard pressure sum p V W / sum V W at (x_wall, z) with smoothing length factor h [Pa];
    NaN where the kernel sum (normalised to the wider kernel) is below wet_threshold."""
    hw = _check("factor", factor) * _check("h", h)
    z = np.asarray(z, dtype=float)
    r = np.hypot(x[None, :] - x_wall, y[None, :] - z[:, None])
    w = kernel_w(kernel, r, hw, 2) * volume[None, :]
    s = w.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = (w * p[None, :]).sum(axis=1) / s
    return np.where(s >= wet_threshold, out, np.nan)


def wall_normal_fit(x, y, p, x_wall: float, z, h: float, depth: float,
                    kernel: str = "lucy", order: int = 1) -> np.ndarray:
    """Value at the wall of the weighted least-squares polynomial of degree `order` (0 or 1)
    in x_wall - x through the particles with |y - z| < h and x_wall - x < depth, per probe
    height z [Pa]; NaN with fewer than MIN_FIT_PARTICLES particles or no spread in x."""
    if order not in (0, 1):
        raise ValueError(f"order = {order!r} must be 0 (mean) or 1 (line)")
    _check("h", h)
    _check("depth", depth)
    z = np.asarray(z, dtype=float)
    d = x_wall - x
    near = d < depth
    out = np.full(z.shape, np.nan)
    for j, zj in enumerate(z):
        sel = near & (np.abs(y - zj) < h)
        if np.count_nonzero(sel) < MIN_FIT_PARTICLES:
            continue
        # the kernel of the vertical offset, support 2 (h/2) = h: nearest rows count most
        w = kernel_w(kernel, np.abs(y[sel] - zj), 0.5 * h, 2)  # shape only; the norm cancels
        if np.count_nonzero(w > 0) < MIN_FIT_PARTICLES:
            continue
        X = np.column_stack([np.ones(np.count_nonzero(sel)), d[sel]])[:, :order + 1]
        sw = np.sqrt(w)
        coef, _, rank, _ = np.linalg.lstsq(X * sw[:, None], p[sel] * sw, rcond=None)
        if rank == order + 1:
            out[j] = coef[0]
    return out


def estimator_series(dump_path, *, x_wall: float, z, h: float, mass: float, rho0: float,
                     c0: float, gamma: float, dt: float, kernel: str = "lucy",
                     wide_factor: float = 2.0, fit_depth: float | None = None) -> dict:
    """The variants over every frame of a near-wall dump: dict(time [s], z [m], wide, fit
    and mean [Pa], each shape [time, z]).  fit_depth default 4h."""
    fit_depth = 4.0 * h if fit_depth is None else fit_depth
    z = np.asarray(z, dtype=float)
    reader = LammpsDump(dump_path, dt=dt, columns=("type", "x", "y", "c_rho"))
    wide = np.full((reader.n_frames, z.size), np.nan)
    fit = np.full((reader.n_frames, z.size), np.nan)
    mean = np.full((reader.n_frames, z.size), np.nan)
    for fr in reader:
        fluid = fr["type"] == FLUID
        x, y, rho = fr["x"][fluid], fr["y"][fluid], fr["c_rho"][fluid]
        if x.size == 0:
            continue
        p = tait_pressure(rho, rho0, c0, gamma)
        wide[fr.frame] = wide_shepard(x, y, p, mass / rho, x_wall, z, h, kernel, wide_factor)
        fit[fr.frame] = wall_normal_fit(x, y, p, x_wall, z, h, fit_depth, kernel, 1)
        mean[fr.frame] = wall_normal_fit(x, y, p, x_wall, z, h, fit_depth, kernel, 0)
    out = {"time": reader.times.astype(float), "z": z, "wide": wide, "fit": fit, "mean": mean}
    reader.close()
    return out
