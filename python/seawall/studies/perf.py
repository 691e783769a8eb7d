"""Performance report of the seawall pipeline: `seawall bench perf` -> results/perf.{md,json}.

Every number comes from LAMMPS runs (and reductions) made by one call of :func:`perf`, so the
ratios compare runs made under the same load. Per bench size (the paper scene at a coarse dx):

1. a *warm-up* run of inputs/wave.in from t = 0 to ``warm`` s writes a restart file:
   the segments below start from that state (waves running, the paddle at speed), not from
   the fluid at rest (where the lists are rebuilt less than half as often: every 45 steps
   against 20 at dx = 0.1 m);
2. *full*: wave.in resumed from it (`-var restart`, as ``seawall run --resume`` runs it: plugin
   wall force and paddle, run guard, dumps, rcb load balance) on 1 rank, on 2 ranks with rcb and
   on 2 ranks with the stock brick decomposition (balance 0);
3. *pair-only*: inputs/bench/pair_only.in on the same restart, 1 rank: stock pair sph/taitwater
   and fix sph only, the particles held still (timestep 0) and the neighbour lists rebuilt at
   the full run's average interval, i.e. the same particles, neighbours and build count;
4. the *tuning* options (neighbour skin, check interval, dumps, balance interval) as segments
   of the full 2-rank run, from copies of wave.in with one line changed (:func:`tuned_input`);
5. *reduction*: a full 1-rank segment with the near-wall dump written every step, reduced by
   the dump reader before its speed-up (reduce.py at git revision REDUCER_BASELINE) and now.

And once: the paper scene at paper resolution on 2 ranks from t = 0 for ``paper_steps``
steps, whose rate, corrected by the slow-down of a whole run against its first steps, is
extrapolated to the 40 s run (time to solution; an extrapolation, not a measurement).
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import re
import shutil
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.run.lammps import parse_thermo, run_lammps
from seawall.run.pipeline import run_metadata, wave_input, write_run_json
from seawall.run.provenance import versions
from seawall.run.rundir import PADDLE_DAT, RUN_JSON, WALL_DUMP, WALL_DUMP_FILES, RunDir
from seawall.run.runtime import repo_root
from seawall.run.wave_vars import lammps_vars
from seawall.scene import Scene, derived, geometry, load_scene

PAPER_SCENE = "inputs/scenes/seawall_paper.toml"
PAIR_ONLY = "inputs/bench/pair_only.in"
PAPER_RUN = "runs/paper_full"  # where the README's whole paper-resolution run goes
SIZES = (0.1, 0.07)    # m: the bench sizes (7.7k and 15.7k particles)
STEPS = 3000           # steps per segment
WARM = 5.0             # s: the segments start here (the paddle at 40 % of its stroke)
PAPER_STEPS = 2000     # steps of the paper-resolution segment
RANKS = 2
# the reduce.py whose dump reader the speed-up replaced (the "before" of the reduction rate)
REDUCER_BASELINE = "2ba0960"
TARGETS = {"pipeline_vs_pair": 0.9, "parallel_efficiency": 0.85,
           "reduction_rate": 2.0e6, "time_to_solution_min": 45.0}
# tuning options: name -> (wave.in changes for tuned_input, -var overrides)
TUNING = {
    "default (skin 0.2 h, check every step, balance every 1000)": ({}, {}),
    "skin 0.1 h": ({"skin": 0.1}, {}),
    "skin 0.3 h": ({"skin": 0.3}, {}),
    "skin 0.5 h": ({"skin": 0.5}, {}),
    "check every 2 steps": ({"neigh_every": 2}, {}),
    "check every 5 steps": ({"neigh_every": 5}, {}),
    "no dumps": ({}, {"probe_every": 100_000_000, "snap_every": 0, "restart_every": 0}),
    "balance every 100": ({"balance_every": 100}, {}),
    "balance every 10000": ({"balance_every": 10000}, {}),
}


# --------------------------------------------------------------------------------------------
# LAMMPS log: the timer breakdown
# --------------------------------------------------------------------------------------------

SECTIONS = ("Pair", "Bond", "Kspace", "Neigh", "Comm", "Output", "Modify", "Other")
_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                   re.M)
_ROW = re.compile(r"^(\w+)\s*\|(.*)$")
_BUILDS = re.compile(r"^Neighbor list builds = (\d+)", re.M)
_DANGEROUS = re.compile(r"^Dangerous builds = (\d+)", re.M)
_CPU_USE = re.compile(r"^([0-9.]+)% CPU use with", re.M)


@dataclass(frozen=True)
class Timing:
    """One `run` of a LAMMPS log: loop time [s], ranks, steps, atoms, and per section of the
    "MPI task timing breakdown" the average time over ranks [s] and its % of the loop time;
    cpu_use: LAMMPS' "% CPU use" (CPU time / wall time per rank: well below 100 on a machine
    busy with other work)."""
    loop_time: float
    procs: int
    steps: int
    atoms: int
    seconds: dict
    percent: dict
    neighbor_builds: int | None
    dangerous_builds: int | None
    cpu_use: float | None = None

    @property
    def steps_per_s(self) -> float:
        return self.steps / self.loop_time if self.loop_time > 0 else math.nan


def parse_timing(text: str) -> list[Timing]:
    """Every run's timing in a LAMMPS log (one Timing per "Loop time of" line)."""
    out = []
    loops = list(_LOOP.finditer(text))
    for n, m in enumerate(loops):
        end = loops[n + 1].start() if n + 1 < len(loops) else len(text)
        chunk = text[m.end():end]
        seconds, percent = {}, {}
        head = chunk.find("MPI task timing breakdown:")
        if head >= 0:
            for line in chunk[head:].splitlines()[3:]:
                row = _ROW.match(line)
                if row is None or row.group(1) not in SECTIONS:
                    if seconds:
                        break
                    continue
                cells = [c.strip() for c in row.group(2).split("|")]
                if len(cells) != 5:
                    raise ValueError(f"timing breakdown row {line!r}: expected 6 '|' fields")
                seconds[row.group(1)] = float(cells[1])  # avg over ranks
                percent[row.group(1)] = float(cells[4])
        builds, dangerous = _BUILDS.search(chunk), _DANGEROUS.search(chunk)
        cpu = _CPU_USE.search(chunk)
        out.append(Timing(float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4)),
                          seconds, percent, int(builds.group(1)) if builds else None,
                          int(dangerous.group(1)) if dangerous else None,
                          float(cpu.group(1)) if cpu else None))
    return out


def last_timing(log: Path) -> Timing:
    runs = parse_timing(Path(log).read_text())
    if not runs:
        raise ValueError(f"{log}: no 'Loop time of' line (did the run finish?)")
    return runs[-1]


def rate_profile(text: str) -> tuple[list[float], list[float]]:
    """(step, elapsed loop seconds) at every thermo line of the last run (thermo column CPU)."""
    return _rate_profile(parse_thermo(text)[-1])


