"""Validation case `absorption`: the reflection coefficient of the absorbing paddle.

A short wave group (flume_absorption.toml) runs down a flat flume, is reflected by the far
wall and comes back to the paddle.  Three gauges in front of the paddle record it; once the
group the paddle made has passed them, what travels towards the paddle is the wave coming
back and what travels away from it is the paddle's answer (Mansard & Funke's split,
seawall.reduce.reflection, over that window).  The paddle's reflection coefficient is the
ratio of the two: Kr = Hm0 leaving / Hm0 arriving.  The same run without absorption (a
fixed-law paddle reflects everything) measures what the flume itself takes off the waves
between the gauges and the paddle; Kr / Kr_without is the paddle's own coefficient.  Both
are set against the linear theory of the absorber (seawall.model.waves.
shallow_absorber_reflection) per frequency.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import waves
from seawall.reduce.reduction import reduce_run
from seawall.scene import Scene, geometry
from seawall.scene.paddle import absorb_band, settings
from seawall.studies.harness import CaseReport, Metric
from seawall.studies.validation.common import (Changes, case_scene, gauge_split,
                                               largest_offset, run, save_figure)

KR_TARGET = 0.1
"""The paddle's reflection coefficient with absorption on must stay below this."""
F_BAND = (0.5, 2.0)
"""The analysed band in units of the peak frequency (the group's energy: 97 % of m0 for
gamma 3.3)."""


def window(scene: Scene) -> tuple[float, float]:
    """(t_from, t_to) [s] at the gauges in which only the wave coming back from the far wall and
    the paddle's answer pass: from when the paddle's group (duration and ramp of the jonswap
    form) has passed the farthest gauge at the group velocity of the band's upper edge, to
    when the fastest (shallow-water) part of the paddle's answer could be back from the far
    wall at the nearest gauge."""
    g, p = scene.geometry, scene.paddle
    depth = float(geometry.still_water_depth(scene, g.x0))
    s = settings(p, scene.time.t_end)
    x = np.asarray(scene.output.gauges) - g.x0
    cg_slow = waves.group_velocity(s["Tp"] / F_BAND[1], depth, scene.fluid.g)
    c_fast = math.sqrt(scene.fluid.g * depth)
    t_from = p.t_start + s["duration"] + x.max() / cg_slow
    t_to = min(scene.time.t_end, p.t_start + (4.0 * g.L - x.min()) / c_fast)
    return t_from, t_to


def absorption(size: str, out_dir: Path, scheme: str | None = None,
               ranks: int | None = None, changes: Changes = None) -> CaseReport:
    base = case_scene("absorption", size, scheme=scheme, ranks=ranks,
                      changes=changes)
    rep = CaseReport("absorption", "Absorbing paddle: reflection coefficient of a wave group "
                     "coming back from the far wall", f"{base.name}.toml",
                     base.resolution.dx, geometry.particle_counts(base)["total"], 0.0)
    splits = {}
    for absorb in (True, False):
        scene = base.replace({"paddle.absorb": absorb})
        run_dir, wall = run(scene, out_dir / ("absorption" if absorb else "absorption_off"))
        rep.wall_time += wall
        if absorb:
            rep.run_dir = run_dir
        splits[absorb] = paddle_split(scene, read_results(reduce_run(run_dir)))
    on, off = splits[True], splits[False]
    depth = float(geometry.still_water_depth(base, base.geometry.x0))
    t0, t1 = window(base)
    rep.metrics += [
        Metric(f"Kr of the paddle with absorption: Hm0 leaving / Hm0 arriving, t = [{t0:.1f}, "
               f"{t1:.1f}] s", on["Kr"], "-", f"< {KR_TARGET:g}", on["Kr"] < KR_TARGET),
        Metric("the same without absorption (the flume's loss between gauges and paddle and "
               "back; 1 for a lossless flume)", off["Kr"], "-"),
        Metric("Kr of the paddle with absorption / without (its own coefficient)",
               on["Kr"] / off["Kr"], "-", f"< {KR_TARGET:g}", on["Kr"] / off["Kr"] < KR_TARGET),
        Metric("linear theory of the absorber, energy-weighted over the band",
               on["Kr_theory"], "-"),
        Metric("Hm0 arriving at the paddle (from the far wall), with / without absorption",
               on["Hm0_in"] / off["Hm0_in"], "-"),
        Metric("Hm0 arriving, with absorption", on["Hm0_in"], "m"),
        Metric("largest offset of the paddle from its table (the absorption's drift)",
               on["offset_max"], "m"),
    ]
    rep.notes.append(f"h = {depth:g} m, kh over the band {on['kh'][0]:.2f}-{on['kh'][1]:.2f} "
                     f"(peak {on['kh_peak']:.2f}); gauges at x = {list(base.output.gauges)} m; "
                     f"band {F_BAND[0]:g}-{F_BAND[1]:g} fp; absorb band "
                     f"{on['band']:g} m; excluded (singular) energy {100 * on['excluded']:.2g} %")
    rep.figures.append(_figure(base, splits, out_dir / "absorption.png"))
    return rep


