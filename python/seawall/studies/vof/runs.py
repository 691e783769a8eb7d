"""The runs the SPH-vs-VOF comparison needs: reused when their results.h5 holds the wanted
scene, made otherwise; and what each cost (LAMMPS' and interFoam's logs)."""

from __future__ import annotations

import json
from pathlib import Path

from seawall.foam import reader
from seawall.foam.case import FOAM_JSON, RESULTS_H5
from seawall.run.log import parse_timing
from seawall.run import rundir
from seawall.run.rundir import LOG, RUN_JSON
from seawall.scene import Scene

DEMO_DIR = Path("runs/demo")


def same_scene(path: Path, scene: Scene) -> bool:
    """Does the run directory's foam.json / run.json hold this scene (seawall.run.rundir.
    same_scene: read back through the scene loader)?"""
    for name in (FOAM_JSON, RUN_JSON):
        meta = path / name
        if meta.is_file():
            try:
                return rundir.same_scene(json.loads(meta.read_text())["scene"], scene)
            except (ValueError, KeyError):
                return False
    return False


def vof_run(scene: Scene, run_dir: Path, *, ranks: int, log=print) -> Path:
    """results.h5 of the interFoam run of `scene` in run_dir on `ranks` ranks (made unless
    already there)."""
    from seawall.foam.run import run_foam

    h5 = run_dir / RESULTS_H5
    if h5.is_file() and same_scene(run_dir, scene):
        log(f"reusing VOF run {run_dir}")
        return h5
    log(f"interFoam: {scene.name} (cell {scene.resolution.dx:g} m, {scene.time.t_end:g} s) -> "
        f"{run_dir} on {ranks} rank(s)")
    return run_foam(scene, run_dir, ranks=ranks).results


def sph_run(scene: Scene, run_dir: Path, *, ranks: int, log=print) -> Path:
    """results.h5 of the SPH run of `scene` on `ranks` ranks (runs/demo when it is that run,
    else run_dir)."""
    from seawall.reduce.reduction import reduce_run
    from seawall.run.pipeline import run_scene

    for cand in (DEMO_DIR, run_dir):
        if (cand / "results.h5").is_file() and same_scene(cand, scene):
            log(f"reusing SPH run {cand}")
            return cand / "results.h5"
    log(f"LAMMPS: {scene.name} (dx {scene.resolution.dx:g} m) -> {run_dir} on {ranks} rank(s)")
    run_scene(scene.replace({"run.ranks": ranks}) if scene.run.ranks != ranks else scene,
              run_dir, overwrite=True)
    return reduce_run(run_dir)


def sph_wall_time(run_dir: Path) -> dict:
    """LAMMPS' loop time [s], ranks, steps and CPU use [%] of a run's last `run`
    (log.lammps); empty if it finished none."""
    runs = parse_timing((run_dir / LOG).read_text(errors="replace"))
    if not runs:
        return {}
    last = runs[-1]
    return {"loop_time_s": last.loop_time, "ranks": last.procs, "steps": last.steps,
            "cpu_use_percent": last.cpu_use}


def vof_wall_time(run_dir: Path) -> dict:
    """interFoam's step count, cells, ranks and load averages (foam.json), and its clock and
    execution (CPU, per rank) time [s] (its log)."""
    times = reader.solver_times((run_dir / reader.LOG).read_text(errors="replace"))
    meta = json.loads((run_dir / FOAM_JSON).read_text())
    out = {"steps": times.pop("steps"), "cells": meta["mesh"]["n_cells"], "ranks": meta["np"],
           "load_average_start": meta.get("load_average_start"),
           "load_average_end": meta.get("load_average_end")}
    return {**out, **times}


def vof_volume_change(run_dir: Path) -> float:
    """Relative change of the water volume over an interFoam run [-] (reader.volume_change of
    its log); the SPH particle count is fixed."""
    return reader.volume_change((Path(run_dir) / reader.LOG).read_text(errors="replace"))


def cpu_seconds(sph: dict, vof: dict) -> tuple[float, float]:
    """Core-seconds of both codes: LAMMPS loop time x ranks x CPU use; interFoam's execution
    (CPU) time x ranks."""
    cpu_s = sph["loop_time_s"] * sph["ranks"] * (sph.get("cpu_use_percent") or 100.0) / 100.0
    return cpu_s, vof.get("execution_time_s", float("nan")) * vof["ranks"]
