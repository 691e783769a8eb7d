"""Speed-accuracy trade study: `seawall bench tradeoff [--size quick|full]`.

Sweeps the resolution (depth / dx, the "H/dx" levels, and h/dx), the kernel (Lucy, cubic
spline), the CFL number and the Mach number on four cases and measures, for every point, the
error against a reference and the cost (CPU time, wall time, particle-steps/s, memory):

  front        dam break, surge front vs Martin & Moyce (1952): mean |Z - Z_exp| / Z_exp, T <= 3;
               and against the finest run of the same kernel (the discretisation error)
  p1           dam break, wall pressure P1 vs Buchner (2002): first-rise time error and the
               plateau (3 <= t sqrt(g/H) <= 5) mean error, Shepard estimator on the wall face
  hydrostatic  tank at rest: max |p - rho g (H - z)| / rho g H on the wall (z <= H - 2h),
               mean of the last second, Shepard on the face (eq. 8 in the CSV too)
  seawall      seawall_small (the paper scene at 1:10, Froude-scaled; same dt as the paper
               scene at equal ds/dx): no reference exists, so self-convergence against its
               finest Lucy run: the 0.1 s-smoothed peak and the time mean (t >= t_end / 2)
               of the horizontal wall force

The metrics are validation.py's (its front_position, first_rise, data_rows and the same
windows); the cost is the CPU time of the 1-rank LAMMPS run (getrusage; steadier than the
wall time on a shared machine, both are kept), particle-steps/s from LAMMPS' "Loop time"
line, and the memory peak as the max RSS of the LAMMPS process
(getrusage(RUSAGE_CHILDREN) in a fresh Python process per point, so runs do not mask each
other), with LAMMPS' own "Per MPI rank memory allocation" max beside it. A run stopped by the
run guard (fix sph/guard) is a data point: its status is the guard's cause.

Output (results_dir): tradeoff.csv (one row per point), tradeoff.md (tables, convergence
orders, presets) and tradeoff.png (error vs CPU time per metric, the Pareto front marked,
the presets labelled). The presets draft / standard / fine are picked from the Pareto front
of the surge front's discretisation error by :func:`choose_presets`; python/seawall/presets.py holds the chosen numbers
(tests/test_presets.py checks them against results/tradeoff.csv).
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import resource
import subprocess
import sys
import time
import warnings
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from seawall.run.guards import GuardError, parse_guard
from seawall.run.lammps import LammpsError
from seawall.scene import Scene, derived, geometry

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
# presets are chosen among points inside these limits: the paper scene's spray reaches Mach
# 0.25 at Mach 0.1 and CFL 0.2 fills it with noise the guard does not catch (results/envelope);
# the wall-pressure reducer's wet threshold needs h >= 1.08 dx (Lucy), 1.15 dx (cubic)
PRESET_LIMITS = {"cfl": 0.1, "mach": 0.1, "h_over_dx_min": 1.15}
# the presets on the surge-front Pareto front of PRESET_METRIC: at each resolution level (each
# doubles H/dx, ~8x the cost; H/dx = 160 is the reference) the cheapest front point within
# PRESET_TOLERANCE (relative) of the level's smallest error: a few % of error are not worth
# twice the cost (e.g. CFL 0.05).
# The metric is the discretisation error (the front against the finest run of its kernel):
# against Martin & Moyce the finer runs lead the experiment by ~7 %, so the coarse runs'
# smaller experimental error is numerical damping, not accuracy
PRESET_METRIC = "err_front_self"
PRESET_LEVELS = {"draft": 20, "standard": 40, "fine": 80}
PRESET_TOLERANCE = 0.10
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
    """The points of a sweep size. quick: two dx levels of the front (H/dx = 20, 40; ~10 CPU
    s), for the test suite; full: the study (~1000 CPU s: about 9 min on 2 idle cores).
    The finest levels only where they are cheap or decide the presets: H/dx = 160 for the
    front at h/dx 1.3 (12.8k particles)."""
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
        # P1: two dx levels (H/dx = 80 is 12.8k particles, 4-5 CPU min per kernel; 160 is
        # 51k, ~30) and Mach 0.2 (acoustic noise) at H/dx = 40; h/dx, CFL and Mach 0.05
        # (65-85 CPU s a P1 point at H/dx = 40) are swept on the cheaper front
        pts += [Point("p1", H, kernel=k) for H in (20, 40)]
        pts.append(Point("p1", 40, kernel=k, mach=0.2))
        # hydrostatic and seawall: dx levels (the hydrostatic error is the LJ walls'
        # near-wall layering, not the resolution: H/dx = 40 would be 4k particles, 1 CPU min)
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
    from seawall.studies.validation import scene_file

    return load_scene(scene_file(name))


_LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
_MEM = re.compile(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| \S+ \| ([0-9.eE+-]+) "
                  r"Mbytes")


def parse_loop(log: str) -> tuple[float, int, int, int]:
    """(loop time [s], procs, steps, atoms) summed over the log's runs; (nan, 0, 0, 0) if none."""
    runs = _LOOP.findall(log)
    if not runs:
        return math.nan, 0, 0, 0
    return (sum(float(r[0]) for r in runs), int(runs[-1][1]), sum(int(r[2]) for r in runs),
            int(runs[-1][3]))


