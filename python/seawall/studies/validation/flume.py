"""Validation case `flume`: the piston wavemaker's wave height at 1, 2 and 3 wavelengths
against the Biesel target, and why the waves shrink along the flume."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import physics, waves
from seawall.reduce.gauges import wave_heights
from seawall.reduce.reduction import reduce_run
from seawall.scene import Scene, derived, geometry, paddle_motion
from seawall.studies.harness import CaseReport, Metric
from seawall.studies.validation.common import (Changes, RAMP_FRACTION, TREATMENTS, case_scene, run,
                                               save_figure, tname, tprefix)

def gauge_windows(scene: Scene) -> list[tuple[float, float]]:
    """(t_from, t_to) [s] of the steady incident waves at each gauge: from the moment the part
    of the wave train made after the paddle's ramp (1 - exp(lambda t) >= 95 %) arrives at the
    group velocity, to one period before the train reflected by the far wall does."""
    p, g = scene.paddle, scene.geometry
    depth = float(geometry.still_water_depth(scene, g.x0))
    cg = waves.group_velocity(p.period, depth, scene.fluid.g)
    ramp = p.t_start + math.log(1.0 / (1.0 - RAMP_FRACTION)) / -p.lam
    return [(ramp + (x - g.x0) / cg,
             min(scene.time.t_end, (2.0 * g.L - (x - g.x0)) / cg - p.period))
            for x in scene.output.gauges]


def flume(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS,
          scheme: str | None = None, ranks: int | None = None,
          changes: Changes = None) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("flume", size, scheme=scheme, ranks=ranks,
                           changes=changes).replace({"walls.treatment": treatment})
        rep = flume_case(rep, scene, out_dir, treatment)
    return rep


def flume_case(rep: CaseReport | None, scene: Scene, out_dir: Path, treatment: str) -> CaseReport:
    """Run the flume for one wall treatment and add its metrics and figure to `rep` (a new
    report if None)."""
    p, g = scene.paddle, scene.geometry
    tp = tprefix(treatment)
    run_dir, wall = run(scene, out_dir / tname("flume", treatment))
    res = read_results(reduce_run(run_dir))
    t, eta = np.asarray(res["gauges/time"]), np.asarray(res["gauges/eta"])
    depth = float(geometry.still_water_depth(scene, g.x0))
    L = waves.wavelength(p.period, depth, scene.fluid.g)
    if rep is None:
        rep = CaseReport("flume", "Piston wavemaker flume: wave height at 1-3 wavelengths vs the "
                         "Biesel target", f"{scene.name}.toml", scene.resolution.dx,
                         geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    else:
        rep.wall_time = (rep.wall_time or 0.0) + wall
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(scene.output.gauges), 1, figsize=(7, 6), sharex=True)
    measured = []  # (x [m], mean H [m]) of the gauges that saw waves
    for k, (x, (t0, t1)) in enumerate(zip(scene.output.gauges, gauge_windows(scene))):
        n_l = (x - g.x0) / L
        heights = wave_heights(t, eta[:, k], t0, t1) if t1 > t0 else np.zeros(0)
        waves_in = len(heights)
        mean_h = float(np.mean(heights)) if waves_in else float("nan")
        if waves_in:
            measured.append((x, mean_h))
        err = mean_h / p.wave_height - 1.0
        target = "within 5 %" if n_l > 1.5 else ""
        rep.metrics.append(Metric(f"{tp}H at {n_l:.2f} L (x = {x:g} m) / H_target - 1, mean of "
                                  f"{waves_in} waves in t = [{t0:.1f}, {t1:.1f}] s",
                                  100 * err, "%", target,
                                  abs(err) <= 0.05 if target and waves_in else None))
        ax = axes[k]
        ax.plot(t, eta[:, k], lw=0.8, label=f"SPH, x = {x:g} m ({n_l:.0f} L)")
        ax.axvspan(t0, t1, color="0.9", label="window (incident waves)")
        for s in (+1, -1):
            ax.axhline(s * p.wave_height / 2, color="k", ls=":", lw=0.8)
        ax.set_ylabel("eta [m]")
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"Wave gauges, walls {treatment}, target H = {p.wave_height:g} m (dotted: +-H/2), "
                      f"T = {p.period:g} s, h = {depth:g} m, dx = {scene.resolution.dx:.3g} m",
                      fontsize=8)
    rep.figures.append(save_figure(fig, out_dir / tname("flume_gauges", treatment, ".png")))
    rep.metrics += flume_decay(scene, measured, depth, L, tp)
    if treatment == TREATMENTS[0]:
        rep.metrics.append(Metric("h / dx", depth / scene.resolution.dx, "-"))
        rep.metrics.append(Metric("H / dx", p.wave_height / scene.resolution.dx, "-"))
    rep.notes.append(f"{treatment}: H/L = {p.wave_height / L:.4f}, kh = {2 * math.pi / L * depth:.3f}, "
                     f"paddle stroke S = {2 * paddle_motion(scene)[0]:.4f} m (Biesel), "
                     f"alpha = {scene.fluid.alpha:g}, {geometry.particle_counts(scene)['total']} "
                     f"particles, run in {run_dir} ({wall:.0f} s)")
    return rep


def flume_decay(scene: Scene, measured: list, depth: float, L: float, tp: str) -> list[Metric]:
    """Why the waves shrink along the flume: the amplitude decay fitted over the gauges, as the
    viscosity that would cause it (Lamb's bulk decay), next to the viscosity Monaghan's
    artificial viscosity amounts to at this resolution and the one the 5 % target allows."""
    if len(measured) < 2:
        return []
    d = derived(scene)
    p, grav = scene.paddle, scene.fluid.g
    x, height = np.array(measured).T
    slope = float(np.polyfit(x, np.log(height), 1)[0])  # d ln H / dx [1/m]
    nu_av = physics.artificial_viscosity_nu(scene.fluid.alpha, d["c0"], d["cutoff"])
    # the decay length is inversely proportional to nu: nu l is that of nu = 1 m^2/s (alpha = 0
    # is allowed: no artificial viscosity, no decay of its own)
    nu_l = waves.viscous_decay_length(1.0, p.period, depth, grav)
    out = [Metric(f"{tp}measured height ratio per wavelength, exp(L d ln H / dx) fitted over "
                  f"{len(x)} gauges", math.exp(slope * L), "-", "(>= 0.983 for the target)")]
    if slope < 0:
        out.append(Metric(f"{tp}equivalent viscosity of that decay (Lamb: H ~ exp(-2 nu k^2 x / "
                          "c_g))", nu_l * -slope, "m^2/s"))
    out.append(Metric(f"{tp}artificial viscosity as a shear viscosity, alpha c0 h_support / 8",
                      nu_av, "m^2/s"))
    out.append(Metric(f"{tp}its bulk decay alone: height ratio per wavelength",
                      math.exp(-L * nu_av / nu_l), "-"))
    x3 = 3.0 * L
    out.append(Metric(f"{tp}viscosity that loses 5 % over 3 L (the target at 3 L)",
                      nu_l * -math.log(0.95) / x3, "m^2/s"))
    return out

