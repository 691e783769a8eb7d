"""paddle.dat, the paddle's measured motion (fix ave/time in inputs/wave.in)."""

from __future__ import annotations

import numpy as np


def read_paddle(path):
    """paddle.dat (fix ave/time: step, time [s], x [m], v [m/s]) -> dict of arrays."""
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            fields = s.split()
            if len(fields) < 4:
                raise ValueError(
                    f"{path}: expected 4 whitespace-separated columns (step time x v), got "
                    f"{s[:80]!r}; a fix ave/time 'format' without a leading space (e.g. "
                    f"'%.12g' instead of ' %.12g') runs the numbers together")
            rows.append([float(v) for v in fields[:4]])
    a = np.array(rows, dtype=float).reshape(-1, 4)
    return {"step": a[:, 0].astype(np.int64), "time": a[:, 1], "x_measured": a[:, 2],
            "v_measured": a[:, 3]}
