"""Running an interFoam case: OpenFOAM's environment (an optional dependency: without it
:func:`foam_env` raises :class:`FoamMissing` with the install hint), the tools in order, and
:func:`run_foam`, scene -> case directory with results.h5 in the SPH layout (`seawall foam`).
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seawall.errors import RunFailed, ToolMissing
from seawall.foam.case import FOAM_JSON, MAX_CO, build_case
from seawall.foam.mesh import Mesh
from seawall.foam.reader import reduce_case
from seawall.scene import Scene, derived

FOAM_BASHRC_DEFAULT = "/usr/share/openfoam/etc/bashrc"
INSTALL_HINT = ("OpenFOAM v1912 (interFoam) is an optional dependency of `seawall foam`: on "
                "Debian/Ubuntu, as root, `apt-get install -y openfoam`, then "
                "`. /usr/share/openfoam/etc/bashrc` (set SEAWALL_FOAM_BASHRC for another "
                "install)")
TOOLS = ("blockMesh", "setFields", "interFoam", "postProcess")
LOG_TAIL_LINES = 25


class FoamMissing(ToolMissing):
    """OpenFOAM is not installed (or not found); the message says how to install it."""


class FoamError(RunFailed):
    """An OpenFOAM utility or the solver failed; the message carries the log's tail."""

    def __init__(self, message: str, *, returncode: int | None, log_tail: str,
                 command: list[str]):
        super().__init__(message)
        self.returncode = returncode
        self.log_tail = log_tail
        self.command = command


def foam_bashrc() -> Path:
    return Path(os.environ.get("SEAWALL_FOAM_BASHRC", FOAM_BASHRC_DEFAULT))


def foam_env(base: dict | None = None) -> dict:
    """The environment OpenFOAM's tools need: `base` (default os.environ) after sourcing the
    v1912 bashrc.  Raises FoamMissing (with the install hint) when the bashrc or one of TOOLS
    is missing from the resulting PATH."""
    base = dict(os.environ if base is None else base)
    rc = foam_bashrc()
    if not rc.is_file():
        raise FoamMissing(f"no OpenFOAM bashrc at {rc}. {INSTALL_HINT}")
    # the Debian bashrc prints warnings about helper scripts it does not ship: harmless
    out = subprocess.run(["/bin/bash", "-c", f'. "{rc}" >/dev/null 2>&1; env -0'], env=base,
                         capture_output=True, check=False)
    env = dict(kv.split("=", 1) for kv in out.stdout.decode().split("\0") if "=" in kv)
    if "WM_PROJECT_DIR" not in env:
        raise FoamMissing(f"sourcing {rc} did not set up OpenFOAM. {INSTALL_HINT}")
    missing = [t for t in TOOLS if shutil.which(t, path=env.get("PATH", "")) is None]
    if missing:
        raise FoamMissing(f"OpenFOAM tools not on PATH: {', '.join(missing)}. {INSTALL_HINT}")
    return env


def _mpirun(env: dict) -> list[str]:
    """OpenFOAM's MPI launcher (Debian: Open MPI's mpirun.openmpi; the venv's mpirun is the
    LAMMPS wheel's MPICH and cannot start an Open MPI program)."""
    for name in ("mpirun.openmpi", "orterun"):
        exe = shutil.which(name, path=env.get("PATH", "")) or shutil.which(name)
        if exe:
            # containers and CI run as root, which Open MPI refuses without this flag
            root = ["--allow-run-as-root"] if os.geteuid() == 0 else []
            return [exe, "--oversubscribe", *root]
    raise FoamMissing("no Open MPI launcher (mpirun.openmpi) for a parallel interFoam run; "
                      "install openmpi-bin or run with --np 1")


