#!/usr/bin/env python3
"""Steps/s of the paper scene on 1 and 2 ranks, with and without the rcb load balance.

    .venv/bin/python scripts/bench_steps.py [--dx 0.1] [--steps 6000]

Runs the first N steps of inputs/wave.in (no snapshots or restarts) in a temporary directory
and writes results/bench_steps.md (the README points there). Ratios are measured in one run of
this script; the absolute numbers depend on the machine and on what else it is doing.
`seawall bench perf` (scripts/bench_perf.py) is the fuller benchmark: segments from a running
state, the pair-only reference, two sizes, tuning options, paper resolution.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from seawall.run.lammps import run_lammps
from seawall.run.log import parse_timing
from seawall.run.pipeline import wave_input
from seawall.run.provenance import versions
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, geometry, load_scene

ROOT = Path(__file__).resolve().parents[1]


def timing(log: str) -> tuple[float, dict[str, float]]:
    """Loop time [s] and the timer breakdown (% of it) of the log's last run."""
    t = parse_timing(log)[-1]
    return t.loop_time, t.percent


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, default=0.1)
    ap.add_argument("--steps", type=int, default=6000)
    args = ap.parse_args()
    scene = load_scene(ROOT / "inputs" / "scenes" / "seawall_paper.toml").replace(
        {"resolution.dx": args.dx})
    n = geometry.particle_counts(scene)["total"]
    variables = {**lammps_vars(scene), "run_steps": args.steps, "snap_every": 0, "restart_every": 0}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for ranks, balance in ((1, 0), (2, 0), (2, 1)):
            run = run_lammps(input=wave_input(), cwd=Path(tmp) / f"np{ranks}b{balance}", ranks=ranks,
                             variables={**variables, "balance": balance})
            loop, sections = timing(run.log.read_text())
            rows.append((ranks, balance, args.steps / loop, sections))
    serial = rows[0][2]
    lines = [f"# Steps per second, paper scene at dx = {args.dx} m ({n} particles, "
             f"dt = {derived(scene)['dt']:.3e} s)", "",
             f"`{Path(__file__).relative_to(ROOT)} --dx {args.dx} --steps {args.steps}`; "
             f"lammps {versions()['lammps']}, first {args.steps} steps.", "",
             "| ranks | balance | steps/s | particle-steps/s | speed-up | parallel efficiency "
             "| Pair % | Comm % | Modify % |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for ranks, balance, rate, sec in rows:
        lines.append(f"| {ranks} | {'rcb' if balance else 'brick'} | {rate:.0f} | {rate * n:.3g} | "
                     f"{rate / serial:.2f} | {rate / serial / ranks:.0%} | {sec.get('Pair', 0):.1f} "
                     f"| {sec.get('Comm', 0):.1f} | {sec.get('Modify', 0):.1f} |")
    out = ROOT / "results" / "bench_steps.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
