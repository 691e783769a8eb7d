"""The SPH-vs-VOF comparison report: `seawall foam --report` -> results/foam/report.md.

1. The referee first: the VOF dam breaks (dambreak_buchner, dambreak_martin_moyce) against
   Buchner's P1 and the Martin & Moyce front with the metrics of seawall.studies.validation (its
   data_rows, first_rise, Metric, CaseReport and write_report; the report of that part is
   referee.md, in the validation report's format).
2. The two seawall scenes (the paper's and the regular non-breaking one) in both codes at
   the same resolution (dx = cell = 0.1 m, 40 s): free surface at 20 s, wall-pressure
   profiles at 10/20/30/40 s with hydrostatic, wall force against time; RMS differences of
   the free-surface elevation next to the wall and mid-flume, of the wall-pressure profiles
   at the four times, and the peak wall forces.

Runs live under runs/foam/ (not committed) and are reused when their results.h5 exists and
their scene is the wanted one; the paper scene's SPH run is runs/demo (`make demo`) when it
is that scene at dx 0.1 m.  Only the report, PNGs and summary.{json,csv} go to results/foam/.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seawall.foam import case as fc
from seawall.io.results import RunResults, read_results
from seawall.reduce.figures import PAPER_TIMES
from seawall.scene import Scene, geometry, load_scene
from seawall.studies.harness import CaseReport, Metric
from seawall.studies.metrics import data_rows, first_rise, front_metric, plot_front
from seawall.studies.validation.common import SIZES, scene_file
from seawall.studies.validation import write_report as write_validation_report

SEAWALL_SCENES = ("seawall_paper", "seawall_regular")
SEAWALL_DX = 0.1          # m: SPH dx of the cross-check (runs/demo's)
# VOF cell [m] per scene: the regular scene at the SPH's 0.1 m; the paper scene at 0.2 m
# because at 0.1 m its paddle's jets (17-40 m/s in the first cell column) cut interFoam's
# Courant step from 0.0063 to 0.0013 s within 7 s (1,590 steps for 7.7 s simulated; 40 s
# would have taken ~1.5 h on the shared machine)
VOF_CELL = {"seawall_paper": 0.2, "seawall_regular": 0.1}
SNAPSHOT_TIME = 20.0      # s, paper Fig. 6
MEAN_WINDOW = 1.0         # s, the time-mean profiles average t -+ MEAN_WINDOW / 2
REFEREE = {"p1": "dambreak_buchner", "front": "dambreak_martin_moyce"}
DEMO_DIR = Path("runs/demo")


# --------------------------------------------------------------------------------------------
# runs: reuse or make
# --------------------------------------------------------------------------------------------

def _same_scene(path: Path, scene: Scene) -> bool:
    """Does the run directory's foam.json / run.json hold this scene?  The stored scene is
    re-read through scene_from_dict, so fields added to the Scene since (with defaults) do
    not make an old run look different."""
    from seawall.scene import SceneError, scene_from_dict

    for name in (fc.FOAM_JSON, "run.json"):
        meta = path / name
        if meta.is_file():
            try:
                stored = scene_from_dict(json.loads(meta.read_text())["scene"])
            except (ValueError, KeyError, SceneError):
                return False
            return stored.to_dict() == scene.to_dict()
    return False


def vof_run(scene: Scene, run_dir: Path, np_: int, log=print) -> Path:
    """results.h5 of the interFoam run of `scene` in run_dir (made unless already there)."""
    h5 = run_dir / fc.RESULTS_H5
    if h5.is_file() and _same_scene(run_dir, scene):
        log(f"reusing VOF run {run_dir}")
        return h5
    log(f"interFoam: {scene.name} (cell {scene.resolution.dx:g} m, {scene.time.t_end:g} s) -> "
        f"{run_dir} on {np_} rank(s)")
    return fc.run_foam(scene, run_dir, np=np_).results


def sph_run(scene: Scene, run_dir: Path, np_: int, log=print) -> Path:
    """results.h5 of the SPH run of `scene` (runs/demo when it is that run, else run_dir)."""
    from seawall.reduce.reduction import reduce_run
    from seawall.run.pipeline import run_scene

    for cand in (DEMO_DIR, run_dir):
        if (cand / "results.h5").is_file() and _same_scene(cand, scene):
            log(f"reusing SPH run {cand}")
            return cand / "results.h5"
    log(f"LAMMPS: {scene.name} (dx {scene.resolution.dx:g} m) -> {run_dir} on {np_} rank(s)")
    run_scene(scene.replace({"run.ranks": np_}) if scene.run.ranks != np_ else scene, run_dir)
    return reduce_run(run_dir)


def sph_wall_time(run_dir: Path) -> dict:
    """LAMMPS' loop time [s], steps and CPU use of a run (log.lammps)."""
    text = (run_dir / "log.lammps").read_text(errors="replace")
    loop = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)
    cpu = re.findall(r"([0-9.]+)% CPU use", text)
    if not loop:
        return {}
    return {"loop_time_s": float(loop[-1][0]), "ranks": int(loop[-1][1]),
            "steps": int(loop[-1][2]), "cpu_use_percent": float(cpu[-1]) if cpu else None}


