"""Validation cases `sea_state`: the JONSWAP sea state at the seawall's toe against its target,
and `calibration`: the same sea state in a flume without the seawall.

seawall_jonswap.toml sends an irregular sea state (Hs, Tp at the paddle) up the paper's 1:20
foreshore to the seawall, the paddle absorbing what the wall reflects.  Three gauges before
the wall split the record into incident and reflected waves (Mansard & Funke,
seawall.reduce.reflection).  The target at the toe is the sea state the paddle was told to
make (the realisation of the table's target elevation, over a window of the same length
shifted by the peak's group travel time) shoaled to the gauges by linear theory
(energy-weighted over the components).  Hm0 and the peak period of the incident waves must
be within 5 % of it.  The peak period of a record of a few peak periods is that of the
JONSWAP spectrum (the scene's gamma) fitted to it by least squares: the FFT's bins are 14 %
apart at the peak here, and a single record's periodogram scatters bin by bin (chi-square
with 2 degrees of freedom), so that its largest bin, or Read's Fp5, move by 5-10 % between
two windows of the same waves.  The same fit is made to the target's realisation; the
nominal Tp is shown next to it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import spectra, waves
from seawall.reduce.reduction import reduce_run
from seawall.scene import Scene, geometry
from seawall.scene.paddle import scene_series, settings
from seawall.studies.harness import CaseReport, Metric
from seawall.studies.validation.common import (Changes, case_scene, gauge_split,
                                               largest_offset, run, save_figure)

F_BAND = (0.5, 3.0)
"""The analysed band in units of the peak frequency: the band the components fill."""
TARGET = 0.05
"""Hm0 and the peak period within this of the target."""
KR_ZONE = 0.1
"""The damping zone's reflection coefficient below this (as the absorbing paddle's)."""


def fit_tp(f, s, gamma: float, tp_guess: float) -> float:
    """Tp [s] of the JONSWAP spectrum of peak enhancement gamma [-] fitted to the spectrum s
    [m^2/Hz] on the frequencies f [Hz] by least squares (its Hs free), searched over
    [0.6, 1.6] tp_guess [s] in steps of 0.1 %."""
    f, s = np.asarray(f, float), np.nan_to_num(np.asarray(s, float))
    best, tp_best = math.inf, math.nan
    for tp in tp_guess * np.exp(np.arange(math.log(0.6), math.log(1.6), 1e-3)):
        model = spectra.jonswap(f, 1.0, tp, gamma)
        c = float(np.dot(s, model) / np.dot(model, model))
        err = float(np.sum((s - c * model) ** 2))
        if err < best:
            best, tp_best = err, float(tp)
    return tp_best


def periodogram(t, eta, t_from: float, t_to: float):
    """(f [Hz], one-sided variance density [m^2/Hz]) of eta [m] over [t_from, t_to] (the same
    normalisation as seawall.reduce.reflection)."""
    sel = (t >= t_from) & (t <= t_to)
    e = np.asarray(eta, float)[sel]
    n, dt = e.size, float(np.mean(np.diff(np.asarray(t, float)[sel])))
    c = np.fft.rfft(e - e.mean())
    f = np.fft.rfftfreq(n, dt)
    return f, np.abs(c) ** 2 * 2.0 / (n * n * (f[1] - f[0]))


def windows(scene: Scene) -> dict:
    """The analysed window at the toe gauges: from the end of the ramp-up plus the travel of
    the band's slowest components (3 fp) to the start of the ramp-down plus the travel of the
    peak; the same window at the paddle, earlier by the peak's travel time; the depths."""
    g, p = scene.geometry, scene.paddle
    s = settings(p, scene.time.t_end)
    grav = scene.fluid.g
    h_pad = float(geometry.still_water_depth(scene, g.x0))
    x = np.asarray(scene.output.gauges)
    h_toe = float(np.mean(geometry.still_water_depth(scene, x)))
    dist = float(np.mean(x)) - g.x0
    cg_mean = lambda T: 0.5 * (waves.group_velocity(T, h_pad, grav)  # noqa: E731
                               + waves.group_velocity(T, h_toe, grav))
    tau = dist / cg_mean(s["Tp"])
    t_from = p.t_start + s["ramp"] + (x.max() - g.x0) / cg_mean(s["Tp"] / F_BAND[1])
    t_to = min(scene.time.t_end, p.t_start + s["duration"] - s["ramp"] + tau)
    return {"toe": (t_from, t_to), "paddle": (t_from - tau - p.t_start, t_to - tau - p.t_start),
            "tau": tau, "h_paddle": h_pad, "h_toe": h_toe}


