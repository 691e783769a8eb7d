#!/usr/bin/env python3
"""Von Neumann stability of WCSPH time integrators on a 1D lattice at rest.

Linearises the SPH continuity and momentum equations of pair sph/taitwater (Tait EOS about
rho0, p = 0; Monaghan viscosity, which acts on approaching pairs only: taken linear on a
fraction --switch of the pairs, 0.5 by default, 1 the upper bound; optional Molteni density
diffusion) on an infinite 1D lattice of spacing dx, kernel support 2h, h = hfac dx. Each
Fourier mode k gives a 2x2 system

    d rho/dt = i dx S(k) v - kappa(k) rho,   d v/dt = i dx c0^2 S(k) rho - nu(k) v

(rho scaled by rho0). Every integrator below is applied to it with its own staggering of
density and velocity at the force call, the amplification matrix of one step built, and its
spectral radius maximised over k. The stable c0 dt / h is the largest value up to which
every value is stable (a scan in steps of 0.01, then bisection to 1e-3).

    python scripts/stability_1d.py                 # table for alpha 0.1 0.05 0.02 0.01
    python scripts/stability_1d.py --alpha 0.05 --delta 0.1 --kernel cubic
    python scripts/stability_1d.py --switch 1      # viscosity on every pair

Schemes (dt is LAMMPS' time step; 'calls' is force evaluations per step):
  fixsph      LAMMPS fix sph: rho + dt/2 drho before the force, x a whole step (1 call)
  pc          density predicted to the full step before the force, trapezoid after
              (fix sph/integrate scheme pc; 1 call)
  verlet      DualSPHysics Verlet, leapfrog with an Euler step every N = 40 (1 call)
  symplectic  DualSPHysics symplectic position Verlet, 2 calls per step; reported per step
              of length dt and per force call (fix sph/integrate scheme symplectic runs it
              as two LAMMPS steps of dt/2)
"""

from __future__ import annotations

import argparse

import numpy as np


def kernel_grad_over_r(kind: str, r: np.ndarray, support: float) -> np.ndarray:
    """dW/dr / r in 1D shape only (the normalisation cancels in c0 dt/h after scaling S to
    match the continuum sound speed, see symbols())."""
    out = np.zeros_like(r)
    inside = r < support
    if kind == "lucy":
        out[inside] = -((support - r[inside]) ** 2)
    elif kind == "cubic":
        h = 0.5 * support
        q = r / h
        a = inside & (q < 1.0)
        b = inside & (q >= 1.0)
        out[a] = -3.0 + 2.25 * q[a]
        out[b] = -0.75 * (2.0 - q[b]) ** 2 / q[b]
    elif kind == "wendland":
        w = 1.0 - r / support
        out[inside] = -(w[inside] ** 3)
    else:
        raise ValueError(kind)
    return out


def symbols(kind: str, hfac: float, alpha: float, delta: float, nk: int = 400):
    """k grid and the symbols S, nu, kappa for dx = 1, c0 = 1, h = hfac.

    The kernel normalisation is fixed by consistency: dx sum_l l^2 dx^2 wfd = -1 (the SPH
    gradient of a linear field is exact), which makes omega -> c0 k at small k."""
    h = hfac
    support = 2.0 * h
    ls = np.arange(1, int(np.ceil(support)) + 1, dtype=float)
    w = kernel_grad_over_r(kind, ls, support)
    w = w / (-2.0 * np.sum(ls * ls * w))  # both signs of l
    k = np.linspace(1e-3, np.pi, nk)
    th = np.outer(k, ls)
    # S(k) = sum_{l != 0} l wfd sin(k l) = 2 sum_{l > 0} l wfd sin(k l)
    S = 2.0 * np.sum(ls * w * np.sin(th), axis=1)
    # viscosity, Monaghan (1992) with stock's length = support and c_i + c_j = 2 c0:
    # nu(k) = -alpha c0 support 2 sum_l (1 - cos k l) l^2 wfd / (l^2 + 0.01 support^2)
    nu = -alpha * support * 2.0 * np.sum((1 - np.cos(th)) * ls**2 * w / (ls**2 + 0.01 * support**2),
                                         axis=1)
    # Molteni diffusion: 2 delta h c0 sum_l (1 - cos k l) l^2 wfd / (l^2 + 0.01 h^2), both signs
    kap = -2.0 * delta * h * 2.0 * np.sum((1 - np.cos(th)) * ls**2 * w / (ls**2 + 0.01 * h * h),
                                          axis=1)
    return k, S, nu, kap


