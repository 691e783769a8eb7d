"""Schemes side by side on the paper scene: `seawall bench schemes`.

The paper scene (inputs/scenes/seawall_paper.toml) at one dx, run whole with each scheme, and
what a scheme changes in the answers an engineer reads:

- the wall pressure's acoustic noise: the rms over the wet samples of every probe of the
  pressure minus its NOISE_WINDOW running mean, from NOISE_FROM s on (the standing sound
  waves of a weakly compressible fluid ring at c0 / (2 depth), a few Hz: the running mean
  keeps the waves' own pressure, which changes over seconds);
- the water's largest stand-off from the paddle face (/paddle_gap), in m and in dx;
- the peak horizontal force on the wall and its 0.5 s running mean's peak;
- the steps and the wall time; with `t_end` shorter than the scene's (a cost probe: the
  first seconds only, not reduced), the loop's steps per second and the scene's whole run at
  that rate.

Each run is a CaseReport; the report is results/scheme/paper_scene.md with Fig. 6 and 7 of
each run beside it.
"""

from __future__ import annotations

import math
import shutil
import time
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.reduce.figures import plot_run
from seawall.reduce.reduction import reduce_run
from seawall.run.log import last_timing
from seawall.run.rundir import FIGURE_FILES, LOG
from seawall.scene import Scene, derived, geometry, load_scene
from seawall.studies.harness import CaseReport, run_case, running_mean
from seawall.studies.report import Markdown, case_section
from seawall.studies.validation.common import scene_file

__all__ = ["NOISE_FROM", "NOISE_WINDOW", "SCHEMES_COMPARED", "WHOLE_RUN", "compare", "noise",
           "run_scheme"]

SCHEMES_COMPARED = ("paper", "pc-ddt")
NOISE_WINDOW = 0.5   # s
NOISE_FROM = 5.0     # s: after the paddle's start-up
NOISE_TARGET = 5.0   # the new default's noise at most 1/5 of the paper scheme's
WHOLE_RUN = "the whole run at this rate (the first seconds' rate: a lower bound)"
"""A cost probe's metric: the scene's whole run at the probe's loop rate [min]."""


def noise(t: np.ndarray, p: np.ndarray, *, t_from: float = NOISE_FROM,
          window: float = NOISE_WINDOW) -> float:
    """rms [Pa] over the wet samples (finite p) at t >= t_from of p minus its running mean
    over `window` s (of the samples from t_from on); p [time, probe] (NaN: a dry probe)."""
    keep = t >= t_from
    t, p = t[keep], p[keep]
    if t.size < 2:  # a run that ends before t_from (a cost probe)
        return math.nan
    dev = p - running_mean(t, p, window)
    dev = dev[np.isfinite(dev)]
    return float(np.sqrt(np.mean(dev * dev))) if dev.size else math.nan


def _paddle_stand_off(res) -> float:
    """The largest gap [m] between the paddle face and the water in any band and snapshot."""
    if not res.present.get("paddle_gap", False) or res["paddle_gap/gap"].size == 0:
        return math.nan
    gap = res["paddle_gap/gap"]
    return float(np.nanmax(gap)) if np.isfinite(gap).any() else math.nan


