"""Helpers for the tests of fix sph/integrate and pair sph/wcsph: run a LAMMPS input in-process
with index-variable overrides, read the state by atom id, run an input under mpirun."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from testkit import ROOT
from testkit.lammps import new_lammps

FLUME = ROOT / "tests" / "inputs" / "scheme_flume.in"
TANK = ROOT / "inputs" / "bench" / "scheme_tank.in"
RHO0 = 1000.0


def run_file(path: Path, variables: dict, cwd: Path | None = None):
    """A LAMMPS instance that has run `path` with `variables` (index variables defined first
    win over the file's). The caller closes it."""
    lmp = new_lammps()
    old = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        for k, v in variables.items():
            lmp.command(f"variable {k} index {v}")
        lmp.file(str(path))
    except Exception:
        lmp.close()
        raise
    finally:
        os.chdir(old)
    return lmp


def state(lmp) -> dict:
    """Owned atoms sorted by id: id, type, x, v, rho (serial runs)."""
    n = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)[:n]
    order = np.argsort(ids)

    def get(name):
        return np.array(lmp.numpy.extract_atom(name), copy=True)[:n][order]

    return {"id": ids[order], "type": get("type"), "x": get("x")[:, :2], "v": get("v")[:, :2],
            "rho": get("rho"), "mass": np.array(lmp.numpy.extract_atom("mass"), copy=True)}


def read_dump(path: Path) -> np.ndarray:
    """write_dump rows of scheme_flume.in: id proc x y vx vy rho, sorted by id."""
    return np.loadtxt(path, skiprows=9, ndmin=2)


def mpirun(np_: int, path: Path, variables: dict, cwd: Path, timeout: float = 300) -> None:
    """`mpirun -np N lmp -in path -var ...` in cwd; raises with the log tail on failure."""
    venv_bin = ROOT / ".venv" / "bin"
    mpi = shutil.which("mpirun", path=str(venv_bin)) or shutil.which("mpirun")
    lmp = shutil.which("lmp", path=str(venv_bin)) or shutil.which("lmp")
    assert mpi and lmp, "mpirun and lmp are needed (make setup)"
    cmd = [mpi, "-np", str(np_), lmp, "-in", str(path), "-log", "log.lammps", "-screen", "none"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ)
    env.setdefault("LAMMPS_PLUGIN_PATH", str(ROOT / "lammps_plugins"))
    env["LD_LIBRARY_PATH"] = str(ROOT / ".venv" / "lib") + (
        ":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    env["OMP_NUM_THREADS"] = "1"
    cwd.mkdir(parents=True, exist_ok=True)
    p = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    if p.returncode != 0:
        log = (cwd / "log.lammps").read_text() if (cwd / "log.lammps").exists() else ""
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{log[-3000:]}\n{p.stdout[-2000:]}{p.stderr[-2000:]}")


def tait_energy(rho: np.ndarray, rho0: float, c0: float) -> np.ndarray:
    """Specific elastic energy e(rho) = int_rho0^rho p / r^2 dr of the Tait EOS (gamma 7,
    B = c0^2 rho0 / 7) [J/kg]: KE + sum m e(rho) is what the SPH equations conserve without
    viscosity."""
    B = c0 * c0 * rho0 / 7.0
    return B * ((rho**6 - rho0**6) / (6.0 * rho0**7) + 1.0 / rho - 1.0 / rho0)
