#!/usr/bin/env python3
"""Write tests/data/sph_wcsph_reference.json: a small fixed 2D configuration and the forces and
drho of pair sph/wcsph on it for every kernel and density diffusion, in the spirit of LAMMPS'
unittest/force-styles YAML files.

The Lucy case without diffusion is taken from LAMMPS' stock pair sph/taitwater; every other
case from the independent numpy implementation below, written from the formulas of
lammps_plugins/doc/pair_sph_wcsph.rst (kernel gradients by differentiating W). The numpy code
is first checked against stock sph/taitwater on the Lucy case (it must agree to 1e-12).

    python scripts/make_wcsph_reference.py
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "sph_wcsph_reference.json"

# the configuration: a periodic 2D box, a perturbed lattice, random velocities and densities
L = 0.4
DX = 0.04
RHO0, C0, ALPHA = 1000.0, 20.0, 0.1
SUPPORT = 2.0 * 1.3 * DX
MASS = RHO0 * DX * DX
G = (0.0, -9.81, 0.0)
DELTA = 0.1


def configuration(seed: int = 20261217) -> dict:
    rng = np.random.default_rng(seed)
    n = int(round(L / DX))
    gx, gy = np.meshgrid((np.arange(n) + 0.5) * DX, (np.arange(n) + 0.5) * DX, indexing="ij")
    x = np.column_stack([gx.ravel(), gy.ravel()]) + rng.uniform(-0.15, 0.15, (n * n, 2)) * DX
    v = rng.normal(0.0, 0.3, (n * n, 2))
    rho = RHO0 * (1.0 + rng.uniform(-0.02, 0.02, n * n))
    return {"L": L, "x": x.tolist(), "v": v.tolist(), "rho": rho.tolist(), "mass": MASS,
            "rho0": RHO0, "c0": C0, "alpha": ALPHA, "support": SUPPORT, "g": list(G),
            "delta": DELTA}


# ---- independent numpy implementation ------------------------------------------------------

def dwdr(kind: str, r: np.ndarray, H: float) -> np.ndarray:
    """dW/dr in 2D for support H (W from the doc page, differentiated by hand)."""
    out = np.zeros_like(r)
    inside = r < H
    if kind == "lucy":
        q = r / H
        sigma = 5.0 / (np.pi * H * H)
        # W = sigma (1 + 3q)(1 - q)^3 -> dW/dq = -12 sigma q (1 - q)^2
        out[inside] = -12.0 * sigma * q[inside] * (1.0 - q[inside]) ** 2 / H
        return out
    h = 0.5 * H
    q = r / h
    if kind == "cubic":
        sigma = 10.0 / (7.0 * np.pi * h * h)
        a = inside & (q < 1.0)
        b = inside & (q >= 1.0)
        # W = sigma (1 - 3/2 q^2 + 3/4 q^3) | sigma/4 (2 - q)^3
        out[a] = sigma * (-3.0 * q[a] + 2.25 * q[a] ** 2) / h
        out[b] = -0.75 * sigma * (2.0 - q[b]) ** 2 / h
        return out
    if kind == "wendland":
        a = 7.0 / (4.0 * np.pi * h * h)
        # W = a (1 - q/2)^4 (2q + 1) -> dW/dq = a [-2 (1 - q/2)^3 (2q + 1) + 2 (1 - q/2)^4]
        w = 1.0 - 0.5 * q[inside]
        out[inside] = a * (-2.0 * w**3 * (2.0 * q[inside] + 1.0) + 2.0 * w**4) / h
        return out
    raise ValueError(kind)


def numpy_forces(cfg: dict, kind: str, diffusion: str) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(cfg["x"])
    v = np.asarray(cfg["v"])
    rho = np.asarray(cfg["rho"])
    m, rho0, c0, alpha, H = cfg["mass"], cfg["rho0"], cfg["c0"], cfg["alpha"], cfg["support"]
    g = np.asarray(cfg["g"][:2])
    Lb = cfg["L"]
    B = c0 * c0 * rho0 / 7.0
    p = B * ((rho / rho0) ** 7 - 1.0)
    n = len(rho)
    rij = x[:, None, :] - x[None, :, :]
    rij -= Lb * np.round(rij / Lb)  # minimum image
    r = np.sqrt(np.sum(rij**2, axis=2))
    np.fill_diagonal(r, np.inf)
    dW = dwdr(kind, np.where(np.isfinite(r), r, 10 * H), H)
    gradW = rij * (dW / np.where(np.isfinite(r), r, 1.0))[:, :, None]  # grad_i W_ij
    vij = v[:, None, :] - v[None, :, :]
    vr = np.sum(vij * rij, axis=2)
    mu = H * vr / (r**2 + 0.01 * H * H)
    pi_visc = np.where(vr < 0.0, -alpha * (2.0 * c0) * mu / (rho[:, None] + rho[None, :]), 0.0)
    coef = -m * m * (p[:, None] / rho[:, None] ** 2 + p[None, :] / rho[None, :] ** 2 + pi_visc)
    f = np.sum(coef[:, :, None] * gradW, axis=1)
    drho = np.sum(m * np.sum(vij * gradW, axis=2), axis=1)
    if diffusion != "none":
        h = 0.5 * H
        drh = rho[:, None] - rho[None, :]
        if diffusion == "fourtakas":
            s = rho0 * (rij @ g) / B
            drh = drh - 0.5 * rho0 * ((1.0 + s) ** (1.0 / 7.0) - (1.0 - s) ** (1.0 / 7.0))
        psi = 2.0 * cfg["delta"] * h * c0 * drh * np.sum(rij * gradW, axis=2) / (r**2 + (0.1 * h) ** 2)
        drho = drho + np.sum((m / rho[None, :]) * psi, axis=1)
    assert n == len(f)
    return f, drho


# ---- LAMMPS ---------------------------------------------------------------------------------

def lammps_forces(cfg: dict, pair_style: str, lmp_factory) -> tuple[np.ndarray, np.ndarray]:
    """f and drho (by atom id) of `pair_style` on the configuration, `run 0`."""
    lmp = lmp_factory()
    try:
        Lb = cfg["L"]
        lmp.commands_string(f"""
            dimension 2
            units si
            atom_style sph
            atom_modify map array
            boundary p p p
            region box block 0 {Lb} 0 {Lb} -0.05 0.05 units box
            create_box 1 box
            mass 1 {cfg['mass']!r}
        """)
        for k, (xi, vi, ri) in enumerate(zip(cfg["x"], cfg["v"], cfg["rho"])):
            lmp.command(f"create_atoms 1 single {xi[0]!r} {xi[1]!r} 0.0 units box")
            lmp.command(f"set atom {k + 1} vx {vi[0]!r} vy {vi[1]!r} sph/rho {ri!r}")
        lmp.command(f"pair_style {pair_style}")
        lmp.command(f"pair_coeff * * {cfg['rho0']!r} {cfg['c0']!r} {cfg['alpha']!r} {cfg['support']!r}")
        lmp.command("neighbor 0.01 bin")
        # fix sph copies v into vest (which the pair reads) in its setup, after the ghosts are
        # made: one step of dt = 0 sends vest to the ghosts and evaluates the forces again
        lmp.command("fix s all sph")
        lmp.command("timestep 0.0")
        lmp.command("run 1")
        n = lmp.extract_global("nlocal")
        ids = np.array(lmp.numpy.extract_atom("id"), copy=True)[:n]
        order = np.argsort(ids)
        f = np.array(lmp.numpy.extract_atom("f"), copy=True)[:n][order, :2]
        drho = np.array(lmp.numpy.extract_atom("drho"), copy=True)[:n][order]
        return f, drho
    finally:
        lmp.close()


CASES = {
    # name: (kernel, diffusion)
    "lucy-none": ("lucy", "none"),
    "cubic-none": ("cubic", "none"),
    "wendland-none": ("wendland", "none"),
    "lucy-molteni": ("lucy", "molteni"),
    "cubic-molteni": ("cubic", "molteni"),
    "lucy-fourtakas": ("lucy", "fourtakas"),
    "wendland-fourtakas": ("wendland", "fourtakas"),
}


def pair_style_line(kind: str, diffusion: str, cfg: dict) -> str:
    s = f"sph/wcsph kernel {kind} diffusion {diffusion}"
    if diffusion != "none":
        s += f" delta {cfg['delta']!r}"
    if diffusion == "fourtakas":
        s += " gravity " + " ".join(repr(c) for c in cfg["g"])
    return s


def relerr(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def main() -> None:
    sys.path.insert(0, str(ROOT / "tests"))
    from testkit.lammps import new_lammps  # noqa: E402

    cfg = configuration()
    f_stock, d_stock = lammps_forces(cfg, "sph/taitwater", new_lammps)
    f_np, d_np = numpy_forces(cfg, "lucy", "none")
    ef, ed = relerr(f_np, f_stock), relerr(d_np, d_stock)
    print(f"numpy vs stock sph/taitwater (Lucy): force {ef:.2e}, drho {ed:.2e}")
    if ef > 1e-12 or ed > 1e-12:
        sys.exit("the numpy implementation disagrees with stock sph/taitwater")
    cases = {}
    for name, (kind, diffusion) in CASES.items():
        if name == "lucy-none":
            f, d, source = f_stock, d_stock, "LAMMPS pair sph/taitwater"
        else:
            f, d = numpy_forces(cfg, kind, diffusion)
            source = "numpy (scripts/make_wcsph_reference.py)"
        cases[name] = {"pair_style": pair_style_line(kind, diffusion, cfg), "source": source,
                       "f": f.tolist(), "drho": d.tolist()}
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps({"config": cfg, "cases": cases}, indent=1) + "\n")
    print(f"wrote {OUT} ({len(cfg['rho'])} atoms, {len(cases)} cases)")


if __name__ == "__main__":
    main()
