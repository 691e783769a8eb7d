"""The SPH-vs-VOF report's files: report.md, referee.md (in the validation report's format),
summary.json and summary.csv."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from seawall.studies.harness import CaseReport
from seawall.studies.report import METRIC_HEADER, Markdown, metric_cells
from seawall.studies.validation import write_report as write_validation_report
from seawall.studies.vof.runs import cpu_seconds


def write_referee(reps: list[CaseReport], path: Path, size: str) -> Path:
    """referee.md: the validation report of the VOF dam breaks, its header this report's."""
    text = write_validation_report(reps, path, size).read_text().split("\n")
    # validation's header names its own command; "particles" are the mesh's cells here
    path.write_text("\n".join(
        [f"# VOF referee: interFoam dam breaks at the validation's `{size}` size", "",
         "Regenerate: `seawall foam --report` (the format of `seawall validate`; "
         "\"particles\" = cells, wall time = interFoam's clock time)."] + text[3:]))
    return path


def write_summary(out_dir: Path, reps: list[CaseReport], comparisons: list[CaseReport],
                  timing: dict, size: str, wall_time: float) -> None:
    """summary.json (every number, the runs' costs) and summary.csv (case, metric, value,
    unit)."""
    summary = {"referee": {r.name: {"dx": r.dx, "cells": r.particles, "wall_time_s": r.wall_time,
                                    "metrics": [m.__dict__ for m in r.metrics]} for r in reps},
               "seawall": {c.name: {"metrics": c.values(), "units": c.units()}
                           for c in comparisons},
               "wall_time": timing, "size": size, "report_wall_time_s": wall_time}
    (out_dir / "summary.json").write_text(json.dumps(summary, indent=2, default=str) + "\n")
    with open(out_dir / "summary.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["case", "metric", "value", "unit"])
        for r in [*reps, *comparisons]:
            for m in r.metrics:
                w.writerow([r.name, m.name, f"{m.value:.6g}", m.unit])


def _loads(la) -> str:
    return "/".join(f"{x:.1f}" for x in la) if la else "?"


def write_markdown(path: Path, reps: list[CaseReport], comparisons: list[CaseReport],
                   timing: dict, size: str, *, sph_dx: float, vof_cell: dict) -> Path:
    """report.md: the referee's metrics, then a section a seawall scene."""
    doc = Markdown(
        "# Cross-check: SPH (LAMMPS) against VOF (OpenFOAM interFoam)", "",
        "Regenerate: `seawall foam --report` (runs what is missing under runs/foam/, reuses "
        "the rest; `make demo` provides the paper scene's SPH run). SPH at dx = "
        f"{sph_dx:g} m, VOF cells " + ", ".join(f"{k} {v:g} m" for k, v in vof_cell.items())
        + " (see VOF_CELL in python/seawall/studies/vof/__init__.py for why), 40 s; the VOF "
        "mesh follows the 1:20 bed (python/seawall/foam/mesh.py).", "",
        "## 1. The referee: VOF dam breaks", "",
        f"Resolution: the SPH validation's `{size}` size (cell = its dx). Metrics as in "
        "`seawall validate` ([referee.md](referee.md)).", "")
    doc.table(("case", *METRIC_HEADER),
              ([f"{r.title} (cell {r.dx:g} m, {r.particles} cells, {r.wall_time:.0f} s)",
                *metric_cells(m)] for r in reps for m in r.metrics)).add("")
    for r in reps:
        doc.bullets(r.notes).images(r.figures)
    doc.add("")
    for k, c in enumerate(comparisons, start=2):
        doc.add(f"## {k}. {c.name}", "")
        doc.table(("quantity", "value"), ([m.name, f"{m.value:.4g} {m.unit}"]
                                          for m in c.metrics))
        doc.add("").bullets(c.notes)
        doc.add(*_costs(timing[c.name]))
        doc.add("").images(c.figures).add("")
    return doc.write(path)


def _costs(t: dict) -> list[str]:
    """The lines on what each code's run cost (none when either log is missing)."""
    s, v = t["sph"], t["vof"]
    if not (s and v):
        return []
    cpu_s, cpu_v = cpu_seconds(s, v)
    return [f"- wall time: SPH (LAMMPS, `{t['sph_run']}`) loop {s['loop_time_s']:.0f} s "
            f"for {s['steps']} steps on {s['ranks']} ranks ({s['cpu_use_percent']}% CPU "
            f"use); VOF (interFoam, `{t['vof_run']}`) clock {v.get('clock_time_s', 0):.0f}"
            f" s, execution (CPU) {v.get('execution_time_s', 0):.0f} s for {v['steps']} "
            f"steps, {v['cells']} cells on {v['ranks']} rank(s) (1/5/15-min load averages "
            f"of the 2-core machine at its start {_loads(v['load_average_start'])}, "
            f"end {_loads(v['load_average_end'])})",
            f"- CPU time (less sensitive to the load than clock time): SPH {cpu_s:.0f} "
            f"core-s (loop x ranks x CPU use), VOF {cpu_v:.0f} core-s (execution time x "
            f"ranks): VOF / SPH = {cpu_v / cpu_s:.2f}"]
