"""The reduction's throughput: the near-wall dump of a segment reduced by the reader before
its speed-up (the reducer at git REDUCER_BASELINE, from its stored copy in
studies/baselines/) and by today's, interleaved, best of a few."""

from __future__ import annotations

import importlib.util
import math
import os
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from seawall.io.dump import LammpsDump
from seawall.run.rundir import PADDLE_DAT, RUN_JSON, WALL_DUMP, WALL_DUMP_FILES, RunDir

# the reduce.py whose dump reader the speed-up replaced (the "before" of the reduction rate)
REDUCER_BASELINE = "2ba0960"
LEAN_COLUMNS = ("id", "type", "x", "y", "c_rho")  # what the reduction reads (+ id)


def baseline_reducer(revision: str = REDUCER_BASELINE):
    """The reducer at git `revision`, from its stored copy studies/baselines/reduce_<revision>.py.txt,
    imported as seawall._reduce_<revision>."""
    name = f"seawall._reduce_{revision}"
    if name in sys.modules:
        return sys.modules[name]
    path = Path(__file__).parents[1] / "baselines" / f"reduce_{revision}.py.txt"
    spec = importlib.util.spec_from_loader(name, loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "seawall"
    exec(compile(path.read_text(), str(path), "exec"), module.__dict__)  # noqa: S102
    # its reduce_run writes with today's seawall.io.results: the /surface fields added since
    # (eta_body, format 3) it does not compute are written as NaN, the wall particles' kernel
    # sum (format 4) as 0 (it sums the fluid only, as today's does with LJ walls)
    old_surface, old_conclude = module.free_surface, module.WallPressure._conclude

    def free_surface(*args, **kwargs):
        out = old_surface(*args, **kwargs)
        out.setdefault("eta_body", np.full_like(out["eta"], np.nan))
        return out

    def conclude(self):
        old_conclude(self)
        self.results.wall_kernel_sum = np.zeros_like(self.results.kernel_sum)

    module.free_surface = free_surface
    module.WallPressure._conclude = conclude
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
    now, before = current_reducer(), baseline_reducer()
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


def _time_analysis(module, run_dir: Path, path: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of the WallPressure sums alone, over frames parsed beforehand."""
    reader = module.LammpsDump(path, dt=1.0, columns=(), on_corrupt="stop")
    wp = _wall_pressure(module, run_dir, reader)  # sets the columns
    frames = list(reader)
    reader._iter_frames = lambda indices: (frames[k] for k in indices)
    t0, c0 = time.perf_counter(), time.process_time()
    wp.run()
    return time.perf_counter() - t0, time.process_time() - c0

