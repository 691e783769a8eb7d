"""SPH against VOF on one seawall scene (:func:`compare`): the free surface next to the wall
and mid-flume, the wall-pressure profiles at the paper's times, the wall force; a
CaseReport with a metric a number and the comparison's figures."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from seawall.io.results import RunResults, read_results
from seawall.reduce.figures import PAPER_TIMES
from seawall.scene import Scene, geometry
from seawall.studies.harness import CaseReport
from seawall.studies.vof.figures import eta_figure, force_figure, profiles_figure, surface_figure
from seawall.studies.vof.runs import vof_volume_change

SNAPSHOT_TIME = 20.0      # s, paper Fig. 6
MEAN_WINDOW = 1.0         # s, the time-mean profiles average t -+ MEAN_WINDOW / 2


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




def compare(scene: Scene, sph_h5: Path, vof_h5: Path, figdir: Path) -> CaseReport:
    """The comparison of the SPH and VOF results.h5 of `scene`, figures into figdir."""
    sph, vof = read_results(sph_h5), read_results(vof_h5)
    rep = CaseReport(scene.name, scene.name, f"{scene.name}.toml", scene.resolution.dx)
    y_swl = geometry.y_swl(scene)
    eta_series = _eta_metrics(rep, scene, sph, vof, y_swl)
    hyd = np.asarray(vof["wall/hydrostatic"])
    t_end = min(float(sph["wall/time"][-1]), float(vof["wall/time"][-1]))
    profiles = _profile_metrics(rep, sph, vof, t_end)
    rep.add("RMS hydrostatic (reference scale)", _rms(hyd[hyd > 0]) / 1e3, "kPa")
    forces, grid, smooth = _force_metrics(rep, sph, vof, t_end)
    if (Path(vof_h5).parent / "log.interFoam").is_file():
        rep.add("water volume change over the VOF run",
                100 * vof_volume_change(Path(vof_h5).parent), "%")
    hydro_force = 0.5 * scene.fluid.rho0 * scene.fluid.g * scene.geometry.ds ** 2
    rep.add("hydrostatic wall force rho g ds^2 / 2", hydro_force / 1e3, "kN/m")
    tag = scene.name
    rep.figures += [
        surface_figure(scene, sph_h5, vof_h5, figdir / f"{tag}_surface_20s.png", SNAPSHOT_TIME),
        profiles_figure(scene, profiles, hyd, np.asarray(vof["wall/z"]),
                        figdir / f"{tag}_wall_profiles.png", MEAN_WINDOW),
        force_figure(scene, *forces, grid, smooth, hydro_force, figdir / f"{tag}_wall_force.png",
                     MEAN_WINDOW),
        eta_figure(scene, eta_series, y_swl, figdir / f"{tag}_eta.png"),
    ]
    return rep


def _eta_metrics(rep: CaseReport, scene: Scene, sph, vof, y_swl: float) -> dict:
    """RMS differences of the free surface next to the wall (the SPH bin of the fluid column
    next to it) and mid-flume, at the snapshots both codes have [m]; the series by station."""
    xw, dx = geometry.x_wall(scene), scene.resolution.dx
    stations = {"wall": xw - dx, "mid-flume": scene.geometry.x0 + 0.5 * scene.geometry.L}
    eta_series = {}
    for label, x in stations.items():
        ts, es = eta_at(sph, x)
        tv, ev = eta_at(vof, x)
        common = np.array([t for t in ts if np.min(np.abs(tv - t)) < 0.05 and t > 0])
        es_c = np.interp(common, ts, es)
        ev_c = np.array([ev[np.argmin(np.abs(tv - t))] for t in common])
        eta_series[label] = (x, ts, es, tv, ev)
        rep.add(f"RMS eta SPH - VOF at x = {x:.2f} m ({label})", _rms(es_c - ev_c), "m")
        rep.add(f"RMS eta - y_swl at x = {x:.2f} m ({label}), SPH", _rms(es_c - y_swl), "m")
        rep.add(f"RMS eta - y_swl at x = {x:.2f} m ({label}), VOF", _rms(ev_c - y_swl), "m")
        rep.notes.append(f"eta at {label}: {np.isfinite(es_c - ev_c).sum()} snapshots "
                         f"({common.min():.0f}-{common.max():.0f} s) where both are wet")
    return eta_series


def _profile_metrics(rep: CaseReport, sph, vof, t_end: float) -> dict:
    """RMS differences of the wall-pressure profiles at the paper's times both runs reach
    [kPa], instant and MEAN_WINDOW means; the profiles by time."""
    times = [t for t in PAPER_TIMES if t <= t_end + 0.05]
    if len(times) < len(PAPER_TIMES):
        rep.notes.append(f"the runs overlap up to t = {t_end:.2f} s only: profiles at "
                         f"{', '.join(f'{t:g}' for t in times)} s")
    profiles = {}
    for t in times:
        for key, est in (("wall/pressure_shepard", "Shepard"), ("wall/pressure_alpha", "eq. 8")):
            _, ps = _profile(sph, t, key)
            _, pv = _profile(vof, t)
            rms, n = _rms_both_wet(ps, pv)
            rep.add(f"RMS p SPH ({est}) - VOF, t = {t:g} s", rms / 1e3, "kPa")
            _, psm = _profile(sph, t, key, MEAN_WINDOW)
            _, pvm = _profile(vof, t, window=MEAN_WINDOW)
            rms_m, n_m = _rms_both_wet(psm, pvm)
            rep.add(f"RMS p SPH ({est}) - VOF, mean over t = {t:g} -+ {MEAN_WINDOW / 2:g} s",
                    rms_m / 1e3, "kPa")
            if est == "Shepard":
                rep.notes.append(f"profile at {t:g} s: {n} probes wet in both codes "
                                 f"(instant), {n_m} (window)")
        profiles[t] = (_profile(sph, t), _profile(sph, t, window=MEAN_WINDOW),
                       _profile(vof, t), _profile(vof, t, window=MEAN_WINDOW))
    return profiles


def _force_metrics(rep: CaseReport, sph, vof, t_end: float):
    """Peak, time of the peak and late mean of the wall force over the common time span
    [kN/m, s]; the SPH force carries acoustic noise: also its 1 s means against VOF's."""
    t_s, f_s = np.asarray(sph["wall/time"]), np.asarray(sph["wall/force_shepard"])
    f_sa = np.asarray(sph["wall/force_alpha"])
    t_v, f_v = np.asarray(vof["wall/time"]), np.asarray(vof["wall/force_shepard"])
    for label, f, t in (("SPH Shepard", f_s, t_s), ("SPH eq. 8", f_sa, t_s), ("VOF", f_v, t_v)):
        keep = t <= t_end + 1e-9  # the common time span
        f, t = f[keep], t[keep]
        k = int(np.nanargmax(f))
        rep.add(f"peak wall force, {label}", float(f[k]) / 1e3, "kN/m")
        rep.add(f"time of the peak wall force, {label}", float(t[k]), "s")
        late = (t >= 5.0) & np.isfinite(f)
        rep.add(f"mean wall force 5-{t_end:.0f} s, {label}",
                float(f[late].mean()) / 1e3 if late.any() else float("nan"), "kN/m")
    grid = np.arange(0.5, t_end - 0.5 + 1e-9, 0.5)
    smooth = {lab: np.array([np.nanmean(f[np.abs(t - g) <= 0.5 * MEAN_WINDOW]) for g in grid])
              for lab, f, t in (("SPH", f_s, t_s), ("VOF", f_v, t_v))}
    rep.add("RMS wall force SPH (Shepard) - VOF, 1 s means",
            _rms(smooth["SPH"] - smooth["VOF"]) / 1e3, "kN/m")
    rep.add("peak of the 1 s mean wall force, SPH Shepard", float(np.nanmax(smooth["SPH"])) / 1e3,
            "kN/m")
    rep.add("peak of the 1 s mean wall force, VOF", float(np.nanmax(smooth["VOF"])) / 1e3,
            "kN/m")
    return ((t_s, f_s), (t_v, f_v)), grid, smooth
