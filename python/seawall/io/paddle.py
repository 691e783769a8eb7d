"""paddle.dat, the paddle's measured motion (fix ave/time in inputs/wave.in), and the table of
the commanded motion that fix wave/paddle's table form reads."""

from __future__ import annotations

import numpy as np

from seawall.io.columns import read_columns


def read_paddle(path):
    """paddle.dat (fix ave/time: step, time [s], x [m], v [m/s]; with active absorption also
    eta_measured, eta_target [m] and absorb_offset [m], fix wave/paddle's f_ID[3..5]) -> dict
    of arrays (the absorption's NaN without it)."""
    names = ("step", "time", "x", "v") + (ABSORB_COLUMNS if _columns(path) >= 7 else ())
    a = read_columns(path, names,
                     "; a fix ave/time 'format' without a leading space (e.g. '%.12g' instead "
                     "of ' %.12g') runs the numbers together")
    out = {"step": a[:, 0].astype(np.int64), "time": a[:, 1], "x_measured": a[:, 2],
           "v_measured": a[:, 3]}
    for k, name in enumerate(ABSORB_COLUMNS, start=4):
        out[name] = a[:, k] if a.shape[1] > k else np.full(a.shape[0], np.nan)
    return out


ABSORB_COLUMNS = ("eta_measured", "eta_target", "absorb_offset")
"""paddle.dat's columns of active absorption (NaN in a run without it)."""


def _columns(path) -> int:
    """Number of columns of the first data line of a column file."""
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if s and not s.startswith("#"):
                return len(s.split())
    return 0


def write_paddle_table(path, t, x, header: str = "", eta=None) -> None:
    """The table fix wave/paddle reads (its table form): rows "t x" (with eta: "t x eta"), t [s]
    from the start of the motion, x [m] the displacement from x0, eta [m] the target
    elevation at the paddle (for absorb), every float written so that it reads back exactly
    (repr); `header` lines become '#' comments."""
    cols = [np.asarray(t, dtype=float), np.asarray(x, dtype=float)]
    names = "# t [s]  x - x0 [m]"
    if eta is not None:
        cols.append(np.asarray(eta, dtype=float))
        names += "  eta_target [m]"
    lines = [f"# {h}" for h in header.splitlines()]
    lines.append(names)
    lines += [" ".join(repr(float(v)) for v in row) for row in zip(*cols)]
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def read_paddle_table(path) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], x [m]) of a table written by :func:`write_paddle_table`."""
    a = np.loadtxt(path, comments="#", ndmin=2, dtype=float)
    return a[:, 0], a[:, 1]
