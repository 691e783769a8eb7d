"""fix wall/sph/lj: a particle shot at a wall of boundary particles bounces, conserves energy,
and the force on the boundary is the reaction of the force on the fluid."""

from __future__ import annotations

import numpy as np
import pytest

from testkit.lammps import box_2d, forces_by_id, new_lammps, positions_by_id

R0 = 0.1        # LJ range [m]
SPACING = 0.05  # boundary particle spacing [m] = r0 / 2
D = 5 * 9.81 * 1.0  # Monaghan's 5 g H for H = 1 m [m^2/s^2]
SPEED = 5.0     # the paper paddle's peak speed A omega [m/s]


def wall_scene(lmp, dt: float, extra_fluid: list[tuple[float, float]] = ()) -> None:
    """A line of boundary particles (type 2) along y = 0, fluid particles (type 1) above."""
    box_2d(lmp, -3, 3, -1, 2, 2)
    lmp.commands_string(f"""
        mass * 1.0
        timestep {dt}
        pair_style zero {1.2 * R0}
        pair_coeff * *
    """)
    for k in range(-50, 51):
        lmp.command(f"create_atoms 2 single {k * SPACING} 0.0 0.0 units box")
    for x, y in extra_fluid:
        lmp.command(f"create_atoms 1 single {x} {y} 0.0 units box")
    lmp.commands_string(f"""
        group fluid type 1
        group bound type 2
        fix wall fluid wall/sph/lj bound {D} 12 4 {R0}
        fix_modify wall energy yes virial yes
        fix move fluid nve
        neighbor 0.05 bin
        neigh_modify every 1 delay 0 check yes
    """)


def shoot(angle_deg: float, dt: float, steps: int):
    """One particle from (x0, 0.3) toward the wall at SPEED, angle from the wall normal."""
    lmp = new_lammps()
    a = np.radians(angle_deg)
    x0 = -0.3 * np.tan(a)
    wall_scene(lmp, dt, [(x0, 0.3)])
    lmp.command(f"velocity fluid set {SPEED * np.sin(a)} {-SPEED * np.cos(a)} 0.0 units box")
    lmp.command("variable etot equal ke+f_wall")
    lmp.command("run 0 post no")
    e0 = lmp.extract_variable("etot")
    ys, energies = [], []
    for _ in range(steps // 10):
        lmp.command("run 10 pre no post no")
        ys.append(positions_by_id(lmp)[-1, 1])
        energies.append(lmp.extract_variable("etot"))
    v = np.array(lmp.numpy.extract_atom("v"), copy=True)[-1]
    lmp.close()
    return np.array(ys), np.array(energies), e0, v


@pytest.mark.parametrize("angle", [0.0, 30.0, 60.0])
def test_particle_bounces_off_wall_without_crossing(angle):
    # 0.3 m to the wall and back at 5 m/s: 0.12 s
    ys, energies, e0, v = shoot(angle, dt=2e-5, steps=8000)
    assert ys.min() > 0.5 * R0, ys.min()       # never reaches the wall line, stays clear of it
    # rebounds: the normal velocity is reversed and the speed kept; the discrete wall is
    # slightly corrugated, so a few % of the normal speed may go tangential (30 deg: 2.8 %)
    assert v[1] > 0.95 * SPEED * np.cos(np.radians(angle))
    assert np.hypot(v[0], v[1]) == pytest.approx(SPEED, rel=1e-3)
    assert np.max(np.abs(energies - e0)) / e0 < 1e-3


def test_bounce_conserves_energy_with_small_dt():
    _, energies, e0, _ = shoot(30.0, dt=5e-6, steps=30000)
    assert np.max(np.abs(energies - e0)) / e0 < 1e-4  # 1e-3 asked; velocity Verlet gives O(dt^2)


def test_boundary_force_is_minus_force_on_fluid():
    rng = np.random.default_rng(1)
    fluid = [(x, y) for x, y in zip(rng.uniform(-2, 2, 60), rng.uniform(0.03, 0.099, 60))]
    lmp = new_lammps()
    wall_scene(lmp, 1e-5, fluid)
    lmp.command("run 0")
    f = forces_by_id(lmp)
    types = np.array(lmp.numpy.extract_atom("type"), copy=True)[np.argsort(lmp.numpy.extract_atom("id"))]
    f_fluid = f[types == 1].sum(axis=0)
    f_bound = np.array([lmp.extract_fix("wall", 0, 1, k) for k in range(3)])
    assert np.abs(f_fluid).max() > 1.0  # the fluid does feel the wall
    np.testing.assert_allclose(f_bound, -f_fluid, rtol=1e-12, atol=1e-9)
    np.testing.assert_array_equal(f[types == 2], 0.0)  # fixed boundary gets no force
    assert lmp.extract_fix("wall", 0, 1, 3) > 60  # pair count: every particle is within r0
    # all repulsive: every fluid particle is pushed up, away from the wall
    assert np.all(f[types == 1][:, 1] > 0)
    lmp.close()


def test_force_law_matches_monaghan_form():
    """One pair at r = 0.6 r0 straight above a boundary particle: F = m D [(r0/r)^12 - (r0/r)^4] / r."""
    lmp = new_lammps()
    box_2d(lmp, -1, 1, -1, 1, 2)
    lmp.commands_string(f"""
        mass 1 2.5
        mass 2 1.0
        pair_style zero {1.2 * R0}
        pair_coeff * *
        create_atoms 2 single 0.0 0.0 0.0 units box
        create_atoms 1 single 0.0 {0.6 * R0} 0.0 units box
        group fluid type 1
        group bound type 2
        fix wall fluid wall/sph/lj bound {D} 12 4 {R0}
        fix_modify wall energy yes
        run 0
    """)
    r = 0.6 * R0
    expected = 2.5 * D * ((R0 / r) ** 12 - (R0 / r) ** 4) / r
    f = forces_by_id(lmp)
    assert f[1, 1] == pytest.approx(expected, rel=1e-12)
    phi = 2.5 * D * (((R0 / r) ** 12 - 1) / 12 - ((R0 / r) ** 4 - 1) / 4)
    assert lmp.extract_fix("wall", 0, 0) == pytest.approx(phi, rel=1e-12)
    lmp.close()
