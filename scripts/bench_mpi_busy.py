#!/usr/bin/env python3
"""Two MPI ranks when another process holds a core: the wall time of a 2-rank wave.in run with
MPICH's default busy polling and with its settings that give the core away while a rank waits,
on an idle machine and with one core held by a spinning process (what a laptop running
something else, or a shared CI runner, gives).

    .venv/bin/python scripts/bench_mpi_busy.py [--repeats 3] [--dx 0.04] [--t-end 1.0]

The run: inputs/scenes/tank_hydrostatic.toml at --dx for --t-end s, as a run directory holds
wave.in, 2 ranks. Each (load, setting) pair is run --repeats times, the settings interleaved,
the fastest kept. Writes results/mpi_busy.md.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from seawall.run.lammps import lammps_command
from seawall.run.rundir import WAVE_IN, WAVE_PARTS
from seawall.run.runtime import lammps_env
from seawall.run.wave_vars import lammps_vars
from seawall.scene import load_scene

ROOT = Path(__file__).resolve().parents[1]
SETTINGS = {  # name -> MPICH control variables (MPICH 5: strings in the library's help text)
    "MPICH's defaults (busy polling)": {},
    "MPIR_CVAR_CH4_PROGRESS_THROTTLE=1": {"MPIR_CVAR_CH4_PROGRESS_THROTTLE": "1"},
    "MPIR_CVAR_ENABLE_HEAVY_YIELD=1": {"MPIR_CVAR_ENABLE_HEAVY_YIELD": "1"},
    "MPIR_CVAR_POLLS_BEFORE_YIELD=1": {"MPIR_CVAR_POLLS_BEFORE_YIELD": "1"},
}
OURS = {key: value for key, value in lammps_env({}).items() if key.startswith("MPIR_CVAR")}


def _spin(stop) -> None:
    while not stop.is_set():
        pass


def _run_once(work: Path, variables: dict, setting: dict) -> float:
    """Wall time [s] of one 2-rank run with only `setting`'s MPICH variables set."""
    env = {k: v for k, v in lammps_env().items() if not k.startswith("MPIR_CVAR_")}
    env.update(setting)
    cmd = lammps_command(input=work / WAVE_IN, ranks=2, variables=variables, cwd=work)
    start = time.perf_counter()
    subprocess.run(cmd, cwd=work, env=env, stdout=subprocess.DEVNULL, check=True)
    return time.perf_counter() - start


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dx", type=float, default=0.04, help="particle spacing [m]")
    ap.add_argument("--t-end", type=float, default=1.0, help="simulated time [s]")
    ap.add_argument("--results", type=Path, default=ROOT / "results" / "mpi_busy.md")
    args = ap.parse_args(argv)
    scene = load_scene(ROOT / "inputs" / "scenes" / "tank_hydrostatic.toml").replace(
        {"resolution.dx": args.dx, "time.t_end": args.t_end, "run.ranks": 2})
    variables = {**lammps_vars(scene), "wavedir": WAVE_PARTS}
    best: dict[tuple[str, str], float] = {}
    load_start = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        shutil.copyfile(ROOT / "inputs" / WAVE_IN, work / WAVE_IN)
        shutil.copytree(ROOT / "inputs" / WAVE_PARTS, work / WAVE_PARTS)
        for load in ("idle", "one core held"):
            stop = multiprocessing.Event()
            spinner = multiprocessing.Process(target=_spin, args=(stop,), daemon=True)
            if load != "idle":
                spinner.start()
            try:
                for _ in range(args.repeats):
                    for name, env in SETTINGS.items():
                        wall = _run_once(work, variables, env)
                        best[load, name] = min(best.get((load, name), wall), wall)
                        print(f"{load:14s} {name:36s} {wall:7.2f} s", flush=True)
            finally:
                stop.set()
                if spinner.is_alive():
                    spinner.join()
    load_end = os.getloadavg()
    idle0 = best["idle", "MPICH's defaults (busy polling)"]
    lines = ["# Two MPI ranks on a machine with a busy core", "",
             f"`scripts/bench_mpi_busy.py --repeats {args.repeats} --dx {args.dx:g} "
             f"--t-end {args.t_end:g}` ({time.strftime('%Y-%m-%d %H:%M')}, "
             f"{os.cpu_count()} cores; load average (1, 5, 15 min) "
             f"{[round(x, 2) for x in load_start]} at the start, "
             f"{[round(x, 2) for x in load_end]} at the end): "
             "tank_hydrostatic.toml, 2 ranks, wall time of the whole `mpirun -np 2 lmp` call, "
             f"fastest of {args.repeats}; 'one core held': a Python process spinning beside it.",
             "", "| MPICH setting | idle [s] | one core held [s] | held / idle default |",
             "| --- | --- | --- | --- |"]
    for name in SETTINGS:
        idle, held = best["idle", name], best["one core held", name]
        lines.append(f"| {name} | {idle:.2f} | {held:.2f} | {held / idle0:.2f} |")
    ours = ", ".join(f"{k}={v}" for k, v in OURS.items()) or "none"
    lines += ["", f"The runner's environment (seawall.run.runtime.lammps_env) sets: {ours}."]
    args.results.write_text("\n".join(lines) + "\n")
    print(f"table: {args.results}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
