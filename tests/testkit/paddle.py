"""The paddle the fix wave/paddle tests move: the paper's law, the atoms' offsets behind the
face and their heights, and the table of the table form (times [s], displacement [m])."""

from __future__ import annotations

import numpy as np

LAW = dict(x0=1.6, amplitude=0.5, lam=-0.1, omega=10.0)  # the paper's paddle
OFFSETS = np.array([0.0, 0.0, -0.05, -0.10])  # paddle particles behind the face keep their offset
Y = np.array([0.0, 0.5, 1.0, 1.5])
TABLE_T = np.concatenate([np.linspace(0.0, 0.3, 7), np.linspace(0.36, 0.9, 10), [1.0, 1.2]])
TABLE_X = 0.12 * np.sin(7.0 * TABLE_T) * (1.0 - np.exp(-4.0 * TABLE_T))


def write_table(path, t=TABLE_T, x=TABLE_X, header="# t [s]  x - x0 [m]\n") -> str:
    """A table file of fix wave/paddle's table form (repr: the exact floats); its path."""
    path.write_text(header + "".join(f"{float(a)!r} {float(b)!r}\n" for a, b in zip(t, x)))
    return str(path)
