"""The SPH-vs-VOF comparison's figures (the paper's Fig. 6 and 7, the wall force, the free
surface at two stations), drawn on matplotlib Figures without pyplot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from seawall.foam.reader import read_internal_field, time_dirs
from seawall.io.results import read_results
from seawall.scene import Scene, geometry


def new_figure(w, h, n=1, **kw):
    """A (w x h inch) Figure with n axes in a row: (fig, ax) or (fig, axes)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h), layout="constrained")
    axes = fig.subplots(1, n, squeeze=False, **kw)[0]
    return (fig, axes[0]) if n == 1 else (fig, axes)


def save(fig, path: Path) -> Path:
    """Write the figure to path (its folder made), 110 dpi."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return path


def surface_figure(scene: Scene, sph_h5: Path, vof_h5: Path, path: Path, t_snap: float) -> Path:
    """Paper Fig. 6a/b: SPH particles over the VOF water (alpha >= 0.5) at t_snap [s]."""
    from seawall.io.dump import LammpsDump
    from seawall.run.rundir import SNAP_DUMP, RunDir
    from seawall.scene.geometry import FLUID

    sph, vof = read_results(sph_h5), read_results(vof_h5)
    case = Path(vof_h5).parent
    fig, ax = new_figure(11, 3.8)
    tv = [(t, p) for t, p in time_dirs(case) if (p / "alpha.water").is_file()]
    if tv:
        t_vof, d = min(tv, key=lambda tp: abs(tp[0] - t_snap))
        c = read_internal_field(case / "0" / "C")
        alpha = read_internal_field(d / "alpha.water")
        ax.tricontourf(c[:, 0], c[:, 1], alpha, levels=[0.5, 1.5], colors=["#9ecae1"])
        ax.plot([], [], "s", c="#9ecae1", label=f"VOF water, alpha >= 0.5 (t = {t_vof:g} s)")
    snap = RunDir(Path(sph_h5).parent).find_dump(SNAP_DUMP)
    if snap is not None:
        with LammpsDump(snap, dt=float(sph.attrs["dt"]), columns=("type", "x", "y")) as r:
            k = int(np.argmin(np.abs(r.times - t_snap)))
            fr = r[k]
            fl = fr["type"].astype(int) == FLUID
            ax.scatter(fr["x"][fl], fr["y"][fl], s=0.4, c="k", lw=0, rasterized=True,
                       label=f"SPH particles (t = {fr.time:.2f} s)")
    for res, style, lab in ((sph, "r-", "SPH surface"), (vof, "b--", "VOF surface, alpha = 0.5")):
        k = int(np.argmin(np.abs(res["surface/time"] - t_snap)))
        ax.plot(res["surface/x"], res["surface/eta"][k], style, lw=0.9, label=lab)
    xb, yb = geometry.bed_polyline(scene)
    ax.plot(xb, yb, "k-", lw=1.2)
    xw = geometry.x_wall(scene)
    ax.plot([xw, xw], [yb[-1], yb[-1] + scene.geometry.wall_height], "k-", lw=2)
    ax.set_xlim(scene.geometry.x0 - 0.5, xw + 0.3)
    ax.set_ylim(0, geometry.y_swl(scene) + 3.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{scene.name}: free surface at {t_snap:g} s, SPH over VOF "
                 "(paper Fig. 6a/b)")
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    return save(fig, path)


def profiles_figure(scene, profiles, hyd, z, path: Path, window: float) -> Path:
    """Paper Fig. 7: the wall-pressure profiles at the paper's times, instant and `window` s
    means, both codes, with hydrostatic."""
    fig, axes = new_figure(3 * len(profiles) + 0.5, 4.4, n=len(profiles), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, (t, (s_inst, s_mean, v_inst, v_mean)), letter in zip(axes, profiles.items(), "abcd"):
        ax.plot(s_inst[1] / 1e3, z, "-", c="0.6", lw=0.8, label="SPH Shepard, instant")
        ax.plot(s_mean[1] / 1e3, z, "r-", lw=1.3, label=f"SPH Shepard, {window:g} s mean")
        ax.plot(v_inst[1] / 1e3, z, "b--", lw=1.0, label="VOF, instant")
        ax.plot(v_mean[1] / 1e3, z, "b-", lw=1.3, label=f"VOF, {window:g} s mean")
        ax.plot(hyd / 1e3, z, "k:", lw=1.0, label="hydrostatic")
        ax.set_title(f"({letter}) t = {t:g} s")
        ax.set_xlabel("p [kPa]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y [m]")
    axes[0].legend(loc="upper right", fontsize=7)
    fig.suptitle(f"{scene.name}: pressure along the seawall, SPH and VOF (paper Fig. 7)")
    return save(fig, path)


def force_figure(scene, sph, vof, grid, smooth, hydro, path: Path, window: float) -> Path:
    """The horizontal wall force against time, both codes, raw and `window` s means."""
    fig, ax = new_figure(9, 3.6)
    ax.plot(sph[0], sph[1] / 1e3, "-", c="0.7", lw=0.5, label="SPH Shepard")
    ax.plot(vof[0], vof[1] / 1e3, "-", c="#6baed6", lw=0.6, label="VOF")
    ax.plot(grid, smooth["SPH"] / 1e3, "r-", lw=1.3, label=f"SPH, {window:g} s mean")
    ax.plot(grid, smooth["VOF"] / 1e3, "b-", lw=1.3, label=f"VOF, {window:g} s mean")
    ax.axhline(hydro / 1e3, c="k", ls=":", lw=1, label="hydrostatic rho g ds^2 / 2")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("F [kN/m]")
    ax.set_title(f"{scene.name}: horizontal force on the seawall per metre")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    return save(fig, path)


def eta_figure(scene, series, y_swl, path: Path) -> Path:
    """The free-surface elevation at the snapshots, at each station, both codes."""
    fig, axes = new_figure(10, 3.4, n=len(series), sharey=True)
    for ax, (label, (x, ts, es, tv, ev)) in zip(axes, series.items()):
        ax.plot(ts, es - y_swl, "r.-", lw=0.8, ms=3, label="SPH")
        ax.plot(tv, ev - y_swl, "b.--", lw=0.8, ms=3, label="VOF")
        ax.set_title(f"{label}, x = {x:.2f} m")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("eta - y_swl [m]")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{scene.name}: free-surface elevation at the snapshots")
    return save(fig, path)
