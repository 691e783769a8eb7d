"""Regression on dumps: the miniature seawall scene, run, reduced, compared with stored numbers.

Reference: tests/data/seawall_small_reference.json, written by
scripts/make_regression_reference.py (which also records the 1-vs-2-rank spread: 0 at the
dumps' 9 significant digits over these 1.5 s). Tolerances: 0.5 % on window means and 2 % on
window maxima. Summation-order noise is far below that; a change in the kernel, its
normalisation, the particle volume, alpha_cut, the EOS or the boundary force moves these
figures by several % and fails the test, as it should: regenerate the reference only for a
deliberate change, and say so in the commit.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from seawall.io.results import check_layout, read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.pipeline import run_scene
from seawall.scene import load_scene
from seawall.studies import regression
from testkit import ROOT

REFERENCE = json.loads((ROOT / "tests" / "data" / "seawall_small_reference.json").read_text())
MEAN_TOL, MAX_TOL = 0.005, 0.02


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    scene = load_scene(ROOT / "inputs" / "scenes" / REFERENCE["scene"])
    scene = scene.replace({"time.t_end": REFERENCE["t_end"]})
    run = run_scene(scene, tmp_path_factory.mktemp("small"), ranks=1)
    return run.run_dir, reduce_run(run.run_dir)


def test_results_file_has_the_layout(reduced):
    run_dir, h5 = reduced
    assert check_layout(h5) == []
    res = read_results(h5)
    assert res.scene["name"] == "seawall_small"
    assert res.versions["lammps"] == "2025.7.22.4.0"
    assert res.units["wall/pressure_shepard"] == "Pa" and res.units["wall/force_shepard"] == "N/m"
    assert res["wall/pressure_shepard"].shape == (len(res["wall/time"]), len(res["wall/z"]))
    assert len(res["surface/time"]) >= 3  # snapshots every 0.5 s
    assert (run_dir / "run.json").is_file() and (run_dir / "resolved.vars").is_file()


@pytest.mark.parametrize("name", [k for k in REFERENCE["summary"] if k != "n_frames"])
def test_summary_matches_reference(reduced, name):
    got = regression.summary(reduced[1], tuple(REFERENCE["window"]))
    assert got["n_frames"] == REFERENCE["summary"]["n_frames"]
    tol = MAX_TOL if name.endswith("_max") else MEAN_TOL
    assert got[name] == pytest.approx(REFERENCE["summary"][name], rel=tol), name
