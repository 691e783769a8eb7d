"""Validation against experiments and theory: `seawall validate [--size ci|full]`.

Cases (each a scene file that models only what it needs):
  hydrostatic   tank at rest, wall pressure vs rho0 g (H - z), kinetic energy decay
  front         dam break, surge front x/a vs T = t sqrt(2g/a) against Martin & Moyce (1952)
  p1            dam break (Zhou 1999 / Buchner 2002), wall pressure P1 against Buchner
  flume         piston wavemaker: wave height at 1, 2, 3 wavelengths vs the Biesel target
  goda_wall     non-breaking regular wave on the 1:20 slope: wall pressure vs Goda (2000)
  goda          our Goda (2000) implementation against published check values

Every wall-pressure metric is reported for several estimators: the paper's eq. (8) with
alpha_cut at the wall face, and the Shepard estimator on the face and set back from it by h
and 2h (the near-wall particle layer carries an alternating pressure, so a probe on the face
reads it; set back, the kernel averages several layers). The report is Markdown with PNGs, the
reduced HDF5 of every run sits in its run directory.
"""

from __future__ import annotations

import csv
import json
import math
import time
import warnings
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.model import physics, waves
from seawall.reduce.estimators import estimator_series
from seawall.reduce.gauges import wave_heights
from seawall.reduce.reduction import reduce_run
from seawall.run.lammps import parse_thermo
from seawall.run.pipeline import run_scene
from seawall.run.rundir import WALL_DUMP, RunDir
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, geometry, load_scene, paddle_motion

# particle spacing [m] per case and size; "full" gives the documented numbers
SIZES = {
    "ci": {"hydrostatic": (0.02, 3.0), "front": (0.015, 0.6), "p1": (0.02, 1.8),
           "flume": (1.0 / 30.0, 15.0), "goda_wall": (0.2, 22.0)},
    "full": {"hydrostatic": (0.01, 10.0), "front": (0.0075, 0.6), "p1": (0.01, 1.8),
             "flume": (0.025, 15.0), "goda_wall": (0.1, 22.0)},
}
# (dx [m], t_end [s]); averaging window of the hydrostatic case: the last AVERAGE_LAST s
AVERAGE_LAST = {"ci": 1.0, "full": 2.0}
OFFSETS_H = (0.0, 1.0, 2.0)  # Shepard probe set-backs in units of h
# wall treatments compared in the hydrostatic and p1 cases (walls.treatment): the paper's LJ
# boundary, eq. (5) (metric names unprefixed), and LJ + the Adami, Hu & Adams (2012) wall
# layers (metric names prefixed "lj+adami: ", run directories and figures suffixed _lj_adami)
TREATMENTS = ("lj", "lj+adami")


def _tprefix(treatment: str) -> str:
    return "" if treatment == "lj" else f"{treatment}: "


def _tname(name: str, treatment: str, ext: str = "") -> str:
    return (name if treatment == "lj" else f"{name}_{treatment.replace('+', '_')}") + ext


def layering_profile(run_dir: Path, scene: Scene, t_from: float, n_columns: int = 5) -> list:
    """Mean particle pressure / hydrostatic rho0 g (y_swl - y) in the fluid columns 1 ..
    n_columns from the seawall (column k: |x_wall - x - k dx| < dx/2), over the wall-dump
    frames at t >= t_from [s] and the heights from 2h above the bed to 2h below the still-water
    level (the bed corner and the free-surface kernel deficit left out)."""
    from seawall.io.dump import LammpsDump
    from seawall.model.physics import tait_pressure
    from seawall.run.rundir import RunDir

    d = derived(scene)
    dx, h = scene.resolution.dx, d["h"]
    xw, ytoe, yswl = d["x_wall"], d["y_wall_toe"], d["y_swl"]
    rho_g = scene.fluid.rho0 * scene.fluid.g
    sums, counts = np.zeros(n_columns), np.zeros(n_columns)
    with LammpsDump(RunDir(run_dir).find_dump("dump.wall.lammpstrj"), dt=d["dt"]) as dump:
        for frame in dump:
            if frame.time < t_from - 1e-9:
                continue
            x, y = frame["x"], frame["y"]
            col = np.rint((xw - x) / dx).astype(int)
            keep = (col >= 1) & (col <= n_columns) & (y >= ytoe + 2 * h) & (y <= yswl - 2 * h)
            p = tait_pressure(frame["c_rho"][keep], scene.fluid.rho0, d["c0"], scene.fluid.gamma)
            np.add.at(sums, col[keep] - 1, p / (rho_g * (yswl - y[keep])))
            np.add.at(counts, col[keep] - 1, 1)
    return list(sums / np.maximum(counts, 1))


@dataclass(frozen=True)
class Metric:
    name: str
    value: float
    unit: str
    target: str = ""          # e.g. "<= 5 %"; empty: reported, no target
    passed: bool | None = None

    def __post_init__(self):
        object.__setattr__(self, "value", float(self.value))
        if self.passed is not None:
            object.__setattr__(self, "passed", bool(self.passed))


