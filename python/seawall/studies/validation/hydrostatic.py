"""Validation case `hydrostatic`: the tank at rest, wall pressure against rho0 g (H - z) for
every estimator at SETTLED s (within 2 %) and its drift from then to the end of the run
(within 1 % of rho g H: density diffusion without a hydrostatic correction drifts), the
kinetic energy's decay, and the near-wall particle layering."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from seawall.run.log import parse_thermo
from seawall.scene import Scene, derived, geometry
from seawall.studies.harness import CaseReport
from seawall.studies.metrics import hydrostatic_drift, hydrostatic_error
from seawall.studies.validation.common import (Changes, AVERAGE_LAST, TREATMENTS, case_scene,
                                               estimates, estimator_label, run, save_figure,
                                               tname, tprefix)


SETTLED = 10.0      # s: the wall pressure is compared to rho g (H - z) from here
PRESSURE_TARGET = 0.02
DRIFT_TARGET = 0.01


def hydrostatic(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS,
                scheme: str | None = None, ranks: int | None = None,
                changes: Changes = None) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("hydrostatic", size, wide_band=True,
                           scheme=scheme, ranks=ranks, changes=changes).replace(
            {"walls.treatment": treatment})
        rep = _hydrostatic_one(rep, scene, size, out_dir, treatment)
    return rep


def _hydrostatic_one(rep: CaseReport | None, scene: Scene, size: str, out_dir: Path,
                     treatment: str) -> CaseReport:
    d = derived(scene)
    t_end, h = scene.time.t_end, d["h"]
    tp = tprefix(treatment)
    run_dir, wall = run(scene, out_dir / tname("hydrostatic", treatment))
    if rep is None:
        rep = CaseReport("hydrostatic", "Hydrostatic tank (no paddle)", f"{scene.name}.toml",
                         scene.resolution.dx, geometry.particle_counts(scene)["total"], wall,
                         run_dir=run_dir)
    rep.notes.append(f"{treatment}: {geometry.particle_counts(scene)['total']} particles, run "
                     f"in {run_dir}")
    H = scene.geometry.ds
    rho_g = scene.fluid.rho0 * scene.fluid.g
    window = AVERAGE_LAST[size]
    settled = min(SETTLED, t_end)  # a ci-size run is shorter: its end, and no drift
    profiles = {}
    for label, (t, z, pressure) in estimates(run_dir, scene).items():
        z = z - d["y_wall_toe"]
        err, mean = hydrostatic_error(t, z, pressure, depth=H, rho_g=rho_g, h=h, window=window,
                                      until=settled)
        profiles[label] = (z, mean)
        rep.add(f"{tp}max |p - rho g (H - z)| / rho g H at {settled:g} s, "
                f"{estimator_label(label)}", 100 * err, "%",
                f"within {100 * PRESSURE_TARGET:g} %", err <= PRESSURE_TARGET)
        if t_end >= settled + window:
            drift = hydrostatic_drift(t, z, pressure, depth=H, rho_g=rho_g, h=h, window=window,
                                      since=settled)
            rep.add(f"{tp}drift of the wall pressure from {settled:g} to {t_end:g} s, max over "
                    f"the probes / rho g H, {estimator_label(label)}", 100 * drift, "%",
                    f"within {100 * DRIFT_TARGET:g} %", drift <= DRIFT_TARGET)
    (thermo,) = parse_thermo((run_dir / "log.lammps").read_text())
    tt, ke = np.asarray(thermo["Time"]), np.asarray(thermo["KinEng"])
    first = ke[(tt > 0) & (tt <= 0.2 * t_end)].mean()
    last = ke[tt >= 0.8 * t_end].mean()
    rep.add(f"{tp}kinetic energy, mean of the last 20 % / first 20 % of the run",
            float(last / first), "-", "< 1 (decays)", bool(last < first))
    # what is left, as a speed: KE = m N v_rms^2 / 2 over the fluid particles
    n_fluid = geometry.particle_counts(scene)["fluid"]
    v_rms = math.sqrt(2.0 * last / (d["mass"] * n_fluid))
    rep.add(f"{tp}rms fluid speed over the last 20 % of the run / sqrt(g H)",
            v_rms / math.sqrt(scene.fluid.g * H), "-")
    for k, r in enumerate(layering_profile(run_dir, scene, float(tt[-1]) - window), start=1):
        rep.add(f"{tp}layering: particle p / rho g (H - z) in column {k} from the wall (2h "
                "above the bed to 2h below the surface)", r, "-")
    rep.figures.append(_plot_profiles(out_dir / tname("hydrostatic_profile", treatment, ".png"),
                                      profiles, rho_g, H, f"Hydrostatic tank, walls {treatment}, "
                                      f"mean of the {window:g} s to {settled:g} s"))
    return rep


def layering_profile(run_dir: Path, scene: Scene, t_from: float, n_columns: int = 5) -> list:
    """Mean particle pressure / hydrostatic rho0 g (y_swl - y) in the fluid columns 1 ..
    n_columns from the seawall (column k: |x_wall - x - k dx + s| < dx/2, s the lattice's
    geometry.wall_offset), over the wall-dump
    frames at t >= t_from [s] and the heights from 2h above the bed to 2h below the still-water
    level (the bed corner and the free-surface kernel deficit left out)."""
    from seawall.io.dump import LammpsDump
    from seawall.model.physics import tait_pressure
    from seawall.run.rundir import WALL_DUMP, RunDir

    d = derived(scene)
    dx, h = scene.resolution.dx, d["h"]
    xw, ytoe, yswl = d["x_wall"], d["y_wall_toe"], d["y_swl"]
    rho_g = scene.fluid.rho0 * scene.fluid.g
    shift = geometry.wall_offset(scene) / dx
    sums, counts = np.zeros(n_columns), np.zeros(n_columns)
    with LammpsDump(RunDir(run_dir).find_dump(WALL_DUMP), dt=d["dt"]) as dump:
        for frame in dump:
            if frame.time < t_from - 1e-9:
                continue
            x, y = frame["x"], frame["y"]
            col = np.rint((xw - x) / dx + shift).astype(int)
            keep = (col >= 1) & (col <= n_columns) & (y >= ytoe + 2 * h) & (y <= yswl - 2 * h)
            p = tait_pressure(frame["c_rho"][keep], scene.fluid.rho0, d["c0"], scene.fluid.gamma)
            np.add.at(sums, col[keep] - 1, p / (rho_g * (yswl - y[keep])))
            np.add.at(counts, col[keep] - 1, 1)
    return list(sums / np.maximum(counts, 1))


def _plot_profiles(path: Path, profiles, rho_g: float, H: float, title: str) -> Path:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    zz = np.linspace(0, H, 50)
    ax.plot(rho_g * (H - zz) / 1000, zz, "k:", label="rho0 g (H - z)")
    for label, (z, p) in profiles.items():
        ax.plot(p / 1000, z, ".-", label=estimator_label(label))
    ax.set_xlabel("p [kPa]")
    ax.set_ylabel("z above the bed [m]")
    ax.set_title(title)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return save_figure(fig, path)
