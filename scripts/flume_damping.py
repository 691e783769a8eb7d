#!/usr/bin/env python3
"""Why the flume's waves shrink: the validation flume (inputs/scenes/flume_biesel.toml) at one
resolution with the wall treatment and the Mach number varied, each run reduced to the wave
heights at 1, 2, 3 wavelengths and the decay per wavelength fitted over them
(seawall.studies.validation's flume metrics). Monaghan's artificial viscosity acts like a shear
viscosity alpha c0 h / 8, so halving c0 (Mach 0.1 -> 0.2) halves it; a decay that does not
follow comes from elsewhere.

    .venv/bin/python scripts/flume_damping.py [--dx 0.0333] [--out runs/flume_damping]

Writes results/flume_damping.md (the table) next to the run directories' gauge plots.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from seawall.run.runtime import repo_root
from seawall.scene import derived
from seawall.studies.validation.common import SIZES, case_scene, tprefix
from seawall.studies.validation.flume import flume_case

VARIANTS = (  # (walls.treatment, fluid.mach)
    ("lj", 0.1), ("lj", 0.2), ("lj+adami", 0.1), ("lj+adami", 0.2))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dx", type=float, default=SIZES["ci"]["flume"][0],
                    help="particle spacing [m] (default: the ci flume's)")
    ap.add_argument("--out", type=Path, default=repo_root() / "runs" / "flume_damping")
    ap.add_argument("--results", type=Path, default=repo_root() / "results" / "flume_damping.md")
    args = ap.parse_args(argv)
    rows = []
    for treatment, mach in VARIANTS:
        scene = case_scene("flume", "flume_biesel", "ci").replace(
            {"resolution.dx": args.dx, "walls.treatment": treatment, "fluid.mach": mach})
        out = args.out / f"{treatment.replace('+', '_')}_mach{mach:g}"
        out.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        rep = flume_case(None, scene, out, treatment)
        wall = time.perf_counter() - start
        tp = tprefix(treatment)

        def value(start: str) -> float:
            return next((m.value for m in rep.metrics if m.name.startswith(tp + start)),
                        float("nan"))

        heights = [m.value for m in rep.metrics if m.name.startswith(tp + "H at ")]
        rows.append((treatment, mach, derived(scene)["c0"], heights,
                     value("measured height ratio"), value("equivalent viscosity"),
                     value("artificial viscosity"), wall))
        print(rows[-1], flush=True)
    lines = ["# Flume wave damping against wall treatment and Mach number", "",
             f"`scripts/flume_damping.py --dx {args.dx:g}` "
             f"({time.strftime('%Y-%m-%d %H:%M')}): inputs/scenes/flume_biesel.toml (h = 0.5 m, "
             "target H = 0.077 m, T = 1.6 s, L = 3.08 m) for 15 s, alpha = 0.1; wave heights "
             "(mean of the incident waves) at 1, 2, 3 L relative to the target; the height ratio "
             "per wavelength fitted over the three gauges; the viscosity that decay amounts to "
             "(Lamb: H ~ exp(-2 nu k^2 x / c_g)) and the artificial viscosity's alpha c0 h / 8.",
             "", "| walls | Mach | c0 [m/s] | H/H_target - 1 at 1, 2, 3 L [%] | ratio per L | "
             "equivalent nu [m^2/s] | alpha c0 h / 8 [m^2/s] | wall time [s] |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for t, mach, c0, hs, ratio, nu, nu_av, wall in rows:
        lines.append(f"| {t} | {mach:g} | {c0:.3g} | {', '.join(f'{h:.0f}' for h in hs)} | "
                     f"{ratio:.3f} | {nu:.3g} | {nu_av:.3g} | {wall:.0f} |")
    args.results.write_text("\n".join(lines) + "\n")
    print(f"table: {args.results}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
