#!/usr/bin/env python3
"""Cost of the damping zone ([damping], fix wave/damping) in % of the loop time: the
calibration flume's first N steps with no zone, with fix wave/damping (wave.in's zone) and
with the same force from fix addforce and atom-style variables on a block region (wave.in's
zone before the plugin fix), alternated R times, each from a fresh LAMMPS instance in this
process (1 rank) after wave.in's set-up; medians of the wall-clock and CPU times of `run N`.

    .venv/bin/python scripts/bench_damping.py [--dx 0.2] [--steps 4000] [--repeats 3]

Writes results/damping_zone.md. Read the ratios against the spread of the repeats.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from seawall.run.pipeline import write_paddle_table
from seawall.run.rundir import RunDir
from seawall.run.runtime import open_lammps
from seawall.run.wave_vars import lammps_vars
from seawall.scene import geometry, load_scene

ROOT = Path(__file__).resolve().parents[1]
SCENE = ROOT / "inputs" / "scenes" / "jonswap_calibration.toml"


def addforce_zone(scene) -> str:
    """The zone as LAMMPS' own fix addforce with atom-style variables (the former wave.in)."""
    x1, length, rate = geometry.x_wall(scene), scene.damping.length, scene.damping.rate
    x0 = x1 - length
    return f"""unfix damping
region damp_zone block {x0!r} {x1!r} INF INF INF INF units box
variable damp_s atom ((x-{x0!r})/{length!r})^2
variable damp_fx atom -mass*{rate!r}*v_damp_s*vx
variable damp_fy atom -mass*{rate!r}*v_damp_s*vy
fix damping fluid addforce v_damp_fx v_damp_fy 0.0 region damp_zone
"""


MODES = {"no zone": lambda scene: "unfix damping\n",
         "fix wave/damping": lambda scene: "",
         "fix addforce, atom variables": addforce_zone}


def timed_run(scene, steps: int, commands: str, cwd: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of `run steps` after wave.in's set-up and `commands`."""
    args = [a for k, v in {**lammps_vars(scene), "wavedir": "wave", "run_steps": "0",
                           "snap_every": "0", "restart_every": "0"}.items()
            for a in ("-var", k, str(v))]
    here = os.getcwd()
    os.chdir(cwd)
    lmp = open_lammps(["-log", "none", "-screen", "none", "-nocite", *args])
    try:
        lmp.file("wave.in")
        lmp.commands_string(commands)
        wall, cpu = time.perf_counter(), time.process_time()
        lmp.command(f"run {steps}")
        return time.perf_counter() - wall, time.process_time() - cpu
    finally:
        lmp.close()
        os.chdir(here)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.2)
    ap.add_argument("--steps", type=int, default=4000)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    scene = load_scene(SCENE).replace({"resolution.dx": args.dx})
    wall: dict[str, list[float]] = {m: [] for m in MODES}
    cpu: dict[str, list[float]] = {m: [] for m in MODES}
    with tempfile.TemporaryDirectory() as tmp:
        shutil.copytree(ROOT / "inputs" / "wave", Path(tmp) / "wave")
        shutil.copyfile(ROOT / "inputs" / "wave.in", Path(tmp) / "wave.in")
        write_paddle_table(scene, RunDir(tmp))
        for _ in range(args.repeats):
            for mode, commands in MODES.items():
                w, c = timed_run(scene, args.steps, commands(scene), Path(tmp))
                wall[mode].append(w)
                cpu[mode].append(c)
                print(f"{mode}: {w:.2f} s wall, {c:.2f} s CPU", flush=True)
    off_wall, off_cpu = statistics.median(wall["no zone"]), statistics.median(cpu["no zone"])
    n = geometry.particle_counts(scene)
    lines = [f"# Damping-zone cost, {SCENE.stem} at dx = {args.dx} m ({n['total']} particles, "
             f"{scene.damping.length} m zone at {scene.damping.rate} 1/s), {args.steps} steps "
             f"on 1 rank, {args.repeats} alternated repeats", "",
             f"`{Path(__file__).relative_to(ROOT)} --dx {args.dx} --steps {args.steps} "
             f"--repeats {args.repeats}`", "",
             "| zone | median loop time [s] | min-max [s] | vs no zone (wall) | "
             "median CPU time [s] | vs no zone (CPU) |", "| --- | --- | --- | --- | --- | --- |"]
    for mode in MODES:
        w, c = statistics.median(wall[mode]), statistics.median(cpu[mode])
        lines.append(f"| {mode} | {w:.2f} | {min(wall[mode]):.2f}-{max(wall[mode]):.2f} | "
                     f"{100 * (w / off_wall - 1):+.1f} % | {c:.2f} | "
                     f"{100 * (c / off_cpu - 1):+.1f} % |")
    lines += ["", "Each run starts from wave.in's set-up in a fresh LAMMPS instance; the times "
              "are of `run N` alone. The two zones give the same forces to round-off "
              "(tests/lammps_plugins/test_fix_wave_damping.py)."]
    out = ROOT / "results" / "damping_zone.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
