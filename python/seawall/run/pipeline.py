"""Scene -> LAMMPS run directory: the resolved scene, the versions, and the run itself.

The run directory's files are named in seawall.run.rundir.
"""

from __future__ import annotations

import dataclasses
import hashlib
import shutil
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from seawall.run.budget import Budget, Limits, check, check_ranks, estimate
from seawall.run.guards import explain, guard_settings
from seawall.run.lammps import LammpsError, LammpsRun, run_lammps, tail
from seawall.run.provenance import versions
from seawall.run.resume import ResumeError, check_resumable, mark_finished, prepare_resume
from seawall.io.paddle import write_paddle_table as write_table
from seawall.run.rundir import PADDLE_TABLE, RUN_FORMAT, WAVE_PARTS, RunDir
from seawall.run.runtime import repo_root
from seawall.run.wave_vars import lammps_vars
from seawall.scene import Scene, derived, geometry, paddle_motion
from seawall.scene.paddle import (TABLE_FORMS, absorb_band, absorber_target, absorbs,
                                  paddle_form, scene_series, settings, uses_table)


def wave_input() -> Path:
    return repo_root() / "inputs" / "wave.in"


def run_metadata(scene: Scene) -> dict:
    """Everything a reducer needs to know about a run, in SI units, JSON-able."""
    d = dict(derived(scene))
    d.update(rho0=scene.fluid.rho0, gamma=scene.fluid.gamma, g=scene.fluid.g,
             dx=scene.resolution.dx, x0=scene.geometry.x0,
             probe_heights=[float(y) for y in geometry.probe_heights(scene)],
             t_end=scene.time.t_end, kernel=scene.resolution.kernel, dimension=2)
    d["guard"] = guard_settings(scene)  # fix sph/guard's bounds (wave.in's run guard block)
    s = scene.scheme  # the numerics the run used, the scheme's and the scene's own together
    d["scheme"] = dict(name=s.name, integrator=s.integrator, diffusion=s.diffusion,
                       delta=s.delta, kernel=scene.resolution.kernel,
                       h_over_dx=scene.resolution.h_over_dx, alpha=scene.fluid.alpha,
                       cfl=scene.time.cfl, mach=d["mach"], walls=scene.walls.treatment,
                       from_scheme=sorted(scene.defaulted))
    d["paddle"] = paddle_record(scene)
    return {"format": RUN_FORMAT, "scene": scene.to_dict(), "derived": d,
            "lammps_vars": lammps_vars(scene), "versions": versions()}


def paddle_record(scene: Scene) -> dict | None:
    """run.json's paddle: eq. (6)'s law (also for the regular form: A and omega from the
    Biesel stroke), or for a table form its parameters with the defaults filled in (form,
    seed, ...); for every paddle run from a table, the table's file name, rows and stroke
    range [m] and the depth at the paddle [m], and a record's sha256; with absorption
    absorb = true and its band width absorb_band [m]."""
    p = scene.paddle
    if p is None:
        return None
    form = paddle_form(p)
    if form not in TABLE_FORMS:
        A, omega = paddle_motion(scene)  # as given, or from the target waves (Biesel)
        rec = dict(form=form, x0=scene.geometry.x0, amplitude=A, lam=p.lam, omega=omega,
                   t_start=p.t_start)
    else:
        rec = dict(settings(p, scene.time.t_end), x0=scene.geometry.x0)
    if uses_table(p):
        series = scene_series(scene)
        rec.update(table=PADDLE_TABLE, table_rows=int(series.t.size),
                   stroke_min=float(series.x.min()), stroke_max=float(series.x.max()),
                   depth_paddle=float(geometry.still_water_depth(scene, scene.geometry.x0)))
    if form == "series":
        rec["series_sha256"] = hashlib.sha256(Path(p.series_file).read_bytes()).hexdigest()
    if absorbs(p):
        rec.update(absorb=True, absorb_band=absorb_band(scene), absorb_drift=p.absorb_drift)
    return rec