def parse_memory(log: str) -> float:
    """LAMMPS' largest "Per MPI rank memory allocation" of the log [MB], nan if none."""
    vals = [float(v) for v in _MEM.findall(log)]
    return max(vals) if vals else math.nan


def run_point(p: Point, out_dir: Path) -> Row:
    """Run one point on 1 rank in out_dir/<label> and measure it. Call it in a fresh process
    (:func:`run_points` does) for a memory peak of this run alone."""
    from seawall.run.pipeline import run_scene

    scene = point_scene(p)
    run_dir = Path(out_dir) / p.label
    status, detail, t_reached = "ok", "", scene.time.t_end
    start = time.perf_counter()
    try:
        run_scene(scene, run_dir, ranks=1)
    except GuardError as err:
        status, detail, t_reached = err.stop.cause, err.stop.detail, err.stop.time
    except LammpsError as err:
        stop = parse_guard(err.log_tail)
        status = stop.cause if stop else "error"
        t_reached = stop.time if stop else math.nan
        detail = str(err).splitlines()[0][:200]
    wall = time.perf_counter() - start
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu, maxrss = usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0  # kB -> MB
    log_path = run_dir / "log.lammps"
    log = log_path.read_text() if log_path.is_file() else ""
    loop, procs, steps, atoms = parse_loop(log)
    atoms = atoms or geometry.particle_counts(scene)["total"]
    rate = atoms * steps / loop if steps else math.nan
    row = Row(p.case, p.H_over_dx, scene.resolution.dx, p.h_over_dx, p.kernel, p.cfl, p.mach,
              scene.time.t_end, atoms, status, float(t_reached), detail, wall, loop, steps, rate,
              cost_per_sim_second(cpu, t_reached, atoms) if steps else math.nan,
              cpu, maxrss, parse_memory(log), 0.0)
    if row.ok:
        start = time.perf_counter()
        try:
            METRICS[p.case](row, run_dir, scene)
        except Exception as err:  # a metric that cannot be computed is a result, not a crash
            row.status, row.detail = "metric failed", f"{type(err).__name__}: {err}"[:200]
        row.reduce_time_s = time.perf_counter() - start
    return row


def cost_per_sim_second(cpu_seconds: float, sim_seconds: float, particles: int) -> float:
    """CPU seconds per simulated second per 10,000 particles."""
    return cpu_seconds / sim_seconds / (particles / 1.0e4)


# ------------------------------------------------------------------------------------------
# the metrics (validation.py's definitions, on one run)
# ------------------------------------------------------------------------------------------

def _front(row: Row, run_dir: Path, scene: Scene) -> None:
    from seawall.studies.validation import data_rows, front_position

    a, g = scene.geometry.fill_length, scene.fluid.g
    t, x = front_position(run_dir, scene)
    T = t * math.sqrt(2 * g / a)
    ref = data_rows("ocellaris_martin_moyce_table2_surge_front.csv")
    ref = ref[ref[:, 0] <= min(3.0, T[-1])]  # a shorter run: only the times it reached
    Z = np.interp(ref[:, 0], T, x / a)
    row.err_front = float(np.mean(np.abs(Z - ref[:, 1]) / ref[:, 1]))
    row.front_Z = ";".join(f"{z:.7g}" for z in Z)


def front_curve(row: Row) -> np.ndarray:
    return np.array([float(z) for z in row.front_Z.split(";")]) if row.front_Z else np.array([])


def _wall_results(run_dir: Path):
    from seawall.io.results import read_results
    from seawall.reduce.reduction import reduce_run

    return read_results(reduce_run(run_dir, run_dir / "results.h5"))


