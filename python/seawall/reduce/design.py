"""The seawall designer's numbers of a run, from what :func:`seawall.reduce.reduction.reduce_run`
has: overtopping (overtopping.dat), per-wave impacts (the wall force), the incident and
reflected waves (three or more gauges), and for those incident waves EurOtop's overtopping
and the PROVERBS load class (:func:`design_outputs`).

Choices (docs/results-format.md repeats them):

* Still water before the waves: the first wave front cannot reach the wall before half the
  shallow-water travel time from the paddle, t_s = 0.5 (x_wall - x0) / sqrt(g d_paddle); the
  mean force before t_s is the still-water force of :class:`WaveImpacts`, and the impacts
  are counted from t_s (a jonswap or series paddle's: from t_s + its taper, t_start +
  ramp); cuts between waves are at least half a paddle period apart (a jonswap paddle's:
  half its Tp).  A run without frames before t_s takes the hydrostatic force over the
  probes.
* The gauges' window starts when the shallow-water front has passed the farthest gauge; the
  depth of the split is the mean still-water depth at the gauges.
* EurOtop is evaluated with Hm0 and Tm-1,0 of the incident spectrum at the gauges and the
  still-water depth ds at the wall (a plain vertical wall on its foreshore, so eqs. 7.5 /
  7.7 / 7.8 by the impulsiveness parameter), Rc the crest above still water.  The PROVERBS
  class takes h_s = ds, Hs = Hm0_incident and no mound (h_b = 0).
"""

from __future__ import annotations

import math

import numpy as np

from seawall.io.overtopping import read_overtopping
from seawall.model import eurotop
from seawall.model.proverbs import classify
from seawall.reduce.impacts import WaveImpacts
from seawall.reduce.overtopping import Overtopping
from seawall.reduce.reflection import Reflection


def still_water_time(d: dict, scene: dict) -> float:
    """t_s [s]: half the shallow-water travel time from the paddle to the wall."""
    x0 = float(scene.get("geometry", {}).get("x0", 0.0))
    depth = float(d.get("depth_paddle") or d["y_swl"] - d["y_wall_toe"])
    return 0.5 * (float(d["x_wall"]) - x0) / math.sqrt(float(d["g"]) * depth)


def overtopping_group(path, d: dict, *, box_hi_x=None, box_lo_y=None):
    """(the /overtopping group's data, warnings) from overtopping.dat at `path`."""
    ot = read_overtopping(path)
    if ot["time"].size < 2:
        return None, [f"{path.name}: fewer than 2 rows, no overtopping reduced"]
    law = d.get("paddle") or {}
    period = 2.0 * math.pi / law["omega"] if law.get("omega") else None
    capacity = None
    if (not ot["outlet"] and box_hi_x is not None and box_lo_y is not None
            and d.get("y_crest") is not None):  # without the outlet the strip can fill up
        capacity = (box_hi_x - d["x_wall"]) * (d["y_crest"] - box_lo_y)
    r = Overtopping(ot["time"], ot["count"], dx=d["dx"], separation=period,
                    capacity=capacity).run().results
    data = {k: r[k] for k in r.units}
    data["attrs"] = {"separation_s": float(period) if period else float("nan")}
    return data, list(r.warnings)


def impacts_group(wall, d: dict, scene: dict):
    """(the /impacts group's data, warnings) from WallPressure results `wall`, or (None, [])
    without two waves."""
    t, F = np.asarray(wall["time"]), np.asarray(wall["force_shepard"])
    if t.size < 3 or not np.all(np.isfinite(F)):  # too short, or no force (a single probe)
        return None, []
    ts = still_water_time(d, scene)
    before = t < ts
    if before.sum() >= 3:
        f_static = float(F[before].mean())
    else:
        z, hs = np.asarray(wall["z"]), np.asarray(wall["hydrostatic"])
        f_static = float(np.trapezoid(hs, z)) if z.size > 1 else 0.0
    law = d.get("paddle") or {}
    # a sea state's taper makes small waves: count from its end (as it reaches the wall)
    t_count = ts + float(law.get("t_start", 0.0)) + float(law.get("ramp", 0.0) or 0.0)
    if (t >= t_count).sum() < 3:
        return None, []
    # cuts at least half the paddle's period apart (a sea state's: half its peak period)
    min_period = (math.pi / law["omega"] if law.get("omega")
                  else 0.5 * law["Tp"] if law.get("Tp") else None)
    r = WaveImpacts(t, F, wall["pressure_shepard"], wall["z"], f_static=f_static,
                    t_from=t_count, min_period=min_period).run().results
    if r.n_waves < 2:  # a short record, not a fault: /impacts says present = False
        return None, []
    data = {k: r[k] for k in r.units}
    data["attrs"] = {"F_1_250_method": r.F_1_250_method, "force": "force_shepard",
                     "t_from_s": t_count,
                     "min_period_s": float(min_period) if min_period else float("nan")}
    return data, []


