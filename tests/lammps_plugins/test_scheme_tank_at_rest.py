"""The tank at rest (inputs/bench/scheme_tank.in, 1 m x 0.5 m, dx 0.05, c0 25 m/s): with
fix sph/integrate + Fourtakas density diffusion it stays at rest at a time step fix sph cannot
take, with LJ walls and with Adami wall layers (with and without diffusion on the fluid-wall
pairs)."""

from __future__ import annotations

import numpy as np
import pytest
from testkit.scheme import TANK, run_file

SMALL = {"L": 1.0, "H": 0.5, "c0": 25.0, "dx": 0.05, "out_dt": 0.01}


def tank(tmp_path, **variables) -> dict:
    """Run the tank; ke.dat columns: step, t, KE [J/m], gravity PE [J/m], rms(rho/rho0 - 1).
    `stopped` holds the error message if the run guard (or LAMMPS) stopped it."""
    stopped = ""
    tmp_path.mkdir(parents=True, exist_ok=True)
    try:
        run_file(TANK, {**SMALL, **variables}, cwd=tmp_path).close()
    except Exception as exc:  # the guard stops a blow-up with error->all
        stopped = str(exc)
    d = np.loadtxt(tmp_path / "ke.dat", ndmin=2)
    return {"t": d[:, 1], "ke": d[:, 2], "pe": d[:, 3], "stopped": stopped}


def window(r: dict, key: str, t0: float, t1: float) -> np.ndarray:
    sel = (r["t"] >= t0) & (r["t"] <= t1)
    return r[key][sel]


def sinking_mm_per_s(r: dict, t0: float, t1: float) -> float:
    """Rate at which the water's centre of mass goes down, from a line fit of the gravity PE
    (mass per unit depth: rho0 L H)."""
    sel = (r["t"] >= t0) & (r["t"] <= t1)
    slope = np.polyfit(r["t"][sel], r["pe"][sel], 1)[0]
    return -1000.0 * slope / (1000.0 * SMALL["L"] * SMALL["H"] * 9.81)


def test_the_new_scheme_stays_at_rest_where_fix_sph_blows_up(tmp_path):
    # alpha 0.02, c0 dt/h = 0.3: LAMMPS' fix sph is stable only below ~0.03 at this alpha
    common = {"alpha": 0.02, "cdt": 0.3, "tend": 2.0}
    ours = tank(tmp_path / "pc", integrator="pc", diffusion="fourtakas", **common)
    assert not ours["stopped"], ours["stopped"]
    early = window(ours, "ke", 0.0, 0.5).max()
    late = window(ours, "ke", 1.5, 2.0).mean()
    assert late < 0.05 * early, (early, late)  # measured: 3.1 -> 0.03 J/m
    assert late < 0.1  # J/m: speeds ~ 1 cm/s
    stock = tank(tmp_path / "sph", integrator="sph", diffusion="none", **common)
    # measured: the guard stops it at t = 0.19 s with rho > 1.2 rho0 (KE 330 J/m)
    grew = stock["ke"].max() > 10 * early
    assert stock["stopped"] or grew, (stock["stopped"], stock["ke"].max())


@pytest.mark.parametrize(("walls", "wall_ddt"), [("lj", "yes"), ("adami", "yes"),
                                                 ("adami", "no")])
def test_tank_at_rest_does_not_drift_with_diffusion(tmp_path, walls, wall_ddt):
    # after the start-up settling (the square lattice relaxes by ~0.4 dx in the first second),
    # the water column neither sinks nor rises: measured over t = 3-8 s +0.05 mm/s (lj),
    # +0.03 mm/s (adami, diffusion on the fluid-wall pairs) and -0.05 mm/s (adami, ddt no);
    # KE over 7-8 s 2e-4, 3e-5 and 3e-5 J/m
    r = tank(tmp_path, integrator="pc", diffusion="fourtakas", alpha=0.02, cdt=0.25, tend=8.0,
             walls=walls, wall_ddt=wall_ddt)
    assert not r["stopped"], r["stopped"]
    assert abs(sinking_mm_per_s(r, 3.0, 8.0)) < 0.2
    assert window(r, "ke", 7.0, 8.0).mean() < 0.01  # J/m
