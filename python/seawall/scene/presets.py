"""Named resolution presets from the speed-accuracy trade study: `seawall run SCENE --preset NAME`.

Each preset is a point of the measured Pareto front of results/tradeoff.csv (`seawall bench
tradeoff`, :func:`seawall.studies.tradeoff.choose_presets`): the depth per particle spacing H/dx, the
smoothing length h/dx, the kernel, the CFL and the Mach number. Applied to a scene, the spacing
comes from the scene's own depth scale, dx = geometry.ds / (H/dx) (ds is the still-water depth
at the seawall, the column height of a dam break), so a preset means the same resolution of
the flow on every scene.

The expected error is the dam break's surge-front error at that point against the finest run
of its kernel (H/dx = 160: the discretisation error), with the error against Martin & Moyce
beside it; the cost is CPU seconds per simulated second per 10,000 particles of that run
(1 rank), and per particle-step, which carries over to other scenes:
:func:`estimated_cpu_seconds` (the step count per simulated second is (c0 + v_max) /
(cfl h), so the cost per simulated second differs between scenes). tests/scene/test_presets.py
checks these numbers against results/tradeoff.csv, so a new sweep that moves the front fails until they follow.
"""

from __future__ import annotations

from dataclasses import dataclass

from seawall.scene.config import Scene
from seawall.scene.derive import derived
from seawall.scene.geometry import particle_counts


@dataclass(frozen=True)
class Preset:
    name: str
    H_over_dx: float               # still-water depth / particle spacing
    h_over_dx: float
    kernel: str                    # "lucy" | "cubic"
    cfl: float
    mach: float
    front_error: float             # surge front vs the finest run of its kernel (fraction)
    front_error_experiment: float  # surge front vs Martin & Moyce (fraction)
    cost_per_sim_s_per_10k: float  # CPU s per simulated s per 10k particles (dam break)
    cpu_per_particle_step: float   # CPU s per particle and step (dam break, 1 rank)


# from results/tradeoff.csv (sweep of 2026-12-13; tests/scene/test_presets.py checks them): on the
# measured front the default scheme (Lucy, h/dx 1.3, CFL 0.1, Mach 0.1) wins at every level
PRESETS: dict[str, Preset] = {
    "draft": Preset("draft", 20, 1.3, "lucy", 0.1, 0.1, front_error=0.0883,
                    front_error_experiment=0.0394, cost_per_sim_s_per_10k=16.24,
                    cpu_per_particle_step=1.15e-7),
    "standard": Preset("standard", 40, 1.3, "lucy", 0.1, 0.1, front_error=0.0553,
                       front_error_experiment=0.0346, cost_per_sim_s_per_10k=36.43,
                       cpu_per_particle_step=1.29e-7),
    "fine": Preset("fine", 80, 1.3, "lucy", 0.1, 0.1, front_error=0.0225,
                   front_error_experiment=0.0655, cost_per_sim_s_per_10k=90.02,
                   cpu_per_particle_step=1.60e-7),
}


def preset(name: str) -> Preset:
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"preset = {name!r} must be one of {', '.join(PRESETS)}") from None


def estimated_cpu_seconds(scene: Scene, name: str) -> float:
    """CPU seconds (1 rank) to run `scene` at preset `name`: particles x steps x the measured
    CPU time per particle-step of the preset's dam-break run (a 2-rank run takes about half,
    see results/bench_steps.md)."""
    s = apply_preset(scene, name)
    return particle_counts(s)["total"] * derived(s)["n_steps"] * preset(name).cpu_per_particle_step


def apply_preset(scene: Scene, name: str) -> Scene:
    """The scene at preset `name`: dx = geometry.ds / H_over_dx, h_over_dx, kernel, CFL and
    Mach set; a fluid.c0 override is dropped (the preset's Mach number sets c0 = v_max / Mach).
    The result is validated like any scene (seawall.scene.SceneError names a field it breaks)."""
    p = preset(name)
    return scene.replace({
        "resolution.dx": scene.geometry.ds / p.H_over_dx, "resolution.h_over_dx": p.h_over_dx,
        "resolution.kernel": p.kernel, "time.cfl": p.cfl, "fluid.mach": p.mach,
        "fluid.c0": None})
