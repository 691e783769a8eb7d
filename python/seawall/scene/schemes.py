"""Numerical schemes by name: what a scene does not say about its numerics, the scheme does.

A scene holds physics (geometry, water, waves) and a resolution (dx); the numbers that make
the SPH method work -- kernel, h/dx, artificial viscosity, CFL number, Mach number, wall
treatment, time integrator, density diffusion -- come from its scheme (``[scheme] name``,
default :data:`DEFAULT_SCHEME`), and a scene field sets one of them only where the scene
wants another value (:data:`SCHEMED`: resolution.kernel, fluid.alpha, ...).  `seawall run
SCENE --scheme NAME` runs any scene with another scheme.

* ``paper``: the seed paper's method as we read it -- cubic spline (eq. 2), Lennard-Jones
  boundary particles (eq. 5), Monaghan viscosity alpha 0.1, LAMMPS' fix sph.
* ``stock``: LAMMPS' SPH package as it comes -- the same with its Lucy kernel (pair
  sph/taitwater); what every result of this project before the schemes was run with.
* ``pc-ddt``: our plugin's predictor-corrector (fix sph/integrate pc: density, velocity and
  position of the same time at the force call) with the hydrostatic-corrected density
  diffusion of Fourtakas et al. (2019) in pair sph/wcsph, Adami wall layers, low viscosity
  and a CFL number 2.5x the others' (results/scheme/integrator.md: the stable c0 dt/h).
* ``pc-ddt-wendland``: pc-ddt with the Wendland C2 kernel at h/dx 2 (about 2.4x the neighbours
  of Lucy at 1.3, a 1.5x longer step): the wall pressure's scatter and the flume's wave decay
  several times lower (results/scheme/p1_variants_ci.md, results/scheme/flume_damping.md).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Scheme", "SCHEMES", "DEFAULT_SCHEME", "SCHEMED", "scheme", "pair_style"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Scheme:
    """One named scheme (module docstring).  Units: every value is dimensionless.

    kernel      "lucy", "cubic" (eq. 2) or "wendland" (Wendland C2; pair sph/wcsph only).
    h_over_dx   smoothing length / particle spacing (kernel support 2h).
    alpha       Monaghan artificial viscosity coefficient.
    cfl         CFL number: dt = cfl h / (c0 + v_max).
    mach        design Mach number v_max / c0 (a scene's fluid.c0 wins).
    walls       "lj" (eq. 5 boundary particles) or "lj+adami" (plus Adami wall layers).
    integrator  "sph" (LAMMPS' fix sph) or a scheme of our fix sph/integrate: "pc", "symplectic",
                "verlet".
    diffusion   density diffusion of pair sph/wcsph: "none", "molteni", "fourtakas".
    delta       its coefficient.
    pair        "stock" (LAMMPS' sph/taitwater, our sph/taitwater/cubic) or "wcsph" (our
                pair sph/wcsph: any kernel, density diffusion).
    """

    name: str
    summary: str
    kernel: str
    h_over_dx: float
    alpha: float
    cfl: float
    mach: float
    walls: str
    integrator: str
    diffusion: str
    delta: float
    pair: str


SCHEMES: dict[str, Scheme] = {s.name: s for s in (
    Scheme(name="paper", summary="the seed paper: cubic spline, LJ walls, alpha 0.1, fix sph",
           kernel="cubic", h_over_dx=1.3, alpha=0.1, cfl=0.1, mach=0.1, walls="lj",
           integrator="sph", diffusion="none", delta=0.1, pair="stock"),
    Scheme(name="stock", summary="LAMMPS' SPH package: Lucy kernel, LJ walls, alpha 0.1, fix sph",
           kernel="lucy", h_over_dx=1.3, alpha=0.1, cfl=0.1, mach=0.1, walls="lj",
           integrator="sph", diffusion="none", delta=0.1, pair="stock"),
    Scheme(name="pc-ddt", summary="predictor-corrector, Fourtakas density diffusion, Adami "
           "walls, alpha 0.02", kernel="lucy", h_over_dx=1.3, alpha=0.02, cfl=0.25, mach=0.1,
           walls="lj+adami", integrator="pc", diffusion="fourtakas", delta=0.1, pair="wcsph"),
    Scheme(name="pc-ddt-wendland", summary="pc-ddt with the Wendland C2 kernel at h/dx 2",
           kernel="wendland", h_over_dx=2.0, alpha=0.02, cfl=0.25, mach=0.1, walls="lj+adami",
           integrator="pc", diffusion="fourtakas", delta=0.1, pair="wcsph"),
)}

DEFAULT_SCHEME = "stock"
"""The scheme of a scene that names none."""

SCHEMED: dict[str, str] = {
    "resolution.kernel": "kernel", "resolution.h_over_dx": "h_over_dx", "fluid.alpha": "alpha",
    "fluid.mach": "mach", "time.cfl": "cfl", "walls.treatment": "walls",
    "scheme.integrator": "integrator", "scheme.diffusion": "diffusion", "scheme.delta": "delta",
}
"""Scene field (dotted TOML name) -> the Scheme value it takes when the scene leaves it out."""


def scheme(name: str) -> Scheme:
    """The scheme called `name` (ValueError naming the known ones)."""
    try:
        return SCHEMES[name]
    except (KeyError, TypeError):
        raise ValueError(f"scheme = {name!r} must be one of {', '.join(SCHEMES)}") from None


_STOCK_PAIRS = {"lucy": "sph/taitwater", "cubic": "sph/taitwater/cubic"}


def pair_style(pair: str, kernel: str) -> str:
    """The LAMMPS pair style of a scheme's pair family and kernel."""
    if pair == "wcsph":
        return "sph/wcsph"
    return _STOCK_PAIRS[kernel]
