"""A scene as the ``-var NAME VALUE`` pairs of inputs/wave.in (:func:`lammps_vars`).

Every value is written so that LAMMPS reads back exactly the number the scene holds (floats
by repr, step counts as integers); the names and their order are :data:`LAMMPS_VAR_NAMES`.
"""

from __future__ import annotations

from seawall.run.rundir import PADDLE_TABLE, WALL_DUMP_FILES
from seawall.scene import Scene, derived, paddle_motion
from seawall.scene.paddle import absorb_band, absorbs, scene_series, uses_table
from seawall.scene.schemes import SCHEMES, pair_style
from seawall.scene.sections import DAMPING_RATE

LAMMPS_VAR_NAMES = (
    "dx", "hfac", "rho0", "c0", "visc", "g", "xleft", "x0", "L", "xtoe", "slope", "ds",
    "wall_h", "paddle_h", "ytop", "paddle", "A", "lambda", "omega", "tstart", "D", "p1", "p2",
    "r0", "bspace", "tend", "dt", "probe_every", "probe_band", "snap_every", "restart_every",
    "thermo_every", "fill", "adami", "vmax", "pairsph", "gauge_every", "walldump", "gauge_sel",
    "guard_mach", "kernel", "diffusion", "delta", "integrator", "guard_energy", "overtop",
    "paddle_table", "paddle_pmin", "paddle_absorb", "paddle_drift", "damp_len", "damp_rate",
)
"""The ``-var`` names inputs/wave.in reads, in order."""


def _lmp(v: float | int) -> str:
    """Exact text for LAMMPS: repr of a float (shortest round-trip), str of an int."""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, int):
        return str(v)
    return repr(float(v))


def lammps_vars(scene: Scene) -> dict[str, str]:
    """The ``-var NAME VALUE`` pairs for inputs/wave.in (names in :data:`LAMMPS_VAR_NAMES`).

    Floats are written with repr (exact round trip), step counts as integers (0 = off).
    ``paddle`` is "1" or "0"; without a paddle A, lambda, omega and tstart are "0.0" so the
    script still parses.  A paddle run from a table (jonswap, series, or any form with
    absorption: seawall.scene.paddle.uses_table) gives ``paddle_table`` the table's file
    name in the run directory (the runner writes it), A its largest |displacement| (for
    wave.in's tank checks) and lambda, omega "0.0"; otherwise ``paddle_table`` is "none".
    ``paddle_absorb`` is absorb's band width [m], "0.0" without absorption, ``paddle_drift``
    its drift time constant [s], "0.0" for none; ``damp_len`` the damping zone's length [m],
    "0.0" without one.
    Units SI, as in the scene.
    """
    d = derived(scene)
    g, f, p, r = scene.geometry, scene.fluid, scene.paddle, scene.resolution
    table = uses_table(p)
    if table:
        A, omega = float(abs(scene_series(scene).x).max()), 0.0
    else:
        A, omega = paddle_motion(scene)
    out = {
        "dx": scene.resolution.dx, "hfac": scene.resolution.h_over_dx, "rho0": f.rho0,
        "c0": d["c0"], "visc": f.alpha, "g": f.g, "xleft": g.x_left, "x0": g.x0, "L": g.L,
        "xtoe": g.x_toe, "slope": g.slope, "ds": g.ds, "wall_h": g.wall_height,
        "paddle_h": g.paddle_height, "ytop": d["y_top"], "paddle": 1 if p is not None else 0,
        "A": A, "lambda": p.lam if p and not table else 0.0,
        "omega": omega, "tstart": p.t_start if p else 0.0,
        "D": d["D"], "p1": scene.walls.p1, "p2": scene.walls.p2, "r0": d["r0"],
        "bspace": d["b_spacing"], "tend": scene.time.t_end, "dt": d["dt"],
        "probe_every": d["probe_every"], "probe_band": d["probe_band"],
        "snap_every": d["snapshot_every"], "restart_every": d["restart_every"],
        "thermo_every": d["thermo_every"],
        "fill": g.fill_length if g.fill_length is not None else g.L,
        "adami": 1 if scene.walls.treatment == "lj+adami" else 0,
        "vmax": f.v_max,  # design speed: with c0 the Mach number of the run guard's bounds
        "pairsph": pair_style(SCHEMES[scene.scheme.name].pair, r.kernel),
        "gauge_every": d["gauge_every"],
        "walldump": WALL_DUMP_FILES[scene.output.wall_dump],
        # atom-style condition of the gauge bands, one word (wave.in's gauge dump group)
        "gauge_sel": "||".join(f"abs(x-{x!r})<{d['gauge_halfwidth']!r}"
                               for x in (scene.output.gauges or ())) or "none",
        "guard_mach": scene.guard.speed_over_c0,
        "kernel": r.kernel, "diffusion": scene.scheme.diffusion, "delta": scene.scheme.delta,
        "integrator": scene.scheme.integrator,
        "guard_energy": scene.guard.energy_rise,
        # every scene has a crest below the lid (scene validation): count what goes over it
        "overtop": 1,
        "paddle_table": PADDLE_TABLE if table else "none",
        "paddle_pmin": scene.walls.paddle_suction,
        "paddle_absorb": absorb_band(scene) if absorbs(p) else 0.0,
        "paddle_drift": p.absorb_drift if absorbs(p) and p.absorb_drift else 0.0,
        "damp_len": scene.damping.length if scene.damping else 0.0,
        "damp_rate": scene.damping.rate if scene.damping else DAMPING_RATE,
    }
    assert tuple(out) == LAMMPS_VAR_NAMES
    return {k: v if isinstance(v, str) else _lmp(v) for k, v in out.items()}
