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

The metrics are seawall.studies.metrics' (the validation's, with the same windows); the cost is the CPU time of the 1-rank LAMMPS run (getrusage; steadier than the
wall time on a shared machine, both are kept), particle-steps/s from LAMMPS' "Loop time"
line, and the memory peak as the max RSS of the LAMMPS process
(getrusage(RUSAGE_CHILDREN) in a fresh Python process per point, so runs do not mask each
other), with LAMMPS' own "Per MPI rank memory allocation" max beside it. A run stopped by the
run guard (fix sph/guard) is a data point: its status is the guard's cause.

Output (results_dir): tradeoff.csv (one row per point), tradeoff.md (tables, convergence
orders, presets) and tradeoff.png (error vs CPU time per metric, the Pareto front marked,
the presets labelled). The presets draft / standard / fine are picked from the Pareto front
of the surge front's discretisation error by :func:`choose_presets`; python/seawall/scene/presets.py
holds the chosen numbers (tests/scene/test_presets.py checks them against results/tradeoff.csv).

Modules: points (Point, Row, the sweep's points and scenes), sweep (running a point, its
metrics), analysis (errors against the finest runs, Pareto front, orders, presets), files
(CSV, Markdown, PNG). A new case is a scene in points.CASE_SCENES, a measure_* function in
sweep.METRICS and its Row fields; a new error metric a Row field and an ERROR_LABELS entry.
"""

from __future__ import annotations

from __future__ import annotations

import os
import time
from pathlib import Path

from seawall.studies.tradeoff.analysis import (PRESET_LEVELS, PRESET_LIMITS, PRESET_METRIC,
                                               choose_presets, convergence_order,
                                               front_self_errors, order_table, pareto_front,
                                               preset_candidates, reference_row,
                                               richardson_order, seawall_self_errors)
from seawall.studies.tradeoff.files import plot_tradeoff, read_csv, write_csv, write_markdown
from seawall.studies.tradeoff.points import (BASE, CASES, CSV_COLUMNS, KERNELS, Point, Row,
                                             point_scene, sweep_points)
from seawall.studies.tradeoff.sweep import measure_front, run_point, run_points

__all__ = ["BASE", "CASES", "CSV_COLUMNS", "KERNELS", "PRESET_LEVELS", "PRESET_LIMITS",
           "PRESET_METRIC", "Point", "Row", "choose_presets", "convergence_order",
           "front_self_errors", "order_table", "pareto_front", "plot_tradeoff", "point_scene",
           "preset_candidates", "read_csv", "reference_row", "render", "richardson_order",
           "run_point", "run_points", "seawall_self_errors", "sweep_points", "tradeoff",
           "write_csv", "write_markdown"]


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
            measure_front(r, out_dir / p.label, point_scene(p))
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
