"""fix wave/paddle absorb (and drift): the correction u_c = -sqrt(g/h) (eta_m - eta_t) from
the elevation extrapolated to the face from two soft-edged bands, its restart, errors and
two-rank sum (lammps_plugins/doc/fix_wave_paddle.rst)."""

from __future__ import annotations

import numpy as np
import pytest

from testkit.lammps import (box_2d, box_2d_script, lammps_error, new_lammps, positions_by_id,
                            sim_time)
from testkit.paddle import LAW, OFFSETS, TABLE_T, TABLE_X, Y, write_table


# ---- absorb: u_c = -sqrt(g/h) (eta_measured - eta_target) --------------------------------------
# A still column of fluid atoms (no integrator) inside the first band in front of the paddle
# face at any stroke, clear of its soft edge; eta_1 = (sum m / rho in the band - the rest sum)
# / width, and eta_measured its extrapolation to the face with the second band empty,
# ABS_K eta_1, so changing the fluid's density by `set` changes it by a known amount.

ABS = dict(h=1.0, g=9.81, width=0.5)
ABS_EDGE = 0.25 * ABS["width"]  # the bands' soft edges (fix_wave_paddle.rst)
ABS_C1, ABS_C2 = 0.5 * ABS["width"] + ABS_EDGE ** 2 / (24 * ABS["width"]), 1.5 * ABS["width"]
ABS_K = 1.0 + ABS_C1 / (ABS_C2 - ABS_C1)  # eta_m = ABS_K eta_1 - (ABS_K - 1) eta_2
FLUID_X = np.linspace(LAW["x0"] + 0.05, LAW["x0"] + 0.40, 9)  # s < w - edge/2 at any stroke
FLUID_Y = np.linspace(0.05, 0.85, 9)
FLUID_MASS, RHO0 = 2.0, 1000.0
ETA_T = 0.004 * np.sin(9.0 * TABLE_T) * (1.0 - np.exp(-4.0 * TABLE_T))


def write_table3(path) -> str:
    path.write_text("# t [s]  x - x0 [m]  eta target [m]\n" + "".join(
        f"{float(a)!r} {float(b)!r} {float(c)!r}\n" for a, b, c in zip(TABLE_T, 0.1 * TABLE_X, ETA_T)))
    return str(path)


def setup_absorbing_paddle(lmp, table: str, extra: str = "") -> None:
    box_2d(lmp, -2, 6, -1, 3, 2)
    lmp.commands_string(f"""
        mass 1 1.0
        mass 2 {FLUID_MASS}
        timestep 1e-3
    """)
    for off, y in zip(OFFSETS, Y):
        lmp.command(f"create_atoms 1 single {LAW['x0'] + off} {y} 0.0 units box")
    for x in FLUID_X:
        for y in FLUID_Y:
            lmp.command(f"create_atoms 2 single {x} {y} 0.0 units box")
    lmp.command("create_atoms 2 single 4.0 0.5 0.0 units box")  # beyond the band: not counted
    lmp.commands_string(f"""
        group paddle type 1
        group fluid type 2
        set group fluid sph/rho {RHO0}
        fix pad paddle wave/paddle {LAW['x0']} table {table} absorb fluid {ABS['h']} {ABS['g']} {ABS['width']} {extra}
    """)


