#!/usr/bin/env python3
"""Do two runs of one sea-state scene (e.g. on 1 and on 2 MPI ranks) give the same design
numbers within their sampling error? For each reduced run directory: the mean overtopping q
over the steady sea state at the wall (seawall.studies.validation.sea_state.windows) with
its Poisson error q / sqrt(N), N the particles that came over in the window, and F_1/250
(seawall.reduce.impacts.f_one_in, the run's wave peaks) with its bootstrap error over those
waves (f_one_in_spread); then the difference of the two runs in units of their combined
error, sqrt(s1^2 + s2^2).

    .venv/bin/python scripts/design_reproducibility.py RUN_A RUN_B [--out FILE.md]

A run diverges from another at round-off (the sum order of 2 ranks) and an irregular sea's
impacts are chaotic, so the two runs are two samples of the same sea state: they agree when
the difference is within about 2 combined errors.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.reduce.impacts import f_one_in, f_one_in_spread
from seawall.scene import scene_from_dict
from seawall.studies.validation.sea_state import windows


def design_numbers(run_dir: Path) -> dict:
    """q [l/s/m] and its error, N, F_1/250 [kN/m] and its error, the number of waves."""
    scene = scene_from_dict(json.loads((run_dir / "run.json").read_text())["scene"])
    res = read_results(run_dir / "results.h5")
    t0, t1 = windows(scene)["toe"]
    t, count = np.asarray(res["overtopping/time"]), np.asarray(res["overtopping/count"])
    n = float(np.interp(t1, t, count) - np.interp(t0, t, count))
    q = 1e3 * n * scene.resolution.dx ** 2 / (t1 - t0)
    peaks, fs = np.asarray(res["impacts/peak_force"]), float(res["impacts/f_static"])
    f, method = f_one_in(peaks, fs)
    return {"q": q, "q_err": q / math.sqrt(n) if n > 0 else math.nan, "n": n,
            "F": 1e-3 * f, "F_err": 1e-3 * f_one_in_spread(peaks, fs), "waves": peaks.size,
            "method": method, "window": (t0, t1)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs=2, type=Path, help="two reduced run directories")
    ap.add_argument("--out", type=Path, help="also write the table to this Markdown file")
    args = ap.parse_args()
    a, b = (design_numbers(r) for r in args.runs)
    z = lambda k: abs(a[k] - b[k]) / math.hypot(a[f"{k}_err"], b[f"{k}_err"])  # noqa: E731
    lines = ["| run | window [s] | q [l/s/m] (N) | F_1/250 [kN/m] (waves, estimator) |",
             "| --- | --- | --- | --- |"]
    for run, d in zip(args.runs, (a, b)):
        lines.append(f"| {run} | {d['window'][0]:.1f}-{d['window'][1]:.1f} | {d['q']:.3g} "
                     f"+- {d['q_err']:.2g} ({d['n']:.0f}) | {d['F']:.4g} +- {d['F_err']:.2g} "
                     f"({d['waves']}, {d['method']}) |")
    lines.append(f"| difference / combined error | | {z('q'):.2f} | {z('F'):.2f} |")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        args.out.write_text(text)


if __name__ == "__main__":
    main()