def reflection_group(gauges, d: dict, scene: dict):
    """(the /reflection group's data, warnings) from the gauge records, or (None, warnings)
    with fewer than three gauges or a split that cannot be made."""
    x = np.asarray(gauges["x"], float)
    if x.size < 3:
        return None, []
    geo = scene.get("geometry", {})
    slope, x_toe = float(geo.get("slope", 0.0)), float(geo.get("x_toe", 0.0))
    depth = float(np.mean(d["y_swl"] - slope * np.maximum(0.0, x - x_toe)))
    x0 = float(geo.get("x0", 0.0))
    t_from = (x.max() - x0) / math.sqrt(float(d["g"]) * float(d.get("depth_paddle") or depth))
    try:
        r = Reflection(gauges["time"], gauges["eta"], x, depth=depth, t_from=t_from,
                       g=float(d["g"])).run().results
    except ValueError as err:
        return None, [f"reflection: no incident/reflected split: {err}"]
    data = {k: r[k] for k in r.units if k != "f_range"}
    data["attrs"] = {"f_lo_Hz": float(r.f_range[0]), "f_hi_Hz": float(r.f_range[1]),
                     "t_from_s": t_from}
    return data, list(r.warnings)


def design_group(reflection, d: dict, scene: dict):
    """(the /design group's data, warnings) for the incident waves of `reflection`."""
    Hm0, Tm10 = float(reflection["Hm0_incident"]), float(reflection["Tm10_incident"])
    h_s = float(scene.get("geometry", {}).get("ds", d["y_swl"] - d["y_wall_toe"]))
    Rc = float(d["y_crest"]) - float(d["y_swl"])
    g = float(d["g"])
    try:
        q = eurotop.q_vertical_wall(Hm0, Rc, h_s, Tm10, g=g)
        lo, _, hi = eurotop.q_band(Hm0, Rc, h_s, Tm10, g=g)
        cls = classify(h_s, Hm0)
    except ValueError as err:
        return None, [f"design: no EurOtop/PROVERBS figures: {err}"]
    data = {"q_eurotop": q["q"], "q_eurotop_lower90": lo, "q_eurotop_upper90": hi,
            "impulsiveness": q["impulsiveness"], "Rc": Rc, "h_s": h_s,
            "Hs_star": cls.Hs_star,
            "attrs": {"eurotop_equation": q["equation"], "eurotop_conditions": q["conditions"],
                      "proverbs_class": cls.load, "proverbs_structure": cls.structure}}
    return data, []


def design_outputs(rd, meta, wall, gauges, *, box_hi_x=None, box_lo_y=None) -> tuple[dict, list]:
    """The /overtopping, /impacts, /reflection and /design groups of a run (each None where
    the run lacks its data) and the warnings of making them."""
    d, scene = dict(meta.derived), dict(meta.scene)
    out, warnings = {"overtopping": None, "impacts": None, "reflection": None, "design": None}, []
    if rd.overtopping_dat.is_file():
        out["overtopping"], w = overtopping_group(rd.overtopping_dat, d, box_hi_x=box_hi_x,
                                                  box_lo_y=box_lo_y)
        warnings += w
    out["impacts"], w = impacts_group(wall, d, scene)
    warnings += w
    if gauges is not None:
        out["reflection"], w = reflection_group(gauges, d, scene)
        warnings += w
    if out["reflection"] is not None:
        out["design"], w = design_group(out["reflection"], d, scene)
        warnings += w
    return out, warnings
