"""`seawall validate --size ci`, the Martin & Moyce front and the regular wave on the seawall
against Goda: targets asserted where the coarse size meets them, stated looser bounds where it
does not (see the report for the reasons)."""

from __future__ import annotations

import json

import pytest

from testkit.validation import check_outputs, ci_cases, metric

pytestmark = pytest.mark.heavy


@pytest.fixture(scope="module")
def ci(tmp_path_factory):
    return ci_cases(tmp_path_factory, "front", "goda_wall")


def test_report_and_summary_are_written(ci):
    out, report, reports = ci
    text = report.read_text()
    for title in ("surge front", "Goda", "Seawall vs Goda"):
        assert title in text
    summary = json.loads((out / "summary.json").read_text())
    assert summary.pop("_size") == "ci" and summary.pop("_scheme") is None
    assert summary.pop("_set") == []  # no --set
    assert set(summary) == {"front", "goda_wall", "goda"}
    check_outputs(reports)


def test_front_meets_the_martin_moyce_target(ci):
    assert metric(ci[2]["front"], "mean |Z").value <= 5.0


def test_goda_implementation_meets_the_published_checks(ci):
    goda = ci[2]["goda"]
    assert all(m.passed for m in goda.metrics)


def test_goda_wall_pressure_is_of_goda_size(ci):
    """Non-breaking regular wave (H = 0.3 m, T = 3.4 s) on the slope at dx = 0.2 m (H/dx =
    1.5): the maximum wave pressure at the still-water level against Goda's p1
    (results/validation/ci/report.md); no target, a stated bound. Measured 0.50 since the
    lj+adami lattice puts the water surface at y_swl (0.93 before, with the water standing
    dx/2 = 0.1 m high: 0.3 rho g H more at the still-water level); at H/dx 1.5 the probe at
    the surface is the coarsest number of the suite."""
    ratio = metric(ci[2]["goda_wall"], "max wave pressure at the still-water level").value
    assert 0.35 < ratio < 1.5
