"""fix sph/integrate: order in time on a smooth acoustic wave, energy of a standing wave,
a moving paddle with LJ and Adami walls, multiple run commands, the adaptive CFL step."""

from __future__ import annotations

import numpy as np
import pytest
from testkit.lammps import new_lammps
from testkit.scheme import FLUME, TANK, read_dump, run_file, state, tait_energy

RHO0, C0 = 1000.0, 20.0
DX, NX = 0.05, 16
LBOX = DX * NX
HS = 1.3 * DX  # smoothing length h; support 2h


def acoustic_wave(integrator: str, dt: float, nsteps: int, eps: float, alpha: float = 0.0,
                  chunks: int = 1, diffusion: str = "none"):
    """A periodic 2D box of water with rho = rho0 (1 + eps sin(2 pi x / L)) at rest, no gravity:
    a standing sound wave. Returns the id-sorted state after nsteps (in `chunks` run
    commands) and the energy KE + sum m e(rho) after every chunk."""
    lmp = new_lammps()
    try:
        lmp.commands_string(f"""
            dimension 2
            units si
            atom_style sph
            atom_modify map array
            boundary p p p
            region box block 0 {LBOX} 0 {LBOX} -0.025 0.025 units box
            create_box 1 box
            lattice sq {DX} origin 0.5 0.5 0.0
            create_atoms 1 box
            mass 1 {RHO0 * DX * DX}
            variable rw atom {RHO0}*(1.0+{eps}*sin(2.0*PI*x/{LBOX}))
            set group all sph/rho v_rw
            pair_style sph/wcsph diffusion {diffusion}
            pair_coeff * * {RHO0} {C0} {alpha} {2 * HS}
            neighbor {0.2 * HS} bin
            timestep {dt}
        """)
        fix = "sph" if integrator == "sph" else f"sph/integrate scheme {integrator}"
        lmp.command(f"fix integrate all {fix}")
        energies = []
        for _ in range(chunks):
            lmp.command(f"run {nsteps // chunks}")
            s = state(lmp)
            m = s["mass"][1]
            ke = 0.5 * m * np.sum(s["v"] ** 2)
            energies.append(ke + m * np.sum(tait_energy(s["rho"], RHO0, C0)))
        return state(lmp), np.array(energies)
    finally:
        lmp.close()


def errors(integrator: str, ns=(32, 64, 128), nref: int = 1024, T: float = 0.02) -> np.ndarray:
    eps = 1e-3
    ref, _ = acoustic_wave(integrator if integrator != "sph" else "pc", T / nref, nref, eps)
    out = []
    for n in ns:
        s, _ = acoustic_wave(integrator, T / n, n, eps)
        out.append(np.max(np.abs(s["rho"] - ref["rho"])) / (RHO0 * eps))
    return np.array(out)


@pytest.mark.parametrize("scheme", ["pc", "symplectic"])
def test_second_order_in_time_on_a_sound_wave(scheme):
    # half a period of a standing sound wave (c0 dt/h = 0.19, 0.10, 0.05): halving dt divides
    # the density error by 4 (measured: pc 4.0, 4.0; symplectic 4.0, 4.0)
    e = errors(scheme)
    order = np.log2(e[:-1] / e[1:])
    assert np.all(order > 1.9), (scheme, e, order)
    assert e[0] < 0.05  # of the wave amplitude


def test_fix_sph_is_first_order_and_verlet_converges_unevenly():
    # measured density errors / wave amplitude at 32, 64, 128, 256 steps:
    #   pc          2.1e-3 4.5e-4 1.0e-4 2.4e-5   (order 2.1-2.2)
    #   symplectic  4.7e-3 9.0e-4 1.9e-4 4.0e-5   (order 2.2-2.4)
    #   verlet      6.0e-4 2.0e-3 6.3e-4 1.1e-4   (each Euler step restarts the leapfrog)
    #   fix sph     7.6e-2 3.7e-2 1.8e-2 9.0e-3   (order 1.0: the density it hands the pair
    #                                              lags the positions by half a step)
    ns = (32, 64, 128, 256)
    pc = errors("pc", ns)
    sph = errors("sph", ns)
    order = np.log2(sph[:-1] / sph[1:])
    assert np.all((order > 0.9) & (order < 1.2)), (sph, order)
    assert np.all(sph > 30 * pc)
    verlet = errors("verlet", ns)
    assert verlet[-1] < verlet[0] / 4 and np.all(verlet < sph)


def energy_drift_per_period(scheme: str, cdt: float) -> float:
    """Relative change of KE + sum m e(rho) per period of the standing wave (10 periods, no
    viscosity, no diffusion), from a straight-line fit over the 10 periods."""
    dt = cdt * HS / C0
    nsteps = int(round(10 * LBOX / C0 / dt / 20)) * 20  # chunks end on a full step (symplectic)
    _, e = acoustic_wave(scheme, dt, nsteps, eps=1e-3, chunks=10)
    _, e0 = acoustic_wave(scheme, dt, 2, eps=1e-3, chunks=1)
    rel = (e - e0[0]) / e0[0]
    periods = np.arange(1, 11) * nsteps * dt / 10 / (LBOX / C0)
    return float(np.polyfit(periods, rel, 1)[0])


