"""Synthetic LAMMPS dumps and run directories for the reduction, results and plot tests.

The files follow the run side's contract: text ``ITEM:`` dumps with the snapshot columns
``id type x y z vx vy vz c_rho`` (or the wall dump's :data:`WALL_COLUMNS`), a ``paddle.dat`` in fix ave/time format and a ``run.json``
with the ``derived`` keys the reduction reads.  SI units throughout.
"""

from __future__ import annotations

import gzip
import io
import json
from pathlib import Path

import numpy as np

from seawall.model.paddle import paddle_position
from seawall.model.physics import hydrostatic_density

COLUMNS = ("id", "type", "x", "y", "z", "vx", "vy", "vz", "c_rho")
WALL_COLUMNS = ("id", "type", "x", "y", "z", "c_rho")  # inputs/wave.in's near-wall dump

# A small run-like parameter set: dx = 0.02 m, h = 1.3 dx, support 2h = 0.052 m.
PARAMS = dict(dx=0.02, h=0.026, rho0=1000.0, c0=30.0, gamma=7.0, g=9.81, dt=1e-4,
              x_wall=2.0, y_bed=0.0, y_swl=0.5)
PARAMS["mass"] = PARAMS["rho0"] * PARAMS["dx"] ** 2


def lattice(*, dx=PARAMS["dx"], x_wall=PARAMS["x_wall"], n_columns=10, y_bed=PARAMS["y_bed"],
            y_top=PARAMS["y_swl"], y_swl=None, rho0=PARAMS["rho0"], c0=PARAMS["c0"],
            g=PARAMS["g"], gamma=PARAMS["gamma"], atom_type=1):
    """Square lattice of fluid at hydrostatic density.

    Columns at x_wall - dx, x_wall - 2 dx, ... (the first one dx from the wall, like the run's
    fill); rows at y_bed + dx/2 + k dx up to y_top - dx/2, so the particle volumes tile
    [y_bed, y_top].  Densities balance rho0 g (y_swl - y) with y_swl = y_top by default.
    """
    y_swl = y_top if y_swl is None else y_swl
    xs = x_wall - dx * np.arange(1, n_columns + 1)
    n_rows = int(round((y_top - y_bed) / dx))
    ys = y_bed + dx * (np.arange(n_rows) + 0.5)
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    x, y = xx.ravel(), yy.ravel()
    rho = hydrostatic_density(y_swl - y, rho0, c0, g, gamma)
    return {"x": x, "y": y, "rho": rho, "type": np.full(x.size, atom_type)}


def concat(*parts):
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def frame_text(step, atoms, box_lo=(0.0, 0.0, -0.01), box_hi=(4.0, 1.0, 0.01),
               fmt="%.10g", columns=COLUMNS):
    """One dump frame as text; atoms: dict with x, y, rho and optional id, type, vx, vy;
    `columns` a subset of COLUMNS in any order."""
    n = len(atoms["x"])
    values = {"id": atoms.get("id", np.arange(1, n + 1)), "type": atoms.get("type", np.ones(n)),
              "x": atoms["x"], "y": atoms["y"], "z": np.zeros(n),
              "vx": atoms.get("vx", np.zeros(n)), "vy": atoms.get("vy", np.zeros(n)),
              "vz": np.zeros(n), "c_rho": atoms["rho"]}
    cols = np.column_stack([values[c] for c in columns]) if n else np.zeros((0, len(columns)))
    head = (f"ITEM: TIMESTEP\n{int(step)}\nITEM: NUMBER OF ATOMS\n{n}\n"
            f"ITEM: BOX BOUNDS pp pp pp\n"
            + "".join(f"{lo:.16g} {hi:.16g}\n" for lo, hi in zip(box_lo, box_hi))
            + "ITEM: ATOMS " + " ".join(columns) + "\n")
    buf = io.StringIO()
    if n:
        np.savetxt(buf, cols, fmt=["%d" if c in ("id", "type") else fmt for c in columns])
    return head + buf.getvalue()


