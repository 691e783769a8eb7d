"""The run directory: every file a run writes or reads, by name, in this one module.

A run directory is made by :func:`seawall.run.pipeline.run_scene` and holds what is needed to
reduce, plot, resume or audit a run::

    run.json           the resolved scene, derived SI numbers, the -var values given to
                       wave.in, versions (packages, plugin hash, git revision), resumes
    wave.in, wave_*.in the copy of inputs/wave.in (and its include parts) this run executed
    resolved.vars      every value wave.in actually used
    log.lammps, lammps.out          LAMMPS' log and screen output (.1, .2, ... kept on resume)
    dump.wall.lammpstrj (or dump.wall.bin), dump.snap.lammpstrj, dump.gauge.lammpstrj
    paddle.dat         the paddle's measured motion
    wave.restart.1/2   restart files written in turn
    results.h5         the reduction (seawall.reduce), figures/ its PNGs

:class:`RunDir` names these files and reads run.json into a :class:`RunMeta`.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

RUN_JSON = "run.json"
WAVE_IN = "wave.in"
RESOLVED_VARS = "resolved.vars"
LOG = "log.lammps"
SCREEN = "lammps.out"
LOGS = (LOG, SCREEN)
WALL_DUMP = "dump.wall.lammpstrj"
WALL_DUMP_BINARY = "dump.wall.bin"
WALL_DUMP_FILES = {"text": WALL_DUMP, "binary": WALL_DUMP_BINARY}
"""output.wall_dump -> the near-wall dump's file name (LAMMPS writes binary for .bin)."""
SNAP_DUMP = "dump.snap.lammpstrj"
GAUGE_DUMP = "dump.gauge.lammpstrj"
TEXT_DUMPS = (WALL_DUMP, SNAP_DUMP, GAUGE_DUMP)
"""The text dumps of a run, in the order wave.in defines them; a resumed run appends to each."""
PADDLE_DAT = "paddle.dat"
RESTART_FILES = ("wave.restart.1", "wave.restart.2")
RESULTS_H5 = "results.h5"
FIGURES = "figures"

# what a reducer cannot do without (run.json "derived")
_REQUIRED_DERIVED = ("rho0", "c0", "gamma", "g", "h", "mass", "dt", "x_wall", "y_wall_toe",
                     "y_swl", "probe_heights", "dx")


@dataclass(frozen=True)
class RunMeta:
    """run.json, read.

    scene: the resolved scene as a nested dict (Scene.to_dict); derived: the SI numbers of
    seawall.scene.derived plus what the reducer needs (probe heights, paddle law, guard);
    lammps_vars: the ``-var`` values wave.in was started with; versions: what produced the
    run; resumes: one entry per ``--resume``; raw: the whole file.
    """

    scene: Mapping[str, Any]
    derived: Mapping[str, Any]
    lammps_vars: Mapping[str, str]
    versions: Mapping[str, Any]
    resumes: tuple = ()
    raw: Mapping[str, Any] = field(default_factory=dict)

    @property
    def t_end(self) -> float:
        """Simulated end time [s]."""
        return float(self.scene["time"]["t_end"])

    @property
    def ranks(self) -> int:
        """The MPI ranks the scene asked for."""
        return int(self.scene.get("run", {}).get("ranks", 1))

    @property
    def gauges(self) -> tuple[float, ...]:
        """x of the wave gauges [m] (empty without gauges)."""
        return tuple(float(x) for x in (self.scene.get("output", {}).get("gauges") or ()))


class RunDir:
    """A run directory and the names of its files (module docstring)."""

    def __init__(self, path: Path | str):
        self.path = Path(path)

    def __repr__(self) -> str:
        return f"RunDir({str(self.path)!r})"

    def __fspath__(self) -> str:
        return str(self.path)

    def __truediv__(self, name: str) -> Path:
        return self.path / name

    # -- files -----------------------------------------------------------------------------
    @property
    def run_json(self) -> Path:
        return self.path / RUN_JSON

    @property
    def wave_in(self) -> Path:
        return self.path / WAVE_IN

    @property
    def log(self) -> Path:
        return self.path / LOG

    @property
    def screen(self) -> Path:
        return self.path / SCREEN

    @property
    def paddle_dat(self) -> Path:
        return self.path / PADDLE_DAT

    @property
    def results_h5(self) -> Path:
        return self.path / RESULTS_H5

    @property
    def figures(self) -> Path:
        return self.path / FIGURES

    def restart_files(self) -> list[Path]:
        return [self.path / name for name in RESTART_FILES]

    def find_dump(self, name: str) -> Path | None:
        """The dump `name` (one of TEXT_DUMPS) as written: plain, gzipped by the user, or for
        the near-wall dump LAMMPS' binary form; None if there is none."""
        names = [name, name + ".gz"]
        if name == WALL_DUMP:
            names.append(WALL_DUMP_BINARY)
        for candidate in (self.path / n for n in names):
            if candidate.is_file():
                return candidate
        return None

    def run_logs(self, name: str = LOG) -> list[Path]:
        """The logs `name` in the order they were written: those :meth:`keep_logs` kept
        (<name>.1, .2, ...), then <name> itself (which may not exist)."""
        kept = sorted((p for p in self.path.glob(f"{name}.*") if p.suffix[1:].isdigit()),
                      key=lambda p: int(p.suffix[1:]))
        return [*kept, self.path / name]

    def keep_logs(self) -> int:
        """Rename log.lammps and lammps.out to <name>.<k>, k the first number free for both."""
        k = 1
        while any((self.path / f"{name}.{k}").exists() for name in LOGS):
            k += 1
        for name in LOGS:
            if (self.path / name).exists():
                os.replace(self.path / name, self.path / f"{name}.{k}")
        return k

    # -- run.json --------------------------------------------------------------------------
    def read_meta(self) -> RunMeta:
        """run.json as a :class:`RunMeta`; FileNotFoundError if there is none, ValueError if
        it is not a run.json a reducer can use."""
        path = self.run_json
        if not path.is_file():
            raise FileNotFoundError(f"no {RUN_JSON} in {self.path}")
        with open(path) as fh:
            raw = json.load(fh)
        derived = raw.get("derived") or {}
        missing = [k for k in _REQUIRED_DERIVED if k not in derived]
        if missing:
            raise ValueError(f"{path}: 'derived' lacks {missing}")
        return RunMeta(scene=raw.get("scene", {}), derived=derived,
                       lammps_vars=raw.get("lammps_vars", {}), versions=raw.get("versions", {}),
                       resumes=tuple(raw.get("resumes", ())), raw=raw)

    def write_meta(self, meta: Mapping[str, Any]) -> Path:
        """Write run.json atomically (a kill leaves the old or the new file, never half)."""
        tmp = self.run_json.with_name(RUN_JSON + ".tmp")
        tmp.write_text(json.dumps(meta, indent=2) + "\n")
        os.replace(tmp, self.run_json)
        return self.run_json
