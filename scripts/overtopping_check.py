#!/usr/bin/env python3
"""The overtopping validation case's metrics for one run made by hand: EurOtop's q and its
90 % band from the run's own incident waves (the three-gauge split at the wall) against the
particles that came over the crest, exactly as `seawall validate --case overtopping`
computes them for its flumes (seawall.studies.validation.overtopping.flume_metrics), e.g.
for one flume at a dx the validation sizes do not hold.

    .venv/bin/python scripts/overtopping_check.py RUN_DIR [--out FILE.md]

RUN_DIR must be reduced (`seawall run SCENE --reduce`, or `seawall reduce RUN_DIR`). The
formula (the foreshore's eq. 7.5/7.7/7.8 or eq. 7.1 without) follows the scene: a bed slope
in front of the wall is a foreshore.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from seawall.io.results import read_results
from seawall.scene import scene_from_dict
from seawall.studies.validation.overtopping import flume_metrics


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", type=Path)
    ap.add_argument("--out", type=Path, help="also write the table to this Markdown file")
    args = ap.parse_args()
    scene = scene_from_dict(json.loads((args.run_dir / "run.json").read_text())["scene"])
    foreshore = scene.geometry.slope > 0.0
    label = "impulsive" if foreshore else "non-impulsive"
    metrics, note, _ = flume_metrics(scene, read_results(args.run_dir / "results.h5"), label,
                                     foreshore)
    lines = [f"# Overtopping of {args.run_dir} ({scene.name}, dx = {scene.resolution.dx:g} m, "
             f"scheme {scene.scheme.name})", "",
             f"`scripts/overtopping_check.py {args.run_dir}`", "",
             "| metric | value | target | met |", "| --- | --- | --- | --- |"]
    for m in metrics:
        met = "" if m.passed is None else ("yes" if m.passed else "**no**")
        lines.append(f"| {m.name} | {m.value:.4g} {m.unit} | {m.target or ''} | {met} |")
    lines += ["", f"- {note}"]
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
