"""fix wave/paddle: eq. (6) position, exact derivative, variable dt, restart continuity."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model.paddle import paddle_position, paddle_velocity
from testkit.lammps import (box_2d, box_2d_script, lammps_error, new_lammps, positions_by_id,
                            sim_time)
from testkit.paddle import LAW, OFFSETS, TABLE_T, TABLE_X, Y, write_table



def paddle_atoms(lmp, dt: float, law: str) -> None:
    """The paddle's atoms at x0 + OFFSETS and `fix pad all wave/paddle x0 <law>`."""
    box_2d(lmp, -2, 6, -1, 3, 1)
    lmp.commands_string(f"""
        mass 1 1.0
        timestep {dt}
    """)
    for off, y in zip(OFFSETS, Y):
        lmp.command(f"create_atoms 1 single {LAW['x0'] + off} {y} 0.0 units box")
    lmp.command(f"fix pad all wave/paddle {LAW['x0']} {law}")


def setup_paddle(lmp, dt: float, fix_args: str = "") -> None:
    paddle_atoms(lmp, dt, f"{LAW['amplitude']} {LAW['lam']} {LAW['omega']} {fix_args}")


def expected_x(t: float) -> np.ndarray:
    return paddle_position(t, **LAW) + OFFSETS


def test_position_follows_eq6_to_1e12():
    lmp = new_lammps()
    setup_paddle(lmp, dt=1e-3)
    worst = 0.0
    for _ in range(40):
        lmp.command("run 25 pre no post no")
        t = sim_time(lmp)
        x = positions_by_id(lmp)
        rel = np.abs(x[:, 0] - expected_x(t)) / np.abs(expected_x(t))
        worst = max(worst, rel.max())
        np.testing.assert_array_equal(x[:, 1], Y)  # rigid along x only
    assert sim_time(lmp) == pytest.approx(1.0, rel=1e-12)
    assert worst < 1e-12, worst
    # global output f_pad[1], f_pad[2] is the law at the current time
    t = sim_time(lmp)
    assert lmp.extract_fix("pad", 0, 1, 0) == pytest.approx(paddle_position(t, **LAW), rel=1e-12)
    v_expected = paddle_velocity(t, LAW["amplitude"], LAW["lam"], LAW["omega"])
    assert lmp.extract_fix("pad", 0, 1, 1) == pytest.approx(v_expected, rel=1e-12)
    lmp.close()


def centred_difference_error(dt: float, n: int = 200) -> float:
    """max |(x(t+dt) - x(t-dt)) / 2dt - v(t)| over a run, v as reported in the atoms' v."""
    lmp = new_lammps()
    setup_paddle(lmp, dt=dt)
    lmp.command("run 0 post no")
    xs, vs = [positions_by_id(lmp)[0, 0]], [np.array(lmp.numpy.extract_atom("v"))[0, 0]]
    for _ in range(n):
        lmp.command("run 1 pre no post no")
        xs.append(positions_by_id(lmp)[0, 0])
        vs.append(float(np.array(lmp.numpy.extract_atom("v"))[0, 0]))
    vest = np.array(lmp.numpy.extract_atom("vest"), copy=True)[0, 0]
    assert vest == vs[-1]  # sph/taitwater reads vest: it must carry the paddle velocity
    lmp.close()
    xs, vs = np.array(xs), np.array(vs)
    fd = (xs[2:] - xs[:-2]) / (2 * dt)
    return float(np.abs(fd - vs[1:-1]).max())


def test_velocity_is_exact_derivative_second_order():
    e1 = centred_difference_error(2e-3)
    e2 = centred_difference_error(1e-3, n=400)
    # centred difference error ~ dt^2 |x'''| / 6 with |x'''| <= A omega^3 (1 + small ramp terms)
    bound = 1.1 * (1e-3) ** 2 * LAW["amplitude"] * LAW["omega"] ** 3 / 6
    assert e2 < bound, (e2, bound)
    assert 3.5 < e1 / e2 < 4.5, e1 / e2  # halving dt quarters the error: O(dt^2)