def vof_wall_time(run_dir: Path) -> dict:
    """interFoam's clock and execution (CPU, per rank) time [s] and step count (its log)."""
    text = (run_dir / "log.interFoam").read_text(errors="replace")
    times = re.findall(r"ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s", text)
    meta = json.loads((run_dir / fc.FOAM_JSON).read_text())
    out = {"steps": len(re.findall(r"^Time = ", text, re.M)),
           "cells": meta["mesh"]["n_cells"], "ranks": meta["np"],
           "load_average_start": meta.get("load_average_start"),
           "load_average_end": meta.get("load_average_end")}
    if times:
        out.update(execution_time_s=float(times[-1][0]), clock_time_s=float(times[-1][1]))
    return out


def vof_volume_change(run_dir: Path) -> float:
    """Relative change of the water volume over an interFoam run (its log's 'Phase-1 volume
    fraction', first and last step) [-]; the SPH particle count is fixed."""
    text = (Path(run_dir) / "log.interFoam").read_text(errors="replace")
    frac = re.findall(r"^Phase-1 volume fraction = ([0-9.eE+-]+)", text, re.M)
    if len(frac) < 2:
        return float("nan")
    return float(frac[-1]) / float(frac[0]) - 1.0


def cpu_seconds(sph: dict, vof: dict) -> tuple[float, float]:
    """Core-seconds of both codes: LAMMPS loop time x ranks x CPU use; interFoam's execution
    (CPU) time x ranks."""
    cpu_s = sph["loop_time_s"] * sph["ranks"] * (sph.get("cpu_use_percent") or 100.0) / 100.0
    return cpu_s, vof.get("execution_time_s", float("nan")) * vof["ranks"]


# --------------------------------------------------------------------------------------------
# the referee: VOF dam breaks with validation.py's metrics
# --------------------------------------------------------------------------------------------

def referee_scene(case: str, size: str) -> Scene:
    dx, t_end = SIZES[size][case]  # the SPH validation's resolution and duration
    return load_scene(scene_file(REFEREE[case])).replace(
        {"resolution.dx": dx, "time.t_end": t_end})


