"""Validation cases `front` and `p1`: the dam break's surge front against Martin & Moyce
(1952), its wall pressure P1 against Buchner (2002) for every estimator, and the wall pressures
at De Courcy et al.'s (2024) four sensor heights against their converged 2D delta-SPH."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.scene import Scene, geometry
from seawall.studies.harness import CaseReport, Metric, run_case
from seawall.studies.metrics import (DECOURCY_WINDOW, P1_HEIGHT, P1_PLATEAU, P1_RISE_LEVEL,
                                      P1_SCATTER_WINDOW, P1_TARGETS, P1Errors, buchner_reference,
                                      decourcy_reference, front_metric, p1_errors, p1_index,
                                      plot_front, sensor_errors)
from seawall.studies.validation.common import (Changes, TREATMENTS, case_scene, estimates,
                                               estimator_label, front_position, run,
                                               save_figure, tname, tprefix)


def dambreak_front(size: str, out_dir: Path, scheme: str | None = None,
                   ranks: int | None = None, changes: Changes = None) -> CaseReport:
    scene = case_scene("front", size, scheme=scheme, ranks=ranks,
                       changes=changes)
    dx = scene.resolution.dx
    run_dir, wall = run(scene, out_dir / "front")
    a, g = scene.geometry.fill_length, scene.fluid.g
    t, x = front_position(run_dir, scene)
    T, Z = t * math.sqrt(2 * g / a), x / a
    rep = CaseReport("front", "Dam-break surge front vs Martin & Moyce (1952)",
                     f"{scene.name}.toml", dx, geometry.particle_counts(scene)["total"],
                     wall, run_dir=run_dir)
    rep.metrics.append(front_metric(T, Z))
    rep.add("a / dx", a / dx, "-")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4))
    plot_front(ax, T, Z, f"SPH, a/dx = {a / dx:g}")
    rep.figures.append(save_figure(fig, out_dir / "front_martin_moyce.png"))
    return rep


def dambreak_p1(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS,
                scheme: str | None = None, ranks: int | None = None,
                changes: Changes = None) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("p1", size, wide_band=True, scheme=scheme,
                           ranks=ranks, changes=changes).replace({"walls.treatment": treatment})
        rep = p1_case(rep, scene, out_dir, treatment)
    return rep


def p1_metrics(rep: CaseReport, ts: np.ndarray, p: np.ndarray, what: str,
               prefix: str = "") -> P1Errors:
    """Add the P1 rise and plateau metrics of the series p / rho g H [-] at ts = t sqrt(g/H)
    [-] to `rep`, named for the estimator `what` (e.g. "p on the wall face") after `prefix`;
    returns the errors."""
    e = p1_errors(ts, p)
    rise, plateau, scatter = (P1_TARGETS[k] for k in ("rise", "plateau", "scatter"))
    rep.add(f"{prefix}first rise time error, {what}", 100 * e.rise_error, "%",
            f"within {100 * rise:g} %", e.rise_error <= rise)
    rep.add(f"{prefix}plateau mean error (p/rho g H = {e.plateau:.3f}), {what}",
            100 * e.plateau_error, "%", f"within {100 * plateau:g} %", e.plateau_error <= plateau)
    rep.add(f"{prefix}plateau scatter, {what}", e.scatter, "rho g H", f"<= {scatter:g}",
            e.scatter <= scatter)
    return e


def p1_experiment_note() -> str:
    _, rise_exp, plateau_exp = buchner_reference()
    lo, hi = P1_PLATEAU
    return (f"experiment: first rise above p/(rho g H) = {P1_RISE_LEVEL:g} at t sqrt(g/H) = "
            f"{rise_exp:.3f}; plateau mean ({lo:g} <= t sqrt(g/H) <= {hi:g}) = {plateau_exp:.3f};"
            f" the scatter is the rms of p minus its {P1_SCATTER_WINDOW:g} t sqrt(g/H) running "
            f"mean over the plateau")


def p1_case(rep: CaseReport | None, scene: Scene, out_dir: Path, treatment: str) -> CaseReport:
    """Run the P1 dam break for one wall treatment and add its metrics (every estimator) and
    figure to `rep` (a new report if None)."""
    dx = scene.resolution.dx
    tp = tprefix(treatment)
    run_dir = out_dir / tname("p1", treatment)
    outcome = run_case(scene, run_dir)
    H, g, rho = scene.geometry.ds, scene.fluid.g, scene.fluid.rho0
    if rep is None:
        rep = CaseReport("p1", "Dam break, wall pressure P1 vs Buchner (2002)",
                         f"{scene.name}.toml", dx, geometry.particle_counts(scene)["total"],
                         outcome.wall_time, run_dir=run_dir)
        rep.notes.append(p1_experiment_note())
    if outcome.status != "ok":  # the guard stopped it (or LAMMPS failed): say so, no metrics
        t_nd = outcome.t_reached * math.sqrt(g / H)
        rep.notes.append(f"{treatment}: stopped ({outcome.status}) at t sqrt(g/H) = {t_nd:.3g}: "
                         f"{outcome.detail}")
        rep.metrics.append(Metric(f"{tp}simulated time reached", t_nd, "t sqrt(g/H)",
                                  f"= {scene.time.t_end * math.sqrt(g / H):.3g}", False))
        return rep
    t_front, x_front = front_position(run_dir, scene)
    t_hit = np.interp(scene.geometry.L - 1.5 * dx, x_front, t_front) * math.sqrt(g / H)
    rep.notes.append(f"{treatment}: SPH front reaches the wall at t sqrt(g/H) = {t_hit:.3f}")
    i1 = p1_index(geometry.probe_heights(scene), H)
    ref = decourcy_reference()
    series, sensors = {}, {}
    for label, (t, z, pressure) in estimates(run_dir, scene).items():
        ts = t * math.sqrt(g / H)
        p = pressure / (rho * g * H)
        series[label] = (ts, p[:, i1])
        p1_metrics(rep, ts, p[:, i1], estimator_label(label), tp)
        if label == SENSOR_ESTIMATOR:
            sensors = {r: (ts, p[:, j]) for j, y in enumerate(z) for r in ref
                       if abs(r - y) < 1e-6}
    sensor_metrics(rep, sensors, ref, tp)
    rep.figures.append(_plot_p1(out_dir / tname("p1_buchner", treatment, ".png"), series,
                                treatment, H))
    if sensors:
        rep.figures.append(_plot_sensors(out_dir / tname("p1_decourcy", treatment, ".png"),
                                         sensors, ref, treatment))
    return rep


SENSOR_ESTIMATOR = "shepard_0h"
"""The estimator compared with De Courcy et al.: the reducer's Shepard sum on the face."""


