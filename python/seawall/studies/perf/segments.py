"""The bench's LAMMPS runs: the warm-up that writes the restart the segments start from, the
full pipeline (wave.in resumed, optionally with tuned lines or -var overrides), the stock
pair-only loop, each timed as a :class:`Segment`."""

from __future__ import annotations

import json
import math
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from seawall.run.lammps import LammpsRun, run_lammps
from seawall.run.log import Timing, last_timing, parse_timing
from seawall.run.pipeline import wave_input, write_run_json
from seawall.run.rundir import LOG, PADDLE_DAT, RUN_JSON, WAVE_IN
from seawall.run.runtime import repo_root
from seawall.run.wave_vars import lammps_vars
from seawall.scene import Scene, derived, load_scene

PAPER_SCENE = "inputs/scenes/seawall_paper.toml"
PAIR_ONLY = "inputs/bench/pair_only.in"
RANKS = 2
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
_TUNE_LINES = {
    "skin": ("neighbor     $(0.2*v_h) bin\n", "neighbor     $({v}*v_h) bin\n"),
    "neigh_every": ("neigh_modify every 1 delay 0 check yes\n",
                    "neigh_modify every {v} delay 0 check yes\n"),
    "balance_every": ('then "fix balance all balance 1000 1.1 rcb"',
                      'then "fix balance all balance {v} 1.1 rcb"'),
}


# --------------------------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------------------------

def copy_input(dest: Path, source: Path | None = None) -> list[Path]:
    """Copy `source` (default inputs/wave.in) to `dest` and, when there is one, the folder of
    its include parts (inputs/wave/ beside inputs/wave.in) beside `dest`: LAMMPS reads its
    input lazily, so each run gets its own copy (as run_scene does). Returns the copied input
    files, `dest` first."""
    source = wave_input() if source is None else Path(source)
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    if source.resolve() != dest.resolve():
        shutil.copyfile(source, dest)
    parts = source.with_suffix("")
    copied = [dest]
    if parts.is_dir():
        shutil.copytree(parts, dest.parent / parts.name, dirs_exist_ok=True)
        copied += sorted(p for p in (dest.parent / parts.name).rglob("*.in") if p.is_file())
    return copied


def tuned_input(dest: Path, *, source: Path | None = None, **changes) -> Path:
    """A copy of inputs/wave.in (or `source`) and its include parts at `dest` (copy_input)
    with tuning lines changed in whichever copied file holds them: skin (neighbour skin / h),
    neigh_every (steps between list checks), balance_every (steps between rcb balances).
    Raises ValueError if no single line of the copied files is the line a change replaces."""
    for name, value in changes.items():
        if name not in _TUNE_LINES:
            raise ValueError(f"unknown tuning option {name!r}; allowed: {sorted(_TUNE_LINES)}")
        if not (isinstance(value, (int, float)) and value > 0):
            raise ValueError(f"tuning option {name} must be a number > 0, got {value!r}")
    files = copy_input(dest, source)
    texts = {p: p.read_text() for p in files}
    for name, value in changes.items():
        old, new = _TUNE_LINES[name]
        holders = [p for p, t in texts.items() if old in t]
        if sum(texts[p].count(old) for p in holders) != 1:
            raise ValueError(f"{source or 'inputs/wave.in'} and its include parts have no "
                             f"single line {old.strip()!r} to tune")
        texts[holders[0]] = texts[holders[0]].replace(old, new.format(v=value))
    for p, text in texts.items():
        p.write_text(text)
    return Path(dest)


def bench_scene(dx: float, scene_path: str | Path = PAPER_SCENE) -> Scene:
    """The bench's scene (the paper scene) at dx [m]; its walls must be the pair-only input's."""
    scene = load_scene(repo_root() / scene_path)
    if scene.walls.treatment != "lj":
        raise ValueError(f"the pair-only input knows walls.treatment 'lj' only, the scene has "
                         f"{scene.walls.treatment!r}")
    return scene.replace({"resolution.dx": dx})


# --------------------------------------------------------------------------------------------
# runs
# --------------------------------------------------------------------------------------------