def _rate_profile(block: dict) -> tuple[list[float], list[float]]:
    if "CPU" not in block:
        raise ValueError("thermo output has no CPU column")
    return block["Step"], block["CPU"]


def slowdown(text: str, first_steps: int) -> dict:
    """A whole run's mean rate against its rate over the first `first_steps` steps."""
    steps, cpu = rate_profile(text)
    k = next((i for i, s in enumerate(steps) if s - steps[0] >= first_steps), None)
    if k is None or cpu[-1] <= 0 or cpu[k] <= 0:
        raise ValueError(f"the run has fewer than {first_steps} steps of thermo output")
    first = (steps[k] - steps[0]) / cpu[k]
    whole = (steps[-1] - steps[0]) / cpu[-1]
    return {"first_steps": steps[k] - steps[0], "first_rate": first, "mean_rate": whole,
            "factor": whole / first, "steps": steps[-1] - steps[0]}


def measured_run(run_dir: Path | str, scene: Scene) -> dict | None:
    """The time to solution of a whole run of `scene` made by `seawall run` in run_dir, from
    its logs: None if there is no such finished run there (missing, stopped, not from t = 0,
    or of another scene).

    A run resumed after a stop (`seawall run --resume`) counts every LAMMPS call: a call
    that was killed printed no total wall time, so its time is the elapsed loop time of its
    last thermo line (short by the set-up and at most one thermo interval), and the steps it
    made after its last restart file are made again by the next call (`redone_steps`)."""
    run_dir = Path(run_dir)
    logs, meta_path = RunDir(run_dir).run_logs(), run_dir / "run.json"
    if not (logs[-1].is_file() and meta_path.is_file()):
        return None
    d = derived(scene)
    # the run's own record of what it ran, as `seawall run` wrote it (pipeline.run_metadata)
    written = json.loads(json.dumps(run_metadata(scene)["derived"]))
    if json.loads(meta_path.read_text()).get("derived") != written:
        return None
    texts = [p.read_text() for p in logs]
    wall = re.search(r"^Total wall time: (\d+):(\d\d):(\d\d)\s*$", texts[-1], re.M)
    runs = parse_timing(texts[-1]) if wall else []
    blocks = [parse_thermo(t)[-1] for t in texts] if runs else []  # each call's last run
    profiles = [_rate_profile(b) for b in blocks]
    # whole: the calls chain from step 0 to the scene's last step, the final one finished
    if not runs or not all(len(s) > 1 for s, _ in profiles) or profiles[0][0][0] != 0 \
            or profiles[-1][0][-1] != d["n_steps"] \
            or any(nxt[0][0] > prev[0][-1] for prev, nxt in zip(profiles, profiles[1:])):
        return None
    h, m, sec = (int(g) for g in wall.groups())
    killed_s = sum(cpu[-1] for _, cpu in profiles[:-1])
    last = runs[-1]
    # a machine suspended mid-run (a paused VM) shows as one thermo interval far longer than
    # the others: report the longest against the median, and the time without the excess
    gaps = np.concatenate([np.diff(np.asarray(cpu, dtype=float)) for _, cpu in profiles])
    median = float(np.median(gaps)) if gaps.size else 0.0
    excess = float(np.sum(np.maximum(gaps - 20.0 * median, 0.0))) if median > 0 else 0.0
    # other work on the cores slows both ranks (each waits for the other): intervals over 3x
    # the median, and what they took beyond the median rate
    slow = gaps[gaps > 3.0 * median] if median > 0 else gaps[:0]
    return {"run_dir": _shown(run_dir), "wall_s": 3600 * h + 60 * m + sec + killed_s,
            "loop_s": sum(r.loop_time for r in runs) + killed_s, "steps": d["n_steps"],
            "atoms": runs[-1].atoms, "cpu_use": runs[-1].cpu_use,
            "lammps_calls": len(logs), "logs": [p.name for p in logs],
            "redone_steps": int(sum(prev[0][-1] - nxt[0][0]
                                    for prev, nxt in zip(profiles, profiles[1:]))),
            # what those steps took in the call that made them first: without it, the time of
            # one uninterrupted run
            "redone_s": float(sum(prev[1][-1] - np.interp(nxt[0][0], prev[0], prev[1])
                                  for prev, nxt in zip(profiles, profiles[1:]))),
            "longest_thermo_interval_s": float(gaps.max()) if gaps.size else 0.0,
            "median_thermo_interval_s": median, "paused_s": excess,
            "thermo_intervals": int(gaps.size), "disturbed_intervals": int(slow.size),
            "disturbed_s": float(np.sum(slow - median)),
            # the profile of the final call: what the flow costs late in the run
            "last_call": {"steps": last.steps, "percent": last.percent,
                          "neighbor_builds": last.neighbor_builds,
                          "dangerous_builds": last.dangerous_builds},
            **_cost_per_interval(blocks)}


def _cost_per_interval(blocks: list[dict], parts: int = 8) -> dict:
    """LAMMPS loop seconds per 1/parts of the simulated time, over the calls of a stopped and
    resumed run (each stretch from the call that made it first), from the thermo columns Time
    and CPU (blocks: the last thermo block of each call's log, in order): how the cost grows
    with the waves. Empty without a Time column."""
    if not all("Time" in b and len(b["Time"]) > 1 for b in blocks):
        return {}
    times, cost, offset = [], [], 0.0
    for k, b in enumerate(blocks):
        t, cpu = np.asarray(b["Time"]), np.asarray(b["CPU"])
        stop = blocks[k + 1]["Time"][0] if k + 1 < len(blocks) else t[-1]
        keep = t < stop
        t_k = np.append(t[keep], stop)
        c_k = np.append(cpu[keep], np.interp(stop, t, cpu)) - cpu[0] + offset
        times += list(t_k[:-1] if k + 1 < len(blocks) else t_k)
        cost += list(c_k[:-1] if k + 1 < len(blocks) else c_k)
        offset = c_k[-1]
    edges = np.linspace(times[0], times[-1], parts + 1)
    at = np.interp(edges, times, cost)
    return {"interval_s": float(edges[1] - edges[0]),
            "cost_per_interval_s": [float(v) for v in np.diff(at)]}


def _shown(path: Path) -> str:
    """A path as a report names it: relative to the checkout when it is inside it."""
    try:
        return str(Path(path).resolve().relative_to(repo_root()))
    except ValueError:
        return str(path)


def paper_scene(scene_path: str | Path = PAPER_SCENE, dx: float | None = None) -> Scene:
    """The scene of the time-to-solution measure: the paper scene at its own dx (or `dx`)."""
    scene = load_scene(repo_root() / scene_path)
    return scene if dx is None else scene.replace({"resolution.dx": dx})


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
    (results / "perf.json").write_text(json.dumps(report, indent=1, default=float) + "\n")
    (results / "perf.md").write_text(markdown(report))
    log(f"perf: whole run in {run}: {measured['wall_s'] / 60:.1f} min, added to "
        f"{results / 'perf.md'}")
    return measured