def write_paddle_table(scene: Scene, run_dir: RunDir) -> Path | None:
    """Write the paddle's table to run_dir/PADDLE_TABLE (None for a paddle without one); with
    absorption its third column is the target elevation at the paddle as the absorber reads
    it: the extrapolation of its two bands to the face (seawall.model.absorber)."""
    p = scene.paddle
    if not uses_table(p):
        return None
    series = scene_series(scene)
    s = (settings(p, scene.time.t_end) if paddle_form(p) in TABLE_FORMS
         else paddle_record(scene))
    header = (f"seawall paddle table of scene {scene.name}: "
              + ", ".join(f"{k} = {v}" for k, v in s.items()
                          if k not in ("table", "table_rows", "stroke_min", "stroke_max")))
    write_table(run_dir.paddle_table, series.t, series.x, header,
                eta=absorber_target(scene) if absorbs(p) else None)
    return run_dir.paddle_table


def write_run_json(scene: Scene, run_dir: Path) -> Path:
    return RunDir(run_dir).write_meta(run_metadata(scene))


class Progress:
    """Turns thermo lines into 'simulated time, steps/s, ETA' on a stream, every few seconds."""

    def __init__(self, t_end: float, stream=None, every: float = 5.0):
        # None: sys.stderr as it is when the run starts (not when this module was imported)
        self.t_end, self.stream, self.every = t_end, stream or sys.stderr, every
        self.last_print = -1e9
        self.columns: list[str] | None = None
        # (step, simulated time, wall time) at the first thermo line: a resumed run starts at t > 0
        self.first: tuple[float, float, float] | None = None

    def __call__(self, line: str) -> None:
        words = line.split()
        if words[:2] == ["Step", "Time"]:
            self.columns = words
            return
        if self.columns is None or len(words) != len(self.columns):
            if line.startswith("Loop time"):
                self.columns = None
            return
        try:
            step, t = float(words[0]), float(words[1])
        except ValueError:
            return
        now = time.perf_counter()
        if self.first is None:
            self.first = (step, t, now)
            return
        if now - self.last_print < self.every and t < self.t_end:
            return
        self.last_print = now
        step0, t0, wall0 = self.first
        elapsed = now - wall0
        rate = (step - step0) / elapsed if elapsed > 0 else float("nan")
        sim_rate = (t - t0) / elapsed if elapsed > 0 else float("nan")
        eta = (self.t_end - t) / sim_rate if sim_rate > 0 else float("nan")
        self.stream.write(f"  t = {t:8.3f} / {self.t_end:g} s   {rate:9.0f} steps/s   "
                          f"ETA {eta / 60:6.1f} min\n")
        self.stream.flush()


@dataclass(frozen=True)
class RunResult:
    run_dir: Path
    lammps: LammpsRun
    budget: Budget | None = None


def copy_inputs(run_dir: RunDir) -> dict[str, str]:
    """Copy inputs/wave.in and its include parts (inputs/wave/*.in) into the run directory
    as wave.in and wave/; returns the -var that points the copy at its parts.

    LAMMPS reads its input lazily, line by line: a private copy means that editing inputs/
    during a long run cannot derail it, and the run keeps its exact input."""
    shutil.copyfile(wave_input(), run_dir.wave_in)
    parts = wave_input().parent / WAVE_PARTS
    if not parts.is_dir():
        return {}
    (run_dir / WAVE_PARTS).mkdir(exist_ok=True)
    for part in sorted(parts.glob("*.in")):
        shutil.copyfile(part, run_dir / WAVE_PARTS / part.name)
    return {"wavedir": WAVE_PARTS}