def _p1(row: Row, run_dir: Path, scene: Scene) -> None:
    from seawall.studies.validation import data_rows, first_rise

    H, g, rho = scene.geometry.ds, scene.fluid.g, scene.fluid.rho0
    ref = data_rows("trixi_buchner2002_P1_pressure.csv")
    rise_exp = first_rise(ref[:, 0], ref[:, 1])
    plateau_exp = float(ref[(ref[:, 0] >= 3) & (ref[:, 0] <= 5), 1].mean())
    res = _wall_results(run_dir)
    ts = np.asarray(res["wall/time"]) * math.sqrt(g / H)
    sel = (ts >= 3) & (ts <= 5)
    for key, suffix in (("wall/pressure_shepard", ""), ("wall/pressure_alpha", "_alpha")):
        p = np.asarray(res[key])[:, 0] / (rho * g * H)
        rise = first_rise(ts, p)
        mean = float(np.mean(np.where(np.isfinite(p[sel]), p[sel], 0.0)))  # dry = 0
        setattr(row, f"err_p1_rise{suffix}", abs(rise - rise_exp) / rise_exp)
        setattr(row, f"err_p1_plateau{suffix}", abs(mean - plateau_exp) / plateau_exp)


def _hydrostatic(row: Row, run_dir: Path, scene: Scene) -> None:
    d = derived(scene)
    H, rho_g = scene.geometry.ds, scene.fluid.rho0 * scene.fluid.g
    res = _wall_results(run_dir)
    t = np.asarray(res["wall/time"])
    z = np.asarray(res["wall/z"]) - d["y_wall_toe"]
    keep = z <= H - 2.0 * d["h"]  # the top 2h: the free-surface kernel deficit
    for key, name in (("wall/pressure_shepard", "err_hydro"),
                      ("wall/pressure_alpha", "err_hydro_alpha")):
        with warnings.catch_warnings():  # probes above the water are NaN (dry) in every frame
            warnings.simplefilter("ignore", RuntimeWarning)
            mean = np.nanmean(np.asarray(res[key])[t >= t[-1] - HYDRO_AVERAGE], axis=0)
        setattr(row, name, float(np.nanmax(np.abs(mean - rho_g * (H - z))[keep] / (rho_g * H))))


def _seawall(row: Row, run_dir: Path, scene: Scene) -> None:
    res = _wall_results(run_dir)
    t = np.asarray(res["wall/time"])
    f = np.asarray(res["wall/force_shepard"])
    n = max(1, int(round(FORCE_SMOOTH / float(np.median(np.diff(t))))))
    row.seawall_force_peak = float(np.max(np.convolve(f, np.ones(n) / n, mode="valid")))
    row.seawall_force_mean = float(np.mean(f[t >= 0.5 * scene.time.t_end]))


METRICS = {"front": _front, "p1": _p1, "hydrostatic": _hydrostatic, "seawall": _seawall}


def seawall_self_errors(rows: list[Row]) -> None:
    """err_seawall_* of every seawall row against the finest stable Lucy seawall row at the
    base scheme (the reference; its own error stays NaN)."""
    ref = reference_row(rows)
    if ref is None:
        return
    for r in rows:
        if r.case == "seawall" and r.ok and r is not ref:
            r.err_seawall_peak = abs(r.seawall_force_peak / ref.seawall_force_peak - 1.0)
            r.err_seawall_mean = abs(r.seawall_force_mean / ref.seawall_force_mean - 1.0)


def front_self_errors(rows: list[Row]) -> None:
    """err_front_self of every front row: mean |Z - Z_ref| / Z_ref at the reference times,
    Z_ref the finest stable front row of the same kernel at the base scheme. Against the
    experiment the error need not vanish as dx -> 0 (the experiment is not the inviscid 2D
    model); against the finest run it measures the discretisation alone."""
    for kernel in KERNELS:
        ref = _finest(rows, "front", kernel, need=lambda r: r.front_Z != "")
        if ref is None:
            continue
        z_ref = front_curve(ref)
        for r in rows:
            z = front_curve(r) if r.case == "front" and r.kernel == kernel and r.ok else None
            if r is not ref and z is not None and z.shape == z_ref.shape:
                r.err_front_self = float(np.mean(np.abs(z - z_ref) / z_ref))


def _finest(rows: list[Row], case: str, kernel: str, need=lambda r: True) -> Row | None:
    cands = [r for r in rows if r.case == case and r.ok and _is_base(r, kernel) and need(r)]
    return max(cands, key=lambda r: r.H_over_dx) if cands else None


def reference_row(rows: list[Row]) -> Row | None:
    return _finest(rows, "seawall", "lucy")


def _is_base(r, kernel: str) -> bool:
    return (r.kernel == kernel and r.h_over_dx == BASE["h_over_dx"] and r.cfl == BASE["cfl"]
            and r.mach == BASE["mach"])


