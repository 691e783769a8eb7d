#!/usr/bin/env python3
"""Cost of the run guard (fix sph/guard, all checks incl. the density-noise bound) in % of
the step time: the paper scene's first N steps with the guard off, checking every 10 steps
(wave.in's default) and every step, alternated R times; medians of the CPU time of the LAMMPS
processes (user + system, from the rusage of the finished children: on a shared machine the
wall-clock loop time mostly measures the other jobs) and of the loop times.

    .venv/bin/python scripts/bench_guard.py [--dx 0.1] [--steps 3000] [--repeats 3] [--np 1]

Writes results/bench_guard.md. On a shared machine the spread of the repeats is printed with
the medians: read the overhead against it.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import tempfile
from pathlib import Path

from seawall.run.lammps import run_lammps
from seawall.run.log import parse_timing
from seawall.run.pipeline import wave_input
from seawall.run.wave_vars import lammps_vars
from seawall.scene import geometry, load_scene

ROOT = Path(__file__).resolve().parents[1]
MODES = {"off": {"guard": 0}, "every 10 steps": {"guard": 1, "guard_every": 10},
         "every step": {"guard": 1, "guard_every": 1}}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--np", type=int, default=1)
    args = ap.parse_args()
    scene = load_scene(ROOT / "inputs" / "scenes" / "seawall_paper.toml").replace(
        {"resolution.dx": args.dx})
    base = {**lammps_vars(scene), "run_steps": args.steps, "snap_every": 0, "restart_every": 0}
    times: dict[str, list[float]] = {m: [] for m in MODES}
    cpu: dict[str, list[float]] = {m: [] for m in MODES}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for mode, extra in MODES.items():
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                run = run_lammps(input=wave_input(), cwd=Path(tmp) / f"{r}_{extra.get('guard_every', 0)}",
                                 ranks=args.np, variables={**base, **extra})
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                cpu[mode].append(after.ru_utime + after.ru_stime
                                 - before.ru_utime - before.ru_stime)
                times[mode].append(parse_timing(run.log.read_text())[-1].loop_time)
    off = statistics.median(times["off"])
    cpu_off = statistics.median(cpu["off"])
    n = geometry.particle_counts(scene)["total"]
    lines = [f"# Run-guard overhead, paper scene dx = {args.dx} m ({n} particles), "
             f"{args.steps} steps on {args.np} rank(s), {args.repeats} alternated repeats", "",
             f"`{Path(__file__).relative_to(ROOT)} --dx {args.dx} --steps {args.steps} "
             f"--repeats {args.repeats} --np {args.np}`", "",
             "| guard | median CPU time [s] | min-max [s] | overhead vs off (CPU) | "
             "median loop time [s] | overhead vs off (wall) |",
             "| --- | --- | --- | --- | --- | --- |"]
    for mode, ts in times.items():
        med, c = statistics.median(ts), statistics.median(cpu[mode])
        lines.append(f"| {mode} | {c:.3f} | {min(cpu[mode]):.3f}-{max(cpu[mode]):.3f} | "
                     f"{100 * (c / cpu_off - 1):+.1f} % | {med:.3f} | "
                     f"{100 * (med / off - 1):+.1f} % |")
    lines += ["", "CPU time includes the set-up (atoms built in LAMMPS) and the process start, "
              "the same for every mode."]
    out = ROOT / "results" / "bench_guard.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
