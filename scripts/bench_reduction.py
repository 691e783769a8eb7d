#!/usr/bin/env python3
"""The reduction rate of the default near-wall dump (text, appended to on resume) in
particle-frames/s, serial: the reducer at git fd32173 (before the C parser and the batched C
kernel sums), today's numpy code alone (SEAWALL_DUMP_PARSER and SEAWALL_WALL_SUMS = numpy)
and today's, interleaved, best of R; as `seawall bench perf` makes its reduction dump.

    .venv/bin/python scripts/bench_reduction.py [--repeats 5] [--dx 0.1 0.07] [--out DIR]

Per dx: the paper scene's wave.in from t = 0 to 5 s on 1 rank (a restart: waves running;
kept in --out, default runs/bench_reduction, and reused), then 3000 steps from it with the
near-wall dump written every step (frames as the 200 Hz dump's), reduced by
seawall.studies.perf.reduction_rates. The pressures of today's reducer are checked against
fd32173's. Writes results/reduction.md.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import time
from pathlib import Path

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.run.rundir import WALL_DUMP, RunDir
from seawall.studies.perf import STEPS, WARM, bench_scene, reduction_rates
from seawall.studies.perf.reduction import (READER_START, REDUCER_BASELINE, _wall_pressure,
                                            current_reducer, start_reducer)
from seawall.studies.perf.segments import full, warm_up

ROOT = Path(__file__).resolve().parents[1]
TARGET = 3.0e6  # particle-frames/s, serial, default text dump -> pressures
SHOWN = (("pressures_start", f"git {READER_START}"), ("pressures_numpy", "now, numpy only"),
         ("pressures_now", "now (C)"))


def pressures_agree(run_dir: Path) -> float:
    """Largest |p_now - p_start| / max |p_start| of the Shepard pressures (NaN where dry in
    both), after checking both mark the same probes wet."""
    path = RunDir(run_dir).find_dump(WALL_DUMP)
    got = []
    for module in (start_reducer(), current_reducer()):
        reader = module.LammpsDump(path, dt=1.0, columns=(), on_corrupt="stop")
        got.append(_wall_pressure(module, run_dir, reader).run().results)
        reader.close()
    a, b = got
    if not np.array_equal(a.valid, b.valid):
        raise AssertionError("today's reducer marks other probes wet than fd32173's")
    scale = np.nanmax(np.abs(a.pressure_shepard))
    return float(np.nanmax(np.abs(a.pressure_shepard - b.pressure_shepard)) / scale)


def breakdown(run_dir: Path, repeats: int) -> dict:
    """Best-of-`repeats` CPU seconds of today's reducer's parts: the index of the dump, then
    reading and parsing its frames (LammpsDump.iter_batches), the rest being WallPressure."""
    path = RunDir(run_dir).find_dump(WALL_DUMP)
    best = {"index": math.inf, "parse": math.inf}
    for _ in range(repeats):
        c0 = time.process_time()
        reader = LammpsDump(path, dt=1.0, columns=(), on_corrupt="stop")
        c1 = time.process_time()
        reader.set_columns(("type", "x", "y", "c_rho"))
        for _batch in reader.iter_batches(np.arange(reader.n_frames)):
            pass
        c2 = time.process_time()
        reader.close()
        best = {"index": min(best["index"], c1 - c0), "parse": min(best["parse"], c2 - c1)}
    return best


def measure(dx: float, out: Path, repeats: int) -> dict:
    scene = bench_scene(dx)
    base = out / f"dx{dx:g}"
    restart, step, _ = warm_up(scene, base / "warm", WARM, ranks=1, reuse=True)
    red = base / "reduction"
    if not (red / WALL_DUMP).is_file():
        full(scene, restart, step, STEPS, red, ranks=1, overrides={"probe_every": 1})
    with LammpsDump(RunDir(red).find_dump(WALL_DUMP), columns=()) as index:
        assert not index.binary
    rates = reduction_rates(red, repeats=repeats)
    rates["agree"] = pressures_agree(red)
    rates["parts"] = breakdown(red, repeats)
    print(f"dx {dx:g}: " + ", ".join(f"{label} {rates[k + '_rate']:.3g}" for k, label in SHOWN),
          flush=True)
    return rates


def _all(r: dict, key: str) -> str:
    return ", ".join(f"{r['particle_frames'] / s:.3g}" for s in r[key + "_all_s"])


def table(results: dict) -> list[str]:
    rows = ["| dx [m] | frames | atoms/frame | " + " | ".join(f"{label} [pf/s]" for _, label in
                                                           SHOWN)
            + " | now / fd32173 | now / numpy only | now, per CPU s | target >= 3e6 |",
            "| --- " * (7 + len(SHOWN)) + "|"]
    for dx, r in results.items():
        rate = r["pressures_now_rate"]
        rows.append(
            f"| {dx:g} | {r['frames']} | {r['atoms_per_frame']:.0f} | "
            + " | ".join(f"{r[k + '_rate']:.3g} ({_all(r, k)})" for k, _ in SHOWN)
            + f" | {r['pressures_start_s'] / r['pressures_now_s']:.2f} | "
            f"{r['pressures_numpy_s'] / r['pressures_now_s']:.2f} | "
            f"{r['pressures_now_cpu_rate']:.3g} | {'met' if rate >= TARGET else '**missed**'} |")
    return rows


def extra(results: dict) -> list[str]:
    lines = []
    for dx, r in results.items():
        pf, parts = r["particle_frames"], r["parts"]
        total = pf / r["pressures_now_cpu_rate"]
        lines.append(
            f"- dx = {dx:g} m, where today's CPU time goes (best of the repeats, separately): "
            f"the index of the {r['frames']} frame headers {parts['index'] * 1e3:.0f} ms "
            f"({parts['index'] / total:.0%}), reading and parsing the atom lines "
            f"{parts['parse'] * 1e3:.0f} ms ({parts['parse'] / total:.0%}), the rest "
            f"(WallPressure: selection, C sums, pressures, forces) "
            f"{max(total - parts['index'] - parts['parse'], 0) * 1e3:.0f} ms, of "
            f"{total * 1e3:.0f} ms in all.")
        lines.append(
            f"- dx = {dx:g} m ({pf:,} particle-frames): the reader of git {REDUCER_BASELINE} "
            f"{r['pressures_before_rate']:.3g} pf/s; lean columns (id type x y c_rho) "
            f"{r['pressures_lean_rate']:.3g}; analysis alone (frames parsed beforehand) "
            f"{r['analysis_only_rate']:.3g}; reduce_run (-> results.h5) "
            f"{r['reduce_run_now_rate']:.3g} (git {REDUCER_BASELINE}: "
            f"{r['reduce_run_before_rate']:.3g}), 2 processes {r['reduce_run_2proc_rate']:.3g}; "
            f"Shepard pressures of now against git {READER_START}: the same wet probes, "
            f"largest difference {r['agree']:.1e} of the largest pressure.")
    return lines


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--dx", type=float, nargs="+", default=[0.1, 0.07])
    ap.add_argument("--out", type=Path, default=ROOT / "runs" / "bench_reduction")
    args = ap.parse_args()
    rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                         text=True).stdout.strip()
    load0, t0 = os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S")
    results = {dx: measure(dx, args.out.resolve(), args.repeats) for dx in args.dx}
    load1, t1 = os.getloadavg(), time.strftime("%Y-%m-%d %H:%M:%S")
    cmd = (f"scripts/bench_reduction.py --repeats {args.repeats} --dx "
           f"{' '.join(f'{dx:g}' for dx in args.dx)}")
    lines = [
        "# Reduction rate of the default near-wall dump", "",
        f"`{cmd}` ({t0} to {t1}, git {rev}, 1 process, OMP_NUM_THREADS=1); load average (1, 5, "
        f"15 min) {[round(x, 2) for x in load0]} at the start, {[round(x, 2) for x in load1]} "
        "at the end, on the shared 2-core machine (other work going on): the rates move with "
        "that load, the ratios compare runs of this one call.", "",
        "Dump -> pressures (index, parse, WallPressure's kernel sums, as reduce_run does it) of "
        "the default text dump (`id type x y z c_rho`) of a 3000-step 1-rank segment of the "
        "paper scene from t = 5 s with the dump written every step. *git "
        f"{READER_START}*: the reader and WallPressure before the C parser and the batched C "
        f"sums (studies/baselines/reader_{READER_START}.py.txt); *numpy only*: today's code "
        "with SEAWALL_DUMP_PARSER=numpy SEAWALL_WALL_SUMS=numpy (loadtxt, numpy sums, the "
        "batches); *now*: the C parser and the C sums (make setup builds them). Each "
        f"{args.repeats} times, interleaved; the fastest kept (every repeat in brackets).", ""]
    lines += table(results) + [""] + extra(results)
    lines += ["", "The reader of git 2ba0960 (the same stored file as results/perf.md's "
              "*before*) ran at 1.27e6 and 1.43e6 pf/s (dx 0.1, 0.07 m) in results/perf.md's "
              "call on a quieter machine: compare with its rates above. Other work on the "
              "machine slows the CPU seconds too, so only the ratios of one call compare; the "
              "target is judged on the rates measured here."]
    (ROOT / "results" / "reduction.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