@pytest.mark.parametrize("drift_time", [None, 0.2])
def test_absorb_corrects_the_velocity_by_the_measured_elevation(tmp_path, drift_time):
    from scipy.interpolate import CubicSpline

    cx = CubicSpline(TABLE_T, 0.1 * TABLE_X, bc_type="clamped")
    ce = CubicSpline(TABLE_T, ETA_T, bc_type="clamped")
    n_band = FLUID_X.size * FLUID_Y.size
    lmp = new_lammps()
    setup_absorbing_paddle(lmp, write_table3(tmp_path / "paddle3.txt"),
                           f"drift {drift_time}" if drift_time else "")
    # the drift keyword: the running mean of eta_m - eta_t over T out of u_c, - offset / T
    pull = 1.0 / drift_time if drift_time else 0.0
    drift, mean, dt, step = 0.0, 0.0, 1e-3, 0
    for rho, steps in ((RHO0, 300), (990.0, 300), (985.0, 300)):  # eta_m = 0, 3.3, 4.9 mm
        lmp.command(f"set group fluid sph/rho {rho}")
        eta_m = ABS_K * n_band * (FLUID_MASS / rho - FLUID_MASS / RHO0) / ABS["width"]
        for _ in range(steps // 50):
            lmp.command("run 50 pre no post no")
            for k in range(step + 1, step + 51):
                # the step's correction starts from the offset and the mean it finds
                before, mean_before, err = drift, mean, eta_m - ce(k * dt)
                drift += (-np.sqrt(ABS["g"] / ABS["h"]) * (err - mean) - pull * before) * dt
                mean += (err - mean) * dt * pull
            step += 50
            t = sim_time(lmp)
            u_c = (-np.sqrt(ABS["g"] / ABS["h"]) * (eta_m - ce(t) - mean_before)
                   - pull * before)
            x = positions_by_id(lmp)[:4, 0]
            v = np.array(lmp.numpy.extract_atom("v"), copy=True)
            ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
            v_pad = v[np.argsort(ids)][:4, 0]
            np.testing.assert_allclose(x, LAW["x0"] + cx(t) + drift + OFFSETS, rtol=0, atol=1e-13)
            np.testing.assert_allclose(v_pad, cx(t, 1) + u_c, rtol=0, atol=1e-13)
            assert lmp.extract_fix("pad", 0, 1, 2) == pytest.approx(eta_m, abs=1e-15)
            assert lmp.extract_fix("pad", 0, 1, 3) == pytest.approx(float(ce(t)), abs=1e-15)
            assert lmp.extract_fix("pad", 0, 1, 4) == pytest.approx(drift, abs=1e-14)
    assert abs(drift) > 1e-3 if not drift_time else abs(drift) > 1e-5  # it moved the paddle
    if drift_time:  # the steady part of the error is taken out: the offset stays below its
        # bound without the running mean, T sqrt(g/h) |eta_m - eta_t|
        assert abs(drift) < 0.5 * drift_time * np.sqrt(ABS["g"] / ABS["h"]) * abs(eta_m)
    lmp.close()


def test_drift_brings_the_paddle_back_from_a_steady_error(tmp_path):
    """A still paddle table with the fluid 1 % light (eta_m - eta_t = b = 3.3 mm, steady):
    without drift the paddle walks back at sqrt(g/h) b; with drift T the offset peaks near
    -sqrt(g/h) b T / e (at t ~ T) and decays back to the table, instead of settling at
    -sqrt(g/h) b T as a pull alone would hold it."""
    still = tmp_path / "still3.txt"
    still.write_text("0 0 0\n1 0 0\n")
    T, dt = 0.1, 1e-3
    n_band = FLUID_X.size * FLUID_Y.size
    b = ABS_K * n_band * (FLUID_MASS / 990.0 - FLUID_MASS / RHO0) / ABS["width"]
    scale = np.sqrt(ABS["g"] / ABS["h"]) * b * T
    offsets = {}
    for extra in ("", f"drift {T}"):
        lmp = new_lammps()
        setup_absorbing_paddle(lmp, str(still), extra)
        lmp.command("set group fluid sph/rho 990")
        trace = []
        for _ in range(16):  # 8 T
            lmp.command(f"run {int(0.5 * T / dt)} pre no post no")
            trace.append(lmp.extract_fix("pad", 0, 1, 4))
        offsets[extra] = np.array(trace)
        lmp.close()
    walked = offsets[""]
    assert walked[-1] == pytest.approx(-np.sqrt(ABS["g"] / ABS["h"]) * b * 8 * T, rel=0.02)
    pulled = offsets[f"drift {T}"]
    assert -0.45 * scale < pulled.min() < -0.3 * scale  # t e^{-t/T}: -0.37 at t = T
    assert abs(pulled[-1]) < 0.03 * scale  # 8 T later: back on the table (8 e^-8 = 0.3 %)


def _soft_step(s, a):
    return np.clip((a + 0.5 * ABS_EDGE - s) / ABS_EDGE, 0.0, 1.0)


@pytest.mark.parametrize("s", [0.02, 0.30, 0.44, 0.50, 0.55, 0.70, 0.95, 1.00, 1.05, 1.10])
def test_absorb_weighs_an_atom_by_the_two_soft_edged_bands(tmp_path, s):
    """One fluid atom at a distance s [m] from the still paddle's face: its change of volume
    counts in the first band by phi_1(s) (1, a linear ramp down over w +- edge/2, 0) and in the
    second by phi_2(s) = phi_1 of 2w minus phi_1(s); eta_m = ABS_K eta_1 - (ABS_K - 1) eta_2."""
    still = tmp_path / "still.txt"
    still.write_text("0 0 0\n1 0 0\n")
    lmp = new_lammps()
    box_2d(lmp, -2, 6, -1, 3, 2)
    lmp.commands_string(f"""
        mass 1 1.0
        mass 2 {FLUID_MASS}
        timestep 1e-3
        create_atoms 1 single {LAW['x0']} 0.5 0.0 units box
        create_atoms 2 single {LAW['x0'] + s} 0.5 0.0 units box
        group paddle type 1
        group fluid type 2
        set group fluid sph/rho {RHO0}
        fix pad paddle wave/paddle {LAW['x0']} table {still} absorb fluid {ABS['h']} {ABS['g']} {ABS['width']}
        set group fluid sph/rho 990
        run 0
    """)
    dv = FLUID_MASS / 990 - FLUID_MASS / RHO0
    phi1 = _soft_step(s, ABS["width"])
    phi2 = _soft_step(s, 2 * ABS["width"]) - phi1
    eta_m = (ABS_K * phi1 - (ABS_K - 1.0) * phi2) * dv / ABS["width"]
    assert lmp.extract_fix("pad", 0, 1, 2) == pytest.approx(eta_m, rel=1e-12, abs=1e-18)
    lmp.close()


@pytest.mark.parametrize("extra", ["", "drift 0.2"])
def test_absorb_restart_continues_the_correction(tmp_path, extra):
    """The integral of u_c, the rest volumes and (with drift) the error's running mean go
    into the restart: the resumed run follows the uninterrupted one to round-off."""
    table = write_table3(tmp_path / "paddle3.txt")
    restart = tmp_path / "absorb.restart"
    full = new_lammps()
    setup_absorbing_paddle(full, table, extra)
    full.command("set group fluid sph/rho 995")
    full.command("run 400")
    full.command(f"write_restart {restart}")
    reference = []
    for _ in range(5):
        full.command("run 40 pre no post no")
        reference.append((positions_by_id(full)[:4, 0].copy(), full.extract_fix("pad", 0, 1, 4)))
    full.close()

    resumed = new_lammps()
    resumed.command(f"read_restart {restart}")
    resumed.command(f"fix pad paddle wave/paddle {LAW['x0']} table {table} absorb fluid "
                    f"{ABS['h']} {ABS['g']} {ABS['width']} {extra}")
    for x_ref, drift_ref in reference:
        resumed.command("run 40 pre no post no")
        np.testing.assert_allclose(positions_by_id(resumed)[:4, 0], x_ref, rtol=0, atol=1e-13)
        assert resumed.extract_fix("pad", 0, 1, 4) == pytest.approx(drift_ref, abs=1e-15)
    assert abs(reference[-1][1]) > 1e-4
    resumed.close()


def test_absorb_errors_name_the_problem(tmp_path):
    two = write_table(tmp_path / "paddle2.txt")
    three = write_table3(tmp_path / "paddle3.txt")

    def setup(lmp):
        box_2d(lmp, -2, 6, -1, 3, 2)
        lmp.commands_string("create_atoms 1 single 1.6 0.5 0.0 units box\ngroup paddle type 1\n"
                            "group fluid type 2")

    cases = [
        (f"fix pad paddle wave/paddle 1.6 table {two} absorb fluid 1 9.81 0.5",
         "absorb needs the table form with a third column"),
        ("fix pad paddle wave/paddle 1.6 0.5 -0.1 10 absorb fluid 1 9.81 0.5",
         "absorb needs the table form with a third column"),
        (f"fix pad paddle wave/paddle 1.6 table {three} absorb fluid 1 9.81",
         "absorb needs 4 values"),
        (f"fix pad paddle wave/paddle 1.6 table {three} absorb fluid 1 9.81 0.5 drift 0",
         "drift: time constant = 0 must be > 0"),
        (f"fix pad paddle wave/paddle 1.6 table {three} drift 5",
         "drift corrects the absorption's drift: it needs absorb"),
        (f"fix pad paddle wave/paddle 1.6 table {three} absorb water 1 9.81 0.5",
         "fluid group water does not exist"),
        (f"fix pad paddle wave/paddle 1.6 table {three} absorb fluid 0 9.81 0.5",
         "depth h = 0 must be > 0"),
        (f"fix pad paddle wave/paddle 1.6 table {three} absorb fluid 1 9.81 -1",
         "width = -1 must be > 0"),
    ]
    for command, expected in cases:
        message = lammps_error(setup, command)
        assert expected in message, (command, message)


@pytest.mark.mpi
def test_absorb_sums_the_band_over_two_ranks(tmp_path):
    from seawall.run.lammps import run_lammps

    table = write_table3(tmp_path / "paddle3.txt")
    ys = np.linspace(0.1, 2.9, 8)
    paddle = "\n".join(f"create_atoms 1 single {LAW['x0']} {y} 0.0 units box" for y in ys)
    fluid = "\n".join(f"create_atoms 2 single {x} {y} 0.0 units box"
                      for x in FLUID_X for y in ys)
    script = tmp_path / "absorb_mpi.in"
    script.write_text(box_2d_script(-2, 6, 0, 3, 2, processors="1 * 1") + f"""mass 1 1.0
mass 2 {FLUID_MASS}
timestep 1e-3
{paddle}
{fluid}
group paddle type 1
group fluid type 2
set group fluid sph/rho {RHO0}
fix pad paddle wave/paddle {LAW['x0']} table {table} absorb fluid {ABS['h']} {ABS['g']} {ABS['width']}
compute me all property/atom proc
run 100
set group fluid sph/rho 990
run 200
print "$(f_pad[3]:%.17g) $(f_pad[5]:%.17g)" file out.txt screen no
write_dump all custom end.dump id type c_me x modify sort id format float %.17g
""")
    out = {}
    for ranks in (1, 2):
        cwd = tmp_path / f"np{ranks}"
        run_lammps(input=script, cwd=cwd, ranks=ranks, timeout=120)
        out[ranks] = (np.loadtxt(cwd / "out.txt"), np.loadtxt(cwd / "end.dump", skiprows=9))
    eta_2, dump_2 = out[2]
    assert set(dump_2[dump_2[:, 1] == 2, 2]) == {0.0, 1.0}  # fluid in the band on both ranks
    n_band = FLUID_X.size * ys.size
    assert eta_2[0] == pytest.approx(
        ABS_K * n_band * (FLUID_MASS / 990 - FLUID_MASS / RHO0) / ABS["width"], rel=1e-12)
    np.testing.assert_allclose(eta_2, out[1][0], rtol=1e-13, atol=1e-15)  # sums in another order
    np.testing.assert_allclose(dump_2[:, 3], out[1][1][:, 3], rtol=0, atol=1e-13)