# ------------------------------------------------------------------------------------------
# Pareto front, convergence order, presets
# ------------------------------------------------------------------------------------------

def pareto_front(cost, error) -> np.ndarray:
    """Mask of the points no other point dominates (cost <= and error <=, one of them <).
    Points with a NaN or infinite cost or error are never on the front."""
    c, e = np.asarray(cost, dtype=float), np.asarray(error, dtype=float)
    if c.shape != e.shape:
        raise ValueError(f"cost and error must have the same shape, got {c.shape}, {e.shape}")
    good = np.isfinite(c) & np.isfinite(e)
    front = np.zeros(c.shape, dtype=bool)
    for i in np.flatnonzero(good):
        dominated = good & (c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i]))
        front[i] = not dominated.any()
    return front


def convergence_order(dx, error) -> tuple[float, float]:
    """Least-squares slope p and prefactor C of log(error) = log C + p log(dx): the observed
    order of convergence, error ~ C dx^p. Needs >= 2 finite, positive errors at distinct dx."""
    dx, e = np.asarray(dx, dtype=float), np.asarray(error, dtype=float)
    keep = np.isfinite(dx) & np.isfinite(e) & (dx > 0) & (e > 0)
    if len(np.unique(dx[keep])) < 2:
        raise ValueError("convergence_order needs finite positive errors at >= 2 distinct dx, "
                         f"got dx = {dx.tolist()}, error = {e.tolist()}")
    p, logc = np.polyfit(np.log(dx[keep]), np.log(e[keep]), 1)
    return float(p), float(math.exp(logc))


def richardson_order(coarse, mid, fine, ratio: float = 2.0) -> float:
    """Observed order from three solutions at dx, dx/ratio, dx/ratio^2 (arrays on the same
    points): p = log(|f_c - f_m| / |f_m - f_f|) / log(ratio), |.| the mean absolute value."""
    c, m, f = (np.asarray(v, dtype=float) for v in (coarse, mid, fine))
    d1, d2 = float(np.mean(np.abs(c - m))), float(np.mean(np.abs(m - f)))
    if not (d1 > 0 and d2 > 0):
        raise ValueError(f"richardson_order needs distinct solutions, got differences {d1}, {d2}")
    return math.log(d1 / d2) / math.log(ratio)


def order_table(rows: list[Row]) -> list[dict]:
    """The fitted order per case, metric and kernel over the dx levels at the base scheme,
    and the Richardson order of the front curve Z(T) from its three finest levels."""
    out = []
    metrics = {"front": ["err_front", "err_front_self"], "p1": ["err_p1_rise", "err_p1_plateau"],
               "hydrostatic": ["err_hydro"], "seawall": ["err_seawall_peak", "err_seawall_mean"]}
    for case, names in metrics.items():
        for kernel in KERNELS:
            sel = sorted((r for r in rows if r.case == case and r.ok and _is_base(r, kernel)),
                         key=lambda r: r.H_over_dx)
            for m in names:
                pts = [(r.dx, r.error(m)) for r in sel if np.isfinite(r.error(m))]
                if len({dx for dx, _ in pts}) < 2:
                    continue
                p, _ = convergence_order([dx for dx, _ in pts], [e for _, e in pts])
                out.append({"case": case, "metric": m, "kernel": kernel, "order": p,
                            "levels": [round(r.H_over_dx) for r in sel
                                       if np.isfinite(r.error(m))],
                            "errors": [e for _, e in pts]})
    for kernel in KERNELS:
        sel = {r.H_over_dx: r for r in rows if r.case == "front" and r.ok and r.front_Z
               and _is_base(r, kernel)}
        levels = sorted(sel)
        for H in levels[:-2]:
            trio = [sel[H], sel.get(2 * H), sel.get(4 * H)]
            if all(trio) and len({len(front_curve(r)) for r in trio}) == 1:
                p = richardson_order(*(front_curve(r) for r in trio))
                out.append({"case": "front", "metric": "Richardson on Z(T)", "kernel": kernel,
                            "order": p, "levels": [round(r.H_over_dx) for r in trio],
                            "errors": []})
    return out


def preset_candidates(rows: list[Row]) -> list[Row]:
    return [r for r in rows if r.case == "front" and r.ok and np.isfinite(r.error(PRESET_METRIC))
            and r.cfl <= PRESET_LIMITS["cfl"] and r.mach <= PRESET_LIMITS["mach"]
            and r.h_over_dx >= PRESET_LIMITS["h_over_dx_min"]]


