"""Performance report of the seawall pipeline: `seawall bench perf` -> results/perf.{md,json}.

Every number comes from LAMMPS runs (and reductions) made by one call of :func:`perf`, so the
ratios compare runs made under the same load. Per bench size (the paper scene at a coarse dx):

1. a *warm-up* run of inputs/wave.in from t = 0 to ``warm`` s writes a restart file:
   the segments below start from that state (waves running, the paddle at speed), not from
   the fluid at rest (where the neighbour lists are rebuilt less often than in a running flow);
2. *full*: wave.in resumed from it (`-var restart`, as ``seawall run --resume`` runs it: plugin
   wall force and paddle, run guard, dumps, rcb load balance) on 1 rank, on 2 ranks with rcb and
   on 2 ranks with the stock brick decomposition (balance 0);
3. *pair-only*: inputs/bench/pair_only.in on the same restart, 1 rank: stock pair sph/taitwater
   and fix sph only, the particles held still (timestep 0) and the neighbour lists rebuilt at
   the full run's average interval, i.e. the same particles, neighbours and build count;
4. the *tuning* options (neighbour skin, check interval, dumps, balance interval) as segments
   of the full 2-rank run, from copies of wave.in with one line changed (:func:`tuned_input`);
5. *reduction*: a full 1-rank segment with the near-wall dump written every step, reduced by
   the dump reader before its speed-up (reduce.py at git revision REDUCER_BASELINE, its copy
   stored in studies/baselines/) and now.

And once: the paper scene at paper resolution on 2 ranks from t = 0 for ``paper_steps``
steps, whose rate, corrected by the slow-down of a whole run against its first steps, is
extrapolated to the 40 s run (time to solution; an extrapolation, not a measurement).

Modules: segments (the runs and their timing), reduction (the reduction's throughput),
measured (whole runs from their logs), markdown (perf.md). The LAMMPS log parsers are
seawall.run.log's.
"""

from __future__ import annotations

import json
import math
import os
import re
import sys
import time
from dataclasses import asdict
from pathlib import Path

from seawall.run.log import last_timing, parse_timing
from seawall.run.provenance import versions
from seawall.run.rundir import WALL_DUMP_FILES
from seawall.run.runtime import repo_root
from seawall.scene import derived, geometry
from seawall.studies.perf.markdown import markdown
from seawall.studies.perf.measured import (PAPER_RUN, measured_run, paper_scene, rate_profile,
                                           slowdown)
from seawall.studies.perf.reduction import (LEAN_COLUMNS, REDUCER_BASELINE, baseline_reducer,
                                            current_reducer, lean_copy, reduction_rates)
from seawall.studies.perf.segments import (PAPER_SCENE, RANKS, TUNING, Segment, bench_scene,
                                           copy_input, full, pair_only, run_input, tuned_input,
                                           warm_up)

__all__ = ["LEAN_COLUMNS", "PAPER_RUN", "PAPER_SCENE", "RANKS", "REDUCER_BASELINE", "SIZES",
           "TARGETS", "TUNING", "Segment", "baseline_reducer", "bench_scene", "copy_input",
           "current_reducer", "lean_copy", "markdown", "measured_run", "paper_scene", "perf",
           "rate_profile", "record_measured", "reduction_rates", "slowdown", "tuned_input"]

SIZES = (0.1, 0.07)    # m: the bench sizes
STEPS = 3000           # steps per segment
WARM = 5.0             # s: the segments start here (the paddle at 40 % of its stroke)
PAPER_STEPS = 2000     # steps of the paper-resolution segment
TARGETS = {"pipeline_vs_pair": 0.9, "parallel_efficiency": 0.85,
           "reduction_rate": 2.0e6, "time_to_solution_min": 45.0}


def _load() -> list[float]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return []


