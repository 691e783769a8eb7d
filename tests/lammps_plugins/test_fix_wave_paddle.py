"""fix wave/paddle: eq. (6) position, exact derivative, variable dt, restart continuity."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model.paddle import paddle_position, paddle_velocity
from testkit.lammps import box_2d, new_lammps, positions_by_id, sim_time

LAW = dict(x0=1.6, amplitude=0.5, lam=-0.1, omega=10.0)  # the paper's paddle
OFFSETS = np.array([0.0, 0.0, -0.05, -0.10])  # paddle particles behind the face keep their offset
Y = np.array([0.0, 0.5, 1.0, 1.5])


def setup_paddle(lmp, dt: float, fix_args: str = "") -> None:
    box_2d(lmp, -2, 6, -1, 3, 1)
    lmp.commands_string(f"""
        mass 1 1.0
        timestep {dt}
    """)
    for off, y in zip(OFFSETS, Y):
        lmp.command(f"create_atoms 1 single {LAW['x0'] + off} {y} 0.0 units box")
    lmp.command(f"fix pad all wave/paddle {LAW['x0']} {LAW['amplitude']} {LAW['lam']} "
                f"{LAW['omega']} {fix_args}")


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


def test_restart_continues_the_law_without_jump(tmp_path):
    restart = tmp_path / "paddle.restart"
    full = new_lammps()
    setup_paddle(full, dt=1e-3)
    full.command("run 300")
    full.command(f"write_restart {restart}")
    reference = []
    for _ in range(10):
        full.command("run 30 pre no post no")
        reference.append((sim_time(full), positions_by_id(full)[:, 0].copy()))
    full.close()

    resumed = new_lammps()
    resumed.command(f"read_restart {restart}")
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
