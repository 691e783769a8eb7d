"""Linear water waves and design formulas: dispersion, the piston-wavemaker transfer function,
and Goda's (2000) wave pressures on a vertical wall. SI units throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from seawall.model.physics import STANDARD_GRAVITY


def wavenumber(period: float, depth: float, g: float = STANDARD_GRAVITY) -> float:
    """k [1/m] from the linear dispersion relation omega^2 = g k tanh(k h), solved exactly."""
    if period <= 0 or depth <= 0:
        raise ValueError(f"period and depth must be > 0, got T = {period} s, h = {depth} m")
    omega = 2.0 * math.pi / period
    k_deep, k_shallow = omega * omega / g, omega / math.sqrt(g * depth)
    # tanh(kh) <= min(1, kh) gives k >= max(k_deep, k_shallow); tanh(x) >= min(0.76, 2x/3) puts
    # the root below 1.5 (k_deep + k_shallow)
    lo, hi = 0.5 * max(k_deep, k_shallow), 1.5 * (k_deep + k_shallow)
    return brentq(lambda k: g * k * math.tanh(k * depth) - omega * omega, lo, hi,
                  xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)


def wavelength(period: float, depth: float, g: float = STANDARD_GRAVITY) -> float:
    """L = 2 pi / k [m] at depth h for period T."""
    return 2.0 * math.pi / wavenumber(period, depth, g)


def group_velocity(period: float, depth: float, g: float = STANDARD_GRAVITY) -> float:
    """c_g = n c [m/s], n = (1 + 2kh / sinh 2kh) / 2, c = omega / k: the speed of a wave train's
    front (and of its energy)."""
    k = wavenumber(period, depth, g)
    kh2 = 2.0 * k * depth
    return 0.5 * (1.0 + kh2 / math.sinh(kh2)) * (2.0 * math.pi / period) / k


def viscous_decay_length(nu: float, period: float, depth: float,
                         g: float = STANDARD_GRAVITY) -> float:
    """Distance [m] over which a progressive wave's amplitude falls by 1/e in a fluid of
    kinematic viscosity nu [m^2/s]: Lamb (1932, sec. 348) a ~ exp(-2 nu k^2 t), carried at the
    group velocity, a ~ exp(-x / l) with l = c_g / (2 nu k^2) (bulk dissipation only; no
    bottom boundary layer)."""
    if nu <= 0:
        raise ValueError(f"nu = {nu} m^2/s must be > 0")
    k = wavenumber(period, depth, g)
    return group_velocity(period, depth, g) / (2.0 * nu * k * k)


def piston_height_to_stroke(k: float, depth: float) -> float:
    """Biesel transfer function of a piston wavemaker: H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh),
    S the full stroke (twice the piston amplitude)."""
    kh2 = 2.0 * k * depth
    if kh2 <= 20.0:
        return 2.0 * (math.cosh(kh2) - 1.0) / (math.sinh(kh2) + kh2)
    e = math.exp(-kh2)  # the same ratio over e^(2kh)/2: no overflow in deep water (-> 2)
    return 2.0 * (1.0 - 2.0 * e + e * e) / (1.0 - e * e + 2.0 * kh2 * e)


def piston_stroke(height: float, period: float, depth: float, g: float = STANDARD_GRAVITY) -> float:
    """Full stroke S [m] that makes regular waves of height H [m] and period T [s] at depth h."""
    return height / piston_height_to_stroke(wavenumber(period, depth, g), depth)


@dataclass(frozen=True)
class GodaPressure:
    """Goda (2000) design pressures on a vertical wall [Pa] and the heights they refer to [m]."""

    eta_star: float  # elevation above still water where the pressure vanishes [m]
    p1: float        # at the still-water level [Pa]
    p2: float        # at the sea bed [Pa]
    p3: float        # at the base of the upright section [Pa]
    alpha1: float
    alpha2: float
    alpha3: float
    wavelength: float  # at depth h for the design period [m]


def goda(*, wave_height: float, period: float, depth: float, d: float, depth_breaking: float,
         h_prime: float | None = None, beta_deg: float = 0.0, rho: float = 1025.0,
         g: float = STANDARD_GRAVITY, lambda1: float = 1.0, lambda2: float = 1.0) -> GodaPressure:
    """Goda's pressures on a vertical (composite) breakwater, Goda (2000) eqs. 4.3-4.8.

    wave_height H_D [m] design (maximum) height, period [s] its period, depth h [m] at the
    wall, d [m] depth above the armour / berm, depth_breaking h_b [m] at 5 H_1/3 seaward,
    h_prime h' [m] depth at the base of the upright section (default d), beta_deg the angle
    of incidence [deg].
    """
    h_prime = d if h_prime is None else h_prime
    length = wavelength(period, depth, g)
    cb = math.cos(math.radians(beta_deg))
    x = 4.0 * math.pi * depth / length
    alpha1 = 0.6 + 0.5 * (x / math.sinh(x)) ** 2
    alpha2 = min((depth_breaking - d) / (3.0 * depth_breaking) * (wave_height / d) ** 2,
                 2.0 * d / wave_height)
    cosh_kh = math.cosh(2.0 * math.pi * depth / length)
    alpha3 = 1.0 - h_prime / depth * (1.0 - 1.0 / cosh_kh)
    eta_star = 0.75 * (1.0 + cb) * lambda1 * wave_height
    p1 = 0.5 * (1.0 + cb) * (alpha1 * lambda1 + alpha2 * lambda2 * cb * cb) * rho * g * wave_height
    return GodaPressure(eta_star=eta_star, p1=p1, p2=p1 / cosh_kh, p3=alpha3 * p1,
                        alpha1=alpha1, alpha2=alpha2, alpha3=alpha3, wavelength=length)


def goda_profile(z, pressure: GodaPressure, depth: float):
    """Goda's pressure [Pa] at heights z [m] above the still-water level (negative below) on a
    vertical wall standing on the bed at depth h: p1 at z = 0, linear to 0 at eta*, linear to
    p2 at the bed z = -h; 0 outside."""
    z = np.asarray(z, dtype=float)
    above = np.where(z <= pressure.eta_star, pressure.p1 * (1.0 - z / pressure.eta_star), 0.0)
    below = pressure.p2 + (pressure.p1 - pressure.p2) * (z + depth) / depth
    return np.where(z >= 0.0, above, np.where(z >= -depth, below, 0.0))


def shallow_absorber_reflection(kh: float) -> float:
    """Reflection coefficient [-] of a piston with first-order shallow-water active absorption
    (u_c = -sqrt(g/h) (eta_m - eta_t), fix wave/paddle absorb; Schaffer & Klopman 2000) for a
    linear wave of k h: the paddle's own wave is Biesel's H/S times its stroke, so with
    beta = (H/S)(kh) / (omega sqrt(h/g)) the wave leaving the paddle is (1 - beta) / (1 + beta)
    times the one arriving (beta = 1, no reflection, in shallow water; evanescent modes and
    the measuring band's width left out)."""
    beta = piston_height_to_stroke(kh, 1.0) / math.sqrt(kh * math.tanh(kh))
    return abs(1.0 - beta) / (1.0 + beta)