def sensor_metrics(rep: CaseReport, sensors: dict, ref: dict, prefix: str = "") -> None:
    """Add, for every probe at one of De Courcy et al.'s heights (`sensors`: y [m] -> (t
    sqrt(g/H), p / rho g H); `ref`: decourcy_reference()), the first rise and the plateau
    against theirs (P1's targets) and the rms difference of the running means over
    DECOURCY_WINDOW (reported)."""
    lo, hi = DECOURCY_WINDOW
    for y, (ts, p) in sorted(sensors.items()):
        e = sensor_errors(ts, p, y, ref)
        what = f"{prefix}y = {1000 * y:g} mm vs De Courcy et al. (2024)"
        rep.add(f"{what}: first rise error (at {e.rise:.3f}, theirs {e.rise_ref:.3f})",
                100 * e.rise_error, "%", f"within {100 * P1_TARGETS['rise']:g} %",
                abs(e.rise_error) <= P1_TARGETS["rise"])
        rep.add(f"{what}: plateau error (p/rho g H = {e.plateau:.3f}, theirs "
                f"{e.plateau_ref:.3f})", 100 * e.plateau_error, "%",
                f"within {100 * P1_TARGETS['plateau']:g} %",
                abs(e.plateau_error) <= P1_TARGETS["plateau"])
        rep.add(f"{what}: rms of the running means' difference over t sqrt(g/H) {lo:g}-{hi:g}",
                e.rms, "rho g H")


def _plot_p1(path: Path, series: dict, treatment: str, H: float) -> Path:
    import matplotlib.pyplot as plt

    ref, _, _ = buchner_reference()
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(ref[:, 0], ref[:, 1], "k.", ms=4,
            label=f"Buchner (2002), P1 (y = {P1_HEIGHT:g} H = {P1_HEIGHT * H:.3g} m)")
    for label, (ts, p) in series.items():
        ax.plot(ts, p, lw=0.8, label=estimator_label(label))
    ax.set_xlim(1.5, 7.5)
    ax.set_ylim(-0.5, 2.0)
    ax.set_xlabel("t sqrt(g/H) [-]")
    ax.set_ylabel("p / (rho g H) [-]")
    ax.set_title(f"walls {treatment}")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)


def _plot_sensors(path: Path, sensors: dict, ref: dict, treatment: str) -> Path:
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(len(sensors), 1, figsize=(7, 2.2 * len(sensors)), sharex=True)
    axs = np.atleast_1d(axs)
    for ax, (y, (ts, p)) in zip(axs, sorted(sensors.items(), reverse=True)):
        ax.plot(*ref[y].T, "k-", lw=1.2, label="De Courcy et al. (2024), delta-SPH H/dx 400")
        ax.plot(ts, p, lw=0.8, label=estimator_label(SENSOR_ESTIMATOR))
        ax.set_ylabel(f"y = {1000 * y:g} mm\np / (rho g H)", fontsize=8)
        ax.set_xlim(2.0, 7.0)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=7)
    axs[0].set_title(f"walls {treatment}")
    axs[-1].set_xlabel("t sqrt(g/H) [-]")
    return save_figure(fig, path)
