"""Bad arguments of pair sph/wcsph and fix sph/integrate stop LAMMPS with a message that names
the style and the bad value."""

from __future__ import annotations

import pytest
from testkit.lammps import box_2d, lammps_error, new_lammps

ATOMS = """
mass * 1.0
create_atoms 1 single 0.0 0.05 0.0 units box
create_atoms 1 single 0.0 0.10 0.0 units box
create_atoms 2 single 0.0 0.0 0.0 units box
set type * sph/rho 1000.0
group fluid type 1
"""


def two_types(lmp) -> None:
    box_2d(lmp, -1, 1, -1, 1, 2)
    lmp.commands_string(ATOMS)


@pytest.mark.parametrize("command, expected", [
    ("pair_style sph/wcsph kernel", "keyword kernel needs lucy, cubic or wendland"),
    ("pair_style sph/wcsph kernel gauss", "Pair style sph/wcsph: unknown kernel gauss"),
    ("pair_style sph/wcsph diffusion", "keyword diffusion needs none, molteni or fourtakas"),
    ("pair_style sph/wcsph diffusion antuono", "Pair style sph/wcsph: unknown diffusion antuono"),
    ("pair_style sph/wcsph diffusion molteni delta", "keyword delta needs a value"),
    ("pair_style sph/wcsph diffusion molteni delta 1.5", "delta = 1.5 must be in (0, 1]"),
    ("pair_style sph/wcsph diffusion molteni delta -0.1", "delta = -0.1 must be in (0, 1]"),
    ("pair_style sph/wcsph diffusion molteni delta abc", "abc"),
    ("pair_style sph/wcsph diffusion fourtakas", "diffusion fourtakas needs keyword gravity"),
    ("pair_style sph/wcsph diffusion fourtakas gravity 0 -9.81",
     "keyword gravity needs gx gy gz [length/time^2]"),
    ("pair_style sph/wcsph diffusion molteni gravity 0 -9.81 0",
     "keyword gravity is only used by diffusion fourtakas"),
    ("pair_style sph/wcsph shifting 0.1", "Pair style sph/wcsph: unknown keyword shifting"),
])
def test_pair_style_errors(command, expected):
    assert expected in lammps_error(two_types, command)


@pytest.mark.parametrize("coeff, expected", [
    ("1 1 1000.0 20.0 0.1", "got 5 values"),
    ("1 1 -1000.0 20.0 0.1 0.1", "Pair sph/wcsph rho0 = -1000.0 must be > 0"),
    ("1 1 1000.0 0 0.1 0.1", "Pair sph/wcsph c0 = 0 must be > 0"),
    ("1 1 1000.0 20.0 -0.1 0.1", "Pair sph/wcsph alpha = -0.1 must be >= 0"),
    ("1 1 1000.0 20.0 0.1 0.0", "Pair sph/wcsph support = 0.0 must be > 0"),
    ("1 1 1000.0 20.0 0.1 0.1 diff no", "unknown keyword diff (ddt yes|no)"),
    ("1 1 1000.0 20.0 0.1 0.1 ddt maybe", "ddt maybe must be yes or no"),
])
def test_pair_coeff_errors(coeff, expected):
    assert expected in lammps_error(two_types, "pair_style sph/wcsph", f"pair_coeff {coeff}")


def test_missing_coefficients_name_the_types():
    # LAMMPS' own check (Pair::init) comes before the style's init_one
    msg = lammps_error(two_types, "pair_style sph/wcsph", "pair_coeff 1 1 1000.0 20.0 0.1 0.1",
                       "run 0")
    assert "All pair coeffs are not set" in msg and "1      2: is not set" in msg


def test_a_type_met_only_as_j_is_named():
    # pair_coeff 1 2 sets rho0 and c0 of type 1 only (the I range, as sph/taitwater): type 2's
    # pressure would be zero whatever its density
    msg = lammps_error(two_types, "pair_style hybrid sph/wcsph zero 0.1",
                       "pair_coeff 1 1 sph/wcsph 1000.0 20.0 0.1 0.1",
                       "pair_coeff 1 2 sph/wcsph 1000.0 20.0 0.0 0.1", "pair_coeff 2 2 zero",
                       "run 0")
    assert "Pair sph/wcsph: type 2 has no rho0 and c0" in msg and "pair_coeff 2 2" in msg


def test_fourtakas_refuses_a_sound_speed_too_small_for_its_series():
    # rho0 |g| support / B = 7 |g| support / c0^2 = 7 * 9.81 * 0.5 / 4 = 8.6 > 0.1
    msg = lammps_error(two_types, "pair_style sph/wcsph diffusion fourtakas gravity 0 -9.81 0",
                       "pair_coeff * * 1000.0 2.0 0.1 0.5", "run 0")
    assert "Pair sph/wcsph diffusion fourtakas: rho0 |g| support / B = 8.58" in msg
    assert "types 1 1" in msg


def test_pair_needs_atom_style_sph():
    def atomic(lmp):
        lmp.commands_string("""
            dimension 2
            units si
            region box block -1 1 -1 1 -0.1 0.1
            create_box 1 box
        """)
    assert "Pair sph/wcsph needs the atom attributes rho, esph and vest" in lammps_error(
        atomic, "pair_style sph/wcsph")


@pytest.mark.parametrize("args, expected", [
    ("scheme", "Fix sph/integrate keyword scheme needs pc, symplectic or verlet"),
    ("scheme rk4", "Fix sph/integrate: unknown scheme rk4"),
    ("scheme verlet euler_every 0", "Fix sph/integrate euler_every = 0 must be >= 1 step"),
    ("scheme verlet euler_every", "keyword euler_every needs N [steps]"),
    ("scheme pc euler_every 40", "keyword euler_every is only used by scheme verlet"),
    ("cfl 2.5", "Fix sph/integrate cfl = 2.5 must be in (0, 2]"),
    ("cfl 0", "Fix sph/integrate cfl = 0 must be in (0, 2]"),
    ("cfl", "keyword cfl needs a number"),
    ("cfl abc", "abc"),
    ("substeps 2", "Fix sph/integrate: unknown keyword substeps"),
])
def test_fix_errors(args, expected):
    assert expected in lammps_error(two_types, f"fix i fluid sph/integrate {args}")


def test_fix_cfl_needs_pair_sph_wcsph():
    msg = lammps_error(two_types, "pair_style sph/taitwater", "pair_coeff * * 1000.0 20.0 0.1 0.1",
                       "fix i fluid sph/integrate cfl 0.2", "run 0")
    assert "Fix sph/integrate cfl 0.2 needs pair sph/wcsph" in msg


def test_fix_needs_atom_style_sph():
    def atomic(lmp):
        lmp.commands_string("""
            dimension 2
            units si
            region box block -1 1 -1 1 -0.1 0.1
            create_box 1 box
        """)
    assert "Fix sph/integrate needs the atom attributes rho, esph and vest" in lammps_error(
        atomic, "fix i all sph/integrate")


def test_restart_with_another_scheme_is_refused(tmp_path):
    rfile = tmp_path / "r.restart"
    lmp = new_lammps()
    try:
        two_types(lmp)
        lmp.commands_string(f"""
            pair_style sph/wcsph
            pair_coeff * * 1000.0 20.0 0.1 0.1
            fix i fluid sph/integrate scheme symplectic
            timestep 1.0e-4
            run 3
            write_restart {rfile}
        """)
    finally:
        lmp.close()
    msg = lammps_error(f"read_restart {rfile}", "fix i fluid sph/integrate scheme pc")
    assert "Fix sph/integrate i: the restart file holds the state of scheme symplectic, not pc" in msg
