"""Weakly compressible SPH physics shared by scene set-up and reduction.

The Tait equation of state is the paper's eq. (4); LAMMPS' pair sph/taitwater evaluates the
same law inside the run (with gamma fixed at 7), this module is its single Python home.
All quantities are SI: Pa, kg/m^3, m/s, m, s.
"""

from __future__ import annotations

import numpy as np

STANDARD_GRAVITY = 9.81  # m/s^2


def tait_b(rho0: float, c0: float, gamma: float = 7.0) -> float:
    """Tait stiffness B = c0^2 rho0 / gamma [Pa], so that c0 is the sound speed at rho0."""
    return c0 * c0 * rho0 / gamma


def tait_pressure(rho, rho0: float, c0: float, gamma: float = 7.0):
    """Eq. (4): p = B [(rho/rho0)^gamma - 1] [Pa]."""
    return tait_b(rho0, c0, gamma) * (np.power(np.asarray(rho, dtype=float) / rho0, gamma) - 1.0)


def tait_density(p, rho0: float, c0: float, gamma: float = 7.0):
    """Inverse of eq. (4): the density that carries pressure p [kg/m^3]."""
    return rho0 * np.power(1.0 + np.asarray(p, dtype=float) / tait_b(rho0, c0, gamma), 1.0 / gamma)


def hydrostatic_density(depth, rho0: float, c0: float, g: float = STANDARD_GRAVITY,
                        gamma: float = 7.0):
    """Density at `depth` [m] below the still-water level that balances rho0 g depth.

    Starting from this field instead of uniform rho0 keeps the column from collapsing and
    ringing at the start of a run.
    """
    return tait_density(rho0 * g * np.maximum(np.asarray(depth, dtype=float), 0.0), rho0, c0, gamma)


def sound_speed(v_max: float, mach: float) -> float:
    """Numerical sound speed c0 = v_max / Mach [m/s]: density noise scales with Mach^2."""
    return v_max / mach


def cfl_time_step(h: float, c0: float, v_max: float, cfl: float) -> float:
    """CFL-limited step dt = CFL h / (c0 + v_max) [s], h the smoothing length (support 2h)."""
    return cfl * h / (c0 + v_max)


def artificial_viscosity_nu(alpha: float, c0: float, support: float, dim: int = 2) -> float:
    """Shear viscosity [m^2/s] Monaghan's artificial viscosity acts like in the continuum limit,
    nu = alpha c0 h_mu / (2 (dim + 2)) (Monaghan 2005, Rep. Prog. Phys. 68, 1703, sec. 4.2),
    h_mu the length in mu_ij = h_mu v_ij.r_ij / (r^2 + 0.01 h_mu^2): the kernel support for
    LAMMPS' pair sph/taitwater (and our cubic pair), which take the support as "h"."""
    return alpha * c0 * support / (2.0 * (dim + 2))
