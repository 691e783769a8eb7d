"""SPH smoothing kernels W(r) and dW/dr, vectorised, in 2D and 3D.

Three kernels, all with compact support 2h (h the smoothing length of run.json):

* Lucy (1977), exactly as LAMMPS ``pair sph/taitwater`` (and ``sph/rhosum``, ``fix sph``)
  evaluates it.  LAMMPS' pair coefficient ``h`` is the *support radius* (the cutoff), called
  ``hc`` here; in our runs hc = 2h.  With s = r/hc < 1::

      W = norm (1 + 3 s) (1 - s)^3,     norm = 5/(pi hc^2) (2D), 105/(16 pi hc^3) (3D)
      dW/dr = -12 norm s (1 - s)^2 / hc

  which is LAMMPS' ``wfd`` times r: in pair_sph_taitwater.cpp
  ``wfd = -19.098593171027440292 (hc - r)^2 / hc^6`` (2D, = -60/pi) and
  ``wfd = -25.066903536973515383 (hc - r)^2 / hc^7`` (3D, = -315/(4 pi)) are dW/dr / r.

* The paper's cubic spline, eq. (2) (Monaghan & Lattanzio 1985).  The paper prints
  q = r/2h, but that would put the end of the spline (q = 2) at r = 4h and contradict its own
  interaction radius r_c = 2h; the standard M4 spline, used here, has q = r/h.  The paper's
  polynomial 2/3 - q^2 + q^3/2 is 2/3 of the usual 1 - 3/2 q^2 + 3/4 q^3, so the constant
  that normalises it is 3/2 of the familiar 10/(7 pi h^2) (2D) and 1/(pi h^3) (3D):
  A_n = 15/(7 pi h^2) in 2D and 3/(2 pi h^3) in 3D.  (Eq. (2) with A_n = 10/(7 pi h^2) taken
  literally integrates to 2/3.)  The kernel is the same function as the textbook M4 spline.

* Wendland C2 (Wendland 1995; the default kernel of DualSPHysics), as our pair sph/wcsph
  evaluates it: with q = r/h < 2, W = A (1 - q/2)^4 (2q + 1), A = 7/(4 pi h^2) (2D),
  21/(16 pi h^3) (3D); dW/dr = -5 A q (1 - q/2)^3 / h.

All functions accept array-like r [m] and return float arrays of W [1/m^dim] or
dW/dr [1/m^(dim+1)]; W and dW/dr are exactly 0 for r >= support.
"""

from __future__ import annotations

import math

import numpy as np

KERNEL_NAMES = ("lucy", "cubic", "wendland")

#: LAMMPS pair sph/taitwater derivative constants (wfd = dW/dr / r times hc^6 or hc^7).
LAMMPS_LUCY_WFD_2D = 19.098593171027440292
LAMMPS_LUCY_WFD_3D = 25.066903536973515383


def _check_dim(dim: int) -> int:
    if dim not in (2, 3):
        raise ValueError(f"dim must be 2 or 3, got {dim!r}")
    return dim


def _check_length(name: str, value: float) -> float:
    value = float(value)
    if not (value > 0.0 and math.isfinite(value)):
        raise ValueError(f"{name} must be a finite length > 0 m, got {value!r}")
    return value


def lucy_norm(support: float, dim: int = 2) -> float:
    """Normalisation of the Lucy kernel with support radius `support` (= LAMMPS' h) [1/m^dim]."""
    hc = _check_length("support", support)
    if _check_dim(dim) == 2:
        return 5.0 / (math.pi * hc * hc)
    return 105.0 / (16.0 * math.pi * hc ** 3)


def lucy(r, support: float, dim: int = 2):
    """Lucy kernel W(r) with support radius `support` (LAMMPS' pair coefficient h) [1/m^dim]."""
    norm = lucy_norm(support, dim)
    s = np.abs(np.asarray(r, dtype=float)) / support
    t = np.maximum(1.0 - s, 0.0)  # 0 outside the support
    w = t * t
    w *= t
    s *= 3.0
    s += 1.0
    w *= s
    w *= norm
    return w