def referee_p1(run_dir: Path, scene: Scene, figdir: Path) -> CaseReport:
    res = read_results(run_dir / fc.RESULTS_H5)
    H, g, rho = scene.geometry.ds, scene.fluid.g, scene.fluid.rho0
    ref = data_rows("trixi_buchner2002_P1_pressure.csv")
    rise_exp = first_rise(ref[:, 0], ref[:, 1])
    plateau = (ref[:, 0] >= 3) & (ref[:, 0] <= 5)
    plateau_exp = float(ref[plateau, 1].mean())
    ts = np.asarray(res["wall/time"]) * math.sqrt(g / H)
    p = np.asarray(res["wall/pressure_shepard"])[:, 0] / (rho * g * H)
    rep = CaseReport("vof_p1", "VOF dam break, wall pressure P1 vs Buchner (2002)",
                     "dambreak_buchner.toml", scene.resolution.dx,
                     int(res.attrs["n_cells"]), float(res.attrs["wall_time_interfoam_s"]),
                     run_dir=run_dir)
    rise = first_rise(ts, p)
    rise_err = abs(rise - rise_exp) / rise_exp
    rep.metrics.append(Metric("first rise time error, p on the wall face", 100 * rise_err, "%",
                              "within 5 %", bool(rise_err <= 0.05)))
    sel = (ts >= 3) & (ts <= 5)
    mean = float(np.nanmean(np.where(np.isfinite(p[sel]), p[sel], 0.0)))
    pl_err = abs(mean - plateau_exp) / plateau_exp
    rep.metrics.append(Metric(f"plateau mean error (p/rho g H = {mean:.3f}), p on the wall face",
                              100 * pl_err, "%", "within 15 %", bool(pl_err <= 0.15)))
    rep.notes.append(f"experiment: first rise above p/(rho g H) = 0.1 at t sqrt(g/H) = "
                     f"{rise_exp:.3f}; plateau mean (3 <= t sqrt(g/H) <= 5) = {plateau_exp:.3f}; "
                     f"VOF rise at {rise:.3f}")
    fig, ax = _fig(7, 4)
    ax.plot(ref[:, 0], ref[:, 1], "k.", ms=4, label="Buchner (2002), P1")
    ax.plot(ts, p, lw=0.9, label=f"interFoam, cell {scene.resolution.dx:g} m")
    ax.set_xlim(1.5, 7.5)
    ax.set_ylim(-0.5, 2.0)
    ax.set_xlabel("t sqrt(g/H) [-]")
    ax.set_ylabel("p / (rho g H) [-]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    rep.figures.append(_save(fig, figdir / "referee_p1_buchner.png"))
    return rep


def referee_front(run_dir: Path, scene: Scene, figdir: Path) -> CaseReport:
    res = read_results(run_dir / fc.RESULTS_H5)
    a, g = scene.geometry.fill_length, scene.fluid.g
    t, x = fc.front_series(run_dir, scene)
    T, Z = t * math.sqrt(2 * g / a), x / a
    rep = CaseReport("vof_front", "VOF dam-break surge front vs Martin & Moyce (1952)",
                     "dambreak_martin_moyce.toml", scene.resolution.dx,
                     int(res.attrs["n_cells"]), float(res.attrs["wall_time_interfoam_s"]),
                     run_dir=run_dir)
    rep.metrics.append(front_metric(T, Z))
    rep.metrics.append(Metric("a / cell", a / scene.resolution.dx, "-"))
    rep.notes.append("front: the alpha = 0.5 crossing along the bottom cell row")
    fig, ax = _fig(5.5, 4)
    plot_front(ax, T, Z, f"interFoam, a/cell = {a / scene.resolution.dx:g}")
    rep.figures.append(_save(fig, figdir / "referee_front_martin_moyce.png"))
    return rep


def referee(size: str, runs: Path, figdir: Path, np_: int = 1, log=print) -> list[CaseReport]:
    reps = []
    for case, make in (("p1", referee_p1), ("front", referee_front)):
        scene = referee_scene(case, size)
        run_dir = runs / f"vof_{scene.name}_{size}"
        vof_run(scene, run_dir, np_, log)
        reps.append(make(run_dir, scene, figdir))
    return reps


# --------------------------------------------------------------------------------------------
# SPH vs VOF on a seawall scene
# --------------------------------------------------------------------------------------------

def eta_at(res: RunResults, x: float) -> tuple[np.ndarray, np.ndarray]:
    """(snapshot times, free-surface elevation at x) linearly interpolated between the wet
    bins/columns on either side of x (NaN if either is dry or farther than one bin)."""
    xs, eta = np.asarray(res["surface/x"]), np.asarray(res["surface/eta"])
    t = np.asarray(res["surface/time"])
    if xs.size == 0:
        return t, np.full(t.size, np.nan)
    k = int(np.clip(np.searchsorted(xs, x), 1, xs.size - 1))
    x0, x1 = xs[k - 1], xs[k]
    w = 0.0 if x1 == x0 else float(np.clip((x - x0) / (x1 - x0), 0.0, 1.0))
    return t, (1 - w) * eta[:, k - 1] + w * eta[:, k]


def _rms(d) -> float:
    d = np.asarray(d, dtype=float)
    d = d[np.isfinite(d)]
    return float(np.sqrt(np.mean(d * d))) if d.size else float("nan")


def _profile(res: RunResults, t: float, key: str = "wall/pressure_shepard", window: float = 0.0):
    """(time, wall pressure profile [Pa]) at the sample nearest t (window 0), or the mean over
    t -+ window/2 with dry samples as p = 0 (the force convention); NaN where the probe is
    dry at that sample / in the whole window."""
    times = np.asarray(res["wall/time"])
    p = np.asarray(res[key])
    if window <= 0:
        k = int(np.argmin(np.abs(times - t)))
        return float(times[k]), p[k]
    sel = np.abs(times - t) <= 0.5 * window
    if not sel.any():
        sel = np.abs(times - t) == np.abs(times - t).min()
    wet = np.isfinite(p[sel]).any(axis=0)
    return t, np.where(wet, np.nan_to_num(p[sel], nan=0.0).mean(axis=0), np.nan)


def _rms_both_wet(a, b) -> tuple[float, int]:
    """RMS of a - b over the probes wet in both profiles [same unit], and their number."""
    both = np.isfinite(a) & np.isfinite(b)
    return _rms((a - b)[both]), int(both.sum())


@dataclass
class Comparison:
    scene: str
    metrics: dict = field(default_factory=dict)      # name -> value
    units: dict = field(default_factory=dict)
    figures: list = field(default_factory=list)
    notes: list = field(default_factory=list)


def compare(scene: Scene, sph_h5: Path, vof_h5: Path, figdir: Path) -> Comparison:
    sph, vof = read_results(sph_h5), read_results(vof_h5)
    cmp_ = Comparison(scene.name)
    m, u = cmp_.metrics, cmp_.units
    xw = geometry.x_wall(scene)
    dx = scene.resolution.dx
    y_swl = geometry.y_swl(scene)
    # free surface next to the wall (the SPH bin of the fluid column next to it) and mid-flume
    stations = {"wall": xw - dx, "mid-flume": scene.geometry.x0 + 0.5 * scene.geometry.L}
    eta_series = {}
    for label, x in stations.items():
        ts, es = eta_at(sph, x)
        tv, ev = eta_at(vof, x)
        common = np.array([t for t in ts if np.min(np.abs(tv - t)) < 0.05 and t > 0])
        es_c = np.interp(common, ts, es)
        ev_c = np.array([ev[np.argmin(np.abs(tv - t))] for t in common])
        eta_series[label] = (x, ts, es, tv, ev)
        m[f"RMS eta SPH - VOF at x = {x:.2f} m ({label})"] = _rms(es_c - ev_c)
        m[f"RMS eta - y_swl at x = {x:.2f} m ({label}), SPH"] = _rms(es_c - y_swl)
        m[f"RMS eta - y_swl at x = {x:.2f} m ({label}), VOF"] = _rms(ev_c - y_swl)
        for k in list(m)[-3:]:
            u[k] = "m"
        cmp_.notes.append(f"eta at {label}: {np.isfinite(es_c - ev_c).sum()} snapshots "
                          f"({common.min():.0f}-{common.max():.0f} s) where both are wet")
    # wall pressure profiles at the paper's times that both runs reach
    hyd = np.asarray(vof["wall/hydrostatic"])
    t_end = min(float(sph["wall/time"][-1]), float(vof["wall/time"][-1]))
    times = [t for t in PAPER_TIMES if t <= t_end + 0.05]
    if len(times) < len(PAPER_TIMES):
        cmp_.notes.append(f"the runs overlap up to t = {t_end:.2f} s only: profiles at "
                          f"{', '.join(f'{t:g}' for t in times)} s")
    profiles = {}
    for t in times:
        for key, est in (("wall/pressure_shepard", "Shepard"), ("wall/pressure_alpha", "eq. 8")):
            _, ps = _profile(sph, t, key)
            _, pv = _profile(vof, t)
            rms, n = _rms_both_wet(ps, pv)
            m[f"RMS p SPH ({est}) - VOF, t = {t:g} s"] = rms / 1e3
            _, psm = _profile(sph, t, key, MEAN_WINDOW)
            _, pvm = _profile(vof, t, window=MEAN_WINDOW)
            rms_m, n_m = _rms_both_wet(psm, pvm)
            m[f"RMS p SPH ({est}) - VOF, mean over t = {t:g} -+ {MEAN_WINDOW / 2:g} s"] = \
                rms_m / 1e3
            for k in list(m)[-2:]:
                u[k] = "kPa"
            if est == "Shepard":
                cmp_.notes.append(f"profile at {t:g} s: {n} probes wet in both codes "
                                  f"(instant), {n_m} (window)")
        profiles[t] = (_profile(sph, t), _profile(sph, t, window=MEAN_WINDOW),
                       _profile(vof, t), _profile(vof, t, window=MEAN_WINDOW))
    m["RMS hydrostatic (reference scale)"] = _rms(hyd[hyd > 0]) / 1e3
    u["RMS hydrostatic (reference scale)"] = "kPa"
    # wall force
    t_s, f_s = np.asarray(sph["wall/time"]), np.asarray(sph["wall/force_shepard"])
    f_sa = np.asarray(sph["wall/force_alpha"])
    t_v, f_v = np.asarray(vof["wall/time"]), np.asarray(vof["wall/force_shepard"])
    for label, f, t in (("SPH Shepard", f_s, t_s), ("SPH eq. 8", f_sa, t_s), ("VOF", f_v, t_v)):
        keep = t <= t_end + 1e-9  # the common time span
        f, t = f[keep], t[keep]
        k = int(np.nanargmax(f))
        m[f"peak wall force, {label}"] = float(f[k]) / 1e3
        u[f"peak wall force, {label}"] = "kN/m"
        m[f"time of the peak wall force, {label}"] = float(t[k])
        u[f"time of the peak wall force, {label}"] = "s"
        late = (t >= 5.0) & np.isfinite(f)
        name = f"mean wall force 5-{t_end:.0f} s, {label}"
        m[name] = float(f[late].mean()) / 1e3 if late.any() else float("nan")
        u[name] = "kN/m"
    # the SPH force carries acoustic noise: also compare 1 s means
    grid = np.arange(0.5, t_end - 0.5 + 1e-9, 0.5)
    smooth = {lab: np.array([np.nanmean(f[np.abs(t - g) <= 0.5 * MEAN_WINDOW]) for g in grid])
              for lab, f, t in (("SPH", f_s, t_s), ("VOF", f_v, t_v))}
    m["RMS wall force SPH (Shepard) - VOF, 1 s means"] = _rms(smooth["SPH"] - smooth["VOF"]) / 1e3
    u["RMS wall force SPH (Shepard) - VOF, 1 s means"] = "kN/m"
    m["peak of the 1 s mean wall force, SPH Shepard"] = float(np.nanmax(smooth["SPH"])) / 1e3
    m["peak of the 1 s mean wall force, VOF"] = float(np.nanmax(smooth["VOF"])) / 1e3
    u["peak of the 1 s mean wall force, SPH Shepard"] = u["peak of the 1 s mean wall force, VOF"] \
        = "kN/m"
    if (Path(vof_h5).parent / "log.interFoam").is_file():
        m["water volume change over the VOF run"] = 100 * vof_volume_change(Path(vof_h5).parent)
        u["water volume change over the VOF run"] = "%"
    hydro_force = 0.5 * scene.fluid.rho0 * scene.fluid.g * scene.geometry.ds ** 2
    m["hydrostatic wall force rho g ds^2 / 2"] = hydro_force / 1e3
    u["hydrostatic wall force rho g ds^2 / 2"] = "kN/m"

    tag = scene.name
    cmp_.figures += [
        _fig_surface(scene, sph_h5, vof_h5, figdir / f"{tag}_surface_20s.png"),
        _fig_profiles(scene, profiles, hyd, np.asarray(vof["wall/z"]),
                      figdir / f"{tag}_wall_profiles.png"),
        _fig_force(scene, (t_s, f_s), (t_v, f_v), grid, smooth, hydro_force,
                   figdir / f"{tag}_wall_force.png"),
        _fig_eta(scene, eta_series, y_swl, figdir / f"{tag}_eta.png"),
    ]
    return cmp_


# --------------------------------------------------------------------------------------------
# figures
# --------------------------------------------------------------------------------------------

def _fig(w, h, n=1, **kw):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(w, h), layout="constrained")
    axes = fig.subplots(1, n, squeeze=False, **kw)[0]
    return (fig, axes[0]) if n == 1 else (fig, axes)


