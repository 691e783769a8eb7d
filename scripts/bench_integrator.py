#!/usr/bin/env python3
"""Measure the stable c0 dt / h and the cost per step of WCSPH time integrators, and write
results/scheme/integrator.md.

Runs inputs/bench/scheme_tank.in (serial, one run at a time) for LAMMPS' fix sph and the
schemes of fix sph/integrate (pc, symplectic, verlet), with pair sph/wcsph (Lucy kernel) with
and without density diffusion (fourtakas, delta 0.1), at artificial viscosity alpha 0.1, 0.05,
0.02, 0.01, on two cases:

  tank      2 m x 1 m of water at rest, dx 0.05 (780 fluid atoms), LJ walls, 3 s. Stable: the
            run completes (no fix sph/guard stop) and the mean kinetic energy over its last
            second is below half its mean over t = 0.5-1.5 s (the start-up sloshing decays).
  dambreak  a 0.5 m x 1 m column in the same tank, dx 0.025 (800 fluid atoms), 1 s (the front
            hits the far wall at t ~ 0.5 s and runs up it). Stable: the run completes and the
            mechanical energy (kinetic + gravity) never exceeds its start by 2 % (the released
            elastic energy of the hydrostatic start is ~0.4 %).

For each combination the c0 dt / h grid below is walked from a first guess up (while stable)
or down (while unstable); the limit is the largest stable grid value below the first unstable
one. Symplectic's c0 dt / h is per LAMMPS step, i.e. per force evaluation (its own step of two
evaluations is 2 dt).

Cost: each integrator (and the stock pair sph/taitwater) on the tank at dx 0.025 for 923
steps: CPU microseconds per step (the run's CPU time less its set-up's), the least of 3
interleaved runs, and the pair's share from LAMMPS' timer breakdown; and the cost per
simulated second at each one's stable step.

    python scripts/bench_integrator.py                # everything (~1.5 h on one core)
    python scripts/bench_integrator.py --fresh        # ... ignoring the kept verdicts
    python scripts/bench_integrator.py --quick        # alpha 0.05 only, tank only
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
INPUT = ROOT / "inputs" / "bench" / "scheme_tank.in"
OUT = ROOT / "results" / "scheme" / "integrator.md"
GRID = [0.01, 0.015, 0.02, 0.03, 0.04, 0.05, 0.07, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5,
        0.6, 0.7, 0.8, 1.0]
SCHEMES = ("sph", "pc", "symplectic", "verlet")
CASES = {
    "tank": {"case": "tank", "dx": 0.05, "tend": 3.0},
    # the impact on the far wall (t ~ 0.5 s) changes the density by ~ v/c0 = 20 %: the guard
    # bounds are those of inputs/wave.in (+-50 %, c0), the energy criterion judges stability
    "dambreak": {"case": "dambreak", "dx": 0.025, "tend": 1.0, "guard_v": 30.0,
                 "guard_drho": 0.5},
}
CACHE = ROOT / "results" / "scheme" / "bench_integrator.json"


def lmp_exe() -> str:
    """The LAMMPS executable of the lammps wheel itself, not the Python launcher in .venv/bin
    (whose interpreter start-up would be counted in the CPU time of a run)."""
    for cand in sorted((ROOT / ".venv" / "lib").glob("python3*/site-packages/lammps/lmp")):
        return str(cand)
    exe = shutil.which("lmp", path=str(ROOT / ".venv" / "bin")) or shutil.which("lmp")
    if not exe:
        sys.exit("no lmp on PATH (make setup; source .venv/bin/activate)")
    return exe


def env() -> dict:
    e = dict(os.environ)
    e.setdefault("LAMMPS_PLUGIN_PATH", str(ROOT / "lammps_plugins"))
    e["LD_LIBRARY_PATH"] = str(ROOT / ".venv" / "lib") + (
        ":" + e["LD_LIBRARY_PATH"] if e.get("LD_LIBRARY_PATH") else "")
    e["OMP_NUM_THREADS"] = "1"
    return e


def command(vars_: dict) -> list[str]:
    cmd = [lmp_exe(), "-in", str(INPUT), "-log", "log.lammps", "-screen", "none"]
    for k, v in vars_.items():
        cmd += ["-var", k, str(v)]
    return cmd


def shell_line(vars_: dict) -> str:
    return "lmp -in inputs/bench/scheme_tank.in " + " ".join(f"-var {k} {v}" for k, v in vars_.items())


def run(vars_: dict) -> dict:
    """One LAMMPS run in a scratch directory: ke.dat, completion, timer breakdown."""
    with tempfile.TemporaryDirectory(prefix="bench_int_") as tmp:
        t0 = time.time()
        c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        p = subprocess.run(command(vars_), cwd=tmp, env=env(), capture_output=True, text=True)
        c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall = time.time() - t0
        log = (Path(tmp) / "log.lammps").read_text() if (Path(tmp) / "log.lammps").exists() else ""
        data = np.loadtxt(Path(tmp) / "ke.dat", ndmin=2) if (Path(tmp) / "ke.dat").exists() else \
            np.zeros((0, 5))
    err = re.search(r"ERROR: (.*)", log + p.stdout + p.stderr)
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log)
    pair = re.search(r"^Pair\s*\|\s*[0-9.eE+-]+\s*\|\s*([0-9.eE+-]+)", log, re.M)
    cpu = re.search(r"([0-9.]+)% CPU use", log)
    return {
        "ok": p.returncode == 0 and err is None and loop is not None,
        "error": err.group(1).strip()[:120] if err else "",
        "t": data[:, 1], "ke": data[:, 2], "pe": data[:, 3],
        "loop": float(loop.group(1)) if loop else float("nan"),
        "steps": int(loop.group(2)) if loop else 0,
        "pair": float(pair.group(1)) if pair else float("nan"),
        "cpu": float(cpu.group(1)) if cpu else float("nan"),
        "wall": wall,
        # CPU time of the LAMMPS process: unlike wall time, not stretched by other jobs
        "cpu_s": (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime),
    }


def mech_energy(res: dict) -> np.ndarray:
    return res["ke"] + res["pe"]


def verdict(case: str, res: dict) -> tuple[bool, str]:
    if not res["ok"]:
        return False, "stopped: " + res["error"]
    t, ke = res["t"], res["ke"]
    if case == "tank":
        early = ke[(t >= 0.5) & (t <= 1.5)].mean()
        late = ke[t >= t[-1] - 1.0].mean()
        return late < 0.5 * early, f"KE {early:.3g} -> {late:.3g} J/m"
    e = mech_energy(res)
    rise = (e.max() - e[0]) / e[0]
    return rise <= 0.02, f"energy rise {100 * rise:.2f} %"


def base_vars(case: str, integrator: str, alpha: float, diffusion: str, cdt: float) -> dict:
    v = {"integrator": integrator, "pairsph": "wcsph", "diffusion": diffusion, "alpha": alpha,
         "cdt": cdt}
    v.update(CASES[case])
    return v


def first_guess(integrator: str, alpha: float, diffusion: str) -> float:
    if diffusion != "none":
        return {"sph": 0.15, "pc": 0.4, "symplectic": 0.3, "verlet": 0.2}[integrator]
    return {"sph": alpha, "pc": 0.25, "symplectic": 0.2, "verlet": 0.3}[integrator]


def scan(case: str, integrator: str, alpha: float, diffusion: str, log, cache: dict) -> dict:
    """Largest stable grid value below the first unstable one, walking from the guess. Every
    verdict is kept in `cache` (key: case, integrator, alpha, diffusion, c0 dt/h)."""
    guess = first_guess(integrator, alpha, diffusion)
    i = int(np.argmin([abs(g - guess) for g in GRID]))
    seen: dict[int, tuple[bool, str]] = {}

    def test(k: int) -> bool:
        if k not in seen:
            key = f"{case} {integrator} {alpha} {diffusion} {GRID[k]}"
            if key in cache:
                seen[k] = tuple(cache[key][:2])
                wall = cache[key][2]
            else:
                res = run(base_vars(case, integrator, alpha, diffusion, GRID[k]))
                seen[k] = verdict(case, res)
                wall = res["wall"]
                cache[key] = [bool(seen[k][0]), seen[k][1], wall]
                CACHE.write_text(json.dumps(cache, indent=0, sort_keys=True) + "\n")
            log(f"  {case} {integrator} alpha {alpha} {diffusion} c0dt/h {GRID[k]}: "
                f"{'stable' if seen[k][0] else 'UNSTABLE'} ({seen[k][1]}; {wall:.0f} s)")
        return seen[k][0]

    if test(i):
        while i + 1 < len(GRID) and test(i + 1):
            i += 1
        limit, unstable = GRID[i], (GRID[i + 1] if i + 1 < len(GRID) else None)
    else:
        while i > 0 and not test(i - 1):
            i -= 1
        limit = GRID[i - 1] if i > 0 else None
        unstable = GRID[i]
    return {"limit": limit, "unstable": unstable}


COST_CASE = {"case": "tank", "dx": 0.025, "tend": 0.1}  # 3120 fluid atoms, 923 steps
COST_COMBOS = [("sph", "taitwater", "none"), ("sph", "wcsph", "none"), ("pc", "wcsph", "none"),
               ("symplectic", "wcsph", "none"), ("verlet", "wcsph", "none"),
               ("pc", "wcsph", "molteni"), ("pc", "wcsph", "fourtakas")]


def cost_rows(log, repeats: int = 3) -> list[tuple]:
    """CPU microseconds per step of each combination: CPU time of a 923-step run less that of
    the same input with no steps (set-up), the least of `repeats` interleaved runs; and the
    pair's share of the step from LAMMPS' timer breakdown."""
    best: dict[tuple, list] = {}
    for _ in range(repeats):
        for integrator, pairsph, diffusion in COST_COMBOS:
            v = base_vars("tank", integrator, 0.05, diffusion, 0.1)
            v.update(COST_CASE)
            v["pairsph"] = pairsph
            res = run(v)
            setup = run({**v, "tend": 0.0})
            us = 1e6 * (res["cpu_s"] - setup["cpu_s"]) / max(res["steps"], 1)
            share = res["pair"] / res["loop"]
            key = (integrator, pairsph, diffusion)
            if key not in best or us < best[key][0]:
                best[key] = [us, share, res["steps"], shell_line(v), res["cpu"]]
    rows = []
    for key in COST_COMBOS:
        us, share, steps, cmd, cpu = best[key]
        log(f"  cost {' '.join(key)}: {us:.0f} us/step (CPU), pair {100 * share:.0f} %, "
            f"LAMMPS got {cpu:.0f} % of a core")
        rows.append((*key, us, us * share, steps, cmd, cpu))
    return rows


PAIR_CASE = {"case": "tank", "L": 4.0, "H": 1.0, "dx": 0.0125, "tend": 0.01}  # 26,671 atoms


def pair_speed(log, repeats: int = 3) -> list[tuple]:
    """CPU time per step of fix sph with stock pair sph/taitwater and with pair sph/wcsph
    (Lucy, no diffusion) on a larger tank (25,600 fluid atoms, 183 steps), least of `repeats`
    interleaved runs each, the set-up subtracted as in cost_rows."""
    best: dict[str, tuple[float, float, str]] = {}
    for _ in range(repeats):
        for pairsph in ("taitwater", "wcsph"):
            v = base_vars("tank", "sph", 0.05, "none", 0.1)
            v.update(PAIR_CASE)
            v["pairsph"] = pairsph
            res = run(v)
            setup = run({**v, "tend": 0.0})
            us = 1e6 * (res["cpu_s"] - setup["cpu_s"]) / max(res["steps"], 1)
            if pairsph not in best or us < best[pairsph][0]:
                best[pairsph] = (us, res["pair"] / res["loop"], shell_line(v))
    rows = []
    for pairsph, (us, share, cmd) in best.items():
        log(f"  pair speed sph/{pairsph}: {us:.0f} us/step (CPU), pair {100 * share:.0f} %")
        rows.append((pairsph, us, us * share, cmd))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="alpha 0.05, tank only (a check)")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--fresh", action="store_true",
                    help=f"ignore the verdicts kept in {CACHE.relative_to(ROOT)} (rerun every case)")
    args = ap.parse_args()
    cache = {} if args.fresh or not CACHE.exists() else json.loads(CACHE.read_text())
    CACHE.parent.mkdir(parents=True, exist_ok=True)
    alphas = [0.05] if args.quick else [0.1, 0.05, 0.02, 0.01]
    cases = ["tank"] if args.quick else ["tank", "dambreak"]
    lines: list[str] = []

    def log(s: str) -> None:
        print(s, flush=True)
        lines.append(s)

    t_start = time.time()
    limits = {}
    for case in cases:
        for diffusion in ("none", "fourtakas"):
            for alpha in alphas:
                for integrator in SCHEMES:
                    limits[case, diffusion, alpha, integrator] = scan(case, integrator, alpha,
                                                                      diffusion, log, cache)
    costs = cost_rows(log)
    speed = pair_speed(log)
    one_d = subprocess.run([sys.executable, str(ROOT / "scripts" / "stability_1d.py")],
                           capture_output=True, text=True, check=True).stdout

    md = ["# Time integrators and density diffusion: stability and cost", "",
          f"Written by `python scripts/bench_integrator.py{' --quick' if args.quick else ''}` "
          f"(this call {(time.time() - t_start) / 60:.0f} min on one core; stability verdicts "
          f"of earlier calls with the same input are reused from "
          f"`{CACHE.relative_to(ROOT)}`, `--fresh` reruns them, ~1.5 h). Input: "
          "`inputs/bench/scheme_tank.in`, pair sph/wcsph with the Lucy kernel, h = 1.3 dx, "
          "c0 = 30 m/s, LJ walls, 1 MPI rank. `sph` is LAMMPS' fix sph; pc, symplectic, verlet "
          "are the schemes of fix sph/integrate. Symplectic's c0 dt/h is per LAMMPS step = per "
          "force evaluation (its own step of two evaluations is 2 dt), so every column costs the "
          "same number of force evaluations per unit of simulated time at equal c0 dt/h.", ""]
    for case in cases:
        md += [f"## Stable c0 dt / h: {case}", "",
               "Largest stable value of the grid " + ", ".join(f"{g:g}" for g in GRID) +
               " (in brackets: the first unstable one).", "",
               "| diffusion | alpha | " + " | ".join(SCHEMES) + " |",
               "|---|---|" + "---|" * len(SCHEMES)]
        for diffusion in ("none", "fourtakas"):
            for alpha in alphas:
                cells = []
                for s in SCHEMES:
                    r = limits[case, diffusion, alpha, s]
                    lim = "< %g" % GRID[0] if r["limit"] is None else "%g" % r["limit"]
                    cells.append(lim + (f" ({r['unstable']:g})" if r["unstable"] else ""))
                dname = "none" if diffusion == "none" else "fourtakas 0.1"
                md.append(f"| {dname} | {alpha} | " + " | ".join(cells) + " |")
        md.append("")
        criterion = (
            "the run completes and the mean kinetic energy over the last second is below half "
            "its mean over t = 0.5-1.5 s." if case == "tank" else
            "the run completes and kinetic + gravity energy never exceeds its initial value by "
            "2 % (the elastic energy of the compressed start is ~0.4 %).")
        md += ["Criterion: " + criterion, ""]
        md += ["Every number: " + "`" + shell_line(base_vars(case, "INTEGRATOR", "ALPHA",
                                                               "DIFFUSION", "CDT")) + "`", ""]
    md += ["## Cost per step (tank at dx 0.025: 3120 fluid + 407 boundary atoms, 923 steps)", "",
           "CPU time of the LAMMPS process per step (a 923-step run less the same input's set-up "
           "alone), least of 3 interleaved runs; the pair's part from LAMMPS' timer breakdown. "
           "CPU time, not wall time: the machine is shared with other jobs ('core' is the share "
           "of a core LAMMPS got, its '% CPU use').", "",
           "| integrator | pair | diffusion | CPU us/step | pair us/step | core | steps | command |",
           "|---|---|---|---|---|---|---|---|"]
    for integrator, pairsph, diffusion, us, pair_us, steps, cmd, cpu in costs:
        md.append(f"| {integrator} | sph/{pairsph} | {diffusion} | {us:.0f} | {pair_us:.0f} | "
                  f"{cpu:.0f} % | {steps} | `{cmd}` |")
    cost = {(r[0], r[2]): r[3] for r in costs if r[1] == "wcsph"}
    stock = next(r[3] for r in costs if r[1] == "taitwater")
    # the integrators' own costs differ by less than the measurement noise (same pair, same
    # work per step): one cost per step for all, the mean of their rows without diffusion
    step = float(np.mean([cost[sch, "none"] for sch in SCHEMES]))
    if "tank" in cases:
        md += ["", "## Cost per simulated second at the stable step (tank)", "",
               f"One cost per step for every integrator (the mean of their sph/wcsph rows "
               f"without diffusion, {step:.0f} us: their differences are below the noise), times "
               f"the diffusion's cost (pc rows), divided by the largest stable step of the tank "
               f"table; relative to LAMMPS' fix sph with the stock pair sph/taitwater "
               f"({stock:.0f} us) at its own stable step without diffusion: how many times "
               f"faster each combination simulates the tank at rest.", "",
               "| diffusion | alpha | " + " | ".join(SCHEMES) + " |",
               "|---|---|" + "---|" * len(SCHEMES)]
        for diffusion in ("none", "fourtakas"):
            for alpha in alphas:
                ref = limits["tank", "none", alpha, "sph"]["limit"]
                cells = []
                for sch in SCHEMES:
                    lim = limits["tank", diffusion, alpha, sch]["limit"]
                    c = step * (cost["pc", diffusion] / cost["pc", "none"])
                    cells.append("-" if not lim or not ref else f"{(stock / ref) / (c / lim):.1f}x")
                dname = "none" if diffusion == "none" else "fourtakas 0.1"
                md.append(f"| {dname} | {alpha} | " + " | ".join(cells) + " |")
    md += ["", "## Pair sph/wcsph against stock sph/taitwater (larger tank)", "",
           "fix sph, Lucy kernel, no diffusion, 26,671 atoms (25,600 fluid), 183 steps; CPU time "
           "per step as above, least of 3 interleaved runs.", "",
           "| pair | CPU us/step | pair us/step | command |", "|---|---|---|---|"]
    for pairsph, us, pair_us, cmd in speed:
        md.append(f"| sph/{pairsph} | {us:.0f} | {pair_us:.0f} | `{cmd}` |")
    ratio = speed[0][2] / speed[1][2]
    md += ["", f"Pair sph/wcsph takes {ratio:.2f}x less CPU time per step than stock "
               f"sph/taitwater here ({speed[0][1] / speed[1][1]:.2f}x for the whole step)."]
    md += ["", "## 1D von Neumann analysis (`python scripts/stability_1d.py`)", "", "```",
           one_d.rstrip(), "```", "", "## Log", "", "```"] + lines + ["```", ""]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text("\n".join(md))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