def choose_presets(rows: list[Row]) -> dict[str, Row]:
    """draft / standard / fine from the Pareto front (PRESET_METRIC vs CPU time, Row.cost) of
    the surge-front points within PRESET_LIMITS: at the preset's H/dx (PRESET_LEVELS) the
    cheapest front point with an error <= (1 + PRESET_TOLERANCE) x the level's smallest; a
    level without a front point uses its candidates, a level without candidates no preset."""
    cands = preset_candidates(rows)
    if not cands:
        raise ValueError("no stable surge-front point within PRESET_LIMITS to choose presets from")
    mask = pareto_front([r.cost for r in cands], [r.error(PRESET_METRIC) for r in cands])
    out = {}
    for name, level in PRESET_LEVELS.items():
        at = [r for r, m in zip(cands, mask) if m and r.H_over_dx == level] or \
            [r for r in cands if r.H_over_dx == level]
        if at:
            best = min(r.error(PRESET_METRIC) for r in at)
            out[name] = min((r for r in at
                             if r.error(PRESET_METRIC) <= (1 + PRESET_TOLERANCE) * best),
                            key=lambda r: r.cost)
    return out


# ------------------------------------------------------------------------------------------
# files
# ------------------------------------------------------------------------------------------

def write_csv(rows: list[Row], path: Path) -> Path:
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                        for k, v in asdict(r).items()})
    return path


def read_csv(path: Path | str) -> list[Row]:
    types = {f.name: f.type for f in fields(Row)}
    out = []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        for rec in reader:
            kw = {}
            for k, v in rec.items():
                t = types[k]
                kw[k] = int(v) if t in ("int", int) else v if t in ("str", str) else float(v)
            out.append(Row(**kw))
    return out


def _per_cpu(r: Row) -> float:
    """Particle-steps per CPU second: the throughput of one idle core."""
    return r.particles * r.steps / r.cpu_time_s if r.steps and r.cpu_time_s > 0 else math.nan


def _pct(v: float) -> str:
    return "-" if not np.isfinite(v) else f"{100 * v:.3g} %"