def _run_tool(args: list[str], case: Path, env: dict, log_name: str) -> float:
    """Run one OpenFOAM command in the case with its output in log.<name>; wall time [s]."""
    log = case / f"log.{log_name}"
    start = time.perf_counter()
    with open(log, "w") as fh:
        proc = subprocess.run(args, cwd=case, env=env, stdout=fh, stderr=subprocess.STDOUT,
                              check=False)
    wall = time.perf_counter() - start
    text = log.read_text(errors="replace")
    if proc.returncode != 0 or "FOAM FATAL" in text:
        tail = "\n".join(text.splitlines()[-LOG_TAIL_LINES:])
        raise FoamError(f"{' '.join(args)} failed (exit {proc.returncode}) in {case}; tail of "
                        f"{log}:\n{tail}", returncode=proc.returncode, log_tail=tail,
                        command=list(args))
    return wall



@dataclass(frozen=True)
class FoamRun:
    """A finished run_foam: the case, its results.h5, wall times [s] and mesh."""
    case: Path
    results: Path
    wall_time: float                 # s, interFoam alone
    total_time: float                # s, mesh + solver + reduction
    mesh: Mesh
    times: dict = field(default_factory=dict)


def run_foam(scene: Scene, out: Path | str, *, ranks: int = 1, cell: float | None = None,
             env: dict | None = None) -> FoamRun:
    """Build, mesh, initialise and run the interFoam case of `scene` in `out` on `ranks` MPI
    ranks, reduce it to out/results.h5 and write out/foam.json (scene, mesh, wall times,
    versions). Raises FoamMissing without OpenFOAM, FoamError (with the log's tail) when a
    tool fails."""
    env = foam_env() if env is None else env
    out = Path(out)
    if out.exists():
        for sub in out.iterdir():  # a fresh case: old time directories would be read back
            if sub.is_dir() and (re.fullmatch(r"[0-9.e+-]+", sub.name) or sub.name in (
                    "postProcessing", "constant", "system") or sub.name.startswith("processor")):
                shutil.rmtree(sub)
    out.mkdir(parents=True, exist_ok=True)
    start, load_start = time.perf_counter(), list(os.getloadavg())
    mesh = build_case(scene, out, cell=cell, ranks=ranks)
    times = {"blockMesh": _run_tool(["blockMesh"], out, env, "blockMesh")}
    shutil.copyfile(out / "0/alpha.water.orig", out / "0/alpha.water")
    times["setFields"] = _run_tool(["setFields"], out, env, "setFields")
    times["writeCellCentres"] = _run_tool(
        ["postProcess", "-func", "writeCellCentres", "-time", "0"], out, env, "writeCellCentres")
    if ranks > 1:
        times["decomposePar"] = _run_tool(["decomposePar", "-force"], out, env, "decomposePar")
        times["interFoam"] = _run_tool(
            _mpirun(env) + ["-np", str(ranks), "interFoam", "-parallel"], out, env, "interFoam")
        times["reconstructPar"] = _run_tool(["reconstructPar", "-fields", "(alpha.water)"], out,
                                            env, "reconstructPar")
    else:
        times["interFoam"] = _run_tool(["interFoam"], out, env, "interFoam")
    meta = {"scene": scene.to_dict(), "derived": derived(scene),
            "mesh": {"cell": mesh.cell, "n_cells": mesh.n_cells, "xs": mesh.xs, "nx": mesh.nx,
                     "levels": mesh.levels, "ny": mesh.ny, "grading": mesh.grading,
                     "y_top": mesh.y_top},
            "np": ranks, "max_co": MAX_CO, "wall_times_s": times,
            "versions": {"openfoam": env.get("WM_PROJECT_VERSION", "")},
            "load_average_start": load_start, "load_average_end": list(os.getloadavg())}
    (out / FOAM_JSON).write_text(json.dumps(meta, indent=2, default=_jsonable) + "\n")
    results = reduce_case(out, scene)
    total = time.perf_counter() - start
    meta["total_time_s"] = total
    (out / FOAM_JSON).write_text(json.dumps(meta, indent=2, default=_jsonable) + "\n")
    return FoamRun(out, results, times["interFoam"], total, mesh, times)


def _jsonable(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o).__name__)

