#!/usr/bin/env python3
"""Why the flume's waves shrink: the validation flume (inputs/scenes/flume_biesel.toml) at one
resolution with the wall treatment and the Mach number varied, each run reduced to the wave
heights at 1, 2, 3 wavelengths and the decay per wavelength fitted over them
(seawall.studies.validation's flume metrics). Monaghan's artificial viscosity acts like a shear
viscosity alpha c0 h / 8, so halving c0 (Mach 0.1 -> 0.2) halves it; a decay that does not
follow comes from elsewhere. Each --scheme (seawall.scene.schemes) runs with its own alpha, CFL
and integrator; --mach and --walls choose the variants run for every scheme.

    .venv/bin/python scripts/flume_damping.py [--dx 0.0333] [--scheme stock --scheme pc-ddt]
        [--walls lj lj+adami] [--mach 0.1 0.2] [--out runs/flume_damping]

Writes results/flume_damping.md (the table) next to the run directories' gauge plots.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from seawall.run.runtime import repo_root
from seawall.scene import derived
from seawall.scene.schemes import SCHEMES
from seawall.studies.harness import scene_changes
from seawall.studies.validation.common import SIZES, case_scene, tprefix
from seawall.studies.validation.flume import flume_case



def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dx", type=float, default=SIZES["ci"]["flume"][0],
                    help="particle spacing [m] (default: the ci flume's)")
    ap.add_argument("--scheme", action="append", choices=tuple(SCHEMES),
                    help="numerical scheme (repeatable; default stock)")
    ap.add_argument("--walls", nargs="+", default=["lj", "lj+adami"],
                    choices=("lj", "lj+adami"), help="wall treatments to run")
    ap.add_argument("--mach", type=float, nargs="+", default=[0.1, 0.2],
                    help="Mach numbers to run (c0 = max speed / Mach)")
    ap.add_argument("--t-end", type=float, help="simulated time [s] (default the scene's)")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="another scene field for every run, e.g. resolution.kernel=wendland")
    ap.add_argument("--out", type=Path, default=repo_root() / "runs" / "flume_damping")
    ap.add_argument("--results", type=Path, default=repo_root() / "results" / "flume_damping.md")
    args = ap.parse_args(argv)
    rows = []
    for scheme in args.scheme or ["stock"]:
        for treatment in args.walls:
            for mach in args.mach:
                rows.append(_variant(args, scheme, treatment, mach))
                print(rows[-1], flush=True)
    lines = ["# Flume wave damping against wall treatment and Mach number", "",
             f"`scripts/flume_damping.py --dx {args.dx:g}"
             + "".join(f" --scheme {s}" for s in args.scheme or ["stock"])
             + f" --walls {' '.join(args.walls)} --mach {' '.join(f'{m:g}' for m in args.mach)}"
             + (f" --t-end {args.t_end:g}" if args.t_end else "")
             + "".join(f" --set {item}" for item in args.set) + "` "
             f"({time.strftime('%Y-%m-%d %H:%M')}): inputs/scenes/flume_biesel.toml (h = 0.5 m, "
             "target H = 0.077 m, T = 1.6 s, L = 3.08 m); wave heights "
             "(mean of the incident waves) at 1, 2, 3 L relative to the target; the height ratio "
             "per wavelength fitted over the three gauges; the viscosity that decay amounts to "
             "(Lamb: H ~ exp(-2 nu k^2 x / c_g)) and the artificial viscosity's alpha c0 h / 8.",
             "", "| scheme | walls | alpha | Mach | c0 [m/s] | H/dx | "
             "H/H_target - 1 at 1, 2, 3 L [%] | ratio per L | equivalent nu [m^2/s] | "
             "alpha c0 h / 8 [m^2/s] | steps | wall time [s] |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for scheme, t, alpha, mach, c0, h_dx, hs, ratio, nu, nu_av, steps, wall in rows:
        lines.append(f"| {scheme} | {t} | {alpha:g} | {mach:g} | {c0:.3g} | {h_dx:.2g} | "
                     f"{', '.join(f'{h:.0f}' for h in hs)} | {ratio:.3f} | {nu:.3g} | "
                     f"{nu_av:.3g} | {steps} | {wall:.0f} |")
    args.results.write_text("\n".join(lines) + "\n")
    print(f"table: {args.results}")
    return 0


def _variant(args, scheme: str, treatment: str, mach: float) -> tuple:
    """Run one (scheme, walls, Mach) flume and return its table row."""
    changes = {"resolution.dx": args.dx, "walls.treatment": treatment, "scheme.name": scheme,
               "fluid.mach": mach}
    if args.t_end:
        changes["time.t_end"] = args.t_end
    changes.update(scene_changes(args.set))
    scene = case_scene("flume", "ci").replace(changes)
    tag = "".join(f"_{item.rpartition('.')[2]}" for item in args.set).replace("=", "")
    out = args.out / f"{scheme}_{treatment.replace('+', '_')}_mach{mach:g}{tag}"
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    rep = flume_case(None, scene, out, treatment)
    wall = time.perf_counter() - start
    tp = tprefix(treatment)

    def value(start: str) -> float:
        return next((m.value for m in rep.metrics if m.name.startswith(tp + start)),
                    float("nan"))

    heights = [m.value for m in rep.metrics if m.name.startswith(tp + "H at ")]
    d = derived(scene)
    steps = round(scene.time.t_end / d["dt"])
    return (scheme, treatment, scene.fluid.alpha, mach, d["c0"],
            scene.paddle.wave_height / args.dx, heights, value("measured height ratio"),
            value("equivalent viscosity"), value("artificial viscosity"), steps, wall)


if __name__ == "__main__":
    raise SystemExit(main())
