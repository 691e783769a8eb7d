"""pair sph/taitwater/cubic: the paper's cubic spline (eq. 2) with sph/taitwater's physics."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model import kernels
from testkit.lammps import box_2d, forces_by_id, new_lammps

STYLES = {"lucy": "sph/taitwater", "cubic": "sph/taitwater/cubic"}


def lattice_divergence(style: str, dim: int, spacing: float = 0.01, support: float = 0.026,
                       eps: float = 0.5) -> float:
    """drho/dt of an interior particle on a lattice moving with v = eps * (x, 0, 0) at rho0.

    Continuity (3a) gives -rho0 div v = -rho0 eps exactly when the kernel gradient is
    normalised (sum_j V_j (x_j - x_i) dW/dx = -1, i.e. W integrates to 1)."""
    lmp = new_lammps()
    n = 8
    lo, hi = -n * spacing - 1e-9, n * spacing + 1e-9
    if dim == 2:
        box_2d(lmp, lo, hi, lo, hi, 1)
    else:
        lmp.commands_string(f"""
            units si
            atom_style sph
            atom_modify map array
            boundary f f f
            region box block {lo} {hi} {lo} {hi} {lo} {hi}
            create_box 1 box
        """)
    lmp.commands_string(f"""
        lattice {'sq' if dim == 2 else 'sc'} {spacing}
        create_atoms 1 box
        mass 1 {1000.0 * spacing ** dim}
        set type 1 sph/rho 1000.0
        variable vx atom {eps}*x
        velocity all set v_vx 0 0 units box
        pair_style {STYLES[style]}
        pair_coeff * * 1000.0 20.0 0.0 {support}
        fix sph all sph
        run 0
    """)
    x = np.array(lmp.numpy.extract_atom("x"), copy=True)
    drho = np.array(lmp.numpy.extract_atom("drho"), copy=True)
    lmp.close()
    centre = np.argmin(np.sum(x[:, :dim] ** 2, axis=1))
    return float(drho[centre])


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("style", ["lucy", "cubic"])
def test_kernel_gradient_is_normalised(style, dim):
    """Both kernels recover -rho0 div v on a lattice interior (support 2.6 spacings).

    The lattice sum differs from the integral by up to 1.2 % at this support (measured: Lucy
    0.6 % in 2D, 1.2 % in 3D; cubic 1.1 % and 0.7 %); a mis-normalised kernel, e.g. the
    10/(7 pi h^2) factor with the paper's printed 2/3 - q^2 + q^3/2 form, is off by 33 %."""
    drho = lattice_divergence(style, dim)
    assert drho == pytest.approx(-1000.0 * 0.5, rel=0.02)


def test_pair_force_matches_the_python_kernel():
    lmp = new_lammps()
    box_2d(lmp, -1, 1, -1, 1, 1)
    lmp.commands_string("""
        mass 1 0.5
        create_atoms 1 single 0 0 0 units box
        create_atoms 1 single 0.03 0.01 0 units box
        set atom 1 sph/rho 1010
        set atom 2 sph/rho 1005
        pair_style sph/taitwater/cubic
        pair_coeff * * 1000 20 0.0 0.1
        run 0
    """)
    f = forces_by_id(lmp)
    lmp.close()
    r = np.hypot(0.03, 0.01)
    b = 20.0**2 * 1000 / 7

    def p(rho):
        return b * ((rho / 1000) ** 7 - 1)

    dw = kernels.cubic_spline_dr(np.array([r]), 0.05, dim=2)[0]  # h = support / 2
    expected = -0.25 * (p(1010) / 1010**2 + p(1005) / 1005**2) * dw * np.array([-0.03, -0.01]) / r
    np.testing.assert_allclose(f[0, :2], expected, rtol=1e-12)
    np.testing.assert_allclose(f[1, :2], -expected, rtol=1e-12)


@pytest.mark.parametrize("args, expected", [
    ("1000 20 0.1", "got 5 values"),
    ("-1000 20 0.1 0.1", "rho0 = -1000"),
    ("1000 0 0.1 0.1", "c0 = 0"),
    ("1000 20 -0.1 0.1", "alpha = -0.1"),
    ("1000 20 0.1 0", "support = 0"),
])
def test_bad_coefficients_name_the_value(args, expected):
    lmp = new_lammps()
    box_2d(lmp, -1, 1, -1, 1, 1)
    lmp.command("pair_style sph/taitwater/cubic")
    with pytest.raises(Exception, match=expected.replace("(", r"\(")):
        lmp.command(f"pair_coeff * * {args}")
    lmp.close()