def write_dump(path, frames, *, truncate_last=None, **kw):
    """Write frames (list of (step, atoms) or (step, atoms, box_lo, box_hi)) to `path`.

    truncate_last: cut that many bytes off the end of the file (a run killed mid-write).
    A path ending in .gz is gzip-compressed.
    """
    text = []
    for fr in frames:
        step, atoms = fr[0], fr[1]
        box = {} if len(fr) == 2 else {"box_lo": fr[2], "box_hi": fr[3]}
        text.append(frame_text(step, atoms, **box, **kw))
    data = "".join(text).encode()
    if truncate_last:
        data = data[:-truncate_last]
    path = Path(path)
    if path.suffix == ".gz":
        with gzip.open(path, "wb") as fh:
            fh.write(data)
    else:
        path.write_bytes(data)
    return path


def probe_heights(y_bed=PARAMS["y_bed"], y_max=0.6, spacing=0.01):
    return list(np.round(np.arange(y_bed, y_max + 1e-9, spacing), 10))


def write_run_dir(run_dir, *, n_frames=12, probe_every=50, snapshot_every=200, paddle=True,
                  snapshot=True, gz=False, truncate_last=None):
    """A fake run directory: run.json, dump.wall, dump.snap, paddle.dat.

    The wall dump holds the hydrostatic lattice with a slowly sloshing surface (the water
    level at the wall rises by 5 mm a frame) so that frames differ in atom count.
    """
    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    p = PARAMS
    dt = p["dt"]
    paddle_law = {"x0": 0.2, "amplitude": 0.05, "lam": -0.1, "omega": 10.0, "t_start": 0.0}
    derived = dict(rho0=p["rho0"], c0=p["c0"], gamma=p["gamma"], g=p["g"], h=p["h"],
                   cutoff=2 * p["h"], dx=p["dx"], mass=p["mass"], dt=dt, x_wall=p["x_wall"],
                   y_wall_toe=p["y_bed"], y_swl=p["y_swl"], probe_every=probe_every,
                   probe_heights=probe_heights(), x0=paddle_law["x0"],
                   paddle=paddle_law if paddle else None, probe_band=3 * p["h"])
    meta = {"scene": {"name": "synthetic", "tank": {"length": 2.0, "depth": p["y_swl"]}},
            "derived": derived, "versions": {"lammps": "synthetic", "seawall": "test"}}
    (run_dir / "run.json").write_text(json.dumps(meta, indent=1))

    box_lo, box_hi = (0.0, -0.1, -0.01), (p["x_wall"] + 0.1, 1.0, 0.01)
    frames = []
    for i in range(n_frames):
        level = p["y_swl"] - 0.04 + 0.005 * i
        # the dump band: the 4 columns nearest the wall (x >= x_wall - probe_band)
        atoms = lattice(n_columns=4, y_top=round(level / p["dx"]) * p["dx"], y_swl=level)
        frames.append((i * probe_every, atoms, box_lo, box_hi))
    suffix = ".gz" if gz else ""
    write_dump(run_dir / ("dump.wall.lammpstrj" + suffix), frames, truncate_last=truncate_last)

    if snapshot:
        snaps = []
        bx = np.arange(0.0, p["x_wall"] + 1e-9, p["dx"])  # a row of bed particles
        bed = {"x": bx, "y": np.full(bx.size, -p["dx"]), "rho": np.full(bx.size, p["rho0"]),
               "type": np.full(bx.size, 2)}
        for step in range(0, n_frames * probe_every, snapshot_every):
            fluid = lattice(n_columns=90)  # still water, 1.8 m long
            snaps.append((step, concat(fluid, bed), box_lo, box_hi))
        write_dump(run_dir / ("dump.snap.lammpstrj" + suffix), snaps)

    if paddle:
        steps = np.arange(0, n_frames * probe_every, 10)
        t = steps * dt
        x = paddle_position(t, paddle_law["x0"], paddle_law["amplitude"], paddle_law["lam"],
                            paddle_law["omega"])
        v = np.gradient(x, t) if t.size > 1 else np.zeros_like(t)
        lines = ["# Time-averaged data for fix pad", "# TimeStep v_t f_pad[1] f_pad[2]"]
        lines += [f"{s} {ti:.10g} {xi:.10g} {vi:.10g}" for s, ti, xi, vi in zip(steps, t, x, v)]
        (run_dir / "paddle.dat").write_text("\n".join(lines) + "\n")
    return meta