def write_markdown(rows: list[Row], path: Path, presets: dict[str, Row] | None,
                   note: str = "") -> Path:
    lines = ["# Speed-accuracy trade study", "",
             "Regenerate: `seawall bench tradeoff --size full` (or `scripts/bench_tradeoff.py`);"
             " the plot is `tradeoff.png`, every point is a row of `tradeoff.csv`.", ""]
    if note:
        lines += [note, ""]
    lines += ["Errors are relative (validation metrics, `seawall.studies.validation`). Cost: CPU time"
              " (user + system, getrusage) of the 1-rank LAMMPS run, the Pareto axis: on a shared"
              " machine it is steadier than the wall time, which is listed too; *cost/sim-s/10k*"
              " = CPU seconds per simulated second per 10,000 particles; *particle-steps/s* ="
              " atoms x steps / LAMMPS loop time (wall: on the shared machine a fraction of a"
              " core's), *particle-steps / CPU s* the same per CPU second (an idle core's); *RSS* = max resident memory of the"
              " LAMMPS process (getrusage RUSAGE_CHILDREN in a fresh process per run), *LAMMPS mem* = its own"
              " 'Per MPI rank memory allocation' max. H = still-water depth (geometry.ds), so"
              " dx = H / (H/dx). A status other than ok is the run guard's stop cause.", ""]
    if presets:
        lines += ["## Presets (python/seawall/presets.py)", "",
                  "Chosen from the Pareto front of the surge-front case (the discretisation "
                  "error, the front against the finest run of its kernel, vs CPU time) "
                  f"among points with CFL <= {PRESET_LIMITS['cfl']}, Mach <= "
                  f"{PRESET_LIMITS['mach']} (the paper scene's spray, results/envelope.md) and "
                  f"h/dx >= {PRESET_LIMITS['h_over_dx_min']} (the wall-pressure reducer's wet "
                  "threshold needs it): at H/dx = "
                  + ", ".join(f"{v} ({k})" for k, v in PRESET_LEVELS.items())
                  + f" the cheapest front point within {100 * PRESET_TOLERANCE:g} % (relative) "
                  "of the level's smallest error. "
                  "Errors at the preset's scheme and H/dx in the other cases are listed where "
                  "measured.", "",
                  "| preset | H/dx | h/dx | kernel | CFL | Mach | front error vs finest | front "
                  "error vs experiment | P1 rise / plateau error | hydrostatic error | "
                  "cost/sim-s/10k [CPU s] | particle-steps / CPU s |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for name, r in presets.items():
            same = [o for o in rows if o.ok and o.H_over_dx == r.H_over_dx and
                    (o.h_over_dx, o.kernel, o.cfl, o.mach) == (r.h_over_dx, r.kernel, r.cfl, r.mach)]
            p1 = next((o for o in same if o.case == "p1"), None)
            hy = next((o for o in same if o.case == "hydrostatic"), None)
            lines.append(f"| {name} | {r.H_over_dx:g} | {r.h_over_dx:g} | {r.kernel} | {r.cfl:g}"
                         f" | {r.mach:g} | {_pct(r.err_front_self)} | {_pct(r.err_front)} | "
                         + (f"{_pct(p1.err_p1_rise)} / {_pct(p1.err_p1_plateau)}" if p1 else "-")
                         + f" | {_pct(hy.err_hydro) if hy else '-'} | "
                         f"{r.cost_per_sim_s_per_10k:.4g} | {_per_cpu(r):.3g} |")
        lines.append("")
    orders = order_table(rows)
    if orders:
        lines += ["## Convergence order", "",
                  "Least-squares slope of log(error) vs log(dx) over the dx levels at h/dx = "
                  f"{BASE['h_over_dx']}, CFL {BASE['cfl']}, Mach {BASE['mach']} "
                  "(`tradeoff.convergence_order`); error ~ dx^order. `err_front_self` is the "
                  "front against the finest run of the same kernel (H/dx = 160; discretisation "
                  "error alone); *Richardson on Z(T)* is the order from three levels at dx ratio "
                  "2 (`tradeoff.richardson_order`). A small or negative order against an "
                  "experiment means the error is no longer the discretisation's.", "",
                  "| case | metric | kernel | H/dx levels | errors | order |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for o in orders:
            lines.append(f"| {o['case']} | {o['metric']} | {o['kernel']} | "
                         f"{', '.join(map(str, o['levels']))} | "
                         f"{', '.join(_pct(e) for e in o['errors']) or '-'} | {o['order']:.2f} |")
        lines.append("")
    heads = {"front": ["error vs experiment", "error vs finest"], "p1": ["rise error", "plateau error", "rise (eq. 8)",
                                              "plateau (eq. 8)"],
             "hydrostatic": ["Shepard error", "eq. 8 error"],
             "seawall": ["peak force [N/m]", "mean force [N/m]", "peak error", "mean error"]}
    for case in CASES:
        sel = [r for r in rows if r.case == case]
        if not sel:
            continue
        lines += [f"## {case}", "", "| H/dx | dx [m] | h/dx | kernel | CFL | Mach | particles | "
                  "status | " + " | ".join(heads[case]) + " | CPU [s] | wall [s] | "
                  "particle-steps/s | particle-steps / CPU s | cost/sim-s/10k | RSS [MB] | "
                  "LAMMPS mem [MB] |",
                  "|" + " --- |" * (16 + len(heads[case]) - 1)]
        for r in sel:
            vals = {"front": [_pct(r.err_front), _pct(r.err_front_self)],
                    "p1": [_pct(r.err_p1_rise), _pct(r.err_p1_plateau),
                           _pct(r.err_p1_rise_alpha), _pct(r.err_p1_plateau_alpha)],
                    "hydrostatic": [_pct(r.err_hydro), _pct(r.err_hydro_alpha)],
                    "seawall": [f"{r.seawall_force_peak:.5g}", f"{r.seawall_force_mean:.5g}",
                                _pct(r.err_seawall_peak) if r is not reference_row(rows)
                                else "reference", _pct(r.err_seawall_mean)]}[case]
            status = r.status if r.ok else f"**{r.status}** at {r.t_reached:.3g} s"
            lines.append(f"| {r.H_over_dx:g} | {r.dx:.4g} | {r.h_over_dx:g} | {r.kernel} | "
                         f"{r.cfl:g} | {r.mach:g} | {r.particles} | {status} | "
                         + " | ".join(vals) + f" | {r.cpu_time_s:.1f} | {r.wall_time_s:.1f} | "
                         f"{r.particle_steps_per_s:.3g} | {_per_cpu(r):.3g} | "
                         f"{r.cost_per_sim_s_per_10k:.4g} | {r.maxrss_mb:.0f} | "
                         f"{r.lammps_mem_mb:.3g} |")
        lines.append("")
    path.write_text("\n".join(lines) + "\n")
    return path


def plot_tradeoff(rows: list[Row], path: Path, presets: dict[str, Row] | None = None) -> Path:
    """Error vs CPU time (Row.cost), one panel per metric; Pareto front drawn as a step line,
    guard stops as crosses on the panel's top edge, presets labelled on the front panel."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    metrics = [m for m in ERROR_LABELS
               if any(r.case == _case_of(m) for r in rows)]
    ncol = 3
    nrow = len(metrics) // ncol + 1  # one spare panel at least: the legend
    fig, grid = plt.subplots(nrow, ncol, figsize=(4.4 * ncol, 3.9 * nrow), squeeze=False)
    axes = [list(grid.flat)]
    markers = {1.0: "v", 1.3: "o", 1.6: "^"}
    colors = {"lucy": "#1f77b4", "cubic": "#d62728"}
    for ax, m in zip(axes[0], metrics):
        sel = [r for r in rows if r.case == _case_of(m)]
        good = [r for r in sel if r.ok and np.isfinite(r.error(m)) and r.error(m) > 0]
        for r in good:
            ax.scatter(r.cost, r.error(m), s=14 + 0.25 * r.H_over_dx,
                       marker=markers.get(r.h_over_dx, "s"), color=colors[r.kernel],
                       alpha=0.45 if (r.cfl, r.mach) != (BASE["cfl"], BASE["mach"]) else 0.9,
                       edgecolors="none")
        if good:
            mask = pareto_front([r.cost for r in good], [r.error(m) for r in good])
            front = sorted((r for r, k in zip(good, mask) if k), key=lambda r: r.cost)
            ax.step([r.cost for r in front], [r.error(m) for r in front], "k-", lw=0.8,
                    where="post", label="Pareto front")
            ax.scatter([r.cost for r in front], [r.error(m) for r in front], s=60,
                       facecolors="none", edgecolors="k", lw=0.8)
            for r in front:
                ax.annotate(f"{r.H_over_dx:g}", (r.cost, r.error(m)), fontsize=6,
                            xytext=(3, 3), textcoords="offset points")
            stopped = [r for r in sel if not r.ok]
            top = max(r.error(m) for r in good) * 1.5
            if stopped:
                ax.scatter([max(r.cost, 1e-3) for r in stopped], [top] * len(stopped),
                           marker="x", color="m", label="guard stop")
        if presets and m == PRESET_METRIC:
            names: dict[int, list[str]] = {}
            for name, r in presets.items():  # presets on the same point share one label
                names.setdefault(id(r), []).append(name)
            for r in {id(r): r for r in presets.values()}.values():
                ax.annotate(", ".join(names[id(r)]), (r.cost, r.error(m)), fontsize=8,
                            color="g", xytext=(-12, -14), textcoords="offset points",
                            weight="bold")
        xs = [r.cost for r in sel if np.isfinite(r.cost) and r.cost > 0]
        ys = [r.error(m) for r in good]
        if xs:  # explicit limits: one point alone would give a singular log axis
            ax.set_xlim(min(xs) / 2, max(xs) * 2)
        if ys:
            ax.set_ylim(min(ys) / 2, max(ys) * 3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        for axis in (ax.xaxis, ax.yaxis):  # minor labels of a short log range overlap
            axis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("CPU time of the run, 1 rank [s]")
        ax.set_ylabel("relative error")
        ax.set_title(ERROR_LABELS[m], fontsize=8)
        ax.grid(alpha=0.3, which="both")
    handles = [plt.Line2D([], [], color=c, marker="o", ls="", label=k) for k, c in colors.items()]
    handles += [plt.Line2D([], [], color="gray", marker=mk, ls="", label=f"h/dx {h:g}")
                for h, mk in markers.items()]
    handles += [plt.Line2D([], [], color="k", lw=0.8, label="Pareto front (label: H/dx)"),
                plt.Line2D([], [], color="m", marker="x", ls="", label="guard stop"),
                plt.Line2D([], [], color="gray", marker="o", alpha=0.4, ls="",
                           label="CFL/Mach off base (faint)")]
    spare = axes[0][len(metrics):]
    for ax in spare:
        ax.axis("off")
    spare[0].legend(handles=handles, fontsize=8, loc="center")
    fig.suptitle("Speed-accuracy trade (marker size ~ H/dx); the presets (green) are points "
                 "of the measured front of the 'vs finest' panel (results/tradeoff.md)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _case_of(metric: str) -> str:
    return {"err_front": "front", "err_front_self": "front", "err_p1_rise": "p1", "err_p1_plateau": "p1",
            "err_hydro": "hydrostatic", "err_seawall_peak": "seawall"}[metric]


# ------------------------------------------------------------------------------------------
# driver
# ------------------------------------------------------------------------------------------

ROW_JSON = "tradeoff_row.json"


def _spawn(cmd: list[str]) -> int:
    return subprocess.run(cmd).returncode


def _run_isolated(p: Point, out_dir: Path) -> Row:
    """run_point in a fresh Python process (`python -m seawall.studies.tradeoff`): its
    RUSAGE_CHILDREN then holds this run's LAMMPS process alone."""
    rc = _spawn([sys.executable, "-m", "seawall.studies.tradeoff", json.dumps(asdict(p)), str(out_dir)])
    done = Path(out_dir) / p.label / ROW_JSON
    if rc == 0 and done.is_file():
        return Row(**json.loads(done.read_text()))
    # a worker that died (killed, out of memory) is a data point too; the sweep goes on
    scene, nan = point_scene(p), math.nan
    return Row(p.case, p.H_over_dx, scene.resolution.dx, p.h_over_dx, p.kernel, p.cfl, p.mach,
               scene.time.t_end, geometry.particle_counts(scene)["total"], "error", nan,
               f"worker exited with code {rc}", nan, nan, 0, nan, nan, nan, nan,
               nan, 0.0)


def run_points(points: list[Point], out_dir: Path, workers: int = 2,
               reuse: bool = False) -> list[Row]:
    """Every point in its own process, `workers` at once, the most expensive first so the
    pool ends together. reuse: a point whose run directory holds a finished row (an
    interrupted sweep) is read, not run again."""
    rows: dict[Point, Row] = {}
    for p in points:
        done = Path(out_dir) / p.label / ROW_JSON
        if reuse and done.is_file():
            rows[p] = Row(**json.loads(done.read_text()))
    order = sorted((p for p in points if p not in rows), key=_estimated_cost, reverse=True)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        rows.update(zip(order, pool.map(lambda p: _run_isolated(p, out_dir), order)))
    return [rows[p] for p in points]


def _estimated_cost(p: Point) -> float:
    s = point_scene(p)
    d = derived(s)
    return geometry.estimated_particle_count(s) * d["n_steps"] * p.h_over_dx ** 2


def tradeoff(size: str = "full", out_dir: Path | str = "runs/tradeoff",
             results_dir: Path | str | None = None, workers: int = 2,
             points: list[Point] | None = None,
             reuse: bool = False) -> tuple[list[Path], list[Row]]:
    """Run the sweep, write tradeoff.{csv,md,png} into results_dir (default out_dir);
    reuse: keep the finished points of an interrupted sweep in out_dir (run_points)."""
    out_dir = Path(out_dir)
    results_dir = Path(results_dir) if results_dir is not None else out_dir
    out_dir.mkdir(parents=True, exist_ok=True)
    results_dir.mkdir(parents=True, exist_ok=True)
    points = sweep_points(size) if points is None else points
    load = os.getloadavg()[0]
    start = time.perf_counter()
    rows = run_points(points, out_dir, workers, reuse)
    for p, r in zip(points, rows):  # rows of an older sweep lack the front curve
        if r.case == "front" and r.ok and not r.front_Z:
            _front(r, out_dir / p.label, point_scene(p))
    note = (f"Measured with {workers} runs at once (1 rank each) on a machine shared with "
            f"other jobs (1-min load average {load:.2f} at the start, "
            f"{os.getloadavg()[0]:.2f} at the end); the sweep took "
            f"{(time.perf_counter() - start) / 60:.1f} min. Wall times are noisy; compare ratios.")
    csv_path = write_csv(rows, results_dir / "tradeoff.csv")
    return [csv_path, *render(csv_path, note)], read_csv(csv_path)


def render(csv_path: Path | str, note: str = "") -> list[Path]:
    """tradeoff.md and tradeoff.png next to a tradeoff.csv, from the CSV alone (seawall
    errors against the reference, the Pareto fronts, the presets, the orders)."""
    csv_path = Path(csv_path)
    rows = read_csv(csv_path)
    seawall_self_errors(rows)
    front_self_errors(rows)
    write_csv(rows, csv_path)
    try:
        presets = choose_presets(rows)
    except ValueError:  # no stable front point within the limits (e.g. a partial sweep)
        presets = None
    return [write_markdown(rows, csv_path.with_suffix(".md"), presets, note),
            plot_tradeoff(rows, csv_path.with_suffix(".png"), presets)]


def _main(argv: list[str]) -> int:
    """`python -m seawall.studies.tradeoff POINT_JSON OUT_DIR`: one point, its row as JSON."""
    p = Point(**json.loads(argv[0]))
    row = run_point(p, Path(argv[1]))
    (Path(argv[1]) / p.label / ROW_JSON).write_text(json.dumps(asdict(row)) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(_main(sys.argv[1:]))
