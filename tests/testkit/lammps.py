"""Small helpers for tests that drive LAMMPS in-process through the Python module."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.run.runtime import open_lammps


def new_lammps(args: list[str] | None = None):
    return open_lammps(["-log", "none", "-screen", "none", "-nocite", *(args or [])])


def box_2d_script(xlo: float, xhi: float, ylo: float, yhi: float, ntypes: int,
                  processors: str | None = None) -> str:
    """The commands of a 2D SI box with atom_style sph (atom map on), fixed x/y walls,
    periodic z; `processors` (e.g. "1 2 1") fixes the rank grid (input files of mpi tests)."""
    grid = f"processors {processors}\n" if processors else ""
    return (f"dimension 2\nunits si\natom_style sph\natom_modify map array\n"
            f"boundary f f p\n{grid}region box block {xlo} {xhi} {ylo} {yhi} -0.1 0.1\n"
            f"create_box {ntypes} box\n")


def box_2d(lmp, xlo: float, xhi: float, ylo: float, yhi: float, ntypes: int) -> None:
    """A 2D SI box with atom_style sph (atom map on), fixed x/y walls, periodic z."""
    lmp.commands_string(box_2d_script(xlo, xhi, ylo, yhi, ntypes))


def fluid_atoms(*xy: tuple[float, float], yhi: float = 2.0, ntypes: int = 1) -> str:
    """The script of the guard tests' scene: a 2D SI box x in [-1, 3] m, y in [-1, yhi] m
    with `ntypes` types, mass 1 kg/m per atom, dt 0.01 s, and fluid atoms (type 1, group
    fluid, rho 1000 kg/m^3) at the positions `xy` [m]."""
    atoms = "".join(f"create_atoms 1 single {x} {y} 0.0 units box\n" for x, y in xy)
    return f"""
dimension 2
units si
atom_style sph
atom_modify map array
boundary f f p
region box block -1 3 -1 {yhi} -0.1 0.1
create_box {ntypes} box
mass * 1.0
timestep 0.01
{atoms}group fluid type 1
set group fluid sph/rho 1000
"""


def positions_by_id(lmp) -> np.ndarray:
    """Owned atom positions [natoms, 3] sorted by atom id (serial runs)."""
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
    x = np.array(lmp.numpy.extract_atom("x"), copy=True)
    return x[np.argsort(ids)]


def forces_by_id(lmp) -> np.ndarray:
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
    f = np.array(lmp.numpy.extract_atom("f"), copy=True)
    return f[np.argsort(ids)]


def sim_time(lmp) -> float:
    return float(lmp.get_thermo("time"))


def lammps_error(setup, *commands: str) -> str:
    """The message of the error `commands` raise after `setup`, a script or a function of the
    LAMMPS instance (the calling test fails if none is raised)."""
    lmp = new_lammps()
    try:
        if callable(setup):
            setup(lmp)
        else:
            lmp.commands_string(setup)
        with pytest.raises(Exception) as info:
            for c in commands:
                lmp.command(c)
        return str(info.value)
    finally:
        lmp.close()
