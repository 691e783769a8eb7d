"""The paper's figures from a reduced run: Fig. 3 (paddle), Fig. 6 (snapshot), Fig. 7 (wall
pressure profiles) and the wall force history.  PNG files, SI axes (pressures in kPa).

Matplotlib is used through its object API with the Agg canvas (no pyplot, no global backend
switch), so importing this module never changes another caller's matplotlib state.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from seawall.io.dump import LammpsDump
from seawall.io.results import RunResults, read_results
from seawall.model.physics import tait_pressure
from seawall.reduce.reduction import reduce_run
from seawall.run.rundir import FIGURE_FILES, SNAP_DUMP, RunDir
from seawall.scene.geometry import BOUNDARY, FLUID, PADDLE

PAPER_TIMES = (10.0, 20.0, 30.0, 40.0)  # Fig. 7 (a)-(d) [s]
DPI = 120


def _results(res) -> RunResults:
    return res if isinstance(res, RunResults) else read_results(res)


def _save(fig: Figure, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=DPI)
    return path


def fig3_paddle(res, path) -> Path:
    """Commanded (eq. 6) and measured paddle position x [m] against time t [s]."""
    r = _results(res)
    if not r.present.get("paddle", False):
        raise ValueError("fig3_paddle: the results have no paddle data")
    fig = Figure(figsize=(7, 3.2), layout="constrained")
    ax = fig.add_subplot()
    t = r["paddle/time"]
    ax.plot(t, r["paddle/x_commanded"], "-", lw=1.2, label="commanded, eq. (6)")
    ax.plot(t, r["paddle/x_measured"], "--", lw=1.0, label="measured (paddle.dat)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("paddle x [m]")
    ax.set_title("Paddle motion (paper Fig. 3)")
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return _save(fig, path)


def _nearest(times, t):
    return int(np.argmin(np.abs(np.asarray(times) - t)))


def fig6_snapshot(run_dir, path, time: float = 20.0, res=None) -> Path:
    """Particles of the full snapshot nearest `time` [s], fluid coloured by pressure [kPa],
    with the boundary particles (bed and wall, grey), the paddle (black) and the free surface
    of the water body (/surface/eta_body)."""
    run_dir = Path(run_dir)
    r = _results(res if res is not None else RunDir(run_dir).results_h5)
    snap = RunDir(run_dir).find_dump(SNAP_DUMP)
    if snap is None:
        raise FileNotFoundError(f"fig6_snapshot: no {SNAP_DUMP}(.gz) in {run_dir}")
    reader = LammpsDump(snap, dt=float(r.attrs["dt"]), columns=("type", "x", "y", "c_rho"))
    if reader.n_frames == 0:
        raise ValueError(f"fig6_snapshot: {snap} has no complete frame")
    frame = reader[_nearest(reader.times, time)]
    reader.close()
    kind = frame["type"].astype(int)
    fluid = kind == FLUID
    p = tait_pressure(frame["c_rho"][fluid], float(r.attrs["rho0"]), float(r.attrs["c0"]),
                      float(r.attrs["gamma"])) / 1e3
    fig = Figure(figsize=(10, 3.6), layout="constrained")
    ax = fig.add_subplot()
    # marker diameter ~ the particle spacing dx at the figure's x scale [points]
    xr = max(float(np.ptp(frame["x"])), 1e-9) if frame.n_atoms else 1.0
    size = max((float(r.attrs["dx"]) * 0.8 * 10 * 72 / xr) ** 2, 0.05)
    lo, hi = np.percentile(p, [1, 99]) if p.size else (0.0, 1.0)  # spikes do not set the scale
    sc = ax.scatter(frame["x"][fluid], frame["y"][fluid], c=p, s=size, marker="o", lw=0,
                    cmap="viridis", vmin=lo, vmax=max(hi, lo + 1e-6), rasterized=True)
    fig.colorbar(sc, ax=ax, label="p [kPa]", pad=0.01)
    for t_, colour, label in ((BOUNDARY, "0.55", "bed and wall"), (PADDLE, "k", "paddle")):
        m = kind == t_
        if m.any():
            ax.scatter(frame["x"][m], frame["y"][m], s=size, marker="o", lw=0, c=colour,
                       label=label, rasterized=True)
    if r.present.get("surface", False) and r["surface/time"].size:
        k = _nearest(r["surface/time"], frame.time)
        # the water body's surface; spray and sheets above it show as particles (a results
        # file before format 3 has the highest particle only)
        body = "surface/eta_body" if "surface/eta_body" in r else "surface/eta"
        ax.plot(r["surface/x"], r[body][k], "r-", lw=0.8, label="free surface")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"t = {frame.time:.2f} s (paper Fig. 6a at 20 s)")
    ax.legend(loc="upper left", fontsize="small")
    return _save(fig, path)


def profile_frames(times, wanted=PAPER_TIMES):
    """Indices of the frames nearest the `wanted` times that lie within the run.

    A wanted time counts if it is within one frame interval of [times[0], times[-1]] (dumps
    land on multiples of the dump interval, so the run's end time itself may fall up to one
    interval after the last frame); duplicates are dropped; if none fits, the last frame alone.
    """
    times = np.asarray(times, dtype=float)
    if times.size == 0:
        return []
    tol = np.median(np.diff(times)) if times.size > 1 else 0.0
    picked = []
    for t in wanted:
        if times[0] - tol <= t <= times[-1] + tol:
            k = _nearest(times, t)
            if k not in picked:
                picked.append(k)
    return picked or [times.size - 1]


def fig7_profiles(res, path, times=PAPER_TIMES) -> Path:
    """Pressure along the wall (pressure on x, height on y, as in the paper's Fig. 7) at the
    frames nearest `times` [s]: Shepard and eq. (8) estimators and the hydrostatic line."""
    r = _results(res)
    frames = profile_frames(r["wall/time"], times)
    if not frames:
        raise ValueError("fig7_profiles: the results have no wall frames")
    z = r["wall/z"]
    fig = Figure(figsize=(2.6 * len(frames) + 1.0, 4.2), layout="constrained")
    axes = fig.subplots(1, len(frames), sharey=True, squeeze=False)[0]
    alpha = r.attrs.get("alpha_cut", 2.0)
    for ax, k, letter in zip(axes, frames, "abcdefgh"):
        ax.plot(r["wall/pressure_shepard"][k] / 1e3, z, "-", lw=1.2, label="Shepard")
        ax.plot(r["wall/pressure_alpha"][k] / 1e3, z, "--", lw=1.2,
                label=f"eq. (8), alpha_cut = {alpha:g}")
        ax.plot(r["wall/hydrostatic"] / 1e3, z, ":", c="k", lw=1.0, label="hydrostatic")
        ax.set_title(f"({letter}) t = {r['wall/time'][k]:.2f} s")
        ax.set_xlabel("p [kPa]")
        ax.grid(alpha=0.3)
        ax.set_xlim(left=min(0.0, ax.get_xlim()[0]))
    axes[0].set_ylabel("y [m]")
    axes[0].legend(loc="upper right", fontsize="small")
    fig.suptitle("Pressure along the seawall (paper Fig. 7)")
    return _save(fig, path)


def wall_force(res, path) -> Path:
    """Horizontal force per metre of wall F(t) [kN/m], both estimators."""
    r = _results(res)
    fig = Figure(figsize=(7, 3.2), layout="constrained")
    ax = fig.add_subplot()
    t = r["wall/time"]
    ax.plot(t, r["wall/force_shepard"] / 1e3, "-", lw=1.0, label="Shepard")
    ax.plot(t, r["wall/force_alpha"] / 1e3, "--", lw=1.0, label="eq. (8)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("F [kN/m]")
    ax.set_title("Horizontal force on the seawall per metre")
    ax.grid(alpha=0.3)
    ax.legend()
    return _save(fig, path)


def plot_run(run_dir, out_dir=None) -> list[Path]:
    """All figures of a run directory as PNGs in out_dir (default run_dir/figures).

    Reduces the run first if results.h5 is missing.  Fig. 3 needs a paddle, Fig. 6 the
    snapshot dump; figures whose data the run lacks are skipped.
    """
    rd = RunDir(run_dir)
    out_dir = Path(out_dir) if out_dir is not None else rd.figures
    if not rd.results_h5.is_file():
        reduce_run(rd.path)
    r = read_results(rd.results_h5)
    made = []
    if r.present.get("paddle", False) and r["paddle/time"].size:
        made.append(fig3_paddle(r, out_dir / FIGURE_FILES["fig3"]))
    if rd.find_dump(SNAP_DUMP) is not None:
        made.append(fig6_snapshot(rd.path, out_dir / FIGURE_FILES["fig6"], res=r))
    if r["wall/time"].size:
        made.append(fig7_profiles(r, out_dir / FIGURE_FILES["fig7"]))
        made.append(wall_force(r, out_dir / FIGURE_FILES["force"]))
    return made
