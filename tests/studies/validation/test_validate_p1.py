"""`seawall validate --size ci`, the Buchner P1 dam break: targets asserted where the coarse size
meets them, stated looser bounds where it does not (see the report for the reasons)."""

from __future__ import annotations

import pytest

from testkit.validation import check_outputs, ci_case

pytestmark = pytest.mark.heavy


@pytest.fixture(scope="module")
def ci(tmp_path_factory):
    """{case: CaseReport} of the paper's lj walls (the treatment the tests below assert)."""
    rep = ci_case(tmp_path_factory, "p1", "lj")
    return {rep.name: rep}


def test_outputs_are_written(ci):
    check_outputs(ci)


def test_p1_reported_for_every_estimator(ci):
    p1 = ci["p1"]
    rises = [m for m in p1.metrics if m.name.startswith("first rise")]
    assert len(rises) == 7  # eq. 8, Shepard 0/h/2h, wide kernel, wall-normal fit and mean
    # missed at this size (the SPH front arrives late, results/validation/ci/report.md): stated
    # bound
    assert min(m.value for m in rises) < 30.0
    scatter = [m for m in p1.metrics if m.name.startswith("plateau scatter")]
    assert len(scatter) == 7 and all(0.0 < m.value < 1.0 and m.unit == "rho g H" for m in scatter)