@dataclass
class Segment:
    """One timed LAMMPS run (a row of perf.json)."""
    name: str
    dx: float               # m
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

    @classmethod
    def measure(cls, name: str, dx: float, ranks: int, decomposition: str, run,
                run_dir: Path) -> Segment:
        """The segment of a finished LAMMPS run (its log's last timing)."""
        t: Timing = last_timing(run.log)
        rate = t.steps_per_s
        seg = cls(name, dx, ranks, decomposition, t.atoms, t.steps, t.loop_time,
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


def _lammps(script: Path, run_dir: Path, ranks: int, variables: dict) -> LammpsRun:
    return run_lammps(input=script, cwd=run_dir, ranks=ranks, variables=variables)


def run_input(scene: Scene, run_dir: Path, *, ranks: int, variables: dict) -> LammpsRun:
    """wave.in (a fresh copy with its parts) with run.json in run_dir, from t = 0, the scene's
    -var values updated by `variables`."""
    run_dir.mkdir(parents=True, exist_ok=True)
    write_run_json(scene, run_dir)
    (script, *_) = copy_input(run_dir / WAVE_IN)
    return _lammps(script, run_dir, ranks, {**lammps_vars(scene), **variables})


def warm_up(scene: Scene, run_dir: Path, warm: float, *, ranks: int, reuse: bool):
    """wave.in from t = 0 to `warm` s; returns (restart file, its step, the run).

    reuse: keep a finished warm-up of the same scene and step in run_dir (it only sets the
    state the segments start from, no ratio depends on its speed)."""
    d = derived(scene)
    step = max(1, round(warm / d["dt"]))
    restart = run_dir / "wave.restart.1"
    if reuse and restart.is_file() and (run_dir / LOG).is_file():
        meta = json.loads((run_dir / RUN_JSON).read_text())
        runs = parse_timing((run_dir / LOG).read_text())
        if meta.get("lammps_vars") == lammps_vars(scene) and runs and runs[-1].steps == step:
            return restart, step, _Finished(run_dir / LOG, math.nan)
    run = run_input(scene, run_dir, ranks=ranks,
                    variables={"run_steps": step, "restart_every": step, "snap_every": 0})
    if not restart.is_file():
        raise FileNotFoundError(f"the warm-up run wrote no {restart}")
    return restart, step, run


def full(scene: Scene, restart: Path, step: int, steps: int, run_dir: Path, *, ranks: int,
         balance: int = 1, tune: dict | None = None, overrides: dict | None = None) -> LammpsRun:
    """wave.in resumed from `restart` (step `step`) for `steps` steps."""
    run_dir.mkdir(parents=True, exist_ok=True)
    # a resumed wave.in appends to its dumps: start each segment without an earlier call's
    for old in [*run_dir.glob("dump.*.lammpstrj*"), run_dir / PADDLE_DAT]:
        old.unlink(missing_ok=True)
    shutil.copyfile(restart, run_dir / restart.name)
    script = tuned_input(run_dir / WAVE_IN, **(tune or {}))
    write_run_json(scene, run_dir)
    variables = {**lammps_vars(scene), "restart": restart.name, "run_steps": step + steps,
                 "balance": balance, **(overrides or {})}
    return _lammps(script, run_dir, ranks, variables)


def pair_only(scene: Scene, restart: Path, steps: int, neigh_every: int,
              run_dir: Path) -> LammpsRun:
    """inputs/bench/pair_only.in on `restart`, 1 rank, lists rebuilt every `neigh_every` steps."""
    run_dir.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(restart, run_dir / restart.name)
    v = lammps_vars(scene)
    variables = {"restart": restart.name, "pairsph": v["pairsph"], "dx": v["dx"],
                 "hfac": v["hfac"], "rho0": v["rho0"], "c0": v["c0"], "visc": v["visc"],
                 "g": v["g"], "r0": v["r0"], "neigh_every": neigh_every,
                 "thermo_every": v["thermo_every"], "run_steps": steps}
    (script, *_) = copy_input(run_dir / "pair_only.in", repo_root() / PAIR_ONLY)
    return _lammps(script, run_dir, 1, variables)
