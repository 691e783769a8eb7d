"""fix wave/damping: the force -m rate s^2 v on the group's atoms in xlo <= x <= xhi and on
no other atom, the same numbers as fix addforce with wave.in's former atom-style variables,
the power and count it reports, the exponential decay of a particle held at one s, and its
argument errors."""

from __future__ import annotations

import numpy as np
import pytest

from testkit.lammps import box_2d, forces_by_id, lammps_error, new_lammps

XLO, XHI, RATE = 1.0, 2.5, 7.0  # m, m, 1/s (xhi - xlo exact in binary)
MASS = (0.8, 2.5)  # kg/m of types 1 (the damped group) and 2 (not in it)


def atoms(lmp, n: int = 400, seed: int = 3) -> None:
    """n atoms spread over x in [-0.5, 3.5] m (both ends of the zone and beyond), random
    velocities; the odd ones type 2. No pair style: the forces are the fix's alone."""
    rng = np.random.default_rng(seed)
    box_2d(lmp, -1, 4, -1, 1, 2)
    lmp.command(f"mass 1 {MASS[0]}")
    lmp.command(f"mass 2 {MASS[1]}")
    xs = np.concatenate([rng.uniform(-0.5, 3.5, n - 2), [XLO, XHI]])  # both edges included
    for k, (x, y) in enumerate(zip(xs, rng.uniform(-0.9, 0.9, n))):
        lmp.command(f"create_atoms {1 + k % 2} single {float(x)!r} {float(y)!r} 0.0 units box")
    lmp.command("group fluid type 1")
    for k, (vx, vy) in enumerate(rng.normal(0.0, 1.0, (n, 2)), start=1):
        lmp.command(f"set atom {k} vx {float(vx)!r} vy {float(vy)!r}")


def state(lmp):
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
    order = np.argsort(ids)
    x, v = (np.array(lmp.numpy.extract_atom(n), copy=True)[order] for n in ("x", "v"))
    types = np.array(lmp.numpy.extract_atom("type"), copy=True)[order]
    return x, v, types, forces_by_id(lmp)


@pytest.fixture(scope="module")
def damped():
    lmp = new_lammps()
    atoms(lmp)
    lmp.command(f"fix damping fluid wave/damping {XLO} {XHI} {RATE}")
    lmp.command("run 0 post no")
    x, v, types, f = state(lmp)
    scalar = lmp.extract_fix("damping", 0, 0)
    count = lmp.extract_fix("damping", 0, 1, 0)
    lmp.close()
    return x, v, types, f, scalar, count


def expected_force(x, v, types):
    inside = (types == 1) & (x[:, 0] >= XLO) & (x[:, 0] <= XHI)
    s = np.where(inside, (x[:, 0] - XLO) / (XHI - XLO), 0.0)
    m = np.where(types == 1, MASS[0], MASS[1])
    return -(m * RATE * s ** 2)[:, None] * v * inside[:, None], inside


def test_force_is_the_formula_in_the_zone_and_zero_elsewhere(damped):
    x, v, types, f, _, _ = damped
    expected, inside = expected_force(x, v, types)
    np.testing.assert_allclose(f, expected, rtol=1e-14, atol=0.0)
    assert np.all(f[~inside] == 0.0)
    assert inside.sum() > 40 and ((types == 1) & ~inside).sum() > 40
    assert inside[-2] or inside[-1]  # an atom on an edge of the zone is in it (x = xlo or xhi)


def test_scalar_is_the_power_taken_out_and_vector_the_count(damped):
    x, v, types, f, scalar, count = damped
    _, inside = expected_force(x, v, types)
    assert scalar == pytest.approx(-np.sum(f * v), rel=1e-13)
    assert scalar > 0.0
    assert count == inside.sum()


def test_same_numbers_as_fix_addforce_with_atom_variables(damped):
    # wave.in's damping zone before this fix: atom-style variables on a block region
    x, v, types, f, _, _ = damped
    lmp = new_lammps()
    atoms(lmp)
    lmp.commands_string(f"""
        region damp_zone block {XLO} {XHI} INF INF INF INF units box
        variable damp_s atom ((x-{XLO})/{XHI - XLO})^2
        variable damp_fx atom -mass*{RATE}*v_damp_s*vx
        variable damp_fy atom -mass*{RATE}*v_damp_s*vy
        fix damping fluid addforce v_damp_fx v_damp_fy 0.0 region damp_zone
        run 0 post no
    """)
    f_addforce = forces_by_id(lmp)
    lmp.close()
    np.testing.assert_allclose(f, f_addforce, rtol=1e-15, atol=0.0)


def test_a_particle_held_at_one_s_slows_down_exponentially():
    # moving along y at x fixed, s stays put: v(t) = v0 exp(-rate s^2 t) up to the
    # integrator's O(dt) (velocity Verlet with a velocity-dependent force)
    lmp = new_lammps()
    box_2d(lmp, -1, 4, -50, 50, 1)
    s, v0, dt, steps = 0.6, 2.0, 1e-4, 5000
    lmp.commands_string(f"""
        mass 1 1.0
        create_atoms 1 single {XLO + s * (XHI - XLO)} -40.0 0.0 units box
        group fluid type 1
        velocity fluid set 0.0 {v0} 0.0 units box
        timestep {dt}
        fix move fluid nve
        fix damping fluid wave/damping {XLO} {XHI} {RATE}
        run {steps} post no
    """)
    vy = np.array(lmp.numpy.extract_atom("v"), copy=True)[0, 1]
    lmp.close()
    exact = v0 * np.exp(-RATE * s ** 2 * dt * steps)
    assert vy == pytest.approx(exact, rel=RATE * s ** 2 * dt)


@pytest.mark.parametrize("args, expected", [
    ("1.0 2.5", "needs 3 arguments"),
    ("2.5 1.0 7", "xlo = 2.5 to xhi = 1.0: xhi must be > xlo"),
    ("1.0 1.0 7", "xhi must be > xlo"),
    ("1.0 2.5 0", "rate = 0 must be > 0"),
    ("1.0 2.5 -3", "rate = -3 must be > 0"),
    ("1.0 abc 7", "abc"),
])
def test_bad_arguments_name_the_argument(args, expected):
    message = lammps_error(lambda lmp: atoms(lmp, n=4), f"fix d fluid wave/damping {args}")
    assert "wave/damping" in message and expected in message, message