def lucy_dr(r, support: float, dim: int = 2):
    """dW/dr of the Lucy kernel [1/m^(dim+1)]; equals LAMMPS' wfd * r."""
    norm = lucy_norm(support, dim)
    s = np.abs(np.asarray(r, dtype=float)) / support
    one_minus = np.where(s < 1.0, 1.0 - s, 0.0)
    return -12.0 * norm * s * one_minus ** 2 / support


def cubic_norm(h: float, dim: int = 2) -> float:
    """A_n of eq. (2) for the paper's polynomial form, q = r/h (see the module docstring)."""
    h = _check_length("h", h)
    if _check_dim(dim) == 2:
        return 15.0 / (7.0 * math.pi * h * h)
    return 3.0 / (2.0 * math.pi * h ** 3)


def cubic_spline(r, h: float, dim: int = 2):
    """Eq. (2) cubic spline W(r) with smoothing length h, q = r/h, support 2h [1/m^dim]."""
    norm = cubic_norm(h, dim)
    q = np.abs(np.asarray(r, dtype=float)) / h
    inner = 2.0 / 3.0 - q * q + 0.5 * q ** 3
    outer = np.where(q < 2.0, 2.0 - q, 0.0) ** 3 / 6.0
    return norm * np.where(q < 1.0, inner, outer)


def cubic_spline_dr(r, h: float, dim: int = 2):
    """dW/dr of eq. (2) [1/m^(dim+1)]."""
    norm = cubic_norm(h, dim)
    q = np.abs(np.asarray(r, dtype=float)) / h
    inner = -2.0 * q + 1.5 * q * q
    outer = -0.5 * np.where(q < 2.0, 2.0 - q, 0.0) ** 2
    return norm * np.where(q < 1.0, inner, outer) / h


def wendland_norm(h: float, dim: int = 2) -> float:
    """A of the Wendland C2 kernel with smoothing length h [1/m^dim]."""
    h = _check_length("h", h)
    if _check_dim(dim) == 2:
        return 7.0 / (4.0 * math.pi * h * h)
    return 21.0 / (16.0 * math.pi * h ** 3)


def wendland(r, h: float, dim: int = 2):
    """Wendland C2 W(r) with smoothing length h, q = r/h, support 2h [1/m^dim]."""
    norm = wendland_norm(h, dim)
    q = np.abs(np.asarray(r, dtype=float)) / h
    t = np.maximum(1.0 - 0.5 * q, 0.0)
    return norm * t ** 4 * (2.0 * q + 1.0)


def wendland_dr(r, h: float, dim: int = 2):
    """dW/dr of the Wendland C2 kernel [1/m^(dim+1)]."""
    norm = wendland_norm(h, dim)
    q = np.abs(np.asarray(r, dtype=float)) / h
    t = np.maximum(1.0 - 0.5 * q, 0.0)
    return -5.0 * norm * q * t ** 3 / h


def support_radius(h: float) -> float:
    """Support radius of the kernels for smoothing length h: 2h [m] (= LAMMPS cutoff)."""
    return 2.0 * _check_length("h", h)


def check_kernel_name(kernel: str) -> str:
    if kernel not in KERNEL_NAMES:
        raise ValueError(f"kernel must be one of {KERNEL_NAMES}, got {kernel!r}")
    return kernel


def kernel_w(kernel: str, r, h: float, dim: int = 2):
    """W(r) of the named kernel for smoothing length h (support 2h for all) [1/m^dim]."""
    name = check_kernel_name(kernel)
    if name == "lucy":
        return lucy(r, support_radius(h), dim)
    return (cubic_spline if name == "cubic" else wendland)(r, h, dim)


def kernel_dr(kernel: str, r, h: float, dim: int = 2):
    """dW/dr of the named kernel for smoothing length h (support 2h) [1/m^(dim+1)]."""
    name = check_kernel_name(kernel)
    if name == "lucy":
        return lucy_dr(r, support_radius(h), dim)
    return (cubic_spline_dr if name == "cubic" else wendland_dr)(r, h, dim)
