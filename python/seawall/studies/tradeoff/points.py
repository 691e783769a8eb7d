"""The trade study's points and rows: what a sweep point is (:class:`Point`: a case and its
resolution and scheme), its scene, and what is measured on it (:class:`Row`, a CSV row)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from seawall.scene import Scene

CASES = ("front", "p1", "hydrostatic", "seawall")
CASE_SCENES = {"front": "dambreak_martin_moyce", "p1": "dambreak_buchner",
               "hydrostatic": "tank_hydrostatic", "seawall": "seawall_small"}
# simulated time [s]: front T = t sqrt(2g/a) <= 3 needs 0.37 s; the P1 plateau ends at
# t sqrt(g/H) = 5, 1.24 s; hydrostatic: 1 s to settle + the averaged last second; seawall:
# the waves reach the wall at ~1.5 s
T_END = {"front": 0.4, "p1": 1.3, "hydrostatic": 2.0, "seawall": 3.0}
HYDRO_AVERAGE = 1.0      # s, the hydrostatic case's averaging window (validation's "ci")
FORCE_SMOOTH = 0.1       # s, running mean of the seawall force: removes the acoustic noise
BASE = {"h_over_dx": 1.3, "kernel": "lucy", "cfl": 0.1, "mach": 0.1}
KERNELS = ("lucy", "cubic")

PRIMARY = {"front": "err_front", "p1": "err_p1_rise", "hydrostatic": "err_hydro",
           "seawall": "err_seawall_peak"}
ERROR_LABELS = {
    "err_front": "front: mean |Z - Z_exp| / Z_exp (Martin & Moyce)",
    "err_front_self": "front: mean |Z - Z_finest| / Z_finest (same kernel)",
    "err_p1_rise": "P1: first-rise time error (Buchner)",
    "err_p1_plateau": "P1: plateau mean error (Buchner)",
    "err_hydro": "hydrostatic: max wall-pressure error / rho g H",
    "err_seawall_peak": "seawall: smoothed peak wall force vs finest run",
}


@dataclass(frozen=True)
class Point:
    """One sweep point: a case at depth/dx = H_over_dx (H = geometry.ds) and the scheme."""

    case: str
    H_over_dx: float
    h_over_dx: float = BASE["h_over_dx"]
    kernel: str = BASE["kernel"]
    cfl: float = BASE["cfl"]
    mach: float = BASE["mach"]
    t_end: float | None = None   # None: T_END[case]

    @property
    def label(self) -> str:
        return (f"{self.case}_H{self.H_over_dx:g}_h{self.h_over_dx:g}_{self.kernel}"
                f"_cfl{self.cfl:g}_M{self.mach:g}")


@dataclass
class Row:
    """One measured point (a CSV row). Errors are fractions; NaN where not measured."""

    case: str
    H_over_dx: float
    dx: float
    h_over_dx: float
    kernel: str
    cfl: float
    mach: float
    t_end: float
    particles: int
    status: str                    # "ok", the guard's cause, or "error"
    t_reached: float               # s: t_end, or when the guard stopped the run
    detail: str
    wall_time_s: float             # LAMMPS run (setup + loop), 1 rank
    loop_time_s: float
    steps: int
    particle_steps_per_s: float
    cost_per_sim_s_per_10k: float  # CPU s per simulated s per 10,000 particles
    cpu_time_s: float              # user + system CPU time of the LAMMPS process (getrusage)
    maxrss_mb: float               # max RSS of the LAMMPS process (getrusage)
    lammps_mem_mb: float           # LAMMPS "Per MPI rank memory allocation" max
    reduce_time_s: float
    err_front: float = math.nan
    err_p1_rise: float = math.nan
    err_p1_plateau: float = math.nan
    err_p1_rise_alpha: float = math.nan
    err_p1_plateau_alpha: float = math.nan
    err_hydro: float = math.nan
    err_hydro_alpha: float = math.nan
    seawall_force_peak: float = math.nan   # N/m
    seawall_force_mean: float = math.nan   # N/m
    err_seawall_peak: float = math.nan
    err_seawall_mean: float = math.nan
    err_front_self: float = math.nan       # front vs the finest run of the same kernel
    front_Z: str = ""                      # Z = x_front / a at the reference T <= 3, ";"-joined

    @property
    def cost(self) -> float:
        """The Pareto cost: CPU seconds of the run (on a shared machine steadier than the wall
        time; equal to it on an idle core)."""
        return self.cpu_time_s

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def error(self, metric: str | None = None) -> float:
        return float(getattr(self, metric or PRIMARY[self.case]))


CSV_COLUMNS = [f.name for f in fields(Row)]


# ------------------------------------------------------------------------------------------
# the sweep
# ------------------------------------------------------------------------------------------

def sweep_points(size: str = "full") -> list[Point]:
    """The points of a sweep size. quick: two dx levels of the front (H/dx = 20, 40), for the
    test suite; full: the study (its cost: results/tradeoff.md). The finest levels only where
    they are cheap or decide the presets: H/dx = 160 for the front at h/dx 1.3."""
    if size == "quick":
        return [Point("front", H) for H in (20, 40)]
    if size != "full":
        raise ValueError(f"size = {size!r} must be 'quick' or 'full'")
    pts: list[Point] = []
    for k in KERNELS:
        # front: the dx x h/dx grid, H/dx = 160 at the default h/dx
        pts += [Point("front", H, h, k) for H in (20, 40, 80) for h in (1.0, 1.3, 1.6)]
        pts.append(Point("front", 160, 1.3, k))
        # front: CFL and Mach at H/dx = 40; CFL 0.2 at 80 too (stability at a finer dx)
        pts += [Point("front", 40, kernel=k, cfl=c) for c in (0.05, 0.2)]
        pts += [Point("front", 40, kernel=k, mach=m) for m in (0.05, 0.2)]
        pts.append(Point("front", 80, kernel=k, cfl=0.2))
        # P1: two dx levels (a finer one costs minutes of CPU per kernel) and Mach 0.2
        # (acoustic noise) at H/dx = 40; h/dx, CFL and Mach 0.05 are swept on the cheaper front
        pts += [Point("p1", H, kernel=k) for H in (20, 40)]
        pts.append(Point("p1", 40, kernel=k, mach=0.2))
        # hydrostatic and seawall: dx levels (the hydrostatic error is the LJ walls'
        # near-wall layering, not the resolution: a finer level would not show more)
        pts += [Point("hydrostatic", H, kernel=k) for H in (10, 20)]
        pts += [Point("seawall", H, kernel=k) for H in (10, 20)]
    pts.append(Point("seawall", 30))  # the seawall reference (finest Lucy run)
    return pts


def point_scene(p: Point) -> Scene:
    """The case's scene with the point's resolution and scheme; no snapshots or restarts."""
    base = _load(CASE_SCENES[p.case])
    return base.replace({
        "resolution.dx": base.geometry.ds / p.H_over_dx, "resolution.h_over_dx": p.h_over_dx,
        "resolution.kernel": p.kernel, "time.cfl": p.cfl, "fluid.mach": p.mach,
        "fluid.c0": None, "time.t_end": T_END[p.case] if p.t_end is None else p.t_end,
        "output.snapshot_interval": 0.0, "output.restart_interval": 0.0, "run.ranks": 1})


def _load(name: str) -> Scene:
    from seawall.scene import load_scene
    from seawall.studies.validation.common import scene_file

    return load_scene(scene_file(name))


def front_curve(row: Row) -> np.ndarray:
    """A front row's Z at the reference times (Row.front_Z), empty without one."""
    return np.array([float(z) for z in row.front_Z.split(";")]) if row.front_Z else np.array([])


def cost_per_sim_second(cpu_seconds: float, sim_seconds: float, particles: int) -> float:
    """CPU seconds per simulated second per 10,000 particles."""
    return cpu_seconds / sim_seconds / (particles / 1.0e4)