def paddle_split(scene: Scene, res) -> dict:
    """The incident/reflected split of the gauges over :func:`window`, seen from the paddle:
    Hm0 arriving (towards the paddle) and leaving, Kr, per-frequency Kr and the theory's."""
    g = scene.geometry
    depth = float(geometry.still_water_depth(scene, g.x0))
    fp = 1.0 / settings(scene.paddle, scene.time.t_end)["Tp"]
    r = gauge_split(scene, res, window(scene), depth, F_BAND)
    # Reflection's "incident" travels towards +x: away from the paddle
    kh = np.array([waves.wavenumber(1.0 / f, depth, scene.fluid.g) * depth for f in r.f])
    theory = np.array([waves.shallow_absorber_reflection(k) for k in kh])
    weight = np.nan_to_num(r.S_reflected)
    return {"Kr": r.Hm0_incident / r.Hm0_reflected, "Hm0_in": r.Hm0_reflected,
            "Hm0_out": r.Hm0_incident, "f": r.f, "kh": (kh.min(), kh.max()),
            "kh_peak": waves.wavenumber(1.0 / fp, depth, scene.fluid.g) * depth,
            "Kr_f": np.sqrt(r.S_incident / r.S_reflected), "theory_f": theory,
            "Kr_theory": float(np.sqrt(np.sum(weight * theory ** 2) / np.sum(weight))),
            "excluded": r.excluded_energy, "t": np.asarray(res["gauges/time"]),
            "eta": np.asarray(res["gauges/eta"])[:, 0],
            "offset_max": largest_offset(res),
            "band": absorb_band(scene)}


def _figure(scene: Scene, splits: dict, path: Path) -> Path:
    import matplotlib.pyplot as plt

    t0, t1 = window(scene)
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(7, 6))
    for absorb, style in ((False, "0.6"), (True, "C0")):
        s = splits[absorb]
        label = "absorption on" if absorb else "off"
        ax.plot(s["t"], s["eta"], color=style, lw=0.8, label=label)
        bx.plot(s["f"], s["Kr_f"], "o-" if absorb else "s--", color=style, ms=3,
                label=f"{label}: Kr = {s['Kr']:.3f}")
    on = splits[True]
    bx.plot(on["f"], on["theory_f"], "k:", label="linear theory of the absorber")
    ax.axvspan(t0, t1, color="0.92", label="analysed window")
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"eta at x = {scene.output.gauges[0]:g} m [m]")
    ax.legend(fontsize=7, loc="upper left")
    bx.axhline(KR_TARGET, color="r", lw=0.8, ls="--", label=f"target {KR_TARGET:g}")
    bx.set_xlabel("f [Hz]")
    bx.set_ylabel("Kr of the paddle [-]")
    bx.set_yscale("log")
    bx.legend(fontsize=7)
    ax.set_title(f"flume_absorption, dx = {scene.resolution.dx:g} m, scheme "
                 f"{scene.scheme.name}", fontsize=8)
    return save_figure(fig, path)
