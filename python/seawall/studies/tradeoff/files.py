"""The trade study's files: tradeoff.csv (a row a point), tradeoff.md (tables, convergence
orders, presets) and tradeoff.png (error vs CPU time per metric, the Pareto fronts)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.studies import report
from seawall.studies.report import Markdown, pct
from seawall.studies.tradeoff.analysis import (PRESET_LEVELS, PRESET_LIMITS, PRESET_METRIC,
                                               PRESET_TOLERANCE, order_table, pareto_front,
                                               reference_row)
from seawall.studies.tradeoff.points import BASE, CASES, ERROR_LABELS, Row


def write_csv(rows: list[Row], path: Path) -> Path:
    """tradeoff.csv: a row a point, floats to 6 significant digits."""
    return report.write_csv(path, rows, cls=Row, float_format=".6g")


def read_csv(path: Path | str) -> list[Row]:
    """The rows of a tradeoff.csv; ValueError naming the columns it lacks."""
    return report.read_csv(path, Row)


def _per_cpu(r: Row) -> float:
    """Particle-steps per CPU second: the throughput of one idle core."""
    return r.particles * r.steps / r.cpu_time_s if r.steps and r.cpu_time_s > 0 else math.nan


def write_markdown(rows: list[Row], path: Path, presets: dict[str, Row] | None,
                   note: str = "") -> Path:
    """tradeoff.md: how it was measured, the presets, the convergence orders, a table a case."""
    doc = Markdown("# Speed-accuracy trade study", "",
                   "Regenerate: `seawall bench tradeoff --size full` (or "
                   "`scripts/bench_tradeoff.py`); the plot is `tradeoff.png`, every point is a "
                   "row of `tradeoff.csv`.", "")
    if note:
        doc.add(note, "")
    doc.add("Errors are relative (the metrics of `seawall.studies.metrics`). Cost: CPU time"
            " (user + system, getrusage) of the 1-rank LAMMPS run, the Pareto axis: on a shared"
            " machine it is steadier than the wall time, which is listed too; *cost/sim-s/10k*"
            " = CPU seconds per simulated second per 10,000 particles; *particle-steps/s* ="
            " atoms x steps / LAMMPS loop time (wall: on the shared machine a fraction of a"
            " core's), *particle-steps / CPU s* the same per CPU second (an idle core's); *RSS*"
            " = max resident memory of the LAMMPS process (getrusage RUSAGE_CHILDREN in a fresh"
            " process per run), *LAMMPS mem* = its own 'Per MPI rank memory allocation' max."
            " H = still-water depth (geometry.ds), so dx = H / (H/dx). A status other than ok"
            " is the run guard's stop cause.", "")
    if presets:
        _presets_section(doc, rows, presets)
    _orders_section(doc, rows)
    for case in CASES:
        sel = [r for r in rows if r.case == case]
        if sel:
            _case_section(doc, rows, case, sel)
    return doc.write(path)


def _presets_section(doc: Markdown, rows: list[Row], presets: dict[str, Row]) -> None:
    doc.add("## Presets (python/seawall/scene/presets.py)", "",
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
            "measured.", "")
    cells = []
    for name, r in presets.items():
        same = [o for o in rows if o.ok and o.H_over_dx == r.H_over_dx and
                (o.h_over_dx, o.kernel, o.cfl, o.mach) == (r.h_over_dx, r.kernel, r.cfl, r.mach)]
        p1 = next((o for o in same if o.case == "p1"), None)
        hy = next((o for o in same if o.case == "hydrostatic"), None)
        cells.append([name, f"{r.H_over_dx:g}", f"{r.h_over_dx:g}", r.kernel, f"{r.cfl:g}",
                      f"{r.mach:g}", pct(r.err_front_self), pct(r.err_front),
                      f"{pct(p1.err_p1_rise)} / {pct(p1.err_p1_plateau)}" if p1 else "-",
                      pct(hy.err_hydro) if hy else "-", f"{r.cost_per_sim_s_per_10k:.4g}",
                      f"{_per_cpu(r):.3g}"])
    doc.table(["preset", "H/dx", "h/dx", "kernel", "CFL", "Mach", "front error vs finest",
               "front error vs experiment", "P1 rise / plateau error", "hydrostatic error",
               "cost/sim-s/10k [CPU s]", "particle-steps / CPU s"], cells).add("")


def _orders_section(doc: Markdown, rows: list[Row]) -> None:
    orders = order_table(rows)
    if not orders:
        return
    doc.add("## Convergence order", "",
            "Least-squares slope of log(error) vs log(dx) over the dx levels at h/dx = "
            f"{BASE['h_over_dx']}, CFL {BASE['cfl']}, Mach {BASE['mach']} "
            "(`tradeoff.convergence_order`); error ~ dx^order. `err_front_self` is the "
            "front against the finest run of the same kernel (H/dx = 160; discretisation "
            "error alone); *Richardson on Z(T)* is the order from three levels at dx ratio "
            "2 (`tradeoff.richardson_order`). A small or negative order against an "
            "experiment means the error is no longer the discretisation's.", "")
    doc.table(["case", "metric", "kernel", "H/dx levels", "errors", "order"],
              ([o["case"], o["metric"], o["kernel"], ", ".join(map(str, o["levels"])),
                ", ".join(pct(e) for e in o["errors"]) or "-", f"{o['order']:.2f}"]
               for o in orders)).add("")


_CASE_HEADS = {"front": ["error vs experiment", "error vs finest"],
               "p1": ["rise error", "plateau error", "rise (eq. 8)", "plateau (eq. 8)"],
               "hydrostatic": ["Shepard error", "eq. 8 error"],
               "seawall": ["peak force [N/m]", "mean force [N/m]", "peak error", "mean error"]}


def _case_values(r: Row, case: str, reference: Row | None) -> list[str]:
    if case == "front":
        return [pct(r.err_front), pct(r.err_front_self)]
    if case == "p1":
        return [pct(r.err_p1_rise), pct(r.err_p1_plateau), pct(r.err_p1_rise_alpha),
                pct(r.err_p1_plateau_alpha)]
    if case == "hydrostatic":
        return [pct(r.err_hydro), pct(r.err_hydro_alpha)]
    return [f"{r.seawall_force_peak:.5g}", f"{r.seawall_force_mean:.5g}",
            pct(r.err_seawall_peak) if r is not reference else "reference",
            pct(r.err_seawall_mean)]


def _case_section(doc: Markdown, rows: list[Row], case: str, sel: list[Row]) -> None:
    reference = reference_row(rows)
    cells = []
    for r in sel:
        status = r.status if r.ok else f"**{r.status}** at {r.t_reached:.3g} s"
        cells.append([f"{r.H_over_dx:g}", f"{r.dx:.4g}", f"{r.h_over_dx:g}", r.kernel,
                      f"{r.cfl:g}", f"{r.mach:g}", str(r.particles), status,
                      *_case_values(r, case, reference), f"{r.cpu_time_s:.1f}",
                      f"{r.wall_time_s:.1f}", f"{r.particle_steps_per_s:.3g}",
                      f"{_per_cpu(r):.3g}", f"{r.cost_per_sim_s_per_10k:.4g}",
                      f"{r.maxrss_mb:.0f}", f"{r.lammps_mem_mb:.3g}"])
    doc.add(f"## {case}", "")
    doc.table(["H/dx", "dx [m]", "h/dx", "kernel", "CFL", "Mach", "particles", "status",
               *_CASE_HEADS[case], "CPU [s]", "wall [s]", "particle-steps/s",
               "particle-steps / CPU s", "cost/sim-s/10k", "RSS [MB]", "LAMMPS mem [MB]"],
              cells).add("")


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