def perf(out_dir: Path | str = "runs/perf", *, sizes=SIZES, steps: int = STEPS,
         warm: float = WARM, paper_dx: float | None = None, paper_steps: int = PAPER_STEPS,
         tuning: dict | None = None, tuning_dx: float | None = None,
         full_log: Path | str | None = None, scene_path: str | Path = PAPER_SCENE,
         results: Path | str | None = None, repeats: int = 3, tuning_repeats: int = 2,
         reuse_warm: bool = False, warm_ranks: int = 1,
         paper_run: Path | str | None = None, log=print) -> dict:
    """Run the bench (module docstring) in out_dir; write perf.json and perf.md to `results`
    (default: out_dir). paper_dx None: the scene's own dx; tuning_dx None: the largest dx
    (the quickest segments: `tuning_repeats` runs per option); full_log: a complete 40 s
    wave.in log (thermo CPU column) for the slow-down of a whole run against its first steps
    (None: runs/demo/log.lammps if it is complete, else the warm-up run of the last size);
    reuse_warm: keep finished warm-ups found in out_dir; warm_ranks: ranks of the warm-up (1:
    on a machine shared with other work a 2-rank run waits for its partner and is the slower
    one)."""
    out_dir = Path(out_dir).resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    results = out_dir if results is None else Path(results)
    tuning = TUNING if tuning is None else tuning
    tuning_dx = max(sizes) if tuning_dx is None else tuning_dx
    if steps < 10 or paper_steps < 10:
        raise ValueError(f"steps and paper_steps must be >= 10, got {steps}, {paper_steps}")
    report = {"command": " ".join(sys.argv), "versions": versions(), "load_start": _load(),
              "repeats": repeats, "tuning_repeats": tuning_repeats, "steps": steps,
              "warm": warm, "scene": str(scene_path),
              "sizes": {}, "tuning": [], "targets": TARGETS,
              "started": time.strftime("%Y-%m-%d %H:%M:%S")}
    for dx in sizes:
        scene = bench_scene(dx, scene_path)
        base = out_dir / f"dx{dx:g}"
        log(f"perf: dx = {dx:g} m, {geometry.particle_counts(scene)['total']} particles: "
            f"warm-up to {warm:g} s on {warm_ranks} rank(s)")
        start = warm_up(scene, base / "warm", warm, ranks=warm_ranks, reuse=reuse_warm)
        size = _bench_size(scene, dx, start, steps, base, repeats, log)
        if dx == tuning_dx:
            report["tuning"] = _tuning(scene, dx, start, steps, base, tuning, tuning_repeats,
                                       log)
        report["sizes"][f"{dx:g}"] = size
        last_warm = base / "warm" / "log.lammps"
    if report["tuning"]:
        ref = report["tuning"][0]["steps_per_s"]
        for t in report["tuning"]:
            t["extra"]["vs_default"] = t["steps_per_s"] / ref
    report["paper"] = _paper(scene_path, paper_dx, paper_steps, out_dir / "paper",
                             full_log, last_warm, log)
    # a whole run of the same scene, if one finished (`seawall run SCENE --out runs/paper_full`)
    measured = measured_run(repo_root() / PAPER_RUN if paper_run is None else paper_run,
                            paper_scene(scene_path, paper_dx))
    report["paper"]["measured"] = measured
    if measured:
        log(f"perf: paper resolution, whole run in {measured['run_dir']}: "
            f"{measured['wall_s'] / 60:.0f} min")
    report["load_end"] = _load()
    report["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    _write(results, report)
    return report


def _write(results: Path, report: dict) -> None:
    results.mkdir(parents=True, exist_ok=True)
    (results / "perf.json").write_text(json.dumps(report, indent=1, default=float) + "\n")
    (results / "perf.md").write_text(markdown(report))


def _segments(scene, dx: float, start: tuple, steps: int, base: Path) -> dict[str, Segment]:
    """One of each segment (full on 1 rank, pair-only, full on RANKS ranks rcb and brick)."""
    restart, step, _ = start
    got = {"full_1": Segment.measure("full, 1 rank", dx, 1, "rcb",
                                     full(scene, restart, step, steps, base / "full_1",
                                          ranks=1), base / "full_1")}
    every = max(1, round(steps / (got["full_1"].neighbor_builds or 1)))
    got["pair_1"] = Segment.measure("pair-only, 1 rank", dx, 1, "brick",
                                    pair_only(scene, restart, steps, every, base / "pair_1"),
                                    base / "pair_1")
    got["pair_1"].extra["neigh_every"] = every
    for dec, balance in (("rcb", 1), ("brick", 0)):
        key = f"full_{RANKS}_{dec}"
        got[key] = Segment.measure(f"full, {RANKS} ranks, {dec}", dx, RANKS, dec,
                                   full(scene, restart, step, steps, base / key, ranks=RANKS,
                                        balance=balance), base / key)
    return got


def _bench_size(scene, dx: float, start: tuple, steps: int, base: Path, repeats: int,
                log) -> dict:
    """The segments of one bench size and their ratios, and the reduction's throughput."""
    restart, step, warm_run = start
    # every segment `repeats` times, interleaved, the fastest kept: a segment lasts seconds,
    # and one burst of other work on a shared machine moves a single run
    segs, history = {}, {}
    for _ in range(repeats):
        for key, seg in _segments(scene, dx, start, steps, base).items():
            history.setdefault(key, []).append(round(seg.steps_per_s, 1))
            if key not in segs or seg.steps_per_s > segs[key].steps_per_s:
                segs[key] = seg
    for key, seg in segs.items():
        seg.extra["all_steps_per_s"] = history[key]
    one = segs["full_1"].steps_per_s
    size = {"dx": dx, "particles": geometry.particle_counts(scene)["total"], "warm_step": step,
            "warm_up": asdict(Segment.measure("warm-up", dx, last_timing(warm_run.log).procs,
                                              "rcb", warm_run, base / "warm")),
            "segments": {k: asdict(s) for k, s in segs.items()},
            "pipeline_vs_pair": one / segs["pair_1"].steps_per_s,
            "pair_time_ratio": (segs["full_1"].seconds.get("Pair", math.nan)
                                / segs["pair_1"].seconds.get("Pair", math.nan)),
            "efficiency_rcb": segs["full_2_rcb"].steps_per_s / (RANKS * one),
            "efficiency_brick": segs["full_2_brick"].steps_per_s / (RANKS * one)}
    cpu_one = segs["full_1"].extra["steps_per_cpu_s"]
    for key in ("rcb", "brick"):  # the same ratio in CPU time (see Segment.measure)
        size[f"cpu_efficiency_{key}"] = (segs[f"full_2_{key}"].extra["steps_per_cpu_s"]
                                         / cpu_one)
    size["pipeline_vs_pair_cpu"] = cpu_one / segs["pair_1"].extra["steps_per_cpu_s"]
    log(f"perf: dx = {dx:g}: full/pair-only {size['pipeline_vs_pair']:.3f}, efficiency "
        f"rcb {size['efficiency_rcb']:.1%}, brick {size['efficiency_brick']:.1%}")
    # the reduction: a dump with a frame every step (frames as the 200 Hz dump's)
    red, red_bin = base / "reduction", base / "reduction_binary"  # the same frames, binary
    full(scene, restart, step, steps, red, ranks=1, overrides={"probe_every": 1})
    full(scene, restart, step, steps, red_bin, ranks=1,
         overrides={"probe_every": 1, "restart_every": 0,
                    "walldump": WALL_DUMP_FILES["binary"]})
    size["reduction"] = reduction_rates(red, repeats=repeats, binary_dir=red_bin)
    log(f"perf: dx = {dx:g}: reduction {size['reduction']['pressures_now_rate']:.3g} "
        f"particle-frames/s (before: {size['reduction']['pressures_before_rate']:.3g})")
    return size


def _tuning(scene, dx: float, start: tuple, steps: int, base: Path, tuning: dict,
            repeats: int, log) -> list[dict]:
    """Every tuning option `repeats` times, interleaved; the fastest of each (the least
    disturbed by other work on the machine) is kept, with the rates of all its runs."""
    restart, step, _ = start
    kept: dict[str, Segment] = {}
    for rep in range(repeats):
        for name, (tune, overrides) in tuning.items():
            key = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")[:40]
            run_dir = base / "tune" / f"{key}_{rep}"
            s = Segment.measure(name, dx, RANKS, "rcb",
                                full(scene, restart, step, steps, run_dir, ranks=RANKS,
                                     tune=tune, overrides=overrides), run_dir)
            s.extra["rates"] = kept[name].extra["rates"] if name in kept else []
            s.extra["rates"].append(s.steps_per_s)
            if name not in kept or s.steps_per_s > kept[name].steps_per_s:
                kept[name] = s
            kept[name].extra["rates"] = s.extra["rates"]
            log(f"perf: tuning {name}: {s.steps_per_s:.0f} steps/s")
    return [asdict(s) for s in kept.values()]


def _paper(scene_path, paper_dx, paper_steps: int, run_dir: Path, full_log, last_warm: Path,
           log) -> dict:
    """The paper scene at paper resolution from t = 0 for `paper_steps` steps, and its time to
    solution extrapolated with the slow-down of a whole run (full_log) [min]."""
    scene = paper_scene(scene_path, paper_dx)
    d = derived(scene)
    n = geometry.particle_counts(scene)["total"]
    log(f"perf: paper resolution dx = {scene.resolution.dx:g} m, {n} particles, "
        f"{paper_steps} steps on {RANKS} ranks")
    run = run_input(scene, run_dir, ranks=RANKS, variables={"run_steps": paper_steps})
    seg = Segment.measure("paper resolution, first steps", scene.resolution.dx, RANKS, "rcb",
                          run, run_dir)
    if full_log is None:
        demo = repo_root() / "runs" / "demo" / "log.lammps"
        complete = demo.is_file() and parse_timing(demo.read_text())
        full_log = demo if complete else last_warm
    slow = slowdown(Path(full_log).read_text(), paper_steps)
    nsteps = math.ceil(scene.time.t_end / d["dt"] * (1 - 1e-9))
    setup = max(seg.wall_time - seg.loop_time, 0.0)
    loop = nsteps / (seg.steps_per_s * slow["factor"])
    paper = {"segment": asdict(seg), "nsteps": nsteps, "t_end": scene.time.t_end,
             "dt": d["dt"], "particles": n, "setup_s": setup,
             "slowdown": {**slow, "log": str(full_log)},
             "time_to_solution_min": (setup + loop) / 60.0,
             "time_to_solution_first_rate_min": (setup + nsteps / seg.steps_per_s) / 60.0,
             # the same on cores of its own: CPU steps/s of both ranks / ranks
             "time_to_solution_cpu_min": (setup + nsteps / (
                 seg.extra["steps_per_cpu_s"] * RANKS * slow["factor"])) / 60.0}
    log(f"perf: paper resolution {seg.steps_per_s:.1f} steps/s; extrapolated time to solution "
        f"{paper['time_to_solution_min']:.0f} min")
    return paper


def record_measured(results: Path | str, paper_run: Path | str | None = None,
                    log=print) -> dict:
    """Add a finished whole run (measured_run) to the report a bench call wrote in `results`
    (perf.json, perf.md) without running the bench again: the run is a measurement of its own,
    the ratios stay those of that call. Raises ValueError if there is no report or the run is
    not a finished whole run of the report's paper scene."""
    results = Path(results)
    if not (results / "perf.json").is_file():
        raise ValueError(f"{results / 'perf.json'}: no perf report to add the run to "
                         f"(run `seawall bench perf` first)")
    report = json.loads((results / "perf.json").read_text())
    run = repo_root() / PAPER_RUN if paper_run is None else Path(paper_run)
    dx = report["paper"]["segment"]["dx"]
    measured = measured_run(run, paper_scene(report.get("scene", PAPER_SCENE), dx))
    if measured is None:
        raise ValueError(f"{run}: no finished whole run (from step 0 to the last step) of the "
                         f"paper scene at dx {dx:g} m")
    measured["recorded"] = time.strftime("%Y-%m-%d %H:%M:%S")
    report["paper"]["measured"] = measured
    _write(results, report)
    log(f"perf: whole run in {run}: {measured['wall_s'] / 60:.1f} min, added to "
        f"{results / 'perf.md'}")
    return measured
