"""Validation case `overtopping`: the mean overtopping discharge of a vertical wall against
EurOtop (2018), for a non-impulsive and an impulsive sea state.

Two laboratory-scale flumes (overtopping_nonimpulsive.toml: a flat bed, eq. 7.1;
overtopping_impulsive.toml: a 1:20 foreshore, eq. 7.7) take a JONSWAP sea state from an
absorbing paddle.  Over the window of the steady sea state at the wall
(seawall.studies.validation.sea_state.windows), the three gauges before the wall give the
incident Hm0 and Tm-1,0 (Mansard & Funke), EurOtop gives the mean discharge and its 90 %
band for them (seawall.model.eurotop), and the particles that came over the crest in that
window give the measured one (seawall.reduce.overtopping: q = N dx^2 / window).  The
target: the measured q inside the 90 % band.  The count's own sampling error (Poisson,
1/sqrt(N)) is reported next to it.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import eurotop
from seawall.reduce.overtopping import Overtopping
from seawall.reduce.reduction import reduce_run
from seawall.scene import Scene, derived, geometry
from seawall.studies.harness import CaseReport, Metric
from seawall.studies.validation.common import (SCENE_OF, Changes, case_scene, gauge_split, run,
                                               save_figure)
from seawall.studies.validation.sea_state import F_BAND, windows

FLUMES = tuple((label, SCENE_OF[f"overtopping_{label}"], foreshore)
               for label, foreshore in (("non-impulsive", False), ("impulsive", True)))
"""(label, scene, foreshore: EurOtop's foreshore formulas 7.5/7.7/7.8, else eq. 7.1)."""


def overtopping(size: str, out_dir: Path, scheme: str | None = None,
                ranks: int | None = None, changes: Changes = None) -> CaseReport:
    rep = None
    for label, name, foreshore in FLUMES:
        scene = case_scene(f"overtopping_{label}", size, scheme=scheme, ranks=ranks,
                           changes=changes)
        run_dir, wall = run(scene, out_dir / name)
        res = read_results(reduce_run(run_dir))
        if rep is None:
            rep = CaseReport("overtopping", "Mean overtopping of a vertical wall vs EurOtop "
                             "(2018), non-impulsive and impulsive", f"{name}.toml",
                             scene.resolution.dx, geometry.particle_counts(scene)["total"],
                             0.0, run_dir=run_dir)
        rep.wall_time += wall
        metrics, note, series = flume_metrics(scene, res, label, foreshore)
        rep.metrics += metrics
        rep.notes.append(note)
        rep.figures.append(_figure(scene, series, label, out_dir / f"{name}.png"))
    return rep


def flume_metrics(scene: Scene, res, label: str, foreshore: bool):
    """(metrics, note, what the figure plots) of one flume's reduced results."""
    d, w = derived(scene), windows(scene)
    t0, t1 = w["toe"]
    r = gauge_split(scene, res, (t0, t1), w["h_toe"], F_BAND)
    h_s, Rc = scene.geometry.ds, d["y_crest"] - d["y_swl"]
    q = eurotop.q_vertical_wall(r.Hm0_incident, Rc, h_s, r.Tm10_incident, foreshore=foreshore,
                                g=scene.fluid.g)
    lo, mean, hi = eurotop.q_band(r.Hm0_incident, Rc, h_s, r.Tm10_incident,
                                  foreshore=foreshore, g=scene.fluid.g)
    t, count = np.asarray(res["overtopping/time"]), np.asarray(res["overtopping/count"])
    ot = Overtopping(t, count, dx=scene.resolution.dx, t_from=t0, t_to=t1).run().results
    n = float(np.interp(t1, t, count) - np.interp(t0, t, count))
    p = f"{label}: "
    metrics = [
        Metric(f"{p}q measured, t = [{t0:.1f}, {t1:.1f}] s ({n:.0f} particles)",
               1e3 * ot.q_mean, "l/s/m", f"in EurOtop's 90 % band [{1e3 * lo:.3g}, "
               f"{1e3 * hi:.3g}]", lo <= ot.q_mean <= hi),
        Metric(f"{p}EurOtop (2018) eq. {q['equation']}, mean value", 1e3 * mean, "l/s/m"),
        Metric(f"{p}measured / EurOtop", ot.q_mean / mean if mean > 0 else math.nan, "-"),
        Metric(f"{p}the count's sampling error, 1 / sqrt(N)",
               1.0 / math.sqrt(n) if n > 0 else math.nan, "-"),
        Metric(f"{p}Hm0 incident at the wall", r.Hm0_incident, "m"),
        Metric(f"{p}Tm-1,0 incident", r.Tm10_incident, "s"),
        Metric(f"{p}Rc / Hm0", Rc / r.Hm0_incident, "-"),
        Metric(f"{p}impulsiveness h^2 / (Hm0 L_m-1,0) (impulsive below 0.23)",
               q["impulsiveness"], "-"),
        Metric(f"{p}Kr at the wall", r.Kr, "-"),
    ]
    drop = float(count.max() if count.size else 0.0) * scene.resolution.dx ** 2 / scene.geometry.L
    note = (f"{label}: {q['conditions']} by the measured incident waves (EurOtop eq. "
            f"{q['equation']}); {ot.n_events} events, largest {1e3 * ot.event_max:.3g} l/m; "
            f"the water let out behind the wall lowers the flume's level by {1e3 * drop:.2g} mm "
            f"by the end ({100 * drop / Rc:.2g} % of Rc)")
    return metrics, note, {"t": t, "V": count * scene.resolution.dx ** 2, "window": (t0, t1),
                           "band": (lo, mean, hi), "q": ot.q_mean}


def _figure(scene: Scene, s: dict, label: str, path: Path) -> Path:
    import matplotlib.pyplot as plt

    t0, t1 = s["window"]
    lo, mean, hi = s["band"]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.step(s["t"], 1e3 * s["V"], where="post", label="overtopped volume, SPH")
    v0 = float(np.interp(t0, s["t"], s["V"]))
    tt = np.array([t0, t1])
    ax.fill_between(tt, 1e3 * (v0 + lo * (tt - t0)), 1e3 * (v0 + hi * (tt - t0)), color="0.85",
                    label="EurOtop 90 % band")
    ax.plot(tt, 1e3 * (v0 + mean * (tt - t0)), "k--", lw=1, label="EurOtop mean")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("V [l/m]")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"{scene.name} ({label}), dx = {scene.resolution.dx:g} m, scheme "
                 f"{scene.scheme.name}: q = {1e3 * s['q']:.3g} l/s/m", fontsize=8)
    return save_figure(fig, path)
