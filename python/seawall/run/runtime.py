"""Where LAMMPS, MPI and our plugin live, and the environment a run needs.

The PyPI lammps wheel puts `lmp` and `mpirun` in the venv's bin/ and libmpi.so.12 in the
venv's lib/; `import lammps` needs that library before it loads, and LAMMPS auto-loads our
plugin from LAMMPS_PLUGIN_PATH.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import sys
from pathlib import Path

PLUGIN_NAME = "seawallplugin.so"


def repo_root() -> Path:
    """The source checkout this package is installed from (editable install)."""
    return Path(__file__).resolve().parents[3]


def venv_prefix() -> Path:
    return Path(sys.prefix)


def plugin_dir() -> Path:
    """Folder holding seawallplugin.so: $LAMMPS_PLUGIN_PATH if it has it, else the checkout's."""
    env = os.environ.get("LAMMPS_PLUGIN_PATH")
    if env:
        for part in env.split(os.pathsep):
            if (Path(part) / PLUGIN_NAME).is_file():
                return Path(part)
    return repo_root() / "lammps_plugins"


def plugin_path() -> Path:
    path = plugin_dir() / PLUGIN_NAME
    if not path.is_file():
        raise FileNotFoundError(f"{path} is missing: build it with `make plugin` from {repo_root()}")
    return path


def executable(name: str) -> str:
    """`lmp` or `mpirun` from the venv (preferred) or PATH."""
    candidate = venv_prefix() / "bin" / name
    if candidate.is_file():
        return str(candidate)
    found = shutil.which(name)
    if not found:
        raise FileNotFoundError(f"{name} not found in {venv_prefix() / 'bin'} or on PATH")
    return found


def lammps_env(base: dict[str, str] | None = None) -> dict[str, str]:
    """Environment for a LAMMPS subprocess: plugin path, MPI library path, one OpenMP thread."""
    env = dict(os.environ if base is None else base)
    env["LAMMPS_PLUGIN_PATH"] = str(plugin_dir())
    lib = str(venv_prefix() / "lib")
    env["LD_LIBRARY_PATH"] = lib + (os.pathsep + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def preload_mpi() -> None:
    """Make libmpi.so.12 resolvable for `import lammps` even without LD_LIBRARY_PATH."""
    lib = venv_prefix() / "lib" / "libmpi.so.12"
    if lib.is_file():
        ctypes.CDLL(str(lib), mode=ctypes.RTLD_GLOBAL)


def open_lammps(args: list[str] | None = None):
    """An in-process LAMMPS instance (serial, no log/screen by default) with the plugin loadable."""
    preload_mpi()
    os.environ["LAMMPS_PLUGIN_PATH"] = str(plugin_dir())
    import lammps  # noqa: PLC0415 - must follow preload_mpi()

    return lammps.lammps(cmdargs=args if args is not None else ["-log", "none", "-screen", "none", "-nocite"])
