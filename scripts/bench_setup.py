#!/usr/bin/env python3
"""Set-up time of wave.in (LAMMPS' time from reading its input to the first step) for the
16 m flume at dx = 1/30 m and the paper scene at paper resolution, with the particles built
by geometry.in before the bulk creation (git BASELINE: one create_atoms per fluid column and
per boundary particle, in jump loops) and now; 1 and 2 ranks, interleaved, best of R.

    .venv/bin/python scripts/bench_setup.py [--repeats 3] [--ranks 1 2]

Each run is wave.in as a run directory holds it (wave.in and wave/*.in, the scene's -var
values, -var run_steps 0), started from a two-line wrapper that reads LAMMPS' own wall clock
(a timer variable) before `include wave.in` and after its `run 0` (the set-up of the first
step: box, particles, interactions, output, neighbour lists and the forces of step 0) and
prints the difference into log.lammps. The process's wall time (launcher, MPI start, plugin
load) is given too. Writes results/setup.md.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from seawall.run.lammps import run_lammps
from seawall.run.rundir import WAVE_IN, WAVE_PARTS
from seawall.run.wave_vars import lammps_vars
from seawall.scene import geometry, load_scene

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "fd32173"  # geometry.in before the bulk creation
SCENES = {"flume_biesel": 1.0 / 30.0, "seawall_paper": None}  # None: the scene's own dx
WRAPPER = """variable setup_t0 timer
include wave.in
variable setup_t1 timer
print "bench_setup: set-up $(v_setup_t1-v_setup_t0:%.3f) s"
"""
_SETUP = re.compile(r"^bench_setup: set-up ([0-9.]+) s$", re.M)


def parts(dest: Path, revision: str | None) -> Path:
    """inputs/wave/*.in of the checkout, geometry.in from git `revision` (None: the checkout's)."""
    shutil.copytree(ROOT / "inputs" / "wave", dest)
    if revision is not None:
        text = subprocess.run(["git", "show", f"{revision}:inputs/wave/geometry.in"], cwd=ROOT,
                              check=True, capture_output=True, text=True).stdout
        (dest / "geometry.in").write_text(text)
    return dest


def measure(scene, wave: Path, run_dir: Path, ranks: int) -> tuple[float, float]:
    """(set-up from the log, process wall time) [s] of one fresh run 0 in run_dir."""
    shutil.copytree(wave, run_dir / WAVE_PARTS)
    shutil.copyfile(ROOT / "inputs" / WAVE_IN, run_dir / WAVE_IN)
    (run_dir / "bench_setup.in").write_text(WRAPPER)
    run = run_lammps(input=run_dir / "bench_setup.in", cwd=run_dir, ranks=ranks, timeout=3600,
                     variables={**lammps_vars(scene), "wavedir": WAVE_PARTS, "run_steps": 0})
    found = _SETUP.search(run.log.read_text())
    if not found:
        raise RuntimeError(f"{run.log}: no set-up line")
    return float(found.group(1)), run.wall_time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args()
    scenes = {}
    for name, dx in SCENES.items():
        scene = load_scene(ROOT / "inputs" / "scenes" / f"{name}.toml")
        scenes[name] = scene if dx is None else scene.replace({"resolution.dx": dx})
    rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                         text=True).stdout.strip()
    load0, t0 = os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S")
    times: dict[tuple, list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        variants = {"before": parts(tmp / "before", BASELINE), "now": parts(tmp / "now", None)}
        for r in range(args.repeats):  # interleaved: a burst of other work hits every variant
            for name, scene in scenes.items():
                for ranks in args.ranks:
                    for variant, wave in variants.items():
                        run_dir = tmp / f"{name}_{ranks}_{variant}_{r}"
                        run_dir.mkdir()
                        setup, wall = measure(scene, wave, run_dir, ranks)
                        times.setdefault((name, ranks, variant), []).append((setup, wall))
                        print(f"{name} {ranks} rank(s) {variant}: set-up {setup:.2f} s "
                              f"(process {wall:.2f} s)", flush=True)
                        shutil.rmtree(run_dir)
    load1, t1 = os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S")
    lines = [
        "# Set-up time of wave.in", "",
        f"`{Path(__file__).relative_to(ROOT)} --repeats {args.repeats} --ranks "
        f"{' '.join(map(str, args.ranks))}` ({t0} to {t1}, git {rev}); load average (1, 5, "
        f"15 min) {[round(x, 2) for x in load0]} at the start, {[round(x, 2) for x in load1]} "
        "at the end, on the shared 2-core machine (other LAMMPS runs going on).", "",
        "Set-up: LAMMPS' wall clock from reading wave.in to the end of its `run 0` (box, "
        "particles, interactions, output, neighbour lists and the forces of step 0), printed "
        "into log.lammps by a two-line wrapper (`variable t timer` before `include wave.in` and "
        "after it); process: the whole `lmp` call (launcher, MPI start, plugin load, set-up, "
        f"exit). *before*: geometry.in at git {BASELINE} (one create_atoms per fluid column "
        "and per boundary particle, in jump loops); *now*: one create_atoms per lattice block. "
        f"Each variant {args.repeats} times, interleaved; the fastest kept (all repeats in "
        "brackets). Target: <= 10 s each.", "",
        "| scene | dx [m] | particles | ranks | set-up before [s] | set-up now [s] | speed-up | "
        "process before [s] | process now [s] | target |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, scene in scenes.items():
        n = geometry.particle_counts(scene)["total"]
        for ranks in args.ranks:
            b, a = times[(name, ranks, "before")], times[(name, ranks, "now")]
            sb, sa = min(s for s, _ in b), min(s for s, _ in a)
            met = "met" if max(s for s, _ in a) <= 10.0 else (
                "met (best)" if sa <= 10.0 else "**missed**")
            lines.append(
                f"| {name} | {scene.resolution.dx:.6g} | {n:,} | {ranks} | {sb:.2f} "
                f"({', '.join(f'{s:.2f}' for s, _ in b)}) | {sa:.2f} "
                f"({', '.join(f'{s:.2f}' for s, _ in a)}) | {sb / sa:.0f}x | "
                f"{min(w for _, w in b):.2f} | {min(w for _, w in a):.2f} | {met} |")
    lines += ["", "The same atoms, ids, types and order before and now; the positions are "
              "seawall.scene.geometry's to the last bit now and were within 3.6e-14 m of them "
              "before (15-digit text in the old loops): tests/run/test_wave_input.py."]
    out = ROOT / "results" / "setup.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
