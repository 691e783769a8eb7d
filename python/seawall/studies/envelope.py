"""Stability envelope of the paper scene: `seawall bench envelope [--scheme NAME]`.

One-at-a-time sweeps around a coarse baseline of the paper scene (dx = 0.2 m, the first
T_END s of the paddle law, the scene's scheme or another one): paddle amplitude 0.5x..2x the
paper's, omega 5..15 rad/s, three dx levels, CFL from 0.1 to beyond the limit, Mach
0.05..0.2; the CFL and Mach of the baseline are the scheme's. Each cell is a real run with the run
guard (fix sph/guard) on: it is either stable, with its peak speed, density range, the atom
count kept (mass), the kinetic energy at the end over its peak and the density noise (peak
rms of rho/rho0 - 1 over the fluid, also above the hydrostatic part in units of the design
Mach number: what the guard's noise bound reads), or stopped, with the guard's cause and the
simulated time. Output: a CSV and a PNG map.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

from seawall.run.guards import hydrostatic_noise
from seawall.run.log import guard_summary, parse_thermo
from seawall.run.rundir import LOG
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, load_scene
from seawall.studies.harness import run_case
from seawall.studies.report import write_csv

BASE_DX = 0.2     # m
T_END = 8.0       # s: the paddle ramp reaches 55 % of its stroke
PAPER_A = 0.5     # m

SWEEPS = {
    "amplitude_factor": [0.5, 1.0, 1.5, 2.0],
    "omega": [5.0, 10.0, 15.0],
    "dx": [0.2, 0.14, 0.1],
    "cfl": [0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5],
    "mach": [0.05, 0.1, 0.2],
}
BASELINE = {"amplitude_factor": 1.0, "omega": 10.0, "dx": BASE_DX}
"""The baseline's scene values; its CFL and Mach numbers come from the scheme (baseline())."""


def paper_scene(scheme: str | None = None) -> Scene:
    """inputs/scenes/seawall_paper.toml, with `scheme` (None: the scene's own)."""
    scene = load_scene(repo_root() / "inputs" / "scenes" / "seawall_paper.toml")
    return scene if scheme is None else scene.replace({"scheme.name": scheme})


def baseline(scene: Scene) -> dict[str, float]:
    """The baseline cell's parameters for `scene` (paper_scene() with a scheme): its CFL and
    Mach numbers are the scene's."""
    return {**BASELINE, "cfl": scene.time.cfl, "mach": scene.fluid.mach}


@dataclass(frozen=True)
class Cell:
    """One cell of the map: a run of the baseline with one parameter changed (a CSV row)."""
    parameter: str
    value: float
    status: str              # "stable" or the guard cause (or "error")
    time: float              # s: end of the run, or when the guard fired
    max_speed: float         # m/s (stable cells; NaN otherwise)
    rho_min: float           # kg/m^3
    rho_max: float           # kg/m^3
    atoms_kept: float        # final / initial atom count (stable cells)
    ke_end_over_max: float   # kinetic energy at the end / its maximum (stable cells)
    noise_peak: float        # peak rms(rho/rho0 - 1) over the fluid (stable cells) [-]
    noise_excess_mach: float  # (noise_peak - g y_swl / c0^2) / design Mach [-]
    detail: str
    wall_time: float         # s
    c0_dt_over_h: float = math.nan  # the cell's acoustic Courant number c0 dt / h [-]


def cell_scene(parameter: str, value: float, t_end: float = T_END,
               scheme: str | None = None) -> Scene:
    scene = paper_scene(scheme)
    p = {**baseline(scene), parameter: value}
    return scene.replace({
        "resolution.dx": p["dx"], "time.t_end": t_end, "time.cfl": p["cfl"],
        "fluid.mach": p["mach"], "paddle.amplitude": PAPER_A * p["amplitude_factor"],
        "paddle.omega": p["omega"], "output.snapshot_interval": 0.0,
        "output.restart_interval": 0.0, "output.probe_rate": 20.0, "run.ranks": 1,
        # the envelope's verdicts are those of the default guard (0.5 c0), not of the paper
        # scene's bound for its paper-resolution paddle jets
        "guard.speed_over_c0": 0.5})


def run_cell(parameter: str, value: float, out_dir: Path, t_end: float = T_END,
             scheme: str | None = None) -> Cell:
    """Run one cell in out_dir/<parameter>_<value>: stable, with the guard's summary and the
    thermo's atoms and kinetic energy, or stopped, with the guard's cause."""
    scene = cell_scene(parameter, value, t_end, scheme)
    d = derived(scene)
    courant = d["c0"] * d["dt"] / d["h"]
    run_dir = out_dir / f"{parameter}_{value:g}"
    nan = math.nan
    out = run_case(scene, run_dir)
    if not out.ok:
        return Cell(parameter, value, out.status, out.t_reached, nan, nan, nan, nan, nan, nan,
                    nan, out.detail, out.wall_time, courant)
    log = (run_dir / LOG).read_text()
    seen = guard_summary(log)
    thermo = parse_thermo(log)[-1]
    atoms, ke = thermo["Atoms"], thermo["KinEng"]
    speed, rho_min, rho_max, noise = ((seen.max_speed, seen.rho_min, seen.rho_max,
                                       seen.noise_peak) if seen else (nan,) * 4)
    return Cell(parameter, value, "stable", float(thermo["Time"][-1]), speed, rho_min, rho_max,
                atoms[-1] / atoms[0], ke[-1] / max(ke), noise, noise_excess(scene, noise), "",
                out.wall_time, courant)


