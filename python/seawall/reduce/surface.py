"""The free surface and the paddle gap from the full-snapshot dump.

:func:`free_surface` bins the fluid in dx-wide columns and gives the highest particle of each
(``eta``, spray included) and the top of the water body (``eta_body``, :func:`body_top`);
:func:`paddle_gap` measures how far the water stands off the paddle face per height band.
"""

from __future__ import annotations

import math

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.reduce.checks import positive
from seawall.scene.geometry import FLUID, PADDLE


def free_surface(dump, dx: float, x_wall: float, dt: float, fluid_type: int = FLUID,
                 h: float | None = None):
    """Free-surface elevation from a full-snapshot dump.

    Bins of width dx centred on x_wall - k dx (k = 0, 1, ... back to the box's lower x bound,
    so that the initial lattice columns sit at bin centres); in each bin and snapshot:
    eta, the highest fluid particle's y plus dx/2 (the top of its volume), spray included;
    eta_body, the same for the water body only, spray and sheets above it left out (body_top).
    NaN in empty bins. h: kernel smoothing length [m] (default 1.3 dx), the reach of body_top.
    Returns dict(time [s], step, x [m] bin centres ascending, eta and eta_body [m] shape
    [time, x]).
    """
    dx = positive("dx", dx, "m")
    h = 1.3 * dx if h is None else positive("h", h, "m")
    reader = dump if isinstance(dump, LammpsDump) else LammpsDump(dump, dt=dt)
    reader.set_columns(("type", "x", "y"))
    if reader.n_frames == 0:
        return {"time": np.zeros(0), "step": np.zeros(0, np.int64), "x": np.zeros(0),
                "eta": np.zeros((0, 0)), "eta_body": np.zeros((0, 0)),
                "warnings": list(reader.warnings)}
    nbins = int(math.floor((x_wall - reader.box_lo[:, 0].min()) / dx + 0.5)) + 1
    centres = x_wall - dx * np.arange(nbins)[::-1]
    eta = np.full((reader.n_frames, nbins), -np.inf)
    body = np.full((reader.n_frames, nbins), np.nan)
    for fr in reader:
        fluid = fr["type"] == fluid_type
        x, y = fr["x"][fluid], fr["y"][fluid]
        b = np.floor((x - (x_wall - (nbins - 0.5) * dx)) / dx).astype(np.int64)
        ok = (b >= 0) & (b < nbins)
        np.maximum.at(eta[fr.frame], b[ok], y[ok])
        body[fr.frame] = body_top(b[ok], y[ok], nbins, reach=2.0 * h)
    eta = np.where(np.isfinite(eta), eta + 0.5 * dx, np.nan)
    out = {"time": reader.times.astype(float), "step": reader.steps.copy(), "x": centres,
           "eta": eta, "eta_body": body + 0.5 * dx, "warnings": list(reader.warnings)}
    reader.close()
    return out


def body_top(b: np.ndarray, y: np.ndarray, nbins: int, reach: float, half: int = 1) -> np.ndarray:
    """Per bin, the highest y of the water body: the bin's highest particle below the top of
    what is reached from the lowest particle of its window (the bin and its `half` neighbours
    on either side: a bin one particle wide has gaps of 2h inside the water) by vertical
    steps of at most `reach` [m] (the kernel support 2h: particles farther apart do not
    interact), so that spray and sheets thrown above the water are left out. NaN for empty
    bins, and for bins whose particles all lie above their window's body.

    b: bin index of each particle (0 <= b < nbins); y: its height [m]."""
    b, y = np.asarray(b, np.int64), np.asarray(y, float)
    if b.size == 0:
        return np.full(nbins, np.nan)
    # the window of bin k: the particles of bins k - half .. k + half
    wb = np.concatenate([b + k for k in range(-half, half + 1)])
    wy = np.tile(y, 2 * half + 1)
    keep = (wb >= 0) & (wb < nbins)
    wb, wy = wb[keep], wy[keep]
    order = np.lexsort((wy, wb))
    wb, wy = wb[order], wy[order]
    first = np.r_[True, wb[1:] != wb[:-1]]
    gap = np.r_[False, (np.diff(wy) > reach) & ~first[1:]]
    # connected to the window's lowest particle: no gap between it and the particle
    piece = np.cumsum(gap)
    connected = piece == piece[np.flatnonzero(first)][np.cumsum(first) - 1]
    limit = np.full(nbins, -np.inf)
    np.maximum.at(limit, wb[connected], wy[connected])
    # the bin's own highest particle under the top of its window's body
    mine = y <= limit[b]
    top = np.full(nbins, -np.inf)
    np.maximum.at(top, b[mine], y[mine])
    return np.where(np.isfinite(top), top, np.nan)


PADDLE_GAP_BAND_DX = 4  # height of paddle_gap's bands / dx [-]
PADDLE_GAP_REACH = 1.0  # m: fluid farther than this in front of the paddle face is not counted


def paddle_gap(dump, dx: float, y_top: float, dt: float, *, band_dx: int = PADDLE_GAP_BAND_DX,
               reach: float = PADDLE_GAP_REACH, fluid_type: int = FLUID,
               paddle_type: int = PADDLE):
    """How far the water stands off the paddle face, per height band, from a snapshot dump.

    A piston that retreats faster than the water can follow leaves a gap at its face (the
    model has gauge pressure, no air, and a wall force that only repels): at paper resolution
    the paper's paddle (3 g) opens 0.14 m at mid-depth, and the returning paddle closes it in
    jets up its face (inputs/scenes/seawall_paper.toml, [guard]).  In each snapshot: x_paddle
    the mean x of the paddle's particles (type `paddle_type`; they move as one), and in each
    band [k b, (k + 1) b) of height b = band_dx dx from y = 0 to `y_top` the x of the nearest
    fluid particle in front of the face (x_paddle < x < x_paddle + reach) minus x_paddle:
    dx at rest (the fill's first column is dx in front of the face), more where the water has
    left the paddle.  NaN where the band holds no such fluid, and in a snapshot without
    paddle particles.  Returns dict(time [s], step, y [m] band centres, x_paddle [m],
    gap [m] shape [time, y], warnings).
    """
    dx = positive("dx", dx, "m")
    y_top = positive("y_top", y_top, "m")
    reach = positive("reach", reach, "m")
    if int(band_dx) != band_dx or band_dx < 1:
        raise ValueError(f"band_dx must be an integer >= 1 (bands of band_dx dx), got {band_dx!r}")
    height = int(band_dx) * dx
    nb = max(1, int(math.ceil(y_top / height - 1e-9)))
    reader = dump if isinstance(dump, LammpsDump) else LammpsDump(dump, dt=dt)
    reader.set_columns(("type", "x", "y"))
    x_pad = np.full(reader.n_frames, np.nan)
    gap = np.full((reader.n_frames, nb), np.inf)
    for fr in reader:
        pad = fr["type"] == paddle_type
        if not pad.any():
            continue
        xp = x_pad[fr.frame] = float(np.mean(fr["x"][pad]))
        x, y = fr["x"], fr["y"]
        front = (fr["type"] == fluid_type) & (x > xp) & (x < xp + reach) & (y >= 0.0)
        b = np.floor(y[front] / height).astype(np.int64)
        ok = b < nb
        np.minimum.at(gap[fr.frame], b[ok], x[front][ok] - xp)
    out = {"time": reader.times.astype(float), "step": reader.steps.copy(),
           "y": height * (np.arange(nb) + 0.5), "x_paddle": x_pad,
           "gap": np.where(np.isfinite(gap), gap, np.nan), "warnings": list(reader.warnings)}
    reader.close()
    return out
