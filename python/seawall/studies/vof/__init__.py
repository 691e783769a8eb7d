"""The SPH-vs-VOF comparison report: `seawall foam --report` -> results/foam/report.md.

1. The referee first: the VOF dam breaks (dambreak_buchner, dambreak_martin_moyce) against
   Buchner's P1 and the Martin & Moyce front with the validation's metrics
   (seawall.studies.metrics, validation.dambreak.p1_metrics; the report of that part is
   referee.md, in the validation report's format): module referee.
2. The two seawall scenes (the paper's and the regular non-breaking one) in both codes at
   the same resolution (dx = cell = 0.1 m, 40 s): free surface at 20 s, wall-pressure
   profiles at 10/20/30/40 s with hydrostatic, wall force against time; RMS differences of
   the free-surface elevation next to the wall and mid-flume, of the wall-pressure profiles
   at the four times, and the peak wall forces: modules compare and figures.

Runs live under runs/foam/ (not committed) and are reused when their results.h5 exists and
their scene is the wanted one (module runs); the paper scene's SPH run is runs/demo (`make
demo`) when it is that scene at dx 0.1 m.  Only the report, PNGs and summary.{json,csv} go to
results/foam/ (module files).
"""

from __future__ import annotations

import time
from pathlib import Path

from seawall.scene import Scene, load_scene
from seawall.studies.validation.common import scene_file
from seawall.studies.vof.compare import compare
from seawall.studies.vof.files import write_markdown, write_referee, write_summary
from seawall.studies.vof.referee import referee
from seawall.studies.vof.runs import sph_run, sph_wall_time, vof_run, vof_wall_time

__all__ = ["SEAWALL_DX", "SEAWALL_SCENES", "VOF_CELL", "compare", "referee", "seawall_scene",
           "write_report"]

SEAWALL_SCENES = ("seawall_paper", "seawall_regular")
SEAWALL_DX = 0.1          # m: SPH dx of the cross-check (runs/demo's)
# VOF cell [m] per scene: the regular scene at the SPH's 0.1 m; the paper scene at 0.2 m
# because at 0.1 m its paddle's jets in the first cell column cut interFoam's Courant time
# step several-fold within seconds: 40 s would take hours on the shared machine
VOF_CELL = {"seawall_paper": 0.2, "seawall_regular": 0.1}


def seawall_scene(name: str, dx: float = SEAWALL_DX) -> Scene:
    return load_scene(scene_file(name)).replace({"resolution.dx": dx})


def write_report(out_dir: Path | str = "results/foam", runs: Path | str = "runs/foam", *,
                 size: str = "full", ranks: int = 2, foam_ranks: int = 1,
                 scenes=SEAWALL_SCENES, log=print) -> Path:
    """Run what is missing, compare, and write out_dir/report.md (+ referee.md, PNGs,
    summary.json, summary.csv).  ranks: LAMMPS ranks; foam_ranks: interFoam ranks (1: on a
    shared machine Open MPI's busy-waiting makes 2 ranks slower than 1)."""
    out_dir, runs = Path(out_dir), Path(runs)
    out_dir.mkdir(parents=True, exist_ok=True)
    runs.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    reps = referee(size, runs, out_dir, ranks=foam_ranks, log=log)
    write_referee(reps, out_dir / "referee.md", size)
    comparisons, timing = [], {}
    for name in scenes:
        scene = seawall_scene(name)
        vof_dir, sph_dir = runs / f"vof_{name}", runs / f"sph_{name}"
        vof_h5 = vof_run(seawall_scene(name, VOF_CELL.get(name, SEAWALL_DX)), vof_dir,
                         ranks=foam_ranks, log=log)
        sph_h5 = sph_run(scene, sph_dir, ranks=ranks, log=log)
        comparisons.append(compare(scene, sph_h5, vof_h5, out_dir))
        timing[name] = {"sph": sph_wall_time(Path(sph_h5).parent),
                        "vof": vof_wall_time(vof_dir), "sph_run": str(Path(sph_h5).parent),
                        "vof_run": str(vof_dir)}
    write_summary(out_dir, reps, comparisons, timing, size, time.perf_counter() - start)
    return write_markdown(out_dir / "report.md", reps, comparisons, timing, size,
                          sph_dx=SEAWALL_DX, vof_cell=VOF_CELL)
