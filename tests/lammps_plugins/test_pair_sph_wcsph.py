"""pair sph/wcsph: reference forces and drho on a fixed configuration (Lucy = stock
sph/taitwater, the other kernels and the diffusion terms = an independent numpy
implementation, scripts/make_wcsph_reference.py), the diffusion term's conservation, 3D."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
from testkit.lammps import new_lammps

ROOT = Path(__file__).resolve().parents[2]
REF = json.loads((ROOT / "tests" / "data" / "sph_wcsph_reference.json").read_text())
sys.path.insert(0, str(ROOT / "scripts"))
from make_wcsph_reference import lammps_forces  # noqa: E402

CFG = REF["config"]


def relerr(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))) / np.max(np.abs(np.asarray(b))))


@pytest.mark.parametrize("case", sorted(REF["cases"]))
def test_forces_and_drho_match_the_reference(case):
    ref = REF["cases"][case]
    f, drho = lammps_forces(CFG, ref["pair_style"], new_lammps)
    assert relerr(f, ref["f"]) < 1e-12, (case, relerr(f, ref["f"]))
    assert relerr(drho, ref["drho"]) < 1e-12, (case, relerr(drho, ref["drho"]))


def test_lucy_without_diffusion_is_stock_sph_taitwater_now():
    # the stored reference came from stock sph/taitwater; this compares with it live
    f0, d0 = lammps_forces(CFG, "sph/taitwater", new_lammps)
    f1, d1 = lammps_forces(CFG, "sph/wcsph", new_lammps)
    assert relerr(f1, f0) < 1e-13 and relerr(d1, d0) < 1e-13


def test_cubic_kernel_is_sph_taitwater_cubic():
    f0, d0 = lammps_forces(CFG, "sph/taitwater/cubic", new_lammps)
    f1, d1 = lammps_forces(CFG, "sph/wcsph kernel cubic", new_lammps)
    assert relerr(f1, f0) < 1e-13 and relerr(d1, d0) < 1e-13


def test_the_cases_differ_from_each_other():
    # a reference that did not depend on kernel or diffusion would pass for the wrong reason
    cases = REF["cases"]
    names = sorted(cases)
    for a in names:
        for b in names:
            if a < b:
                assert relerr(cases[a]["drho"], cases[b]["drho"]) > 1e-3, (a, b)


@pytest.mark.parametrize("diffusion", ["molteni", "fourtakas"])
@pytest.mark.parametrize("kernel", ["lucy", "cubic", "wendland"])
def test_diffusion_conserves_volume_to_round_off(kernel, diffusion):
    # sum_i V_i drho_i^diff = 0: the pair term is antisymmetric, across periodic images too
    style = f"sph/wcsph kernel {kernel} diffusion {diffusion} delta 0.1"
    if diffusion == "fourtakas":
        style += " gravity 0.0 -9.81 0.0"
    _, d_on = lammps_forces(CFG, style, new_lammps)
    _, d_off = lammps_forces(CFG, f"sph/wcsph kernel {kernel}", new_lammps)
    dd = d_on - d_off
    vol = CFG["mass"] / np.asarray(CFG["rho"])
    assert np.max(np.abs(dd)) > 1.0  # kg/m^3/s: the term is there
    assert abs(np.sum(vol * dd)) < 1e-13 * np.sum(np.abs(vol * dd))
    # and the continuity part alone does not conserve volume (the check has teeth)
    assert abs(np.sum(vol * d_off)) > 1e-6 * np.sum(np.abs(vol * d_off))


def test_fourtakas_leaves_a_hydrostatic_column_alone_where_molteni_does_not():
    # water at rest with the Tait hydrostatic density: Molteni's term moves density along the
    # gradient where the kernel is truncated (top and bottom rows), Fourtakas' does not
    def drho_of(style):
        lmp = new_lammps()
        try:
            lmp.commands_string(f"""
                dimension 2
                units si
                atom_style sph
                atom_modify map array
                boundary p f p
                region box block 0 0.4 -0.1 0.5 -0.02 0.02 units box
                create_box 1 box
                lattice sq 0.02 origin 0.5 0.5 0.0
                region w block INF INF 0.0 0.3 INF INF units box
                create_atoms 1 region w
                mass 1 0.4
                variable rh atom 1000*(1.0+1000*9.81*(0.3-y)/(20*20*1000/7))^(1.0/7.0)
                set group all sph/rho v_rh
                pair_style {style}
                pair_coeff * * 1000.0 20.0 0.1 0.052
                fix s all sph
                run 0
            """)
            n = lmp.extract_global("nlocal")
            y = np.array(lmp.numpy.extract_atom("x"), copy=True)[:n, 1]
            return y, np.array(lmp.numpy.extract_atom("drho"), copy=True)[:n]
        finally:
            lmp.close()

    y, mol = drho_of("sph/wcsph diffusion molteni")
    _, fou = drho_of("sph/wcsph diffusion fourtakas gravity 0.0 -9.81 0.0")
    top, bottom = y > 0.28, y < 0.02
    assert np.mean(mol[top]) > 10.0 and np.mean(mol[bottom]) < -10.0  # kg/m^3/s: smoothed
    assert np.max(np.abs(fou[top])) < 0.05 * np.max(np.abs(mol[top]))
    assert np.max(np.abs(fou[bottom])) < 0.1 * np.max(np.abs(mol[bottom]))


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("kernel", ["lucy", "cubic", "wendland"])
def test_continuity_gives_the_divergence_of_a_linear_velocity_in_2d_and_3d(kernel, dim):
    # v = (a x, 0, 0) on a lattice: inside, drho = -rho0 a (-sum_j V_j x_ij^2 wfd) = -rho0 a to
    # the lattice's consistency error (~1 % at h = 1.3 dx): checks each kernel's gradient and
    # its 2D and 3D normalisation
    n, dx, a = 12, 0.01, 2.0
    lmp = new_lammps()
    try:
        zlo, zhi = (-0.5 * dx, 0.5 * dx) if dim == 2 else (-0.5 * dx, (n - 0.5) * dx)
        lmp.commands_string(f"""
            dimension {dim}
            units si
            atom_style sph
            atom_modify map array
            boundary f f {'p' if dim == 2 else 'f'}
            region box block {-0.5 * dx} {(n - 0.5) * dx} {-0.5 * dx} {(n - 0.5) * dx} {zlo} {zhi} units box
            create_box 1 box
            lattice {'sq' if dim == 2 else 'sc'} {dx}
            create_atoms 1 box
            mass 1 {1000.0 * dx ** dim}
            set group all sph/rho 1000.0
            variable vx atom {a}*x
            velocity all set v_vx 0.0 0.0
            pair_style sph/wcsph kernel {kernel}
            pair_coeff * * 1000.0 20.0 0.0 {2.6 * dx}
            fix s all sph
            timestep 0.0
            run 1
        """)
        nl = lmp.extract_global("nlocal")
        x = np.array(lmp.numpy.extract_atom("x"), copy=True)[:nl, :dim]
        drho = np.array(lmp.numpy.extract_atom("drho"), copy=True)[:nl]
    finally:
        lmp.close()
    inner = np.all((x > 3.5 * dx) & (x < (n - 4.5) * dx), axis=1)
    assert np.count_nonzero(inner) >= 9
    np.testing.assert_allclose(drho[inner], -1000.0 * a, rtol=0.03)
    # and the same for every inner atom (translation invariance of the lattice sums)
    assert np.ptp(drho[inner]) < 1e-9 * 1000.0 * a
