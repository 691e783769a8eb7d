#!/usr/bin/env python3
"""The Buchner P1 dam break (seawall validate's p1 case) with one scheme and variants of its
numerical fields, side by side: first rise, plateau and scatter of the Shepard probe on the
wall face (the metrics and targets of docs/validation.md), steps and wall time.

    .venv/bin/python scripts/p1_variants.py [--size ci] [--scheme pc-ddt]
        [--variant NAME FIELD=VALUE ...] [--out runs/p1_variants] [--results FILE]

Without --variant: the scheme as it is, the Wendland C2 kernel at h/dx 2, alpha 0.05, Mach 0.2
and CFL 0.1. Writes results/scheme/p1_variants_<size>.md.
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
from seawall.studies.validation.dambreak import p1_case

VARIANTS = {
    "as is": {},
    "Wendland, h/dx 2": {"resolution.kernel": "wendland", "resolution.h_over_dx": 2.0},
    "alpha 0.05": {"fluid.alpha": 0.05},
    "Mach 0.2": {"fluid.mach": 0.2},
    "CFL 0.1": {"time.cfl": 0.1},
}
ESTIMATOR = "Shepard, 0 h from the face"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", choices=tuple(SIZES), default="ci")
    ap.add_argument("--scheme", choices=tuple(SCHEMES), default="pc-ddt")
    ap.add_argument("--variant", nargs="+", action="append", metavar="NAME FIELD=VALUE",
                    help="a variant: its name, then the scene fields it sets (repeatable)")
    ap.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                    help="a scene field for every variant, e.g. geometry.wall_height=2.4")
    ap.add_argument("--out", type=Path, default=repo_root() / "runs" / "p1_variants")
    ap.add_argument("--results", type=Path)
    args = ap.parse_args(argv)
    variants = VARIANTS if not args.variant else {
        v[0]: scene_changes(v[1:])
        for v in args.variant}
    common = scene_changes(args.set)
    rows = []
    for name, changes in variants.items():
        base = case_scene("p1", args.size, scheme=args.scheme)
        base = base.replace(common) if common else base
        scene = base.replace(changes) if changes else base
        h = scene.resolution.h_over_dx * scene.resolution.dx
        scene = scene.replace({"output.probe_band": 2.0 * h + scene.resolution.dx})
        treatment = scene.walls.treatment
        out = args.out / args.size / name.replace(" ", "_").replace(",", "").replace("/", "")
        out.mkdir(parents=True, exist_ok=True)
        start = time.perf_counter()
        rep = p1_case(None, scene, out, treatment)
        wall = time.perf_counter() - start
        got = {m.name.split(",")[0].replace(tprefix(treatment), ""): m.value
               for m in rep.metrics if m.name.endswith(ESTIMATOR)}
        steps = round(scene.time.t_end / derived(scene)["dt"])
        rows.append((name, changes, got, steps, wall))
        print(rows[-1], flush=True)
    results = args.results or (repo_root() / "results" / "scheme" /
                               f"p1_variants_{args.size}.md")
    lines = [f"# Buchner P1 with scheme {args.scheme}: variants ({args.size} size)", "",
             f"`scripts/p1_variants.py --size {args.size} --scheme {args.scheme}"
             + "".join(f" --set {item}" for item in args.set)
             + "".join(f" --variant '{n}' " + " ".join(f"{k}={v}" for k, v in c.items())
                       for n, c in variants.items() if args.variant) + "` "
             f"({time.strftime('%Y-%m-%d %H:%M')}), dx = {SIZES[args.size]['p1'][0]} m, one "
             f"rank; the {ESTIMATOR} (docs/validation.md: first rise above 0.3 rho g H within "
             "3 %, plateau mean over t sqrt(g/H) 3.5-5.3 within 10 %, scatter about the 0.2 "
             "running mean <= 0.1 rho g H).", "",
             "| variant | fields | first rise error [%] | plateau error [%] | "
             "scatter [rho g H] | steps | wall time [s] |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for name, changes, got, steps, wall in rows:
        fields = ", ".join(f"{k} = {v}" for k, v in changes.items()) or "-"

        def pick(start: str) -> float:
            return next((v for k, v in got.items() if k.startswith(start)), float("nan"))

        lines.append(f"| {name} | {fields} | {pick('first rise'):.1f} | "
                     f"{pick('plateau mean'):.1f} | {pick('plateau scatter'):.3f} | {steps} | "
                     f"{wall:.0f} |")
    results.write_text("\n".join(lines) + "\n")
    print(f"table: {results}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