def test_law_exact_under_fix_dt_reset():
    lmp = new_lammps()
    setup_paddle(lmp, dt=1e-3)
    # dt follows the paddle speed: at most 0.05 mm per step, between 1e-4 and 2e-3 s
    lmp.command("fix adapt all dt/reset 1 1.0e-4 2.0e-3 0.00005 units box")
    dts, worst = set(), 0.0
    for _ in range(60):
        lmp.command("run 10 pre no post no")
        dts.add(round(float(lmp.extract_global("dt")), 12))
        t = sim_time(lmp)
        x = positions_by_id(lmp)[:, 0]
        worst = max(worst, float(np.max(np.abs(x - expected_x(t)) / np.abs(expected_x(t)))))
    assert len(dts) > 5, "dt/reset did not vary the step"
    assert worst < 1e-12, worst
    lmp.close()


def run_then_restart(restart, setup, warm: int, chunk: int) -> tuple[list, object]:
    """Run `warm` steps after `setup(lmp)`, write `restart`, then 10 chunks of `chunk` steps:
    ([(time, paddle x by id)] of the chunks, a new LAMMPS that has read the restart)."""
    full = new_lammps()
    setup(full)
    full.command(f"run {warm}")
    full.command(f"write_restart {restart}")
    reference = []
    for _ in range(10):
        full.command(f"run {chunk} pre no post no")
        reference.append((sim_time(full), positions_by_id(full)[:, 0].copy()))
    full.close()
    resumed = new_lammps()
    resumed.command(f"read_restart {restart}")
    return reference, resumed


def test_restart_continues_the_law_without_jump(tmp_path):
    reference, resumed = run_then_restart(tmp_path / "paddle.restart",
                                          lambda lmp: setup_paddle(lmp, dt=1e-3), 300, 30)
    resumed.command(f"fix pad all wave/paddle {LAW['x0']} {LAW['amplitude']} {LAW['lam']} {LAW['omega']}")
    for t_ref, x_ref in reference:
        resumed.command("run 30 pre no post no")
        assert sim_time(resumed) == pytest.approx(t_ref, rel=1e-13)
        np.testing.assert_allclose(positions_by_id(resumed)[:, 0], x_ref, rtol=1e-13, atol=0)
        np.testing.assert_allclose(positions_by_id(resumed)[:, 0], expected_x(t_ref), rtol=1e-12, atol=0)
    resumed.close()


def test_start_keyword_holds_paddle_until_start():
    lmp = new_lammps()
    setup_paddle(lmp, dt=1e-3, fix_args="start 0.2")
    lmp.command("run 150 pre no post no")  # t = 0.15 < start
    np.testing.assert_array_equal(positions_by_id(lmp)[:, 0], LAW["x0"] + OFFSETS)
    lmp.command("run 150 pre no post no")  # t = 0.3
    t = sim_time(lmp)
    x_expected = paddle_position(t, **LAW, t_start=0.2) + OFFSETS
    np.testing.assert_allclose(positions_by_id(lmp)[:, 0], x_expected, rtol=1e-12, atol=0)
    lmp.close()


# ---- table form: fix ID group wave/paddle x0 table FILE ---------------------------------------
# Reference: scipy's CubicSpline with zero end slopes ("clamped"), an independent
# implementation of the same interpolant; knots deliberately unevenly spaced.



def setup_table_paddle(lmp, table: str, dt: float = 1e-3, fix_args: str = "") -> None:
    paddle_atoms(lmp, dt, f"table {table} {fix_args}")


def spline():
    from scipy.interpolate import CubicSpline
    return CubicSpline(TABLE_T, TABLE_X, bc_type="clamped")