def run_scene(scene: Scene, run_dir: Path | str, *, ranks: int | None = None,
              overwrite: bool = False, oversubscribe: bool = False, limits: Limits = Limits(),
              log: Callable[[str], None] | None = None,
              progress: Callable[[str], None] | None = None,
              timeout: float | None = None) -> RunResult:
    """Run a (validated) scene with inputs/wave.in in `run_dir` on `ranks` MPI ranks (default
    the scene's run.ranks).

    Before anything is written, the ranks are checked against this machine's cores
    (run.budget.check_ranks; `oversubscribe` lifts the bound and the memory check) and the
    run's cost against `limits` (run.budget.check; the estimate goes to `log`); `run_dir`
    must be new, empty or a run directory of the same scene, or of any scene with
    `overwrite`, whose run files are then cleared (RunDir.claim); a lock keeps a second
    run out while this one is live (RunDirBusy).

    run.json is written before LAMMPS starts, so a failed run still says what it was. A LAMMPS
    failure raises seawall.run.lammps.LammpsError with the tail of log.lammps, its message led
    by LAMMPS' ERROR line; a stop by the run guard (fix sph/guard) raises its subclass
    seawall.run.guards.GuardError, led by the guard's line (cause, time, step, particle) and
    with that line parsed in ``.stop``. Nothing is deleted: the dumps hold every frame written
    before the stop, the restart files stay (resume with :func:`resume_run`).
    """
    rd = RunDir(run_dir)
    what = "run.ranks" if ranks is None else "ranks"
    ranks = check_ranks(scene.run.ranks if ranks is None else ranks,
                        oversubscribe=oversubscribe, what=what)
    budget = estimate(scene, ranks)
    check(scene, budget, rd.path,
          dataclasses.replace(limits, check_memory=limits.check_memory and not oversubscribe))
    if log is not None:
        log(budget.describe())
    with rd.lock():
        rd.claim(scene, overwrite=overwrite)
        meta = run_metadata(scene)
        meta["budget"] = dataclasses.asdict(budget)
        rd.write_meta(meta)
        parts = copy_inputs(rd)
        write_paddle_table(scene, rd)
        result = _run_wave(rd, ranks, {**lammps_vars(scene), **parts}, progress, timeout)
        mark_finished(rd, int(budget.steps))
    return RunResult(run_dir=rd.path, lammps=result, budget=budget)


def _run_wave(rd: RunDir, ranks: int, variables: dict,
              progress: Callable[[str], None] | None, timeout: float | None) -> LammpsRun:
    """run_lammps, with a failure explained by its first line (guard stop or LAMMPS error)."""
    try:
        return run_lammps(input=rd.wave_in, cwd=rd.path, ranks=ranks, variables=variables,
                          on_line=progress, timeout=timeout)
    except LammpsError as err:
        raise explain(err, tail(rd.screen)) from None


def resume_run(run_dir: Path | str, *, ranks: int | None = None, oversubscribe: bool = False,
               progress: Callable[[str], None] | None = None,
               timeout: float | None = None) -> RunResult:
    """Continue a killed run in `run_dir` from its newest complete restart file.

    Uses the run's own wave.in (and parts) and the -var values recorded in run.json, plus
    ``-var restart FILE``; outputs written at or after the restart step are cut off first and
    the resumed run appends to them (seawall.run.resume), so an uninterrupted and a resumed run
    have the same frames. `ranks` defaults to the scene's (a restart file is read on any
    number of ranks) and is checked as run_scene checks it. Errors as run_scene;
    seawall.run.resume.ResumeError if there is nothing to resume: no run directory, no
    readable restart file, a run that finished.
    """
    rd = RunDir(run_dir)
    if ranks is not None:
        check_ranks(ranks, oversubscribe=oversubscribe, what="ranks")
    if not rd.path.is_dir():
        raise ResumeError(f"cannot resume {rd.path}: there is no such folder")
    with rd.lock():
        meta = check_resumable(rd)
        if ranks is None:
            ranks = check_ranks(meta.ranks, oversubscribe=oversubscribe, what="run.ranks")
        raw, info = prepare_resume(rd.path)
        variables = {**raw["lammps_vars"], "restart": info.path.name,
                     "overtop_deleted": raw["resumes"][-1]["overtop_deleted"]}
        if (rd / WAVE_PARTS).is_dir():
            variables["wavedir"] = WAVE_PARTS
        result = _run_wave(rd, ranks, variables, progress, timeout)
        mark_finished(rd, int(meta.derived.get("n_steps", 0)))
    return RunResult(run_dir=rd.path, lammps=result)