@dataclass
class CaseReport:
    name: str
    title: str
    scene: str
    dx: float | None = None
    particles: int | None = None
    wall_time: float | None = None  # s
    metrics: list[Metric] = field(default_factory=list)
    figures: list[Path] = field(default_factory=list)
    run_dir: Path | None = None
    notes: list[str] = field(default_factory=list)


def data_rows(name: str) -> np.ndarray:
    """A reference CSV of python/seawall/data (comment lines '#'), as a float array."""
    text = resources.files("seawall.data").joinpath(name).read_text()
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    return np.array([[float(v) for v in row] for row in csv.reader(lines[1:])])


def scene_file(name: str) -> Path:
    return repo_root() / "inputs" / "scenes" / f"{name}.toml"


def case_scene(case: str, scene_name: str, size: str, wide_band: bool = False) -> Scene:
    """The case's scene at the size's dx and t_end; wide_band: dump fluid out to 4h + dx from
    the wall, enough for probes set back from the face by up to 2h."""
    dx, t_end = SIZES[size][case]
    base = load_scene(scene_file(scene_name))
    changes = {"resolution.dx": dx, "time.t_end": t_end}
    if wide_band:
        changes["output.probe_band"] = 4.0 * base.resolution.h_over_dx * dx + dx
    return base.replace(changes)


def _run(scene: Scene, run_dir: Path) -> tuple[Path, float]:
    start = time.perf_counter()
    run_scene(scene, run_dir)
    return run_dir, time.perf_counter() - start


def _reduce_variants(run_dir: Path, h: float) -> dict[str, Path]:
    """results.h5 for eq. (8) on the face and Shepard at the OFFSETS_H set-backs."""
    out = {}
    for k in OFFSETS_H:
        label = f"shepard_{k:g}h"
        out[label] = reduce_run(run_dir, run_dir / f"results_{label}.h5", probe_offset=k * h)
    out["alpha"] = out["shepard_0h"]  # same file, the alpha_cut columns
    return out


def _pressure(res, label: str) -> np.ndarray:
    key = "wall/pressure_alpha" if label == "alpha" else "wall/pressure_shepard"
    return np.asarray(res[key])


def _estimates(run_dir: Path, scene: Scene) -> dict[str, tuple]:
    """label -> (t [s], z [m], p [Pa] shape [time, z]) for every estimator compared: the
    reducer's (eq. 8 on the face, Shepard at the OFFSETS_H set-backs) and the variants of
    seawall.reduce.estimators (wider probe kernel, wall-normal line fit and mean)."""
    d = derived(scene)
    out = {}
    for label, path in _reduce_variants(run_dir, d["h"]).items():
        res = read_results(path)
        out[label] = (np.asarray(res["wall/time"]), np.asarray(res["wall/z"]),
                      _pressure(res, label))
    z = out["alpha"][1]
    var = estimator_series(RunDir(run_dir).find_dump(WALL_DUMP), x_wall=d["x_wall"], z=z, h=d["h"],
                           mass=d["mass"], rho0=scene.fluid.rho0, c0=d["c0"],
                           gamma=scene.fluid.gamma, dt=d["dt"], kernel=scene.resolution.kernel)
    for label in ("wide", "fit", "mean"):
        out[label] = (var["time"], z, var[label])
    return out


def _label(label: str) -> str:
    fixed = {"alpha": "eq. (8) alpha_cut = 2 on the face",
             "wide": "Shepard with a 2h probe kernel (support 4h) on the face",
             "fit": "wall-normal line fit over 4h, at the face",
             "mean": "wall-normal mean over 4h"}
    return fixed.get(label) or f"Shepard, {label.split('_')[1].replace('h', ' h')} from the face"


# ------------------------------------------------------------------------------------------
# hydrostatic tank
# ------------------------------------------------------------------------------------------

