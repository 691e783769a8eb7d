"""The same scene on 1 and 2 MPI ranks reduces to the same wall pressures."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.pipeline import run_scene
from seawall.scene import load_scene
from testkit import SCENES

SMALL = SCENES / "seawall_small.toml"


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    scene = load_scene(SMALL).replace({"time.t_end": 1.0})
    out = {}
    for ranks in (1, 2):
        run = run_scene(scene, tmp_path_factory.mktemp(f"np{ranks}"), ranks=ranks, timeout=300)
        out[ranks] = (run.run_dir, read_results(reduce_run(run.run_dir)))
    return out


@pytest.mark.mpi
def test_two_ranks_really_split_the_fluid(reduced):
    log = (reduced[2][0] / "log.lammps").read_text()
    assert re.search(r"Loop time of \S+ on 2 procs", log)
    assert "Loop time of" in (reduced[1][0] / "log.lammps").read_text()


@pytest.mark.mpi
def test_wall_pressure_on_one_and_two_ranks(reduced):
    """seawall_small over 1 s on 1 and on 2 ranks (rcb-balanced, comm_style tiled).

    Measured: the reduced wall pressures are identical, every frame, probe and wet flag (the
    dumps agree in all their 9 significant digits; scripts/make_regression_reference.py found
    the same over 1.5 s). Two ranks sum each particle's neighbours in another order, a 1e-16
    relative difference per step; in this gentle flow it has not grown to the dumps' 9th
    digit after 1 s (a perturbation of 1e-5, the restart's in tests/test_resume.py, does not
    grow either over 0.75 s). The tolerances, 1e-4 on the time-mean force, 1e-3 of the peak
    force in every frame and 1e-3 on each probe's time-mean pressure, allow a rounding
    difference in the 9th digit of a dumped density (~2e-4 Pa) and far more growth than
    measured, and fail for any rank-dependent force (a pair missed or counted twice across
    the rank boundary changes the wall force by percent)."""
    a, b = reduced[1][1], reduced[2][1]
    np.testing.assert_array_equal(b["wall/step"], a["wall/step"])
    fa, fb = a["wall/force_shepard"], b["wall/force_shepard"]
    assert fa.size > 150 and fa.mean() > 100.0  # 200 Hz over 1 s, water on the wall
    assert abs(fb.mean() - fa.mean()) <= 1e-4 * abs(fa.mean())
    assert np.max(np.abs(fb - fa)) <= 1e-3 * np.abs(fa).max()
    wet = a["wall/valid"].any(axis=0) & b["wall/valid"].any(axis=0)
    assert wet.sum() >= 10
    ma = np.nanmean(a["wall/pressure_shepard"][:, wet], axis=0)
    mb = np.nanmean(b["wall/pressure_shepard"][:, wet], axis=0)
    np.testing.assert_allclose(mb, ma, rtol=1e-3, atol=0)
    assert np.mean(a["wall/valid"] == b["wall/valid"]) >= 0.999