def test_standing_wave_energy_is_conserved_to_third_order_in_dt():
    # without viscosity or diffusion KE + sum m e(rho) is conserved by the equations. pc gains
    # (measured) 3.6e-4 of the wave energy per period at c0 dt/h = 0.1, 2.9e-3 at 0.2: third
    # order in dt per period, like any second-order one-step scheme on an oscillator; the
    # symplectic position Verlet, whose (rho, v) update is the explicit midpoint rule, gains
    # 4x more at the same number of force evaluations (1.1e-2 at 0.2)
    pc1 = energy_drift_per_period("pc", 0.1)
    pc2 = energy_drift_per_period("pc", 0.2)
    sy2 = energy_drift_per_period("symplectic", 0.2)
    assert 0 < pc1 < 5e-4, pc1
    assert 6.0 < pc2 / pc1 < 10.0, (pc1, pc2)
    assert 3.0 < sy2 / pc2 < 5.0, (pc2, sy2)


def test_fix_sph_does_not_conserve_the_standing_wave_energy():
    dt = 0.3 * HS / C0
    nsteps = int(round(10 * LBOX / C0 / dt / 2)) * 2
    try:
        _, e = acoustic_wave("sph", dt, nsteps, eps=1e-3, chunks=10)
    except Exception:
        return  # blew up: lost atoms or NaN
    _, e0 = acoustic_wave("pc", dt, 2, eps=1e-3, chunks=1)
    assert np.max(np.abs(e - e0[0])) / e0[0] > 0.1


def test_multiple_run_commands_take_the_same_steps_as_one():
    # setup re-evaluates the last force on the predicted density (pc): run 2N = run N; run N
    dt = 0.2 * HS / C0
    s1, _ = acoustic_wave("pc", dt, 40, eps=1e-2, alpha=0.05, chunks=1, diffusion="molteni")
    s2, _ = acoustic_wave("pc", dt, 40, eps=1e-2, alpha=0.05, chunks=4, diffusion="molteni")
    np.testing.assert_allclose(s2["rho"], s1["rho"], rtol=1e-13)
    np.testing.assert_allclose(s2["v"], s1["v"], rtol=0, atol=1e-13 * np.max(np.abs(s1["v"])))


@pytest.mark.parametrize("scheme", ["pc", "symplectic", "verlet"])
def test_paddle_with_lj_and_adami_walls_runs_and_moves_the_water(tmp_path, scheme):
    # fix wave/paddle sets x, v and vest of the paddle atoms (not in the fix group); the
    # paddle's Adami layers are accelerated with it; the guard watches; c0 dt/h = 0.25
    lmp = run_file(FLUME, {"scheme": scheme, "nsteps": 250, "out": tmp_path / "end.dump"})
    try:
        s = state(lmp)
        xp = lmp.numpy.extract_fix("pad", 0, 1, 0)
    finally:
        lmp.close()
    fluid = s["type"] == 1
    assert xp > 0.2 + 0.01  # the paddle moved forward
    # the water in front of the paddle moves with it, the rest stays nearly at rest
    near = fluid & (s["x"][:, 0] < 0.2 + 0.2)
    assert np.mean(s["v"][near, 0]) > 0.05
    assert np.max(np.abs(s["v"][fluid])) < 2.0
    assert np.all(np.abs(s["rho"][fluid] / 1000.0 - 1.0) < 0.05)
    d = read_dump(tmp_path / "end.dump")
    assert len(d) == len(s["id"])


def test_cfl_sets_the_step_from_sound_speed_and_forces(tmp_path):
    # a tank at rest: dt = C h / (c0 + h max|v.r|/(r^2+eta^2)) ~ C h / c0 (forces ~ g give
    # sqrt(h/g) >> h/c0); the fix's scalar is the dt of the current step
    lmp = run_file(TANK, {"integrator": "pc", "tend": 0.0, "dx": 0.05, "L": 1.0, "H": 0.5,
                          "diffusion": "fourtakas"}, cwd=tmp_path)
    try:
        lmp.command("unfix integrate")
        lmp.command("fix integrate fluid sph/integrate cfl 0.3")
        lmp.command("run 200")
        dt = lmp.numpy.extract_fix("integrate", 0, 0)
        t = lmp.get_thermo("time")
    finally:
        lmp.close()
    h, c0 = 1.3 * 0.05, 30.0
    assert 0.25 * h / c0 < dt <= 0.3 * h / c0 * (1 + 1e-12)
    assert t == pytest.approx(200 * dt, rel=0.2)