def test_table_paddle_follows_the_clamped_spline_to_round_off(tmp_path):
    cs = spline()
    lmp = new_lammps()
    setup_table_paddle(lmp, write_table(tmp_path / "paddle.txt"))
    worst_x = worst_v = 0.0
    for _ in range(48):  # to t = 1.2 s, the last knot
        lmp.command("run 25 pre no post no")
        t = sim_time(lmp)
        x = positions_by_id(lmp)
        v = np.array(lmp.numpy.extract_atom("v"), copy=True)
        vest = np.array(lmp.numpy.extract_atom("vest"), copy=True)
        worst_x = max(worst_x, float(np.abs(x[:, 0] - (LAW["x0"] + cs(t) + OFFSETS)).max()))
        worst_v = max(worst_v, float(np.abs(v[:, 0] - cs(t, 1)).max()))
        np.testing.assert_array_equal(vest[:, 0], v[:, 0])
        np.testing.assert_array_equal(x[:, 1], Y)
    assert worst_x < 1e-13, worst_x  # m, of a 0.12 m stroke
    assert worst_v < 1e-12, worst_v  # m/s
    t = sim_time(lmp)
    assert lmp.extract_fix("pad", 0, 1, 0) == pytest.approx(LAW["x0"] + cs(t), abs=1e-13)
    assert lmp.extract_fix("pad", 0, 1, 1) == pytest.approx(float(cs(t, 1)), abs=1e-12)
    lmp.close()


def test_table_velocity_is_the_derivative_of_the_position(tmp_path):
    """The centred difference of the positions converges to the velocity the fix sets, O(dt^2),
    within the bound dt^2 max|x'''| / 6 of the spline (x''' is constant per interval)."""
    cs = spline()
    table = write_table(tmp_path / "paddle.txt")
    errors = []
    for dt, n in ((2e-3, 500), (1e-3, 1000)):
        lmp = new_lammps()
        setup_table_paddle(lmp, table, dt=dt)
        lmp.command("run 0 post no")
        xs, vs = [positions_by_id(lmp)[0, 0]], [0.0]
        for _ in range(n):
            lmp.command("run 1 pre no post no")
            xs.append(positions_by_id(lmp)[0, 0])
            vs.append(float(np.array(lmp.numpy.extract_atom("v"))[0, 0]))
        lmp.close()
        xs, vs = np.array(xs), np.array(vs)
        errors.append(float(np.abs((xs[2:] - xs[:-2]) / (2 * dt) - vs[1:-1]).max()))
    bound = 1.01 * (1e-3) ** 2 * np.abs(cs(TABLE_T, 3)).max() / 6
    assert errors[1] < bound, (errors, bound)
    assert 3.0 < errors[0] / errors[1] < 5.0, errors


def test_table_holds_the_first_value_before_and_the_last_after(tmp_path):
    t = TABLE_T + 0.1  # the table itself starts at 0.1 s after start
    x = TABLE_X + 0.02
    lmp = new_lammps()
    setup_table_paddle(lmp, write_table(tmp_path / "paddle.txt", t, x), fix_args="start 0.2")
    # the atoms were placed at x0 + offset, the position at creation is x0 + x[0]: offsets kept
    lmp.command("run 250 pre no post no")  # t = 0.25 s: before start + t[0] = 0.3 s
    np.testing.assert_array_equal(positions_by_id(lmp)[:, 0], LAW["x0"] + OFFSETS)
    assert lmp.extract_fix("pad", 0, 1, 0) == LAW["x0"] + x[0]
    assert lmp.extract_fix("pad", 0, 1, 1) == 0.0
    lmp.command("run 1400 pre no post no")  # t = 1.65 s > start + t[-1] = 1.5 s
    np.testing.assert_allclose(positions_by_id(lmp)[:, 0], LAW["x0"] + OFFSETS + x[-1] - x[0],
                               rtol=0, atol=1e-14)
    assert np.all(np.array(lmp.numpy.extract_atom("v"))[:, 0] == 0.0)
    lmp.close()


