"""Summary numbers of a reduced run, for regression tests on dumps.

The figures are time averages and extremes over a window, which are robust to the last-digit
differences that MPI summation order leaves in particle trajectories.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from seawall.io.results import read_results

# the regression case: seawall_small over 1.5 s on 1 rank
REGRESSION_SCENE = "seawall_small.toml"
REGRESSION_T_END = 1.5  # s
WINDOW = (0.5, 1.5)     # s, after the start-up ringing


def summary(results_h5: Path, window: tuple[float, float] = WINDOW) -> dict[str, float]:
    """Wall force, moment and pressure figures of a results.h5 over a time window [s]."""
    res = read_results(results_h5)
    t = np.asarray(res["wall/time"])
    sel = (t >= window[0]) & (t <= window[1])
    z = np.asarray(res["wall/z"])
    p_sh = np.asarray(res["wall/pressure_shepard"])[sel]
    p_al = np.asarray(res["wall/pressure_alpha"])[sel]
    f_sh = np.asarray(res["wall/force_shepard"])[sel]
    f_al = np.asarray(res["wall/force_alpha"])[sel]
    lowest_wet = int(np.argmax(np.all(np.asarray(res["wall/valid"])[sel], axis=0)))
    return {
        "n_frames": int(sel.sum()),
        "force_shepard_mean": float(f_sh.mean()),        # N/m
        "force_shepard_max": float(f_sh.max()),          # N/m
        "force_alpha_mean": float(f_al.mean()),          # N/m
        "moment_shepard_mean": float(np.asarray(res["wall/moment_shepard"])[sel].mean()),  # N m/m
        "pressure_shepard_lowest_wet_mean": float(np.nanmean(p_sh[:, lowest_wet])),        # Pa
        "pressure_alpha_lowest_wet_mean": float(np.nanmean(p_al[:, lowest_wet])),          # Pa
        "z_lowest_wet": float(z[lowest_wet]),            # m
        "paddle_x_max": float(np.max(res["paddle/x_measured"])),                            # m
    }