def _save(fig, path: Path) -> Path:
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=110)
    return path


def _fig_surface(scene: Scene, sph_h5: Path, vof_h5: Path, path: Path) -> Path:
    """Paper Fig. 6a/b: SPH particles over the VOF water (alpha >= 0.5) at 20 s."""
    from seawall.io.dump import LammpsDump
    from seawall.run.rundir import SNAP_DUMP, RunDir
    from seawall.scene.geometry import FLUID

    sph, vof = read_results(sph_h5), read_results(vof_h5)
    case = Path(vof_h5).parent
    fig, ax = _fig(11, 3.8)
    tv = [(t, p) for t, p in fc.time_dirs(case) if (p / "alpha.water").is_file()]
    if tv:
        t_vof, d = min(tv, key=lambda tp: abs(tp[0] - SNAPSHOT_TIME))
        c = fc.read_internal_field(case / "0" / "C")
        alpha = fc.read_internal_field(d / "alpha.water")
        ax.tricontourf(c[:, 0], c[:, 1], alpha, levels=[0.5, 1.5], colors=["#9ecae1"])
        ax.plot([], [], "s", c="#9ecae1", label=f"VOF water, alpha >= 0.5 (t = {t_vof:g} s)")
    snap = RunDir(Path(sph_h5).parent).find_dump(SNAP_DUMP)
    if snap is not None:
        with LammpsDump(snap, dt=float(sph.attrs["dt"]), columns=("type", "x", "y")) as r:
            k = int(np.argmin(np.abs(r.times - SNAPSHOT_TIME)))
            fr = r[k]
            fl = fr["type"].astype(int) == FLUID
            ax.scatter(fr["x"][fl], fr["y"][fl], s=0.4, c="k", lw=0, rasterized=True,
                       label=f"SPH particles (t = {fr.time:.2f} s)")
    for res, style, lab in ((sph, "r-", "SPH surface"), (vof, "b--", "VOF surface, alpha = 0.5")):
        k = int(np.argmin(np.abs(res["surface/time"] - SNAPSHOT_TIME)))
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
    ax.set_title(f"{scene.name}: free surface at {SNAPSHOT_TIME:g} s, SPH over VOF "
                 "(paper Fig. 6a/b)")
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    return _save(fig, path)