def hydrostatic(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("hydrostatic", "tank_hydrostatic", size, wide_band=True).replace(
            {"walls.treatment": treatment})
        rep = _hydrostatic_one(rep, scene, size, out_dir, treatment)
    return rep


def _hydrostatic_one(rep: CaseReport | None, scene: Scene, size: str, out_dir: Path,
                     treatment: str) -> CaseReport:
    d = derived(scene)
    dx, t_end, h = scene.resolution.dx, scene.time.t_end, d["h"]
    tp = _tprefix(treatment)
    run_dir, wall = _run(scene, out_dir / _tname("hydrostatic", treatment))
    if rep is None:
        rep = CaseReport("hydrostatic", "Hydrostatic tank (no paddle)", "tank_hydrostatic.toml",
                         dx, geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    rep.notes.append(f"{treatment}: {geometry.particle_counts(scene)['total']} particles, run "
                     f"in {run_dir}")
    H = scene.geometry.ds
    rho_g = scene.fluid.rho0 * scene.fluid.g
    window = AVERAGE_LAST[size]
    profiles = {}
    for label, (t, z, pressure) in _estimates(run_dir, scene).items():
        z = z - d["y_wall_toe"]
        keep = z <= H - 2.0 * h  # the top 2h: the free-surface kernel deficit
        with warnings.catch_warnings():  # probes above the water are NaN (dry) in every frame
            warnings.simplefilter("ignore", RuntimeWarning)
            mean = np.nanmean(pressure[t >= t[-1] - window], axis=0)
        exact = rho_g * (H - z)
        err = np.abs(mean - exact)[keep] / (rho_g * H)
        profiles[label] = (z, mean)
        rep.metrics.append(Metric(f"{tp}max |p - rho g (H - z)| / rho g H, {_label(label)}",
                                  100 * float(np.nanmax(err)), "%", "< 3 %",
                                  bool(np.nanmax(err) < 0.03)))
    (thermo,) = parse_thermo((run_dir / "log.lammps").read_text())
    tt, ke = np.asarray(thermo["Time"]), np.asarray(thermo["KinEng"])
    first = ke[(tt > 0) & (tt <= 0.2 * t_end)].mean()
    last = ke[tt >= 0.8 * t_end].mean()
    rep.metrics.append(Metric(f"{tp}kinetic energy, mean of the last 20 % / first 20 % of the "
                              "run", float(last / first), "-", "< 1 (decays)", bool(last < first)))
    # what is left, as a speed: KE = m N v_rms^2 / 2 over the fluid particles
    n_fluid = geometry.particle_counts(scene)["fluid"]
    v_rms = math.sqrt(2.0 * last / (d["mass"] * n_fluid))
    rep.metrics.append(Metric(f"{tp}rms fluid speed over the last 20 % of the run / sqrt(g H)",
                              v_rms / math.sqrt(scene.fluid.g * H), "-"))
    for k, r in enumerate(layering_profile(run_dir, scene, float(tt[-1]) - window), start=1):
        rep.metrics.append(Metric(f"{tp}layering: particle p / rho g (H - z) in column {k} from "
                                  "the wall (2h above the bed to 2h below the surface)", r, "-"))
    rep.figures.append(_plot_profiles(out_dir / _tname("hydrostatic_profile", treatment, ".png"),
                                      profiles, rho_g, H, f"Hydrostatic tank, walls {treatment}, "
                                      f"mean of the last {window:g} s"))
    return rep


def _plot_profiles(path: Path, profiles, rho_g: float, H: float, title: str) -> Path:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    zz = np.linspace(0, H, 50)
    ax.plot(rho_g * (H - zz) / 1000, zz, "k:", label="rho0 g (H - z)")
    for label, (z, p) in profiles.items():
        ax.plot(p / 1000, z, ".-", label=_label(label))
    ax.set_xlabel("p [kPa]")
    ax.set_ylabel("z above the bed [m]")
    ax.set_title(title)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ------------------------------------------------------------------------------------------
# dam break: surge front (Martin & Moyce) and wall pressure P1 (Buchner)
# ------------------------------------------------------------------------------------------

def front_position(run_dir: Path, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], x_front - x0 [m]) from the thermo column c_xfront (foremost fluid particle,
    plus dx/2: the edge of its volume)."""
    (thermo,) = parse_thermo((run_dir / "log.lammps").read_text())
    t = np.asarray(thermo["Time"])
    x = np.asarray(thermo["c_xfront"]) + 0.5 * scene.resolution.dx - scene.geometry.x0
    return t, x


MARTIN_MOYCE = "ocellaris_martin_moyce_table2_surge_front.csv"


def front_metric(T: np.ndarray, Z: np.ndarray) -> Metric:
    """Mean relative error of the front Z = x/a against Martin & Moyce over T <= 3 (any code's
    front series in their variables T = t sqrt(2g/a))."""
    ref = data_rows(MARTIN_MOYCE)
    sel = ref[:, 0] <= 3.0
    Zs = np.interp(ref[sel, 0], T, Z)
    err = float(np.mean(np.abs(Zs - ref[sel, 1]) / ref[sel, 1]))
    return Metric("mean |Z - Z_exp| / Z_exp over T <= 3", 100 * err, "%", "<= 5 %", err <= 0.05)


def plot_front(ax, T: np.ndarray, Z: np.ndarray, label: str) -> None:
    """The front series against Martin & Moyce on `ax` (axes, labels, legend)."""
    ref = data_rows(MARTIN_MOYCE)
    ax.plot(T, Z, label=label)
    ax.plot(ref[:, 0], ref[:, 1], "ko", label="Martin & Moyce (1952), n^2 = 2")
    ax.set_xlim(0, max(3.5, float(ref[:, 0].max())))
    ax.set_ylim(1, 4.5)
    ax.set_xlabel("T = t sqrt(2g/a) [-]")
    ax.set_ylabel("Z = x_front / a [-]")
    ax.legend()
    ax.grid(alpha=0.3)


def dambreak_front(size: str, out_dir: Path) -> CaseReport:
    scene = case_scene("front", "dambreak_martin_moyce", size)
    dx = scene.resolution.dx
    run_dir, wall = _run(scene, out_dir / "front")
    a, g = scene.geometry.fill_length, scene.fluid.g
    t, x = front_position(run_dir, scene)
    T, Z = t * math.sqrt(2 * g / a), x / a
    rep = CaseReport("front", "Dam-break surge front vs Martin & Moyce (1952)",
                     "dambreak_martin_moyce.toml", dx, geometry.particle_counts(scene)["total"],
                     wall, run_dir=run_dir)
    rep.metrics.append(front_metric(T, Z))
    rep.metrics.append(Metric("a / dx", a / dx, "-"))
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5.5, 4))
    plot_front(ax, T, Z, f"SPH, a/dx = {a / dx:g}")
    fig.tight_layout()
    rep.figures.append(out_dir / "front_martin_moyce.png")
    fig.savefig(rep.figures[-1], dpi=110)
    plt.close(fig)
    return rep


def first_rise(t: np.ndarray, p: np.ndarray, level: float = 0.1) -> float:
    """First time the series exceeds `level` (linear interpolation; NaN = 0)."""
    p = np.nan_to_num(p, nan=0.0)
    above = np.flatnonzero(p > level)
    if len(above) == 0:
        return float("nan")
    i = above[0]
    if i == 0:
        return float(t[0])
    return float(t[i - 1] + (level - p[i - 1]) * (t[i] - t[i - 1]) / (p[i] - p[i - 1]))


def dambreak_p1(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("p1", "dambreak_buchner", size, wide_band=True).replace(
            {"walls.treatment": treatment})
        rep = _p1_one(rep, scene, out_dir, treatment)
    return rep


def _p1_one(rep: CaseReport | None, scene: Scene, out_dir: Path, treatment: str) -> CaseReport:
    dx = scene.resolution.dx
    tp = _tprefix(treatment)
    run_dir, wall = _run(scene, out_dir / _tname("p1", treatment))
    H, g, rho = scene.geometry.ds, scene.fluid.g, scene.fluid.rho0
    ref = data_rows("trixi_buchner2002_P1_pressure.csv")
    rise_exp = first_rise(ref[:, 0], ref[:, 1])
    plateau = (ref[:, 0] >= 3) & (ref[:, 0] <= 5)
    plateau_exp = float(ref[plateau, 1].mean())
    if rep is None:
        rep = CaseReport("p1", "Dam break, wall pressure P1 vs Buchner (2002)",
                         "dambreak_buchner.toml", dx, geometry.particle_counts(scene)["total"],
                         wall, run_dir=run_dir)
        rep.notes.append(f"experiment: first rise above p/(rho g H) = 0.1 at t sqrt(g/H) = "
                         f"{rise_exp:.3f}; plateau mean (3 <= t sqrt(g/H) <= 5) = "
                         f"{plateau_exp:.3f}")
    t_front, x_front = front_position(run_dir, scene)
    t_hit = np.interp(scene.geometry.L - 1.5 * dx, x_front, t_front) * math.sqrt(g / H)
    rep.notes.append(f"{treatment}: SPH front reaches the wall at t sqrt(g/H) = {t_hit:.3f}")
    series = {}
    for label, (t, _z, pressure) in _estimates(run_dir, scene).items():
        ts = t * math.sqrt(g / H)
        p = pressure[:, 0] / (rho * g * H)
        series[label] = (ts, p)
        rise = first_rise(ts, p)
        rise_err = abs(rise - rise_exp) / rise_exp
        rep.metrics.append(Metric(f"{tp}first rise time error, {_label(label)}", 100 * rise_err,
                                  "%", "within 5 %", bool(rise_err <= 0.05)))
        sel = (ts >= 3) & (ts <= 5)
        mean = float(np.nanmean(np.where(np.isfinite(p[sel]), p[sel], 0.0)))
        pl_err = abs(mean - plateau_exp) / plateau_exp
        rep.metrics.append(Metric(f"{tp}plateau mean error (p/rho g H = {mean:.3f}), "
                                  f"{_label(label)}", 100 * pl_err, "%", "within 15 %",
                                  bool(pl_err <= 0.15)))
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(ref[:, 0], ref[:, 1], "k.", ms=4, label="Buchner (2002), P1")
    for label, (ts, p) in series.items():
        ax.plot(ts, p, lw=0.8, label=_label(label))
    ax.set_xlim(1.5, 7.5)
    ax.set_ylim(-0.5, 2.0)
    ax.set_xlabel("t sqrt(g/H) [-]")
    ax.set_ylabel("p / (rho g H) [-]")
    ax.set_title(f"walls {treatment}")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    rep.figures.append(out_dir / _tname("p1_buchner", treatment, ".png"))
    fig.savefig(rep.figures[-1], dpi=110)
    plt.close(fig)
    return rep


# ------------------------------------------------------------------------------------------
# piston wavemaker flume
# ------------------------------------------------------------------------------------------

RAMP_FRACTION = 0.95  # a gauge's window opens when the paddle has reached 95 % of its stroke


def gauge_windows(scene: Scene) -> list[tuple[float, float]]:
    """(t_from, t_to) [s] of the steady incident waves at each gauge: from the moment the part
    of the wave train made after the paddle's ramp (1 - exp(lambda t) >= 95 %) arrives at the
    group velocity, to one period before the train reflected by the far wall does."""
    p, g = scene.paddle, scene.geometry
    depth = float(geometry.still_water_depth(scene, g.x0))
    cg = waves.group_velocity(p.period, depth, scene.fluid.g)
    ramp = p.t_start + math.log(1.0 / (1.0 - RAMP_FRACTION)) / -p.lam
    return [(ramp + (x - g.x0) / cg,
             min(scene.time.t_end, (2.0 * g.L - (x - g.x0)) / cg - p.period))
            for x in scene.output.gauges]


def flume(size: str, out_dir: Path, treatments: tuple[str, ...] = TREATMENTS) -> CaseReport:
    rep = None
    for treatment in treatments:
        scene = case_scene("flume", "flume_biesel", size).replace({"walls.treatment": treatment})
        rep = _flume_one(rep, scene, out_dir, treatment)
    return rep


def _flume_one(rep: CaseReport | None, scene: Scene, out_dir: Path, treatment: str) -> CaseReport:
    p, g = scene.paddle, scene.geometry
    tp = _tprefix(treatment)
    run_dir, wall = _run(scene, out_dir / _tname("flume", treatment))
    res = read_results(reduce_run(run_dir))
    t, eta = np.asarray(res["gauges/time"]), np.asarray(res["gauges/eta"])
    depth = float(geometry.still_water_depth(scene, g.x0))
    L = waves.wavelength(p.period, depth, scene.fluid.g)
    if rep is None:
        rep = CaseReport("flume", "Piston wavemaker flume: wave height at 1-3 wavelengths vs the "
                         "Biesel target", "flume_biesel.toml", scene.resolution.dx,
                         geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    else:
        rep.wall_time = (rep.wall_time or 0.0) + wall
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(scene.output.gauges), 1, figsize=(7, 6), sharex=True)
    measured = []  # (x [m], mean H [m]) of the gauges that saw waves
    for k, (x, (t0, t1)) in enumerate(zip(scene.output.gauges, gauge_windows(scene))):
        n_l = (x - g.x0) / L
        heights = wave_heights(t, eta[:, k], t0, t1) if t1 > t0 else np.zeros(0)
        waves_in = len(heights)
        mean_h = float(np.mean(heights)) if waves_in else float("nan")
        if waves_in:
            measured.append((x, mean_h))
        err = mean_h / p.wave_height - 1.0
        target = "within 5 %" if n_l > 1.5 else ""
        rep.metrics.append(Metric(f"{tp}H at {n_l:.2f} L (x = {x:g} m) / H_target - 1, mean of "
                                  f"{waves_in} waves in t = [{t0:.1f}, {t1:.1f}] s",
                                  100 * err, "%", target,
                                  abs(err) <= 0.05 if target and waves_in else None))
        ax = axes[k]
        ax.plot(t, eta[:, k], lw=0.8, label=f"SPH, x = {x:g} m ({n_l:.0f} L)")
        ax.axvspan(t0, t1, color="0.9", label="window (incident waves)")
        for s in (+1, -1):
            ax.axhline(s * p.wave_height / 2, color="k", ls=":", lw=0.8)
        ax.set_ylabel("eta [m]")
        ax.legend(fontsize=7, loc="upper left")
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"Wave gauges, walls {treatment}, target H = {p.wave_height:g} m (dotted: +-H/2), "
                      f"T = {p.period:g} s, h = {depth:g} m, dx = {scene.resolution.dx:.3g} m",
                      fontsize=8)
    fig.tight_layout()
    rep.figures.append(out_dir / _tname("flume_gauges", treatment, ".png"))
    fig.savefig(rep.figures[-1], dpi=110)
    plt.close(fig)
    rep.metrics += _flume_decay(scene, measured, depth, L, tp)
    if treatment == TREATMENTS[0]:
        rep.metrics.append(Metric("h / dx", depth / scene.resolution.dx, "-"))
        rep.metrics.append(Metric("H / dx", p.wave_height / scene.resolution.dx, "-"))
    rep.notes.append(f"{treatment}: H/L = {p.wave_height / L:.4f}, kh = {2 * math.pi / L * depth:.3f}, "
                     f"paddle stroke S = {2 * paddle_motion(scene)[0]:.4f} m (Biesel), "
                     f"alpha = {scene.fluid.alpha:g}, {geometry.particle_counts(scene)['total']} "
                     f"particles, run in {run_dir} ({wall:.0f} s)")
    return rep


def _flume_decay(scene: Scene, measured: list, depth: float, L: float, tp: str) -> list[Metric]:
    """Why the waves shrink along the flume: the amplitude decay fitted over the gauges, as the
    viscosity that would cause it (Lamb's bulk decay), next to the viscosity Monaghan's
    artificial viscosity amounts to at this resolution and the one the 5 % target allows."""
    if len(measured) < 2:
        return []
    d = derived(scene)
    p, grav = scene.paddle, scene.fluid.g
    x, height = np.array(measured).T
    slope = float(np.polyfit(x, np.log(height), 1)[0])  # d ln H / dx [1/m]
    nu_av = physics.artificial_viscosity_nu(scene.fluid.alpha, d["c0"], d["cutoff"])
    l_av = waves.viscous_decay_length(nu_av, p.period, depth, grav)
    # nu is inversely proportional to the decay length: scale from the AV's
    out = [Metric(f"{tp}measured height ratio per wavelength, exp(L d ln H / dx) fitted over "
                  f"{len(x)} gauges", math.exp(slope * L), "-", "(>= 0.983 for the target)")]
    if slope < 0:
        out.append(Metric(f"{tp}equivalent viscosity of that decay (Lamb: H ~ exp(-2 nu k^2 x / "
                          "c_g))", nu_av * l_av * -slope, "m^2/s"))
    out.append(Metric(f"{tp}artificial viscosity as a shear viscosity, alpha c0 h_support / 8",
                      nu_av, "m^2/s"))
    out.append(Metric(f"{tp}its bulk decay alone: height ratio per wavelength",
                      math.exp(-L / l_av), "-"))
    x3 = 3.0 * L
    out.append(Metric(f"{tp}viscosity that loses 5 % over 3 L (the target at 3 L)",
                      nu_av * l_av * -math.log(0.95) / x3, "m^2/s"))
    return out


# ------------------------------------------------------------------------------------------
# seawall vs Goda: a non-breaking regular wave on the 1:20 slope
# ------------------------------------------------------------------------------------------

GODA_SMOOTH = 0.2  # s: running mean that removes the acoustic noise (2 depth / c0 ~ 0.13 s)
GODA_WET_THRESHOLD = 0.05  # kernel sum of a wet probe (reducer default 0.2; see goda_wall)


def goda_window(scene: Scene) -> tuple[float, float, float, float]:
    """(t_from, t_to [s], incident height at the wall [m], at the paddle [m]).

    The steady part of the wave train (after the ramp reaches 95 %) arrives at the wall at the
    group velocity (mean of paddle and wall depth); waves reflected by the wall and then by the
    paddle (a reflecting piston) return one round trip later.  The incident height follows
    from the paddle law (Biesel at the paddle depth) shoaled linearly to the wall depth,
    H_wall = H_paddle sqrt(c_g,paddle / c_g,wall)."""
    g, p = scene.geometry, scene.paddle
    A, omega = paddle_motion(scene)
    T = 2.0 * math.pi / omega
    h_pad = float(geometry.still_water_depth(scene, g.x0))
    h_wall = g.ds
    cg_pad, cg_wall = (waves.group_velocity(T, h, scene.fluid.g) for h in (h_pad, h_wall))
    H_pad = 2.0 * A * waves.piston_height_to_stroke(waves.wavenumber(T, h_pad, scene.fluid.g),
                                                    h_pad)
    travel = g.L / (0.5 * (cg_pad + cg_wall))
    ramp = p.t_start + math.log(1.0 / (1.0 - RAMP_FRACTION)) / -p.lam
    return (ramp + travel, min(scene.time.t_end, ramp + 3.0 * travel),
            H_pad * math.sqrt(cg_pad / cg_wall), H_pad)


def _running_mean(t: np.ndarray, p: np.ndarray, width: float) -> np.ndarray:
    """Running mean over `width` [s] along axis 0, NaN-aware: the mean of the wet (finite)
    samples in the window, NaN where fewer than half of them are wet."""
    n = max(1, int(round(width / float(np.median(np.diff(t))))))
    kernel = np.ones(n)
    wet = np.isfinite(p)
    conv = lambda a: np.apply_along_axis(  # noqa: E731
        lambda c: np.convolve(c, kernel, mode="same"), 0, a)
    count, total = conv(wet.astype(float)), conv(np.where(wet, p, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count >= 0.5 * n, total / count, np.nan)


def _at_still_water(z: np.ndarray, p: np.ndarray) -> np.ndarray:
    """p(t) at z = 0 [Pa], linear between the wet probes just below and above still water;
    NaN in frames where either is dry (the surface below z = 0: no wave pressure there)."""
    k = int(np.searchsorted(z, 0.0))
    lo, hi = p[:, k - 1], p[:, k]
    return lo + (hi - lo) * (0.0 - z[k - 1]) / (z[k] - z[k - 1])


def goda_wall(size: str, out_dir: Path, treatment: str = "lj+adami") -> CaseReport:
    dx, t_end = SIZES[size]["goda_wall"]
    scene = load_scene(scene_file("seawall_regular")).replace(
        {"resolution.dx": dx, "time.t_end": t_end, "walls.treatment": treatment,
         "output.snapshot_interval": 0.0, "output.restart_interval": 0.0})
    d = derived(scene)
    run_dir, wall = _run(scene, out_dir / _tname("goda_wall", treatment))
    # the default wet threshold (0.2) drops the probes within ~dx of the surface: at these dx
    # that is most of the crest; a non-breaking wave has no spray, so a lower one is safe
    res = read_results(reduce_run(run_dir, wet_threshold=GODA_WET_THRESHOLD))
    t0, t1, H_wall, H_pad = goda_window(scene)
    A, omega = paddle_motion(scene)
    T, h = 2.0 * math.pi / omega, scene.geometry.ds
    rho, g = scene.fluid.rho0, scene.fluid.g
    # no mound: d = h; breaking depth 5 H seaward on the 1:20 slope
    ref = waves.goda(wave_height=H_wall, period=T, depth=h, d=h,
                     depth_breaking=h + scene.geometry.slope * 5.0 * H_wall, rho=rho, g=g)
    t = np.asarray(res["wall/time"])
    z = np.asarray(res["wall/z"]) - d["y_swl"]          # height above still water
    p = np.asarray(res["wall/pressure_shepard"])          # NaN where the probe is dry
    wave_p = p - rho * g * np.maximum(-z, 0.0)[None, :]   # minus the still-water pressure
    sel = (t >= t0) & (t <= t1)
    smooth = _running_mean(t, wave_p, GODA_SMOOTH)
    p_swl_raw = float(np.nanmax(_at_still_water(z, wave_p)[sel]))
    p_swl = float(np.nanmax(_running_mean(t, _at_still_water(z, wave_p), GODA_SMOOTH)[sel]))
    rep = CaseReport("goda_wall", "Seawall vs Goda (2000): non-breaking regular wave on the "
                     "1:20 slope", "seawall_regular.toml", dx,
                     geometry.particle_counts(scene)["total"], wall, run_dir=run_dir)
    rep.metrics.append(Metric(f"max wave pressure at the still-water level / Goda p1, "
                              f"{GODA_SMOOTH:g} s running mean", p_swl / ref.p1, "-"))
    rep.metrics.append(Metric("the same, unfiltered", p_swl_raw / ref.p1, "-"))
    with warnings.catch_warnings():  # probes dry over the whole window stay NaN
        warnings.simplefilter("ignore", RuntimeWarning)
        profile = np.nanmax(smooth[sel], axis=0)
    goda_z = waves.goda_profile(z, ref, h)
    wet = (z >= -h) & (z <= ref.eta_star) & np.isfinite(profile)
    rms = float(np.sqrt(np.mean((profile[wet] - goda_z[wet]) ** 2)))
    rep.metrics.append(Metric("RMS of (max wave pressure profile - Goda profile) / p1 over "
                              "the bed .. eta*", rms / ref.p1, "-"))
    rep.notes.append(
        f"conditions: walls {treatment}, Shepard on the face; wave T = {T:.3g} s, incident "
        f"H = {H_pad:.3f} m at the paddle (Biesel, stroke {2 * A:.3f} m), {H_wall:.3f} m at the "
        f"wall (linear shoaling), depth {h:g} m at the wall (no mound: d = h); Goda p1 = "
        f"{ref.p1 / 1000:.3f} kPa, eta* = {ref.eta_star:.3f} m, alpha1 = {ref.alpha1:.3f}; "
        f"window t = [{t0:.1f}, {t1:.1f}] s (incident + once-reflected waves); "
        f"measured {p_swl / 1000:.3f} kPa ({p_swl_raw / 1000:.3f} kPa unfiltered)")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    ax.plot(profile / 1000, z, ".-", label=f"SPH max over the window ({GODA_SMOOTH:g} s mean)")
    zz = np.linspace(-h, ref.eta_star, 100)
    ax.plot(waves.goda_profile(zz, ref, h) / 1000, zz, "k-", label="Goda (2000)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("wave pressure p - rho g max(-z, 0) [kPa]")
    ax.set_ylabel("z above still water [m]")
    ax.set_ylim(-h - 0.2, ref.eta_star + 0.5)
    ax.set_title(f"Seawall, regular wave H = {H_wall:.2f} m, T = {T:.3g} s, dx = {dx:g} m",
                 fontsize=8)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    rep.figures.append(out_dir / "goda_wall_profile.png")
    fig.savefig(rep.figures[-1], dpi=110)
    plt.close(fig)
    return rep


# ------------------------------------------------------------------------------------------
# Goda (2000): the implementation against published check values
# ------------------------------------------------------------------------------------------

def goda_reference() -> CaseReport:
    rep = CaseReport("goda", "Goda (2000) p1 and linear wavelengths vs published checks",
                     "(no run)")
    rows = data_rows("deltares_goda_p1_check.csv")
    worst = 0.0
    for HD, Hsi, T, beta, hs, d, cota, rho, expected in rows:
        p = waves.goda(wave_height=HD, period=T, depth=hs, d=d, depth_breaking=hs + 5 * Hsi / cota,
                       beta_deg=beta, rho=rho, g=9.81)
        worst = max(worst, abs(p.p1 / 1000 - expected))
    rep.metrics.append(Metric("max |p1 - p1_ref| over 4 Deltares cases", worst, "kPa",
                              "<= 0.1 kPa", worst <= 0.1))
    worst_l = max(abs(waves.wavelength(T, h, g) - L)
                  for T, h, g, L in data_rows("deltares_goda_wavelength_check.csv"))
    rep.metrics.append(Metric("max |L - L_table| over 5 Goda table entries", worst_l, "m",
                              "<= 0.01 m (2 decimals)", worst_l <= 0.01))
    return rep


# ------------------------------------------------------------------------------------------
# the report
# ------------------------------------------------------------------------------------------

CASES = {"hydrostatic": hydrostatic, "front": dambreak_front, "p1": dambreak_p1,
         "flume": flume, "goda_wall": goda_wall}


def write_report(reports: list[CaseReport], path: Path, size: str) -> Path:
    lines = [f"# Validation report (size `{size}`)", "",
             "Regenerate: `seawall validate --size " + size + "`.", ""]
    for rep in reports:
        lines += [f"## {rep.title}", ""]
        facts = [f"scene `{rep.scene}`"]
        if rep.dx is not None:
            facts.append(f"dx = {rep.dx:g} m")
        if rep.particles is not None:
            facts.append(f"{rep.particles} particles")
        if rep.wall_time is not None:
            facts.append(f"wall time {rep.wall_time:.0f} s (run + reductions)")
        lines += [", ".join(facts), "", "| metric | value | target | met |", "| --- | --- | --- | --- |"]
        for m in rep.metrics:
            met = "" if m.passed is None else ("yes" if m.passed else "**no**")
            lines.append(f"| {m.name} | {m.value:.4g} {m.unit} | {m.target} | {met} |")
        lines.append("")
        lines += [f"- {n}" for n in rep.notes]
        lines += [f"![{f.stem}]({f.name})" for f in rep.figures]
        lines.append("")
    path.write_text("\n".join(lines) + "\n")
    return path


EARLIER_NOTE = "(from an earlier `seawall validate` call into this directory)"


def _summary(rep: CaseReport) -> dict:
    return {"title": rep.title, "scene": rep.scene, "dx": rep.dx, "particles": rep.particles,
            "wall_time_s": rep.wall_time, "metrics": [m.__dict__ for m in rep.metrics],
            "notes": rep.notes, "figures": [Path(f).name for f in rep.figures]}


def _from_summary(name: str, entry: dict, out_dir: Path) -> CaseReport | None:
    """A CaseReport of an earlier call's summary.json entry (None if that entry predates
    the title/scene/figures fields or a figure is gone)."""
    if not {"title", "scene", "figures"} <= set(entry):
        return None
    figures = [out_dir / f for f in entry["figures"]]
    if not all(f.is_file() for f in figures):
        return None
    return CaseReport(name, entry["title"], entry["scene"], entry["dx"], entry["particles"],
                      entry["wall_time_s"], [Metric(**m) for m in entry["metrics"]], figures,
                      notes=list(entry["notes"]))


def validate(size: str = "ci", out_dir: Path | str = "runs/validation",
             cases: tuple[str, ...] = tuple(CASES)) -> tuple[Path, list[CaseReport]]:
    """Run the cases at `size`, write report.md + PNGs + summary.json into out_dir.

    Cases not run by this call but in out_dir's summary.json from an earlier call at the same
    size stay in the report (marked as such): a full-size report can be built case by case."""
    if size not in SIZES:
        raise ValueError(f"size = {size!r} must be one of {sorted(SIZES)}")
    unknown = [c for c in cases if c not in CASES]
    if unknown:
        raise ValueError(f"unknown validation case(s) {unknown}; known: {sorted(CASES)}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    earlier = {}
    summary_path = out_dir / "summary.json"
    if summary_path.is_file():
        old = json.loads(summary_path.read_text())
        if old.get("_size") == size:
            earlier = {k: v for k, v in old.items() if k in CASES}
    reports = {}
    for name in CASES:
        if name in cases:
            start = time.perf_counter()
            rep = CASES[name](size, out_dir)
            rep.wall_time = time.perf_counter() - start
        elif name in earlier:
            rep = _from_summary(name, earlier[name], out_dir)
            if rep is None:
                continue
            if EARLIER_NOTE not in rep.notes:
                rep.notes.append(EARLIER_NOTE)
        else:
            continue
        reports[name] = rep
    reports = list(reports.values()) + [goda_reference()]
    summary = {"_size": size, **{r.name: _summary(r) for r in reports}}
    summary_path.write_text(json.dumps(summary, indent=2) + "\n")
    return write_report(reports, out_dir / "report.md", size), reports