# --------------------------------------------------------------------------------------------
# Inputs
# --------------------------------------------------------------------------------------------

_TUNE_LINES = {
    "skin": ("neighbor     $(0.2*v_h) bin\n", "neighbor     $({v}*v_h) bin\n"),
    "neigh_every": ("neigh_modify every 1 delay 0 check yes\n",
                    "neigh_modify every {v} delay 0 check yes\n"),
    "balance_every": ('then "fix balance all balance 1000 1.1 rcb"',
                      'then "fix balance all balance {v} 1.1 rcb"'),
}


def tuned_input(dest: Path, **changes) -> Path:
    """A copy of inputs/wave.in at `dest` with tuning lines changed: skin (neighbour skin / h),
    neigh_every (steps between list checks), balance_every (steps between rcb balances).
    Raises ValueError if wave.in no longer holds the line a change replaces."""
    text = wave_input().read_text()
    for name, value in changes.items():
        if name not in _TUNE_LINES:
            raise ValueError(f"unknown tuning option {name!r}; allowed: {sorted(_TUNE_LINES)}")
        if not (isinstance(value, (int, float)) and value > 0):
            raise ValueError(f"tuning option {name} must be a number > 0, got {value!r}")
        old, new = _TUNE_LINES[name]
        if text.count(old) != 1:
            raise ValueError(f"inputs/wave.in has no single line {old.strip()!r} to tune")
        text = text.replace(old, new.format(v=value))
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    dest.write_text(text)
    return dest


def bench_scene(dx: float, scene_path: str | Path = PAPER_SCENE) -> Scene:
    scene = load_scene(repo_root() / scene_path)
    if scene.walls.treatment != "lj":
        raise ValueError(f"the pair-only input knows walls.treatment 'lj' only, the scene has "
                         f"{scene.walls.treatment!r}")
    return scene.replace({"resolution.dx": dx})


# --------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------

@dataclass
class Segment:
    """One timed LAMMPS run."""
    name: str
    dx: float
    ranks: int
    decomposition: str      # rcb | brick
    atoms: int
    steps: int
    loop_time: float        # s
    wall_time: float        # s, the whole process (setup included)
    steps_per_s: float
    particle_steps_per_s: float
    percent: dict           # timer breakdown, % of the loop time
    seconds: dict
    neighbor_builds: int | None
    dangerous_builds: int | None
    cpu_use: float | None   # % (LAMMPS' "CPU use": < 100 when other work took the cores)
    run_dir: str
    extra: dict = field(default_factory=dict)


def _segment(name, dx, ranks, decomposition, run, run_dir) -> Segment:
    t = last_timing(run.log)
    rate = t.steps_per_s
    seg = Segment(name, dx, ranks, decomposition, t.atoms, t.steps, t.loop_time,
                  run.wall_time, rate, rate * t.atoms, t.percent, t.seconds,
                  t.neighbor_builds, t.dangerous_builds, t.cpu_use, str(run_dir))
    # steps per CPU second of all ranks: the rate on cores of its own (MPI waits spin, so
    # a rank waiting for a descheduled partner still counts: a pessimistic estimate)
    cpu = t.loop_time * (t.cpu_use or math.nan) / 100.0 * ranks
    seg.extra["steps_per_cpu_s"] = t.steps / cpu if cpu > 0 else math.nan
    return seg


@dataclass(frozen=True)
class _Finished:
    """A LAMMPS run found on disk (the warm-up of an earlier bench call)."""
    log: Path
    wall_time: float


def _warm_up(scene: Scene, run_dir: Path, warm: float, ranks: int, reuse: bool):
    """wave.in from t = 0 to `warm` s; returns (restart file, its step, the run).

    reuse: keep a finished warm-up of the same scene and step in run_dir (it only sets the
    state the segments start from, no ratio depends on its speed)."""
    d = derived(scene)
    step = max(1, round(warm / d["dt"]))
    restart = run_dir / "wave.restart.1"
    if reuse and restart.is_file() and (run_dir / "log.lammps").is_file():
        meta = json.loads((run_dir / "run.json").read_text())
        runs = parse_timing((run_dir / "log.lammps").read_text())
        if meta.get("lammps_vars") == lammps_vars(scene) and runs and runs[-1].steps == step:
            return restart, step, _Finished(run_dir / "log.lammps", math.nan)
    variables = {**lammps_vars(scene), "run_steps": step, "restart_every": step,
                 "snap_every": 0}
    run_dir.mkdir(parents=True, exist_ok=True)
    write_run_json(scene, run_dir)
    run = run_lammps(input=_copy(wave_input(), run_dir), cwd=run_dir, ranks=ranks,
                     variables=variables)
    if not restart.is_file():
        raise FileNotFoundError(f"the warm-up run wrote no {restart}")
    return restart, step, run


def _copy(src: Path, run_dir: Path, name: str = "wave.in") -> Path:
    """LAMMPS reads its input lazily: each run gets its own copy (as run_scene does)."""
    run_dir.mkdir(parents=True, exist_ok=True)
    dest = run_dir / name
    if Path(src).resolve() != dest.resolve():
        shutil.copyfile(src, dest)
    return dest


def _full(scene, restart, step, steps, run_dir, *, ranks, balance=1, tune=None, overrides=None):
    """wave.in resumed from `restart` (step `step`) for `steps` steps."""
    run_dir.mkdir(parents=True, exist_ok=True)
    # a resumed wave.in appends to its dumps: start each segment without an earlier call's
    for old in [*run_dir.glob("dump.*.lammpstrj*"), run_dir / "paddle.dat"]:
        old.unlink(missing_ok=True)
    shutil.copyfile(restart, run_dir / restart.name)
    script = tuned_input(run_dir / "wave.in", **(tune or {}))
    write_run_json(scene, run_dir)
    variables = {**lammps_vars(scene), "restart": restart.name, "run_steps": step + steps,
                 "balance": balance, **(overrides or {})}
    return run_lammps(input=script, cwd=run_dir, ranks=ranks, variables=variables)


def _pair_only(scene, restart, steps, neigh_every, run_dir):
    run_dir.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(restart, run_dir / restart.name)
    v = lammps_vars(scene)
    variables = {"restart": restart.name, "pairsph": v["pairsph"], "dx": v["dx"],
                 "hfac": v["hfac"], "rho0": v["rho0"], "c0": v["c0"], "visc": v["visc"],
                 "g": v["g"], "r0": v["r0"], "neigh_every": neigh_every,
                 "thermo_every": v["thermo_every"], "run_steps": steps}
    script = _copy(repo_root() / PAIR_ONLY, run_dir, "pair_only.in")
    return run_lammps(input=script, cwd=run_dir, ranks=1, variables=variables)


# --------------------------------------------------------------------------------------------
# Reduction throughput
# --------------------------------------------------------------------------------------------

