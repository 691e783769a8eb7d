#!/usr/bin/env python3
"""Regenerate tests/data/dambreak_p1/: the near-wall dump of the ci-size dam break (Buchner
P1, dx = 0.02 m, 1.8 s, walls lj) cut to the fluid that can reach the P1 probe's kernel (|y -
0.16| <= 2h + dx) and gzipped, its run.json, and the P1 series the reducer gives for it
(p1_reference.json), which tests/test_regression_dambreak.py must reproduce. Run after a
deliberate change of the physics (a new run) or of the reducer (--reuse: keep the dump, only
re-reduce):
    .venv/bin/python scripts/make_dambreak_reference.py [--reuse]
"""

from __future__ import annotations

import argparse
import gzip
import json
import shutil
import tempfile
from pathlib import Path

import numpy as np

from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.pipeline import run_scene
from seawall.run.provenance import versions
from seawall.run.rundir import WALL_DUMP
from seawall.studies.validation import case_scene

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "dambreak_p1"


def cut_dump(src: Path, dst: Path, y_lo: float, y_hi: float) -> int:
    """Copy the frames of `src` to gzipped `dst` keeping the atom lines with y_lo <= y <= y_hi
    (the header's atom count adjusted); returns the number of frames."""
    lines = src.read_text().splitlines(keepends=True)
    out, i, frames = [], 0, 0
    while i < len(lines):
        assert lines[i].startswith("ITEM: TIMESTEP"), lines[i]
        step, n = lines[i + 1], int(lines[i + 3])
        box = lines[i + 4:i + 8]
        cols = lines[i + 8].split()[2:]
        iy = cols.index("y")
        atoms = [a for a in lines[i + 9:i + 9 + n] if y_lo <= float(a.split()[iy]) <= y_hi]
        out += ["ITEM: TIMESTEP\n", step, "ITEM: NUMBER OF ATOMS\n", f"{len(atoms)}\n", *box,
                lines[i + 8], *atoms]
        i += 9 + n
        frames += 1
    with gzip.open(dst, "wt") as fh:
        fh.writelines(out)
    return frames


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="keep the stored dump, re-reduce only")
    args = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if not args.reuse:
        scene = case_scene("p1", "ci")
        with tempfile.TemporaryDirectory() as tmp:
            run = run_scene(scene, Path(tmp) / "run", ranks=1)
            meta = json.loads((run.run_dir / "run.json").read_text())
            d = meta["derived"]
            reach = 2.0 * d["h"] + d["dx"]
            (y,) = d["probe_heights"]
            frames = cut_dump(run.run_dir / WALL_DUMP, OUT / (WALL_DUMP + ".gz"),
                              y - reach, y + reach)
            shutil.copy(run.run_dir / "run.json", OUT / "run.json")
        print(f"{frames} frames -> {OUT / (WALL_DUMP + '.gz')}")
    with tempfile.TemporaryDirectory() as tmp:
        res = read_results(reduce_run(OUT, Path(tmp) / "results.h5"))
        ref = {"time": res["wall/time"].tolist(),
               "pressure_shepard": np.nan_to_num(res["wall/pressure_shepard"][:, 0],
                                                 nan=-1.0).tolist(),
               "pressure_alpha": np.nan_to_num(res["wall/pressure_alpha"][:, 0],
                                               nan=-1.0).tolist(),
               "valid": res["wall/valid"][:, 0].astype(int).tolist(),
               "note": "dry probe (valid 0): pressures stored as -1",
               "versions": versions()}
    (OUT / "p1_reference.json").write_text(json.dumps(ref) + "\n")
    print(OUT / "p1_reference.json")


if __name__ == "__main__":
    main()