def run_scheme(scene: Scene, name: str, out_dir: Path, t_end: float | None = None) -> CaseReport:
    """Run `scene` with scheme `name` in out_dir/<name>, reduce and plot it; its report. With
    `t_end` the run stops there, and the report extrapolates the loop's rate to the scene's
    whole run (set-up not included)."""
    scene = scene.replace({"scheme.name": name})
    n_whole = derived(scene)["n_steps"]
    if t_end is not None:
        scene = scene.replace({"time.t_end": float(t_end)})
    d = derived(scene)
    run_dir = Path(out_dir) / name
    start = time.perf_counter()
    outcome = run_case(scene, run_dir)
    rep = CaseReport(name, f"scheme `{name}`", "seawall_paper.toml", scene.resolution.dx,
                     geometry.particle_counts(scene)["total"], run_dir=run_dir)
    rep.add("LAMMPS wall time", outcome.wall_time, "s")
    rep.add("steps", d["n_steps"], "-")
    rep.add("time step", d["dt"], "s")
    rep.add("c0 dt / h", d["c0"] * d["dt"] / d["h"], "-")
    rep.add("simulated time reached", outcome.t_reached, "s", f"= {scene.time.t_end:g} s",
            outcome.ok)
    if not outcome.ok:
        rep.notes.append(f"stopped: {outcome.status}: {outcome.detail}")
    if t_end is not None and outcome.ok:
        rate = last_timing(run_dir / LOG).steps_per_s
        rep.add("loop rate", rate, "steps/s")
        rep.add(f"steps of the whole {n_whole * d['dt']:.3g} s run", n_whole, "-")
        rep.add(WHOLE_RUN, n_whole / rate / 60.0, "min")
    # a cost probe's first seconds hold no answer to reduce (the noise counts from NOISE_FROM)
    if t_end is not None or not (run_dir / "dump.wall.lammpstrj").is_file():
        rep.wall_time = time.perf_counter() - start
        return rep
    res = read_results(reduce_run(run_dir))
    rho_g_h = scene.fluid.rho0 * scene.fluid.g * scene.geometry.ds
    t, p = res["wall/time"], res["wall/pressure_shepard"]
    rms = noise(t, p)
    rep.add(f"wall-pressure noise: rms of p - its {NOISE_WINDOW:g} s running mean, t >= "
            f"{NOISE_FROM:g} s", rms / 1e3, "kPa")
    rep.add("the same / rho g ds", rms / rho_g_h, "-")
    force = res["wall/force_shepard"]
    rep.add("peak horizontal force on the wall", float(np.nanmax(force)) / 1e3, "kN/m")
    smooth = running_mean(t, force, NOISE_WINDOW)
    peak = float(np.nanmax(smooth)) if np.isfinite(smooth).any() else math.nan
    rep.add(f"peak of its {NOISE_WINDOW:g} s running mean", peak / 1e3,
            "kN/m")
    gap = _paddle_stand_off(res)
    rep.add("largest stand-off of the water from the paddle face", gap, "m")
    rep.add("the same / dx", gap / scene.resolution.dx, "-")
    for png in plot_run(run_dir):
        if png.name in (FIGURE_FILES["fig6"], FIGURE_FILES["fig7"]):
            rep.figures.append(png)
    rep.wall_time = time.perf_counter() - start
    return rep


def compare(dx: float = 0.1, *, out_dir: Path | str = "runs/schemes",
            results: Path | str = "results/scheme", ranks: int = 2,
            schemes: tuple[str, ...] = SCHEMES_COMPARED, t_end: float | None = None) -> Path:
    """Run the paper scene at `dx` with each scheme and write
    results/paper_scene_dx<dx>.md; with `t_end` (a cost probe) only the first t_end s, to
    results/paper_scene_dx<dx>_t<t_end>.md."""
    base = load_scene(scene_file("seawall_paper")).replace(
        {"resolution.dx": float(dx), "run.ranks": int(ranks)})
    out_dir, results = Path(out_dir), Path(results)
    results.mkdir(parents=True, exist_ok=True)
    tag = f"dx{dx:g}" + ("" if t_end is None else f"_t{t_end:g}")
    reports = [run_scheme(base, name, out_dir / tag, t_end) for name in schemes]
    option = "" if t_end is None else f" --t-end {t_end:g}"
    doc = Markdown(f"# The paper scene with the schemes {', '.join(schemes)} (dx = {dx:g} m"
                   + ("" if t_end is None else f", the first {t_end:g} s") + ")", "",
                   f"Regenerate: `seawall bench schemes --dx {dx:g}{option} --schemes "
                   f"{' '.join(schemes)} --np {ranks}` "
                   f"({time.strftime('%Y-%m-%d %H:%M')}, {ranks} MPI ranks; the scheme "
                   "definitions: `python/seawall/scene/schemes.py`).", "")
    if t_end is not None:
        _cost_ratios(doc, reports)
    first, last = reports[0].values(), reports[-1].values()
    key = next((k for k in first if k.startswith("wall-pressure noise")), None)
    if key in last and last[key] > 0:
        ratio = first[key] / last[key]
        doc.add(f"Wall-pressure noise, `{schemes[0]}` / `{schemes[-1]}`: **{ratio:.3g}x** "
                f"(target >= {NOISE_TARGET:g}x: {'met' if ratio >= NOISE_TARGET else 'missed'})."
                , "")
    for rep in reports:
        copies = []
        for png in rep.figures:
            dest = results / f"paper_scene_{tag}_{rep.name}_{png.name}"
            shutil.copyfile(png, dest)
            copies.append(dest)
        rep.figures = copies
        case_section(doc, rep)
    return doc.write(results / f"paper_scene_{tag}.md")


def _cost_ratios(doc: Markdown, reports: list[CaseReport]) -> None:
    """The whole run's time at each scheme's probe rate, as a ratio to the first scheme's."""
    base = reports[0].values().get(WHOLE_RUN)
    rows = [f"| `{r.name}` | {r.values()[WHOLE_RUN]:.0f} | {base / r.values()[WHOLE_RUN]:.2f} |"
            for r in reports if WHOLE_RUN in r.values() and base]
    if rows:
        doc.add("| scheme | whole run at the probe's rate [min] | faster than "
                f"`{reports[0].name}` |", "| --- | --- | --- |", *rows, "")
