"""Validation cases `goda_wall` (a non-breaking regular wave on the 1:20 slope: the seawall's
pressure against Goda (2000)) and `goda` (our Goda implementation against published check
values)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import waves
from seawall.reduce.reduction import reduce_run
from seawall.scene import Scene, derived, geometry, paddle_motion
from seawall.studies.harness import CaseReport, Metric, running_mean
from seawall.studies.metrics import data_rows
from seawall.studies.validation.common import (RAMP_FRACTION, Changes, case_scene, run,
                                               save_figure, tname)

GODA_SMOOTH = 0.2  # s: running mean that removes the acoustic noise (2 depth / c0 ~ 0.13 s)
GODA_WET_THRESHOLD = 0.05  # kernel sum of a wet probe (reducer default 0.2; see goda_wall)


def goda_window(scene: Scene) -> tuple[float, float, float, float]:
    """(t_from, t_to [s], incident height at the wall [m], at the paddle [m]).

    The steady part of the wave train (after the ramp reaches 95 %) arrives at the wall at the
    group velocity (mean of paddle and wall depth); waves reflected by the wall and then by the
    paddle (a reflecting piston) return one round trip later.  The incident height follows
    from the paddle law (Biesel at the paddle depth) shoaled linearly to the wall depth,
    H_wall = H_paddle sqrt(c_g,paddle / c_g,wall)."""
    g, p = scene.geometry, scene.paddle
    A, omega = paddle_motion(scene)
    T = 2.0 * math.pi / omega
    h_pad = float(geometry.still_water_depth(scene, g.x0))
    h_wall = g.ds
    cg_pad, cg_wall = (waves.group_velocity(T, h, scene.fluid.g) for h in (h_pad, h_wall))
    H_pad = 2.0 * A * waves.piston_height_to_stroke(waves.wavenumber(T, h_pad, scene.fluid.g),
                                                    h_pad)
    travel = g.L / (0.5 * (cg_pad + cg_wall))
    ramp = p.t_start + math.log(1.0 / (1.0 - RAMP_FRACTION)) / -p.lam
    return (ramp + travel, min(scene.time.t_end, ramp + 3.0 * travel),
            H_pad * math.sqrt(cg_pad / cg_wall), H_pad)


def _at_still_water(z: np.ndarray, p: np.ndarray) -> np.ndarray:
    """p(t) at z = 0 [Pa], linear between the wet probes just below and above still water;
    NaN in frames where either is dry (the surface below z = 0: no wave pressure there)."""
    k = int(np.searchsorted(z, 0.0))
    lo, hi = p[:, k - 1], p[:, k]
    return lo + (hi - lo) * (0.0 - z[k - 1]) / (z[k] - z[k - 1])


def goda_wall(size: str, out_dir: Path, treatment: str = "lj+adami",
              scheme: str | None = None, ranks: int | None = None,
              changes: Changes = None) -> CaseReport:
    scene = case_scene("goda_wall", size, scheme=scheme, ranks=ranks,
                       changes=changes).replace(
        {"walls.treatment": treatment, "output.snapshot_interval": 0.0,
         "output.restart_interval": 0.0})
    d = derived(scene)
    run_dir, wall = run(scene, out_dir / tname("goda_wall", treatment))
    # the default wet threshold (0.2) drops the probes within ~dx of the surface: at these dx
    # that is most of the crest; a non-breaking wave has no spray, so a lower one is safe
    res = read_results(reduce_run(run_dir, wet_threshold=GODA_WET_THRESHOLD))
    t0, t1, H_wall, H_pad = goda_window(scene)
    A, omega = paddle_motion(scene)
    T, h = 2.0 * math.pi / omega, scene.geometry.ds
    rho, g = scene.fluid.rho0, scene.fluid.g
    # no mound: d = h; breaking depth 5 H seaward on the 1:20 slope
    ref = waves.goda(wave_height=H_wall, period=T, depth=h, d=h,
                     depth_breaking=h + scene.geometry.slope * 5.0 * H_wall, rho=rho, g=g)
    t = np.asarray(res["wall/time"])
    z = np.asarray(res["wall/z"]) - d["y_swl"]          # height above still water
    p = np.asarray(res["wall/pressure_shepard"])          # NaN where the probe is dry
    wave_p = p - rho * g * np.maximum(-z, 0.0)[None, :]   # minus the still-water pressure
    sel = (t >= t0) & (t <= t1)
    smooth = running_mean(t, wave_p, GODA_SMOOTH)
    p_swl_raw = float(np.nanmax(_at_still_water(z, wave_p)[sel]))
    p_swl = float(np.nanmax(running_mean(t, _at_still_water(z, wave_p), GODA_SMOOTH)[sel]))
    rep = CaseReport("goda_wall", "Seawall vs Goda (2000): non-breaking regular wave on the "
                     "1:20 slope", f"{scene.name}.toml", scene.resolution.dx,
                     geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    rep.metrics.append(Metric(f"max wave pressure at the still-water level / Goda p1, "
                              f"{GODA_SMOOTH:g} s running mean", p_swl / ref.p1, "-"))
    rep.metrics.append(Metric("the same, unfiltered", p_swl_raw / ref.p1, "-"))
    with warnings.catch_warnings():  # probes dry over the whole window stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        profile = np.nanmax(smooth[sel], axis=0)
    goda_z = waves.goda_profile(z, ref, h)
    wet = (z >= -h) & (z <= ref.eta_star) & np.isfinite(profile)
    rms = float(np.sqrt(np.mean((profile[wet] - goda_z[wet]) ** 2)))
    rep.metrics.append(Metric("RMS of (max wave pressure profile - Goda profile) / p1 over "
                              "the bed .. eta*", rms / ref.p1, "-"))
    rep.notes.append(
        f"conditions: walls {treatment}, Shepard on the face; wave T = {T:.3g} s, incident "
        f"H = {H_pad:.3f} m at the paddle (Biesel, stroke {2 * A:.3f} m), {H_wall:.3f} m at the "
        f"wall (linear shoaling), depth {h:g} m at the wall (no mound: d = h); Goda p1 = "
        f"{ref.p1 / 1000:.3f} kPa, eta* = {ref.eta_star:.3f} m, alpha1 = {ref.alpha1:.3f}; "
        f"window t = [{t0:.1f}, {t1:.1f}] s (incident + once-reflected waves); "
        f"measured {p_swl / 1000:.3f} kPa ({p_swl_raw / 1000:.3f} kPa unfiltered)")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(profile / 1000, z, ".-", label=f"SPH max over the window ({GODA_SMOOTH:g} s mean)")
    zz = np.linspace(-h, ref.eta_star, 100)
    ax.plot(waves.goda_profile(zz, ref, h) / 1000, zz, "k-", label="Goda (2000)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("wave pressure p - rho g max(-z, 0) [kPa]")
    ax.set_ylabel("z above still water [m]")
    ax.set_ylim(-h - 0.2, ref.eta_star + 0.5)
    ax.set_title(f"Seawall, regular wave H = {H_wall:.2f} m, T = {T:.3g} s, "
                 f"dx = {scene.resolution.dx:g} m",
                 fontsize=8)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    rep.figures.append(save_figure(fig, out_dir / "goda_wall_profile.png"))
    return rep


# ------------------------------------------------------------------------------------------
# Goda (2000): the implementation against published check values
# ------------------------------------------------------------------------------------------

def goda_reference() -> CaseReport:
    rep = CaseReport("goda", "Goda (2000) p1 and linear wavelengths vs published checks",
                     "(no run)")
    rows = data_rows("deltares_goda_p1_check.csv")
    worst = 0.0
    for HD, Hsi, T, beta, hs, d, cota, rho, expected in rows:
        p = waves.goda(wave_height=HD, period=T, depth=hs, d=d, depth_breaking=hs + 5 * Hsi / cota,
                       beta_deg=beta, rho=rho, g=9.81)
        worst = max(worst, abs(p.p1 / 1000 - expected))
    rep.metrics.append(Metric("max |p1 - p1_ref| over 4 Deltares cases", worst, "kPa",
                              "<= 0.1 kPa", worst <= 0.1))
    worst_l = max(abs(waves.wavelength(T, h, g) - L)
                  for T, h, g, L in data_rows("deltares_goda_wavelength_check.csv"))
    rep.metrics.append(Metric("max |L - L_table| over 5 Goda table entries", worst_l, "m",
                              "<= 0.01 m (2 decimals)", worst_l <= 0.01))
    return rep

