#!/usr/bin/env python3
"""What the absorbing paddle's two bands read, from a run's snapshots: per time window the
mean elevations eta_1, eta_2 of the bands (their fluid volume sum m / rho, soft edges as
fix wave/paddle weighs them, less the first snapshot's, over the width w) and eta_m, their
extrapolation to the face; next to them the mean free surface of each band above still
water (the top particle of each lattice column plus dx / 2), which no volume reference
enters. A steady eta_m that the surfaces do not show is an error of the bands' rest volumes.

    .venv/bin/python scripts/absorber_bands.py RUN_DIR [--windows 0 10 60 150 300]

RUN_DIR holds dump.snap.lammpstrj and run.json of a scene with `[paddle] absorb`.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.model.absorber import band_weights, centroids
from seawall.scene import derived, geometry, scene_from_dict
from seawall.scene.paddle import absorb_band


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--windows", type=float, nargs="+", default=[0.0, 10.0, 60.0, 150.0, 300.0],
                    help="edges of the time windows [s]")
    args = ap.parse_args()
    scene = scene_from_dict(json.loads((args.run_dir / "run.json").read_text())["scene"])
    dx, rho0, w = scene.resolution.dx, scene.fluid.rho0, absorb_band(scene)
    y_swl = derived(scene)["y_swl"]
    c1, c2 = centroids(w)
    dump = LammpsDump(args.run_dir / "dump.snap.lammpstrj", dt=derived(scene)["dt"],
                      columns=("type", "x", "y", "c_rho"))
    rows, first = [], None
    for fr in dump:
        typ, x, y, rho = fr["type"], fr["x"], fr["y"], fr["c_rho"]
        face = x[typ == geometry.PADDLE].max()  # the paddle group's front, as the fix takes it
        fl = typ == geometry.FLUID
        s, v, yf = x[fl] - face, rho0 * dx * dx / rho[fl], y[fl]
        near, far = band_weights(s, w)
        col = np.floor(s / dx).astype(int)
        tops = []
        for lo, hi in ((0.0, w), (w, 2 * w)):
            sel = (s > lo) & (s < hi)
            c, inv = np.unique(col[sel], return_inverse=True)
            top = np.full(c.size, -np.inf)
            np.maximum.at(top, inv, yf[sel])
            tops.append(top.mean() + 0.5 * dx - y_swl)
        now = np.array([np.sum(v * near), np.sum(v * far)])
        if first is None:
            first = now
        rows.append((fr.time, *(now - first), *tops))
    r = np.array(rows)
    eta1, eta2 = r[:, 1] / w, r[:, 2] / w
    eta_m = eta1 - c1 * (eta2 - eta1) / (c2 - c1)
    print(f"# {args.run_dir}: w = {w:g} m, dx = {dx:g} m, {len(r)} snapshots\n")
    print("| window [s] | eta_1 [m] | eta_2 [m] | eta_m [m] | surface band 1 [m] | "
          "surface band 2 [m] |\n| --- | --- | --- | --- | --- | --- |")
    print(f"| first snapshot | 0 | 0 | 0 | {r[0, 3]:+.4f} | {r[0, 4]:+.4f} |")
    for a, b in zip(args.windows[:-1], args.windows[1:]):
        m = (r[:, 0] >= a) & (r[:, 0] < b)
        if m.any():
            print(f"| {a:g}-{b:g} | {eta1[m].mean():+.4f} | {eta2[m].mean():+.4f} | "
                  f"{eta_m[m].mean():+.4f} | {r[m, 3].mean():+.4f} | {r[m, 4].mean():+.4f} |")


if __name__ == "__main__":
    main()