def shoaling(scene: Scene, h_from: float, h_to: float) -> float:
    """Linear shoaling of the sea state's Hm0 from depth h_from to h_to [m]: sqrt of the
    energy-weighted cg(h_from) / cg(h_to) over its components."""
    s = settings(scene.paddle, scene.time.t_end)
    f, a = spectra.components(s["Hs"], s["Tp"], s["gamma"], s["n_components"])
    grav = scene.fluid.g
    ratio = np.array([waves.group_velocity(1 / fi, h_from, grav)
                      / waves.group_velocity(1 / fi, h_to, grav) for fi in f])
    return float(math.sqrt(np.sum(a ** 2 * ratio) / np.sum(a ** 2)))


def sea_state(size: str, out_dir: Path, scheme: str | None = None,
              ranks: int | None = None, changes: Changes = None) -> CaseReport:
    def note(scene: Scene, s: dict) -> str:
        return (f"Hs = {s['Hs']:g} m, Tp = {s['Tp']:g} s, gamma {s['gamma']:g}, "
                f"{s['duration']:g} s with {s['ramp']:g} s tapers, seed {s['seed']}; "
                f"gauges at x = {list(scene.output.gauges)} m; absorption "
                f"{'on' if scene.paddle.absorb else 'off'}; scheme {scene.scheme.name}")

    return _sea_state_case("sea_state", "JONSWAP sea state: Hm0 and peak "
                           "period of the incident waves at the seawall's toe vs the target",
                           note, size, out_dir, scheme, ranks, changes)


def calibration(size: str, out_dir: Path, scheme: str | None = None,
                ranks: int | None = None, changes: Changes = None) -> CaseReport:
    """The sea state of `sea_state` in its calibration flume (jonswap_calibration.toml: flat
    at the paddle's depth, no seawall, a damping zone at the far end), analysed the same way:
    what the paddle and the flume make of the target before the slope and the wall."""
    def note(scene: Scene, s: dict) -> str:
        return (f"Hs = {s['Hs']:g} m, Tp = {s['Tp']:g} s, seed {s['seed']}, "
                f"{s['duration']:g} s; flat {scene.geometry.ds:g} m; gauges at x = "
                f"{list(scene.output.gauges)} m; damping zone {scene.damping.length:g} m "
                f"at {scene.damping.rate:g} 1/s; scheme {scene.scheme.name}")

    return _sea_state_case("calibration", "JONSWAP sea state without "
                           "the seawall: Hm0 and peak period of the waves at the gauges vs the "
                           "target, the damping zone's reflection", note, size, out_dir, scheme,
                           ranks, changes, where="at the gauges (no seawall)",
                           reflector="the damping zone's reflection", kr_target=KR_ZONE)


