"""Bad fix arguments stop LAMMPS with a message that names the argument."""

from __future__ import annotations

import pytest

from testkit.lammps import box_2d, lammps_error

BASE = """
mass * 1.0
create_atoms 1 single 0.0 0.05 0.0 units box
create_atoms 2 single 0.0 0.0 0.0 units box
group fluid type 1
group bound type 2
"""


def two_atom_box(lmp) -> None:
    box_2d(lmp, -1, 1, -1, 1, 2)
    lmp.commands_string(BASE)


def error_of(*commands: str) -> str:
    return lammps_error(two_atom_box, *commands)


@pytest.mark.parametrize("command, expected", [
    ("fix p bound wave/paddle 1.6 0.5 -0.1", "needs 4 arguments"),
    ("fix p bound wave/paddle 1.6 -0.5 -0.1 10", "amplitude A = -0.5"),
    ("fix p bound wave/paddle 1.6 0.5 0.2 10", "lambda = 0.2"),
    ("fix p bound wave/paddle 1.6 0.5 -0.1 -3", "omega = -3"),
    ("fix p bound wave/paddle 1.6 0.5 -0.1 10 phase 1", "unknown keyword phase"),
    ("fix p bound wave/paddle 1.6 0.5 -0.1 10 start", "start needs a time"),
    ("fix p bound wave/paddle 1.6 abc -0.1 10", "abc"),
    ("fix w fluid wall/sph/lj bound 49 12 4", "needs 5 arguments"),
    ("fix w fluid wall/sph/lj nosuchgroup 49 12 4 0.1", "boundary group nosuchgroup does not exist"),
    ("fix w fluid wall/sph/lj fluid 49 12 4 0.1", "must differ from the fluid group"),
    ("fix w fluid wall/sph/lj bound 49 4 12 0.1", "p1 > p2 > 0"),
    ("fix w fluid wall/sph/lj bound 49 4 4 0.1", "p1 = 4, p2 = 4"),
    ("fix w fluid wall/sph/lj bound 49 12 -1 0.1", "p2 = -1"),
    ("fix w fluid wall/sph/lj bound 49 12 4 -0.1", "r0 = -0.1"),
    ("fix w fluid wall/sph/lj bound 0 12 4 0.1", "D = 0"),
])
def test_bad_arguments_name_the_argument(command, expected):
    message = error_of(command)
    assert expected in message, message


def test_unknown_fix_group():
    assert "nosuchgroup" in error_of("fix p nosuchgroup wave/paddle 1.6 0.5 -0.1 10")


def test_pair_cutoff_shorter_than_r0_is_refused():
    message = error_of("pair_style zero 0.05", "pair_coeff * *",
                       "fix w fluid wall/sph/lj bound 49 12 4 0.1", "run 0")
    assert "r0 = 0.1 exceeds the pair cutoff 0.05 between fluid type 1 and boundary type 2" in message


def test_no_pair_style_is_refused():
    message = error_of("fix w fluid wall/sph/lj bound 49 12 4 0.1", "run 0")
    assert "needs a pair style" in message


def test_atom_in_both_groups_is_refused():
    message = error_of("group both union fluid bound", "pair_style zero 0.2", "pair_coeff * *",
                       "fix w both wall/sph/lj bound 49 12 4 0.1", "run 0")
    assert "1 atoms are in both" in message
