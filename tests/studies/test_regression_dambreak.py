"""Regression on stored dumps: the ci-size dam break's near-wall dump (tests/data/dambreak_p1,
cut to the fluid within reach of the P1 probe's kernel) must reduce to the stored P1 series.
A change of the reducer that moves P1 by more than TOLERANCE of its peak fails; regenerate
deliberately with `scripts/make_dambreak_reference.py --reuse`."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from testkit import DATA as TEST_DATA

DATA = TEST_DATA / "dambreak_p1"
REFERENCE = json.loads((DATA / "p1_reference.json").read_text())
# the dump holds 9 significant digits and the reduction is deterministic: a faithful reducer
# reproduces the series to rounding; 1e-6 of the peak leaves room for summation order only
TOLERANCE = 1e-6


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    return read_results(reduce_run(DATA, tmp_path_factory.mktemp("p1") / "results.h5"))


def test_the_stored_dump_set_is_small():
    assert sum(f.stat().st_size for f in DATA.iterdir()) < 500_000


def test_frames_and_wet_flags_are_unchanged(reduced):
    assert np.array_equal(reduced["wall/time"], np.array(REFERENCE["time"]))
    assert np.array_equal(reduced["wall/valid"][:, 0].astype(int), np.array(REFERENCE["valid"]))
    assert sum(REFERENCE["valid"]) > 0.5 * len(REFERENCE["valid"])  # the probe is mostly wet


@pytest.mark.parametrize("estimator", ["pressure_shepard", "pressure_alpha"])
def test_p1_series_reproduces_the_reference(reduced, estimator):
    ref = np.array(REFERENCE[estimator])
    wet = np.array(REFERENCE["valid"], dtype=bool)
    got = reduced[f"wall/{estimator}"][:, 0]
    peak = float(np.max(ref[wet]))
    assert peak > 1000.0  # Pa: the impact is in the set (rho g H = 5.9 kPa)
    assert np.max(np.abs(got[wet] - ref[wet])) <= TOLERANCE * peak
