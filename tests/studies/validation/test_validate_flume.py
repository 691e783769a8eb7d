"""`seawall validate --size ci`, the piston flume: targets asserted where the coarse size meets
them, stated looser bounds where it does not (see the report for the reasons)."""

from __future__ import annotations

import pytest

from testkit.validation import check_outputs, ci_case

pytestmark = pytest.mark.heavy


@pytest.fixture(scope="module")
def ci(tmp_path_factory):
    """{case: CaseReport} of the paper's lj walls (the treatment the tests below assert)."""
    rep = ci_case(tmp_path_factory, "flume", "lj")
    return {rep.name: rep}


def test_outputs_are_written(ci):
    check_outputs(ci)


def test_flume_gauges_see_the_paddle_waves(ci):
    """At the ci size (h/dx = 12.5, H/dx = 1.9) the waves lose over half their height per
    wavelength to numerical dissipation (results/validation/ci/report.md; the 5 %
    target is for the full size): stated bound, every gauge sees whole waves, heights fall
    with distance, and the first gauge keeps more than 30 % of the target height."""
    heights = [m for m in ci["flume"].metrics if m.name.startswith("H at ")]
    assert len(heights) == 3
    assert all(int(m.name.split("mean of ")[1].split()[0]) >= 2 for m in heights)
    values = [m.value for m in heights]
    assert values[0] > values[1] > values[2]
    assert -70.0 < values[0] < 10.0