def step_matrices(scheme: str, dt: float, S, nu, kap, nverlet: int = 40) -> np.ndarray:
    """Amplification matrices of one step (dx = c0 = 1), one per mode: shape (nk, n, n)."""
    nk = len(S)
    # rates on (rho, v): D = -kap rho + i S v ; F = i S rho - nu v
    FD = np.zeros((nk, 2, 2), complex)
    FD[:, 0, 0], FD[:, 0, 1] = -kap, 1j * S
    FD[:, 1, 0], FD[:, 1, 1] = 1j * S, -nu
    I2 = np.broadcast_to(np.eye(2), (nk, 2, 2))
    if scheme in ("fixsph", "pc"):
        # state (rho, v, D_prev, F_prev); the force sees rho + c dt D_prev (c = 1/2: fix sph,
        # 1: pc) and vest = v + dt F_prev; both then take rho + dt/2 (D_prev + D)
        P = np.zeros((nk, 2, 4), complex)
        P[:, 0, 0], P[:, 0, 2] = 1.0, (0.5 if scheme == "fixsph" else 1.0) * dt
        P[:, 1, 1], P[:, 1, 3] = 1.0, dt
        R = FD @ P  # the new (D, F) on the state
        M = np.zeros((nk, 4, 4), complex)
        M[:, 0, 0], M[:, 0, 2] = 1.0, 0.5 * dt
        M[:, 1, 1], M[:, 1, 3] = 1.0, 0.5 * dt
        M[:, 0:2, :] += 0.5 * dt * R
        M[:, 2:4, :] = R
        return M
    if scheme == "verlet":
        # state (rho_n, v_n, rho_{n-1}, v_{n-1}); N - 1 leapfrog steps and one Euler step
        L = np.zeros((nk, 4, 4), complex)
        L[:, 0:2, 0:2] = 2.0 * dt * FD
        L[:, 0:2, 2:4] = I2
        L[:, 2:4, 0:2] = I2
        E = np.zeros((nk, 4, 4), complex)
        E[:, 0:2, 0:2] = I2 + dt * FD
        E[:, 2:4, 0:2] = I2
        return np.linalg.matrix_power(L, nverlet - 1) @ E
    if scheme == "symplectic":
        # linearised, DualSPHysics' rho (2 + eps)/(2 - eps) is rho + dt D(half state)
        return I2 + dt * FD @ (I2 + 0.5 * dt * FD)
    raise ValueError(scheme)


def growth(scheme: str, cdt_h: float, hfac: float, syms) -> float:
    """Largest amplification per step over all modes (Verlet: per step of its N-step cycle)."""
    _, S, nu, kap = syms
    rad = np.max(np.abs(np.linalg.eigvals(step_matrices(scheme, cdt_h * hfac, S, nu, kap))))
    return rad ** (1.0 / 40.0) if scheme == "verlet" else rad


def stable_limit(scheme: str, hfac: float, syms, tol: float = 1e-10) -> float:
    """Largest c0 dt / h stable together with every smaller value: a scan in steps of 0.01,
    then bisection to 1e-3 inside the first unstable interval."""
    last = 0.0
    for c in np.arange(0.01, 3.0, 0.01):
        if growth(scheme, c, hfac, syms) > 1.0 + tol:
            lo, hi = last, c
            while hi - lo > 1e-3:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if growth(scheme, mid, hfac, syms) <= 1.0 + tol else (lo, mid)
            return lo
        last = c
    return last


SCHEMES = ("fixsph", "pc", "verlet", "symplectic")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kernel", default="lucy", choices=("lucy", "cubic", "wendland"))
    ap.add_argument("--hfac", type=float, default=1.3, help="h / dx (support 2h)")
    ap.add_argument("--alpha", type=float, nargs="*", default=[0.1, 0.05, 0.02, 0.01])
    ap.add_argument("--delta", type=float, nargs="*", default=[0.0, 0.1])
    ap.add_argument("--switch", type=float, default=0.5,
                    help="fraction of pairs the viscosity acts on (1: all, the linear upper "
                         "bound; 0.5: Monaghan's approaching pairs, on average)")
    args = ap.parse_args()
    print(f"stable c0 dt / h, 1D lattice, {args.kernel} kernel, h = {args.hfac} dx "
          f"viscosity on {args.switch:g} of the pairs (symplectic: per step of two force calls / "
          f"per force call)")
    print("| alpha | delta | " + " | ".join(SCHEMES) + " |")
    print("|---|---|" + "---|" * len(SCHEMES))
    for delta in args.delta:
        for alpha in args.alpha:
            syms = symbols(args.kernel, args.hfac, args.switch * alpha, delta)
            cells = []
            for s in SCHEMES:
                c = stable_limit(s, args.hfac, syms)
                cells.append(f"{c:.3f} / {c / 2:.3f}" if s == "symplectic" else f"{c:.3f}")
            print(f"| {alpha} | {delta} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