def baseline_reducer(revision: str = REDUCER_BASELINE):
    """The reducer at git `revision`, from its stored copy baselines/reduce_<revision>.py.txt,
    imported as seawall._reduce_<revision>."""
    name = f"seawall._reduce_{revision}"
    if name in sys.modules:
        return sys.modules[name]
    path = Path(__file__).with_name("baselines") / f"reduce_{revision}.py.txt"
    spec = importlib.util.spec_from_loader(name, loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "seawall"
    exec(compile(path.read_text(), str(path), "exec"), module.__dict__)  # noqa: S102
    # its reduce_run writes with today's seawall.io.results: the /surface fields added since
    # (eta_body, format 3) it does not compute are written as NaN
    old_surface = module.free_surface

    def free_surface(*args, **kwargs):
        out = old_surface(*args, **kwargs)
        out.setdefault("eta_body", np.full_like(out["eta"], np.nan))
        return out

    module.free_surface = free_surface
    sys.modules[name] = module
    return module


def current_reducer() -> SimpleNamespace:
    """Today's reducer in the interface of the baseline module (what the timings call)."""
    from seawall.io.dump import LammpsDump
    from seawall.reduce.reduction import reduce_run
    from seawall.reduce.wall_pressure import WallPressure

    return SimpleNamespace(LammpsDump=LammpsDump, WallPressure=WallPressure,
                           reduce_run=reduce_run,
                           load_run_json=lambda run_dir: RunDir(run_dir).read_meta().raw)


def _wall_pressure(module, run_dir: Path, reader):
    d = module.load_run_json(run_dir)["derived"]
    return module.WallPressure(reader, d["x_wall"], d["probe_heights"], rho0=d["rho0"],
                               c0=d["c0"], gamma=d["gamma"], h=d["h"], mass=d["mass"],
                               dt=d["dt"], g=d["g"], kernel=d.get("kernel", "lucy"),
                               y_swl=d["y_swl"], y_wall_toe=d["y_wall_toe"])


def _time_pressures(module, run_dir: Path, path: Path) -> tuple[float, float]:
    """(wall, CPU) seconds from the dump file to the wall-pressure arrays (index, parse,
    kernel sums), as reduce_run does it (a reader that stops before a damaged frame)."""
    t0, c0 = time.perf_counter(), time.process_time()
    reader = module.LammpsDump(path, dt=1.0, columns=(), on_corrupt="stop")
    _wall_pressure(module, run_dir, reader).run()
    reader.close()
    return time.perf_counter() - t0, time.process_time() - c0


def _time_reduce_run(module, run_dir: Path, out: Path, n_workers: int = 1):
    t0, c0 = time.perf_counter(), time.process_time()
    module.reduce_run(run_dir, out, n_workers=n_workers)
    return time.perf_counter() - t0, time.process_time() - c0


LEAN_COLUMNS = ("id", "type", "x", "y", "c_rho")  # what the reduction reads (+ id)


def lean_copy(src: Path, dest: Path, columns=LEAN_COLUMNS) -> Path:
    """A copy of a text dump with only `columns`, each field's text unchanged: what the dump
    would be with `dump ... custom N FILE id type x y c_rho` in wave.in."""
    data = Path(src).read_bytes()
    lines = data.split(b"\n")
    names = None
    out = []
    for line in lines:
        if line.startswith(b"ITEM: ATOMS"):
            names = line.split()[2:]
            keep = [names.index(c.encode()) for c in columns]
            out.append(b"ITEM: ATOMS " + b" ".join(c.encode() for c in columns))
            continue
        fields = line.split(b" ")
        if names is not None and len(fields) == len(names) and fields[0].isdigit():
            out.append(b" ".join(fields[k] for k in keep))
        else:
            out.append(line)
    Path(dest).write_bytes(b"\n".join(out))
    return Path(dest)


def _link_reduce_dir(src_dir: Path, dest: Path, dump: Path | None = None) -> Path:
    """dest/ with run.json, paddle.dat and the wall dump of src_dir (or `dump`) only."""
    now = current_reducer()

    dest.mkdir(exist_ok=True)
    for name in (RUN_JSON, PADDLE_DAT):
        if (src_dir / name).is_file() and not (dest / name).exists():
            os.symlink((src_dir / name).resolve(), dest / name)
    src = dump or RunDir(src_dir).find_dump(WALL_DUMP)
    binary = WALL_DUMP_FILES["binary"]
    wall = dest / (binary if src.name == binary else WALL_DUMP)
    if not wall.exists():
        os.symlink(src.resolve(), wall)
    return dest


def reduction_rates(run_dir: Path, *, repeats: int = 3, binary_dir: Path | None = None) -> dict:
    """Particle-frames/s of the near-wall dump of `run_dir` (which needs run.json): the reader
    before the speed-up and now, dump -> pressures and reduce_run (-> results.h5, without the
    snapshot dump), interleaved, best of `repeats`; the same dump with the lean columns
    (:data:`LEAN_COLUMNS`), reduce_run in 2 processes, and the analysis alone (frames parsed
    beforehand: the bound for a dump format that costs nothing to parse). binary_dir: a run
    of the same segment with output.wall_dump = "binary" (the same frames as dump.wall.bin),
    timed the same way."""
    now = current_reducer()

    before = baseline_reducer()
    path = RunDir(run_dir).find_dump(WALL_DUMP)
    lean_dir = run_dir / "reduce_lean"
    lean_dir.mkdir(exist_ok=True)
    lean = lean_copy(path, lean_dir / "lean.lammpstrj")
    lean_dir = _link_reduce_dir(run_dir, lean_dir, lean)
    lean = lean_dir / WALL_DUMP
    with LammpsDump(path, columns=()) as index:
        pf = int(index.n_atoms.sum())
        frames = index.n_frames
    red_dir = _link_reduce_dir(run_dir, run_dir / "reduce_only")  # no snapshot dump
    jobs = {
        "pressures_before": lambda: _time_pressures(before, run_dir, path),
        "pressures_now": lambda: _time_pressures(now, run_dir, path),
        "pressures_lean": lambda: _time_pressures(now, lean_dir, lean),
        "reduce_run_before": lambda: _time_reduce_run(before, red_dir, red_dir / "b.h5"),
        "reduce_run_now": lambda: _time_reduce_run(now, red_dir, red_dir / "n.h5"),
        "reduce_run_2proc": lambda: _time_reduce_run(now, red_dir, red_dir / "n2.h5", 2),
        "analysis_only": lambda: _time_analysis(now, run_dir, path),
    }
    if binary_dir is not None:
        bin_path = RunDir(binary_dir).find_dump(WALL_DUMP)
        with LammpsDump(bin_path, columns=()) as index:
            if not index.binary or int(index.n_atoms.sum()) != pf:
                raise ValueError(f"{bin_path}: not a binary dump of the same {pf} "
                                 f"particle-frames")
        bin_red = _link_reduce_dir(binary_dir, binary_dir / "reduce_only", bin_path)
        jobs["pressures_binary"] = lambda: _time_pressures(now, binary_dir, bin_path)
        jobs["reduce_run_binary"] = lambda: _time_reduce_run(now, bin_red, bin_red / "n.h5")
    best = {k: (math.inf, math.inf) for k in jobs}
    for _ in range(repeats):  # interleaved: a burst of other work hits every variant alike
        for k, job in jobs.items():
            wall, cpu = job()
            best[k] = (min(best[k][0], wall), min(best[k][1], cpu))
    out = {"particle_frames": pf, "frames": frames, "atoms_per_frame": pf / max(frames, 1)}
    out.update({f"{k}_s": v[0] for k, v in best.items()})
    out.update({f"{k}_rate": pf / v[0] for k, v in best.items()})
    # per CPU second of this process (the 2-process run's workers are not counted: omitted)
    out.update({f"{k}_cpu_rate": pf / v[1] for k, v in best.items() if k != "reduce_run_2proc"})
    out["speedup_pressures"] = best["pressures_before"][0] / best["pressures_now"][0]
    out["speedup_reduce_run"] = best["reduce_run_before"][0] / best["reduce_run_now"][0]
    out["speedup_pressures_cpu"] = best["pressures_before"][1] / best["pressures_now"][1]
    return out


def _time_analysis(module, run_dir: Path, path: Path) -> float:
    reader = module.LammpsDump(path, dt=1.0, columns=(), on_corrupt="stop")
    wp = _wall_pressure(module, run_dir, reader)  # sets the columns
    frames = list(reader)
    reader._iter_frames = lambda indices: (frames[k] for k in indices)
    t0, c0 = time.perf_counter(), time.process_time()
    wp.run()
    return time.perf_counter() - t0, time.process_time() - c0


# --------------------------------------------------------------------------------------------
# The bench
# --------------------------------------------------------------------------------------------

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
    wave.in log (thermo CPU column) for the slow-down of a whole run against its first steps (None: runs/demo/log.lammps if it is
    complete, else the warm-up run of the last size); reuse_warm: keep finished warm-ups
    found in out_dir; warm_ranks: ranks of the warm-up (1: on a machine shared with other
    work a 2-rank run waits for its partner and is the slower one)."""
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
        n = geometry.particle_counts(scene)["total"]
        base = out_dir / f"dx{dx:g}"
        log(f"perf: dx = {dx:g} m, {n} particles: warm-up to {warm:g} s on {warm_ranks} rank(s)")
        restart, step, warm_run = _warm_up(scene, base / "warm", warm, warm_ranks, reuse_warm)
        # every segment `repeats` times, interleaved, the fastest kept: a 3000-step segment
        # lasts seconds, and one burst of other work on a 2-core machine moves a single run
        segs, history = {}, {}
        for _ in range(repeats):
            got = {}
            got["full_1"] = _segment("full, 1 rank", dx, 1, "rcb",
                                     _full(scene, restart, step, steps, base / "full_1",
                                           ranks=1), base / "full_1")
            builds = got["full_1"].neighbor_builds or 1
            every = max(1, round(steps / builds))
            got["pair_1"] = _segment("pair-only, 1 rank", dx, 1, "brick",
                                     _pair_only(scene, restart, steps, every, base / "pair_1"),
                                     base / "pair_1")
            got["pair_1"].extra["neigh_every"] = every
            got["full_2_rcb"] = _segment(f"full, {RANKS} ranks, rcb", dx, RANKS, "rcb",
                                         _full(scene, restart, step, steps, base / "full_2_rcb",
                                               ranks=RANKS), base / "full_2_rcb")
            got["full_2_brick"] = _segment(f"full, {RANKS} ranks, brick", dx, RANKS, "brick",
                                           _full(scene, restart, step, steps,
                                                 base / "full_2_brick", ranks=RANKS, balance=0),
                                           base / "full_2_brick")
            for key, seg in got.items():
                history.setdefault(key, []).append(round(seg.steps_per_s, 1))
                if key not in segs or seg.steps_per_s > segs[key].steps_per_s:
                    segs[key] = seg
        for key, seg in segs.items():
            seg.extra["all_steps_per_s"] = history[key]
        one = segs["full_1"].steps_per_s
        size = {"dx": dx, "particles": n, "warm_step": step,
                "warm_up": asdict(_segment("warm-up", dx, last_timing(warm_run.log).procs,
                                           "rcb", warm_run, base / "warm")),
                "segments": {k: asdict(s) for k, s in segs.items()},
                "pipeline_vs_pair": one / segs["pair_1"].steps_per_s,
                "pair_time_ratio": (segs["full_1"].seconds.get("Pair", math.nan)
                                    / segs["pair_1"].seconds.get("Pair", math.nan)),
                "efficiency_rcb": segs["full_2_rcb"].steps_per_s / (RANKS * one),
                "efficiency_brick": segs["full_2_brick"].steps_per_s / (RANKS * one)}
        cpu_one = segs["full_1"].extra["steps_per_cpu_s"]
        for key in ("rcb", "brick"):  # the same ratio in CPU time (see _segment)
            size[f"cpu_efficiency_{key}"] = (segs[f"full_2_{key}"].extra["steps_per_cpu_s"]
                                             / cpu_one)
        size["pipeline_vs_pair_cpu"] = cpu_one / segs["pair_1"].extra["steps_per_cpu_s"]
        log(f"perf: dx = {dx:g}: full/pair-only {size['pipeline_vs_pair']:.3f}, efficiency "
            f"rcb {size['efficiency_rcb']:.1%}, brick {size['efficiency_brick']:.1%}")
        # the reduction: a dump with a frame every step (frames as the 200 Hz dump's)
        red = base / "reduction"
        _full(scene, restart, step, steps, red, ranks=1, overrides={"probe_every": 1})
        red_bin = base / "reduction_binary"  # the same frames, output.wall_dump = "binary"
        _full(scene, restart, step, steps, red_bin, ranks=1,
              overrides={"probe_every": 1, "restart_every": 0,
                         "walldump": WALL_DUMP_FILES["binary"]})
        size["reduction"] = reduction_rates(red, repeats=repeats, binary_dir=red_bin)
        log(f"perf: dx = {dx:g}: reduction {size['reduction']['pressures_now_rate']:.3g} "
            f"particle-frames/s (before: {size['reduction']['pressures_before_rate']:.3g})")
        if dx == tuning_dx:
            # every option `repeats` times, interleaved; the fastest of each (the least
            # disturbed by other work on the machine) is kept
            kept = {}
            for rep in range(tuning_repeats):
                for name, (tune, overrides) in tuning.items():
                    key = re.sub(r"[^a-z0-9]+", "_", name.lower()).strip("_")[:40]
                    run_dir = base / "tune" / f"{key}_{rep}"
                    s = _segment(name, dx, RANKS, "rcb",
                                 _full(scene, restart, step, steps, run_dir, ranks=RANKS,
                                       tune=tune, overrides=overrides), run_dir)
                    s.extra["rates"] = kept[name].extra["rates"] if name in kept else []
                    s.extra["rates"].append(s.steps_per_s)
                    if name not in kept or s.steps_per_s > kept[name].steps_per_s:
                        kept[name] = s
                    kept[name].extra["rates"] = s.extra["rates"]
                    log(f"perf: tuning {name}: {s.steps_per_s:.0f} steps/s")
            report["tuning"] = [asdict(s) for s in kept.values()]
        report["sizes"][f"{dx:g}"] = size
        last_warm = base / "warm" / "log.lammps"
    if report["tuning"]:
        ref = report["tuning"][0]["steps_per_s"]
        for t in report["tuning"]:
            t["extra"]["vs_default"] = t["steps_per_s"] / ref
    # time to solution at paper resolution
    scene = paper_scene(scene_path, paper_dx)
    d = derived(scene)
    n = geometry.particle_counts(scene)["total"]
    log(f"perf: paper resolution dx = {scene.resolution.dx:g} m, {n} particles, "
        f"{paper_steps} steps on {RANKS} ranks")
    run_dir = out_dir / "paper"
    run_dir.mkdir(parents=True, exist_ok=True)
    write_run_json(scene, run_dir)
    run = run_lammps(input=_copy(wave_input(), run_dir), cwd=run_dir, ranks=RANKS,
                     variables={**lammps_vars(scene), "run_steps": paper_steps})
    seg = _segment("paper resolution, first steps", scene.resolution.dx, RANKS, "rcb", run,
                   run_dir)
    if full_log is None:
        demo = repo_root() / "runs" / "demo" / "log.lammps"
        complete = demo.is_file() and parse_timing(demo.read_text())
        full_log = demo if complete else last_warm
    slow = slowdown(Path(full_log).read_text(), paper_steps)
    nsteps = math.ceil(scene.time.t_end / d["dt"] * (1 - 1e-9))
    setup = max(seg.wall_time - seg.loop_time, 0.0)
    loop = nsteps / (seg.steps_per_s * slow["factor"])
    report["paper"] = {"segment": asdict(seg), "nsteps": nsteps, "t_end": scene.time.t_end,
                       "dt": d["dt"], "particles": n, "setup_s": setup,
                       "slowdown": {**slow, "log": str(full_log)},
                       "time_to_solution_min": (setup + loop) / 60.0,
                       "time_to_solution_first_rate_min": (setup + nsteps / seg.steps_per_s)
                       / 60.0,
                       # the same on cores of its own: CPU steps/s of both ranks / ranks
                       "time_to_solution_cpu_min": (setup + nsteps / (
                           seg.extra["steps_per_cpu_s"] * RANKS * slow["factor"])) / 60.0}
    log(f"perf: paper resolution {seg.steps_per_s:.1f} steps/s; extrapolated time to solution "
        f"{report['paper']['time_to_solution_min']:.0f} min")
    # a whole run of the same scene, if one finished (`seawall run SCENE --out runs/paper_full`)
    measured = measured_run(repo_root() / PAPER_RUN if paper_run is None else paper_run,
                            scene)
    report["paper"]["measured"] = measured
    if measured:
        log(f"perf: paper resolution, whole run in {measured['run_dir']}: "
            f"{measured['wall_s'] / 60:.0f} min")
    report["load_end"] = _load()
    report["finished"] = time.strftime("%Y-%m-%d %H:%M:%S")
    results.mkdir(parents=True, exist_ok=True)
    (results / "perf.json").write_text(json.dumps(report, indent=1, default=float) + "\n")
    (results / "perf.md").write_text(markdown(report))
    return report


# --------------------------------------------------------------------------------------------
# The report
# --------------------------------------------------------------------------------------------

def _pct(p: dict, key: str) -> str:
    return f"{p[key]:.1f}" if key in p else "-"


def _mark(value: float, target: float, higher: bool = True) -> str:
    ok = value >= target if higher else value <= target
    return "met" if ok else "**missed**"


def _once_min(m: dict) -> float:
    """A measured run's time [min] with the steps a stopped and resumed run made twice
    counted once: the time of one uninterrupted run."""
    return (m["wall_s"] - m.get("redone_s", 0.0)) / 60


def markdown(r: dict) -> str:
    T = r["targets"]
    L = ["# Performance of the seawall pipeline", "",
         f"`{r['command']}` ({r['started']} to {r['finished']}); lammps "
         f"{r['versions'].get('lammps')}, git {r['versions'].get('git')}. Load average (1, 5, "
         f"15 min) {r['load_start']} at the start, {r['load_end']} at the end, on a shared "
         f"{os.cpu_count()}-core machine: absolute rates depend on that load; each ratio below "
         f"compares runs of this one bench call.", "",
         "Segments start from a restart file written by a warm-up run of `inputs/wave.in` "
         "(the paper scene at the bench dx from t = 0), so they see running waves, not the "
         "fluid at rest. *full* = wave.in resumed from it as `seawall run --resume` runs it "
         "(plugin wall force and paddle, run guard every 10 steps, near-wall dump at 200 Hz, "
         "thermo, rcb balance every 1000 steps); *pair-only* = `inputs/bench/pair_only.in`: "
         "stock `pair sph/taitwater` + `fix sph` on the same restart with the particles held "
         "still and the neighbour lists rebuilt at the full run's mean interval (same "
         "particles, same neighbours, same build count).", "",
         "## Summary", "",
         "Wall: from wall-clock times. CPU: the same ratio from CPU seconds (LAMMPS' \"CPU "
         "use\" x loop time x ranks; for the reduction the process's CPU time), an estimate of "
         "the ratio on cores of its own, less disturbed by other work on the machine (for MPI "
         "runs pessimistic: a rank spinning while its partner waits for a core counts).", "",
         "| measure | dx [m] | wall | CPU | target | |", "| --- | --- | --- | --- | --- | --- |"]
    uses = [g["cpu_use"] for s in r["sizes"].values() for g in s["segments"].values()
            if g.get("cpu_use") is not None]
    if uses and min(uses) < 80.0:  # LAMMPS ran on shared cores: say so where the numbers are
        L[-2:-2] = [f"**The machine was busy:** LAMMPS' CPU use was {min(uses):.0f}-"
                    f"{max(uses):.0f} % per rank (100 % on free cores). 1-rank ratios compare "
                    "runs slowed alike; 2-rank runs wait for their partner's core, so their "
                    "efficiencies measure the load, not the code.", ""]
    for key, s in r["sizes"].items():
        L.append(f"| full pipeline / pair-only (particle-steps/s, 1 rank) | {key} | "
                 f"{s['pipeline_vs_pair']:.3f} | {s['pipeline_vs_pair_cpu']:.3f} | "
                 f">= {T['pipeline_vs_pair']} | "
                 f"{_mark(s['pipeline_vs_pair'], T['pipeline_vs_pair'])} |")
    for key, s in r["sizes"].items():
        for dec in ("rcb", "brick"):
            L.append(f"| {RANKS}-rank parallel efficiency, {dec} | {key} | "
                     f"{s['efficiency_' + dec]:.1%} | {s['cpu_efficiency_' + dec]:.1%} | "
                     + (f">= {T['parallel_efficiency']:.0%} | "
                        f"{_mark(s['efficiency_rcb'], T['parallel_efficiency'])} |"
                        if dec == "rcb" else "(reference) | |"))
    for key, s in r["sizes"].items():
        red = s["reduction"]
        L.append(f"| reduction, text dump -> pressures (particle-frames/s, serial; before the "
                 f"speed-up) | {key} | {red['pressures_now_rate']:.3g} "
                 f"({red['pressures_before_rate']:.3g}) | {red['pressures_now_cpu_rate']:.3g} "
                 f"({red['pressures_before_cpu_rate']:.3g}) | >= {T['reduction_rate']:.0e} | "
                 f"{_mark(red['pressures_now_rate'], T['reduction_rate'])} |")
        if "pressures_binary_rate" in red:
            L.append(f"| reduction, binary dump (output.wall_dump = \"binary\") -> pressures "
                     f"(particle-frames/s, serial) | {key} | {red['pressures_binary_rate']:.3g} | "
                     f"{red['pressures_binary_cpu_rate']:.3g} | >= {T['reduction_rate']:.0e} | "
                     f"{_mark(red['pressures_binary_rate'], T['reduction_rate'])} |")
    p = r["paper"]
    if p.get("measured"):
        m = p["measured"]
        once = _once_min(m)
        as_run = (f" ({m['wall_s'] / 60:.0f} min as run, {m['redone_steps']:,} steps made twice)"
                  if m.get("redone_s", 0.0) > 0 else "")
        L.append(f"| time to solution, paper scene (dx {p['segment']['dx']:g} m, {p['t_end']:g} "
                 f"s, {RANKS} ranks), **measured** (`{m['run_dir']}`) | {p['segment']['dx']:g} | "
                 f"{once:.0f} min{as_run} | | <= {T['time_to_solution_min']:.0f} min | "
                 f"{_mark(once, T['time_to_solution_min'], higher=False)} |")
    L.append(f"| time to solution, paper scene (dx {p['segment']['dx']:g} m, {p['t_end']:g} s, "
             f"{RANKS} ranks), **extrapolated** | {p['segment']['dx']:g} | "
             f"{p['time_to_solution_min']:.0f} min | {p['time_to_solution_cpu_min']:.0f} min | "
             f"<= {T['time_to_solution_min']:.0f} min | "
             f"{_mark(p['time_to_solution_min'], T['time_to_solution_min'], higher=False)} |")
    L += ["", "## Full pipeline against the stock pair-only loop, and parallel efficiency", "",
          "| dx [m] | particles | run | ranks | steps | steps/s | particle-steps/s | "
          "ratio | neighbour builds | CPU use % | Pair % | Neigh % | Comm % | Modify % | "
          "Output % | Other % |",
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
          "| --- | --- |"]
    for key, s in r["sizes"].items():
        one = s["segments"]["full_1"]["steps_per_s"]
        for seg in [s["warm_up"]] + list(s["segments"].values()):
            label = f"{seg['steps_per_s'] / one / seg['ranks']:.3f}"
            q = seg["percent"]
            L.append(f"| {key} | {s['particles']} | {seg['name']} | {seg['ranks']} | "
                     f"{seg['steps']} | {seg['steps_per_s']:.0f} | "
                     f"{seg['particle_steps_per_s']:.3g} | {label} | {seg['neighbor_builds']} | "
                     f"{seg['cpu_use']} | "
                     + " | ".join(_pct(q, k) for k in ("Pair", "Neigh", "Comm", "Modify",
                                                        "Output", "Other")) + " |")
    L += ["", f"Each segment ran {r['repeats']} times, interleaved; the table holds the fastest "
          "(steps/s of every repeat: "
          + "; ".join(f"dx {key} {seg['name']}: "
                      + ", ".join(f"{v:.0f}" for v in seg["extra"].get("all_steps_per_s", []))
                      for key, s in r["sizes"].items() for seg in s["segments"].values())
          + ").",
          "", "ratio: steps/s against the full 1-rank run (for the 2-rank runs divided by 2: the "
          "parallel efficiency). The warm-up row runs from t = 0 to the segments' start. "
          "Percentages: LAMMPS' \"MPI task timing breakdown\" (average over ranks, % of the "
          "loop time).", ""]
    for key, s in r["sizes"].items():
        L.append(f"- dx = {key} m: full / pair-only = {s['pipeline_vs_pair']:.3f}; the Pair "
                 f"time of the two runs differs by a factor {s['pair_time_ratio']:.3f} (1 = the "
                 f"same pair work); pair-only rebuilt its lists every "
                 f"{s['segments']['pair_1']['extra']['neigh_every']} steps.")
    L += ["", "## Reduction throughput (dump -> wall pressures)", "",
          "A full 1-rank segment with the near-wall dump written every step (the frames hold "
          "what the 200 Hz dump's hold), reduced serially. *before*: the reader of "
          f"`python/seawall/reduce.py` at git {REDUCER_BASELINE} (its stored copy, seawall/studies/baselines); "
          "*now*: the current one; same process, interleaved, best of "
          f"{r.get('repeats', 3)}. *dump -> pressures*: index, parse and the WallPressure kernel "
          "sums; *reduce_run*: the same plus paddle.dat and writing results.h5. *analysis only*: "
          "WallPressure over frames parsed beforehand, the bound for a dump format that costs "
          "nothing to read.", "",
          "| dx [m] | frames | atoms/frame | dump -> pressures before | now | speed-up | "
          "now, lean columns | reduce_run before | now | now, 2 processes | analysis only | "
          "per CPU s: pressures before | now | lean | analysis only |",
          "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- "
          "| --- |"]
    for key, s in r["sizes"].items():
        x = s["reduction"]
        L.append(f"| {key} | {x['frames']} | {x['atoms_per_frame']:.0f} | "
                 f"{x['pressures_before_rate']:.3g} | {x['pressures_now_rate']:.3g} | "
                 f"{x['speedup_pressures']:.2f} | {x['pressures_lean_rate']:.3g} | "
                 f"{x['reduce_run_before_rate']:.3g} | {x['reduce_run_now_rate']:.3g} | "
                 f"{x['reduce_run_2proc_rate']:.3g} | {x['analysis_only_rate']:.3g} | "
                 f"{x['pressures_before_cpu_rate']:.3g} | {x['pressures_now_cpu_rate']:.3g} | "
                 f"{x['pressures_lean_cpu_rate']:.3g} | {x['analysis_only_cpu_rate']:.3g} |")
    for key, s in r["sizes"].items():
        x = s["reduction"]
        if "pressures_binary_rate" in x:
            L.append("")
            L.append(f"- dx = {key} m, the same segment with `output.wall_dump = \"binary\"` "
                     f"(dump.wall.bin, the same {x['particle_frames']} particle-frames): "
                     f"dump -> pressures {x['pressures_binary_rate']:.3g} particle-frames/s "
                     f"({x['pressures_binary_rate'] / x['pressures_now_rate']:.2f}x the text "
                     f"dump), reduce_run {x['reduce_run_binary_rate']:.3g} "
                     f"({x['reduce_run_binary_rate'] / x['reduce_run_now_rate']:.2f}x).")
    L += ["", "(particle-frames/s.) The dump is wave.in's near-wall dump (`id type x y z c_rho` "
          "since git ad706e2; before it also held vx vy vz). *lean columns*: the same dump with "
          f"only `{' '.join(LEAN_COLUMNS)}` (`seawall.studies.perf.lean_copy`; the reduction reads type, "
          "x, y and c_rho; z stays in wave.in's dump for MDAnalysis' LAMMPSDUMP reader); "
          "*2 processes*: `reduce_run(n_workers=2)`.", ""]
    if r["tuning"]:
        t0 = r["tuning"][0]
        L += ["## Tuning", "",
              f"Segments of the full pipeline on {RANKS} ranks (rcb) at dx = {t0['dx']:g} m from "
              f"the same restart, {r['tuning_repeats']} of each option interleaved (the fastest "
              "kept), each from a copy of wave.in with one line changed "
              "(`seawall.studies.perf.tuned_input`) or with -var overrides (no dumps: probe_every "
              "1e8, snap_every 0, restart_every 0).", "",
              "| option | steps/s (best) | all repeats | vs default | neighbour builds | "
              "dangerous builds | CPU use % | Pair % | Neigh % | Comm % | Modify % | Output % |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for t in r["tuning"]:
            q = t["percent"]
            rates = ", ".join(f"{x:.0f}" for x in t["extra"].get("rates", []))
            L.append(f"| {t['name']} | {t['steps_per_s']:.0f} | {rates} | "
                     f"{t['extra']['vs_default']:.3f} "
                     f"| {t['neighbor_builds']} | {t['dangerous_builds']} | {t['cpu_use']} | "
                     + " | ".join(_pct(q, k) for k in ("Pair", "Neigh", "Comm", "Modify",
                                                        "Output")) + " |")
        L.append("")
    p, seg, sl = r["paper"], r["paper"]["segment"], r["paper"]["slowdown"]
    L += ["## Time to solution at paper resolution (an extrapolation)", "",
          f"The paper scene as `{PAPER_SCENE}` has it (dx = {seg['dx']:g} m, {p['particles']} "
          f"particles, dt = {p['dt']:.4g} s, {p['nsteps']} steps for {p['t_end']:g} s) on "
          f"{RANKS} ranks with rcb balance, from t = 0 for {seg['steps']} steps: "
          f"{seg['steps_per_s']:.1f} steps/s ({seg['particle_steps_per_s']:.3g} particle-steps/s), "
          f"set-up {p['setup_s']:.0f} s. Those first steps see the fluid almost at rest; "
          f"`{sl['log']}` (a whole run, thermo CPU column) ran its first {sl['first_steps']:.0f} "
          f"steps at {sl['first_rate']:.0f} steps/s and all {sl['steps']:.0f} at "
          f"{sl['mean_rate']:.0f} steps/s: a factor {sl['factor']:.3f}, applied here (the "
          "neighbour rebuild interval in steps, the main slow-down, does not depend on dx at "
          "fixed CFL and skin/h).", "",
          f"- extrapolated time to solution: set-up + {p['nsteps']} / ({seg['steps_per_s']:.1f} "
          f"x {sl['factor']:.3f}) = **{p['time_to_solution_min']:.0f} min** (target <= "
          f"{T['time_to_solution_min']:.0f} min); at the first steps' rate alone "
          f"{p['time_to_solution_first_rate_min']:.0f} min.",
          f"- timer breakdown of the segment: "
          + ", ".join(f"{k} {v:.1f} %" for k, v in seg["percent"].items()), ""]
    m = p.get("measured")
    L += ([f"- measured: the whole run in `{m['run_dir']}` ({m['steps']:,} steps, {m['atoms']:,} "
           f"atoms at the end"
           + (f"; added {m['recorded']} by `--record-run`" if m.get("recorded") else "")
           + (f"; the extrapolation's scene had {p['particles']}"
              if m["atoms"] != p["particles"] else "")
           + f") took {m['wall_s'] / 60:.1f} min ({m['loop_s'] / 60:.1f} min "
           f"in the loop, CPU use {m['cpu_use']} %): "
           f"{m['wall_s'] / 60 / p['time_to_solution_min']:.2f}x the extrapolation"
           + (f"; **its longest thermo interval is {m['longest_thermo_interval_s']:.0f} s "
              f"against a median {m['median_thermo_interval_s']:.2f} s: the machine paused "
              f"for about {m['paused_s'] / 60:.0f} min, without it "
              f"{(m['wall_s'] - m['paused_s']) / 60:.1f} min**"
              if m.get("paused_s", 0.0) > 60.0 else "")
           + (f"; {m['disturbed_intervals']} of its {m['thermo_intervals']} thermo intervals "
              f"took more than 3x the median (other work on the cores, or a pause), "
              f"{m['disturbed_s'] / 60:.1f} min beyond the median rate: without them "
              f"{(m['wall_s'] - m['disturbed_s']) / 60:.1f} min"
              if m.get("disturbed_s", 0.0) > 0.0 else "")
           + (f"; it ran in {m['lammps_calls']} LAMMPS calls ({', '.join(m['logs'])}: stopped "
              f"and resumed, {m['redone_steps']:,} steps made twice, which took "
              f"{m['redone_s'] / 60:.1f} min the first time: without them "
              f"**{_once_min(m):.1f} min**, "
              f"{_once_min(m) / p['time_to_solution_min']:.2f}x the extrapolation)"
              if m.get("lammps_calls", 1) > 1 else "") + "."]
          + ([f"- LAMMPS loop time per {m['interval_s']:g} s simulated, in order: "
              + " / ".join(f"{c:.4g}" for c in m["cost_per_interval_s"]) + " s"]
             if m.get("cost_per_interval_s") else [])
          + ([f"- timer breakdown of the final call ({m['last_call']['steps']:,} steps): "
              + ", ".join(f"{k} {v:.1f} %" for k, v in m["last_call"]["percent"].items())
              + (f"; {m['last_call']['neighbor_builds']:,} neighbour builds, "
                 f"{m['last_call']['dangerous_builds']} dangerous"
                 if m["last_call"]["neighbor_builds"] is not None else "")]
             if m.get("last_call") else []) + [""] if m else
          [f"- measured: no finished whole run of this scene in {PAPER_RUN}/ "
           f"(`seawall run {PAPER_SCENE} --out {PAPER_RUN}`; "
           f"~{p['time_to_solution_min']:.0f} min) when this report was made.", ""])
    return "\n".join(L) + "\n"
