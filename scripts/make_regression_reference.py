#!/usr/bin/env python3
"""Regenerate tests/data/seawall_small_reference.json: run the regression scene on 1 and 2
ranks, reduce both, and store the 1-rank summary with the 1-vs-2-rank spread (which the test's
tolerances are based on). Run after a deliberate change of the physics or the reducer:
    .venv/bin/python scripts/make_regression_reference.py
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from seawall.reduce.reduction import reduce_run
from seawall.run.pipeline import run_scene
from seawall.run.provenance import versions
from seawall.scene import load_scene
from seawall.studies import regression

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "seawall_small_reference.json"


def main() -> None:
    scene = load_scene(ROOT / "inputs" / "scenes" / regression.REGRESSION_SCENE)
    scene = scene.replace({"time.t_end": regression.REGRESSION_T_END})
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for ranks in (1, 2):
            run = run_scene(scene, Path(tmp) / f"np{ranks}", ranks=ranks)
            out[ranks] = regression.summary(reduce_run(run.run_dir))
    spread = {k: abs(out[2][k] - out[1][k]) / max(abs(out[1][k]), 1e-12) for k in out[1]}
    OUT.write_text(json.dumps({"scene": regression.REGRESSION_SCENE,
                               "t_end": regression.REGRESSION_T_END,
                               "window": regression.WINDOW, "summary": out[1],
                               "relative_spread_1_vs_2_ranks": spread,
                               "versions": versions()}, indent=2) + "\n")
    print(OUT)
    for k, v in out[1].items():
        print(f"  {k:36s} {v:14.6g}   1-vs-2 ranks {spread[k]:.2e}")


if __name__ == "__main__":
    main()