def _sea_state_case(name: str, title: str, note, size: str, out_dir: Path,
                    scheme: str | None, ranks: int | None, changes: Changes,
                    **where) -> CaseReport:
    """Run the case's scene at the size with its sea state as long as the run, and report
    :func:`toe_metrics` (`where`: its place and reflector keywords) and note(scene,
    settings)."""
    scene = case_scene(name, size, scheme=scheme, ranks=ranks, changes=changes)
    # the sea state as long as the run: its Hm0 and Tp need many more waves than the scene's
    # 60 s show (a 30 s window of it holds 4 std = 0.49 m of its Hs = 0.8 m)
    scene = scene.replace({"paddle.duration": scene.time.t_end})
    run_dir, wall = run(scene, out_dir / name)
    res = read_results(reduce_run(run_dir))
    rep = CaseReport(name, title, f"{scene.name}.toml", scene.resolution.dx,
                     geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    rep.metrics += toe_metrics(scene, res, out_dir / f"{name}.png", **where)
    rep.figures.append(out_dir / f"{name}.png")
    rep.notes.append(note(scene, settings(scene.paddle, scene.time.t_end)))
    return rep


def toe_metrics(scene: Scene, res, figure: Path, where: str = "at the toe",
                reflector: str = "the seawall's reflection",
                kr_target: float | None = None) -> list[Metric]:
    """The incident sea state at the gauges against the target; `where` and `reflector` name
    the place and what the split's Kr measures in the metric names; kr_target: Kr below it."""
    w = windows(scene)
    s = settings(scene.paddle, scene.time.t_end)
    fp = 1.0 / s["Tp"]
    (t0, t1), (p0, p1) = w["toe"], w["paddle"]
    r = gauge_split(scene, res, (t0, t1), w["h_toe"], F_BAND)
    series = scene_series(scene)
    f_t, s_t = periodogram(series.t, series.eta, p0, p1)
    band = (f_t >= F_BAND[0] * fp) & (f_t <= F_BAND[1] * fp)
    ks = shoaling(scene, w["h_paddle"], w["h_toe"])
    hm0_target = 4.0 * math.sqrt(np.sum(s_t[band]) * (f_t[1] - f_t[0])) * ks
    tp_target = fit_tp(f_t[band], s_t[band], s["gamma"], s["Tp"])
    tp = fit_tp(r.f, r.S_incident, s["gamma"], s["Tp"])
    e_h, e_t = r.Hm0_incident / hm0_target - 1.0, tp / tp_target - 1.0
    out = [
        Metric(f"Hm0 incident {where} / target - 1, t = [{t0:.1f}, {t1:.1f}] s", 100 * e_h,
               "%", f"within {100 * TARGET:g} %", abs(e_h) <= TARGET),
        Metric(f"Hm0 incident {where}", r.Hm0_incident, "m"),
        Metric(f"target: the paddle's realisation over [{p0:.1f}, {p1:.1f}] s x linear "
               f"shoaling {ks:.4f} ({w['h_paddle']:g} m -> {w['h_toe']:.3g} m)", hm0_target,
               "m", f"(nominal Hs {s['Hs']:g} m)"),
        Metric(f"peak period (JONSWAP fit) incident {where} / target's - 1", 100 * e_t, "%",
               f"within {100 * TARGET:g} %", abs(e_t) <= TARGET),
        Metric("peak period incident (JONSWAP fit)", tp, "s", f"(target's {tp_target:.3g} s, "
               f"nominal {s['Tp']:g} s)"),
        Metric("peak period incident, FFT bin", r.Tp, "s",
               f"(bins {1 / (t1 - t0):.3g} Hz apart)"),
        Metric("Tm-1,0 incident", r.Tm10_incident, "s"),
        Metric(f"Kr {where} ({reflector})", r.Kr, "-",
               f"< {kr_target:g}" if kr_target is not None else "",
               r.Kr < kr_target if kr_target is not None else None),
        Metric("largest offset of the paddle from its table (absorption)",
               largest_offset(res), "m"),
    ]
    _figure(scene, r, (f_t[band], s_t[band] * ks ** 2), figure, where)
    return out


def _figure(scene: Scene, r, target, path: Path, where: str) -> Path:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(target[0], target[1], "k-", lw=1, label="target (realisation, shoaled)")
    ax.plot(r.f, r.S_incident, "C0o-", ms=3, label=f"incident, Hm0 = {r.Hm0_incident:.3f} m")
    ax.plot(r.f, r.S_reflected, "C1s--", ms=3, label=f"reflected, Kr = {r.Kr:.2f}")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("S [m^2/Hz]")
    ax.legend(fontsize=7)
    ax.set_title(f"{scene.name} {where}, dx = {scene.resolution.dx:g} m, scheme "
                 f"{scene.scheme.name}", fontsize=8)
    return save_figure(fig, path)