def test_table_restart_continues_without_jump(tmp_path):
    table = write_table(tmp_path / "paddle.txt")
    reference, resumed = run_then_restart(tmp_path / "paddle.restart",
                                          lambda lmp: setup_table_paddle(lmp, table), 400, 40)
    resumed.command(f"fix pad all wave/paddle {LAW['x0']} table {table}")
    cs = spline()
    for t_ref, x_ref in reference:
        resumed.command("run 40 pre no post no")
        assert sim_time(resumed) == pytest.approx(t_ref, rel=1e-13)
        np.testing.assert_allclose(positions_by_id(resumed)[:, 0], x_ref, rtol=0, atol=1e-13)
        np.testing.assert_allclose(positions_by_id(resumed)[:, 0],
                                   LAW["x0"] + cs(t_ref) + OFFSETS, rtol=0, atol=1e-13)
    resumed.close()


@pytest.mark.parametrize("content, expected", [
    ("0 0\n0.1 0.01\n0.1 0.02\n", "line 3: time 0.1 must be greater than the time 0.1"),
    ("0 0\n0.2 0.01\n0.1 0.02\n", "line 3: time 0.1 must be greater"),
    ("# only one row\n0 0\n", "has 1 rows of (time, displacement); it needs at least 2"),
    ("", "has 0 rows"),
    ("0 0\n0.1 nan\n", "line 2: displacement = 'nan' is not a finite number"),
    ("0 0\n0.1 1e999\n", "line 2: displacement = '1e999' is not a finite number"),
    ("0 0\nabc 0.1\n", "line 2: time = 'abc' is not a finite number"),
    ("0 0\n0.1 0.2 0.3\n", "line 2: needs 2 columns"),
])
def test_bad_table_is_refused_naming_line_and_value(tmp_path, content, expected):
    path = tmp_path / "bad.txt"
    path.write_text(content)
    message = lammps_error(lambda lmp: box_2d(lmp, -2, 6, -1, 3, 1),
                           "create_atoms 1 single 1.6 0 0 units box",
                           f"fix pad all wave/paddle 1.6 table {path}")
    assert "Fix wave/paddle table" in message and expected in message, message


def test_missing_table_file_and_name_are_refused(tmp_path):
    setup = lambda lmp: box_2d(lmp, -2, 6, -1, 3, 1)  # noqa: E731
    message = lammps_error(setup, f"fix pad all wave/paddle 1.6 table {tmp_path / 'none.txt'}")
    assert "Fix wave/paddle table file" in message and "cannot be opened" in message, message
    message = lammps_error(setup, "fix pad all wave/paddle 1.6 table")
    assert "table needs a file name" in message, message


@pytest.mark.mpi
def test_table_on_two_ranks_moves_atoms_of_both(tmp_path):
    """Rank 0 reads the table and sends it: paddle atoms owned by either rank follow it."""
    from seawall.run.lammps import run_lammps

    table = write_table(tmp_path / "paddle.txt")
    ys = np.linspace(0.1, 2.9, 8)
    atoms = "\n".join(f"create_atoms 1 single {LAW['x0']} {y} 0.0 units box" for y in ys)
    script = tmp_path / "table_mpi.in"
    script.write_text(box_2d_script(-2, 6, 0, 3, 1, processors="1 2 1") + f"""mass 1 1.0
timestep 1e-3
{atoms}
fix pad all wave/paddle {LAW['x0']} table {table}
compute me all property/atom proc
run 700
write_dump all custom end.dump id c_me x vx modify sort id format float %.17g
""")
    run_lammps(input=script, cwd=tmp_path, ranks=2, timeout=120)
    rows = np.loadtxt(tmp_path / "end.dump", skiprows=9, ndmin=2)
    assert set(rows[:, 1]) == {0.0, 1.0}  # atoms on both ranks
    cs = spline()
    np.testing.assert_allclose(rows[:, 2], LAW["x0"] + cs(0.7), rtol=0, atol=1e-13)
    np.testing.assert_allclose(rows[:, 3], cs(0.7, 1), rtol=0, atol=1e-12)
