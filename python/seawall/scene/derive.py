"""Numbers that follow from a scene: :func:`derived` (h, c0, dt, step counts, levels, ...)
and :func:`paddle_motion` (eq. 6's A and omega, also when the scene gives the waves).

Pure functions of a Scene, plain floats and ints in SI.  A new scene field whose value LAMMPS
needs in another form (steps, a length from a ratio) gets it here; run/wave_vars.py passes it
to inputs/wave.in as a -var, and run.json records it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from seawall.model import physics
from seawall.scene import geometry
from seawall.scene.paddle import TABLE_FORMS, law, paddle_form

if TYPE_CHECKING:  # pragma: no cover
    from seawall.scene.config import Scene

__all__ = ["derived", "paddle_motion"]


def _steps(interval: float, dt: float) -> int:
    """Steps between outputs for an interval [s]: 0 if interval is 0, else >= 1."""
    return 0 if interval <= 0.0 else max(1, round(interval / dt))


def paddle_motion(scene: Scene) -> tuple[float, float]:
    """(A [m], omega [rad/s]) of eq. (6) for the scene's paddle: as given, or from the target
    waves (seawall.scene.paddle.law).  (0, 0) without a paddle; ValueError for the jonswap
    and series forms, which have no eq. (6) law (seawall.scene.paddle.scene_series)."""
    p = scene.paddle
    if p is None:
        return 0.0, 0.0
    if paddle_form(p) in TABLE_FORMS:
        raise ValueError(f"the {paddle_form(p)} paddle has no eq. (6) amplitude and omega")
    depth = float(geometry.still_water_depth(scene, scene.geometry.x0))
    return law(p, depth, scene.fluid.g)


def derived(scene: Scene) -> dict[str, float | int]:
    """Resolved numbers of a scene, plain floats/ints in SI.

    h [m] smoothing length h_over_dx dx;  cutoff [m] = 2h (LAMMPS sph/taitwater cutoff);
    c0 [m/s] (override or v_max/mach);  mach [-] effective v_max/c0;  B [Pa] Tait stiffness;
    dt [s] CFL step;  mass [kg/m] rho0 dx^2 (2D, per unit depth);  x_wall [m];
    y_wall_toe [m] bed height at the wall;  y_swl [m] still-water level;  y_top [m] domain
    top;  y_crest [m] seawall crest;  depth_paddle [m] still-water depth at x0;
    D [m^2/s^2] wall strength (override or 5 g depth_paddle);  r0 [m];  b_spacing [m]
    boundary spacing;  probe_every, snapshot_every, restart_every, thermo_every [steps]
    (0 = off);  n_steps = ceil(t_end/dt) (a 1e-9 relative tolerance keeps exact multiples
    from gaining a step);  probe_band [m] x-width of the near-wall dump band = cutoff + dx;
    gauge_every [steps] gauge dump interval (0 = no gauges);  gauge_halfwidth [m] half-width
    of the dumped band around each gauge = 2h + dx (a kernel sum on the gauge line needs it).
    """
    g, f, r, w, t, o = (scene.geometry, scene.fluid, scene.resolution, scene.walls,
                        scene.time, scene.output)
    h = r.h_over_dx * r.dx
    c0 = float(f.c0) if f.c0 is not None else physics.sound_speed(f.v_max, f.mach)
    dt = physics.cfl_time_step(h, c0, f.v_max, t.cfl)
    xw = geometry.x_wall(scene)
    y_toe = float(geometry.bed_height(scene, xw))
    y_swl = y_toe + g.ds
    depth_paddle = float(geometry.still_water_depth(scene, g.x0))
    D = float(w.D) if w.D is not None else 5.0 * f.g * depth_paddle
    return {
        "h": h,
        "cutoff": 2.0 * h,
        "c0": c0,
        "mach": f.v_max / c0,
        "B": physics.tait_b(f.rho0, c0, f.gamma),
        "dt": dt,
        "mass": f.rho0 * r.dx * r.dx,
        "x_wall": xw,
        "y_wall_toe": y_toe,
        "y_swl": y_swl,
        "y_top": y_swl + g.headroom,
        "y_crest": y_toe + g.wall_height,
        "depth_paddle": depth_paddle,
        "D": D,
        "r0": w.r0_over_dx * r.dx,
        "b_spacing": w.spacing_over_dx * r.dx,
        "probe_every": max(1, round(1.0 / (o.probe_rate * dt))),
        "snapshot_every": _steps(o.snapshot_interval, dt),
        "restart_every": _steps(o.restart_interval, dt),
        "thermo_every": _steps(o.thermo_interval, dt),
        "n_steps": math.ceil(t.t_end / dt * (1.0 - 1e-9)),
        "probe_band": o.probe_band if o.probe_band is not None else 2.0 * h + r.dx,
        "gauge_every": max(1, round(1.0 / (o.gauge_rate * dt))) if o.gauges else 0,
        "gauge_halfwidth": 2.0 * h + r.dx,
    }