def _fig_profiles(scene, profiles, hyd, z, path: Path) -> Path:
    fig, axes = _fig(3 * len(profiles) + 0.5, 4.4, n=len(profiles), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, (t, (s_inst, s_mean, v_inst, v_mean)), letter in zip(axes, profiles.items(), "abcd"):
        ax.plot(s_inst[1] / 1e3, z, "-", c="0.6", lw=0.8, label="SPH Shepard, instant")
        ax.plot(s_mean[1] / 1e3, z, "r-", lw=1.3, label=f"SPH Shepard, {MEAN_WINDOW:g} s mean")
        ax.plot(v_inst[1] / 1e3, z, "b--", lw=1.0, label="VOF, instant")
        ax.plot(v_mean[1] / 1e3, z, "b-", lw=1.3, label=f"VOF, {MEAN_WINDOW:g} s mean")
        ax.plot(hyd / 1e3, z, "k:", lw=1.0, label="hydrostatic")
        ax.set_title(f"({letter}) t = {t:g} s")
        ax.set_xlabel("p [kPa]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("y [m]")
    axes[0].legend(loc="upper right", fontsize=7)
    fig.suptitle(f"{scene.name}: pressure along the seawall, SPH and VOF (paper Fig. 7)")
    return _save(fig, path)


def _fig_force(scene, sph, vof, grid, smooth, hydro, path: Path) -> Path:
    fig, ax = _fig(9, 3.6)
    ax.plot(sph[0], sph[1] / 1e3, "-", c="0.7", lw=0.5, label="SPH Shepard")
    ax.plot(vof[0], vof[1] / 1e3, "-", c="#6baed6", lw=0.6, label="VOF")
    ax.plot(grid, smooth["SPH"] / 1e3, "r-", lw=1.3, label=f"SPH, {MEAN_WINDOW:g} s mean")
    ax.plot(grid, smooth["VOF"] / 1e3, "b-", lw=1.3, label=f"VOF, {MEAN_WINDOW:g} s mean")
    ax.axhline(hydro / 1e3, c="k", ls=":", lw=1, label="hydrostatic rho g ds^2 / 2")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("F [kN/m]")
    ax.set_title(f"{scene.name}: horizontal force on the seawall per metre")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    return _save(fig, path)


def _fig_eta(scene, series, y_swl, path: Path) -> Path:
    fig, axes = _fig(10, 3.4, n=len(series), sharey=True)
    for ax, (label, (x, ts, es, tv, ev)) in zip(axes, series.items()):
        ax.plot(ts, es - y_swl, "r.-", lw=0.8, ms=3, label="SPH")
        ax.plot(tv, ev - y_swl, "b.--", lw=0.8, ms=3, label="VOF")
        ax.set_title(f"{label}, x = {x:.2f} m")
        ax.set_xlabel("t [s]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("eta - y_swl [m]")
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{scene.name}: free-surface elevation at the snapshots")
    return _save(fig, path)


# --------------------------------------------------------------------------------------------
# the report
# --------------------------------------------------------------------------------------------

def seawall_scene(name: str, dx: float = SEAWALL_DX) -> Scene:
    return load_scene(scene_file(name)).replace({"resolution.dx": dx})


def write_report(out_dir: Path | str = "results/foam", runs: Path | str = "runs/foam", *,
                 size: str = "full", np_: int = 2, foam_np: int = 1, scenes=SEAWALL_SCENES,
                 log=print) -> Path:
    """Run what is missing, compare, and write out_dir/report.md (+ referee.md, PNGs,
    summary.json, summary.csv).  np_: LAMMPS ranks; foam_np: interFoam ranks (1: on a
    shared 2-core machine Open MPI's busy-waiting made 2 ranks 10x slower than 1)."""
    out_dir, runs = Path(out_dir), Path(runs)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    reps = referee(size, runs, out_dir, np_=foam_np, log=log)
    referee_md = write_validation_report(reps, out_dir / "referee.md", size)
    text = referee_md.read_text().split("\n")
    # validation's header names its own command; "particles" are the mesh's cells here
    referee_md.write_text("\n".join(
        [f"# VOF referee: interFoam dam breaks at the validation's `{size}` size", "",
         "Regenerate: `seawall foam --report` (the format of `seawall validate`; "
         "\"particles\" = cells, wall time = interFoam's clock time)."] + text[3:]))
    comparisons, timing = [], {}
    for name in scenes:
        scene = seawall_scene(name)
        vof_dir, sph_dir = runs / f"vof_{name}", runs / f"sph_{name}"
        vof_h5 = vof_run(seawall_scene(name, VOF_CELL.get(name, SEAWALL_DX)), vof_dir, foam_np,
                         log)
        sph_h5 = sph_run(scene, sph_dir, np_, log)
        comparisons.append(compare(scene, sph_h5, vof_h5, out_dir))
        timing[name] = {"sph": sph_wall_time(Path(sph_h5).parent),
                        "vof": vof_wall_time(vof_dir), "sph_run": str(Path(sph_h5).parent),
                        "vof_run": str(vof_dir)}
    summary = {"referee": {r.name: {"dx": r.dx, "cells": r.particles, "wall_time_s": r.wall_time,
                                    "metrics": [m.__dict__ for m in r.metrics]} for r in reps},
               "seawall": {c.scene: {"metrics": c.metrics, "units": c.units} for c in comparisons},
               "wall_time": timing, "size": size,
               "report_wall_time_s": time.perf_counter() - start}
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    with open(out_dir / "summary.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "metric", "value", "unit"])
        for r in reps:
            for mm in r.metrics:
                w.writerow([r.name, mm.name, f"{mm.value:.6g}", mm.unit])
        for c in comparisons:
            for k, v in c.metrics.items():
                w.writerow([c.scene, k, f"{v:.6g}", c.units.get(k, "")])
    return _markdown(out_dir / "report.md", reps, comparisons, timing, size)


def _loads(la) -> str:
    return "/".join(f"{x:.1f}" for x in la) if la else "?"


def _markdown(path: Path, reps, comparisons, timing, size) -> Path:
    L = ["# Cross-check: SPH (LAMMPS) against VOF (OpenFOAM interFoam)", "",
         "Regenerate: `seawall foam --report` (runs what is missing under runs/foam/, reuses "
         "the rest; `make demo` provides the paper scene's SPH run). SPH at dx = "
         f"{SEAWALL_DX:g} m, VOF cells "
         + ", ".join(f"{k} {v:g} m" for k, v in VOF_CELL.items())
         + " (see VOF_CELL in python/seawall/foam/report.py for why), 40 s; the VOF mesh "
         "follows the 1:20 bed (python/seawall/foam/case.py).", "",
         "## 1. The referee: VOF dam breaks", "",
         f"Resolution: the SPH validation's `{size}` size (cell = its dx). Metrics as in "
         "`seawall validate` ([referee.md](referee.md)).", "",
         "| case | metric | value | target | met |", "| --- | --- | --- | --- | --- |"]
    for r in reps:
        for mm in r.metrics:
            met = "" if mm.passed is None else ("yes" if mm.passed else "**no**")
            L.append(f"| {r.title} (cell {r.dx:g} m, {r.particles} cells, {r.wall_time:.0f} s) "
                     f"| {mm.name} | {mm.value:.4g} {mm.unit} | {mm.target} | {met} |")
    L.append("")
    for r in reps:
        L += [f"- {n}" for n in r.notes]
        L += [f"![{f.stem}]({f.name})" for f in r.figures]
    L.append("")
    for k, c in enumerate(comparisons, start=2):
        t = timing[c.scene]
        L += [f"## {k}. {c.scene}", "", "| quantity | value |", "| --- | --- |"]
        L += [f"| {name} | {v:.4g} {c.units.get(name, '')} |" for name, v in c.metrics.items()]
        L += [""] + [f"- {n}" for n in c.notes]
        s, v = t["sph"], t["vof"]
        if s and v:
            cpu_s, cpu_v = cpu_seconds(s, v)
            L.append(f"- wall time: SPH (LAMMPS, `{t['sph_run']}`) loop {s['loop_time_s']:.0f} s "
                     f"for {s['steps']} steps on {s['ranks']} ranks ({s['cpu_use_percent']}% CPU "
                     f"use); VOF (interFoam, `{t['vof_run']}`) clock {v.get('clock_time_s', 0):.0f}"
                     f" s, execution (CPU) {v.get('execution_time_s', 0):.0f} s for {v['steps']} "
                     f"steps, {v['cells']} cells on {v['ranks']} rank(s) (1/5/15-min load averages "
                     f"of the 2-core machine at its start {_loads(v['load_average_start'])}, "
                     f"end {_loads(v['load_average_end'])})")
            L.append(f"- CPU time (less sensitive to the load than clock time): SPH {cpu_s:.0f} "
                     f"core-s (loop x ranks x CPU use), VOF {cpu_v:.0f} core-s (execution time x "
                     f"ranks): VOF / SPH = {cpu_v / cpu_s:.2f}")
        L += [""] + [f"![{Path(f).stem}]({Path(f).name})" for f in c.figures] + [""]
    path.write_text("\n".join(L) + "\n")
    return path