def noise_excess(scene: Scene, rms: float) -> float:
    """rms(rho/rho0 - 1) above the hydrostatic part (guards.hydrostatic_noise), in units of
    the design Mach number v_max / c0: what the guard's noise bound compares."""
    return (rms - hydrostatic_noise(scene)) / derived(scene)["mach"]


def envelope(out_dir: Path | str = "runs/envelope", *, workers: int = 2,
             t_end: float = T_END, sweeps: dict | None = None,
             scheme: str | None = None) -> tuple[Path, Path, list[Cell]]:
    """Run every cell (baseline once) with `scheme` (None: the paper scene's own), write
    envelope.csv and envelope.png into out_dir."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    sweeps = SWEEPS if sweeps is None else sweeps
    scene = paper_scene(scheme)
    base_p = baseline(scene)
    sweeps = {p: sorted(set(values) | {base_p[p]}) for p, values in sweeps.items()}
    jobs = [(p, v) for p, values in sweeps.items() for v in values
            if v != base_p[p] or p == "amplitude_factor"]  # the baseline once
    with ThreadPoolExecutor(max_workers=workers) as pool:
        cells = list(pool.map(lambda job: run_cell(job[0], job[1], out_dir, t_end, scheme),
                              jobs))
    base = next(c for c in cells if c.parameter == "amplitude_factor" and c.value == 1.0)
    for p in sweeps:
        if p != "amplitude_factor":
            cells.append(Cell(**{**asdict(base), "parameter": p, "value": base_p[p]}))
    cells.sort(key=lambda c: (list(sweeps).index(c.parameter), c.value))
    csv_path = write_csv(out_dir / "envelope.csv", cells)
    title = (f"Stability envelope, paper scene, scheme {scene.scheme.name}, "
             f"first {t_end:g} s\n(baseline dx {BASE_DX} m, CFL {base_p['cfl']:g}, Mach "
             f"{base_p['mach']:g}, A {PAPER_A} m, omega {base_p['omega']:g} rad/s)")
    return csv_path, plot_envelope(cells, out_dir / "envelope.png", title), cells


def read_cells(path: Path | str) -> list[Cell]:
    """The cells of an envelope.csv (write_csv's format; empty fields are NaN)."""
    import csv

    text = {"parameter", "status", "detail"}
    with open(path, newline="") as f:
        return [Cell(**{k: v if k in text else float(v) if v else math.nan
                        for k, v in row.items() if k in Cell.__dataclass_fields__})
                for row in csv.DictReader(f)]


def stable_courant(cells: list[Cell]) -> tuple[float, float]:
    """The CFL sweep's largest stable c0 dt / h and the smallest stopped one (NaN if none)."""
    row = [c for c in cells if c.parameter == "cfl"]
    ok = [c.c0_dt_over_h for c in row if c.status == "stable"]
    bad = [c.c0_dt_over_h for c in row if c.status != "stable"]
    return max(ok, default=math.nan), min(bad, default=math.nan)


def plot_envelope(cells: list[Cell], path: Path, title: str) -> Path:
    import matplotlib.pyplot as plt

    params = list(dict.fromkeys(c.parameter for c in cells))
    width = max(sum(c.parameter == p for c in cells) for p in params)
    fig, axes = plt.subplots(len(params), 1, figsize=(1.45 * width + 1.2,
                                                      1.3 * len(params) + 0.9))
    for ax, p in zip(axes, params):
        row = [c for c in cells if c.parameter == p]
        for k, c in enumerate(row):
            ok = c.status == "stable"
            ax.add_patch(plt.Rectangle((k, 0), 0.95, 1, color="#7fc97f" if ok else "#f0027f"))
            head = f"{p} {c.value:g}\nc0 dt/h {c.c0_dt_over_h:.3f}"
            text = (f"{head}\nstable\n|v| {c.max_speed:.0f} m/s\n"
                    f"noise {c.noise_excess_mach:.2f} Ma" if ok else
                    f"{head}\n{c.status}\nat {c.time:.2f} s")
            ax.text(k + 0.47, 0.5, text, ha="center", va="center", fontsize=7)
        ax.set_xlim(0, width + 0.05)
        ax.set_ylim(0, 1)
        ax.set_yticks([])
        ax.set_xticks([])
        ax.set_ylabel(p, rotation=0, ha="right", va="center", fontsize=8)
    fig.suptitle(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
