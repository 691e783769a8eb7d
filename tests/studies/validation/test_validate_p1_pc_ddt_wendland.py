"""`seawall validate --size ci --case p1 --scheme pc-ddt-wendland`, walls lj+adami: the low-
viscosity scheme meets P1's targets at Buchner's P1 (y = 0.2 H) and follows De Courcy et al.'s
(2024) converged 2D delta-SPH at their four sensor heights (docs/validation.md, "Where P1 is")."""

from __future__ import annotations

import pytest

from seawall.studies.metrics import decourcy_reference
from testkit.validation import check_outputs, ci_case, metric

pytestmark = pytest.mark.heavy


@pytest.fixture(scope="module")
def rep(tmp_path_factory):
    return ci_case(tmp_path_factory, "p1", "lj+adami", scheme="pc-ddt-wendland")


def test_outputs_are_written(rep):
    check_outputs({rep.name: rep})
    assert [f.name for f in rep.figures] == ["p1_buchner_lj_adami.png",
                                             "p1_decourcy_lj_adami.png"]


def test_p1_meets_the_targets(rep):
    for start in ("first rise time error,", "plateau mean error", "plateau scatter,"):
        (m,) = [m for m in rep.metrics
                if m.name.startswith(f"lj+adami: {start}") and m.name.endswith(
                    "Shepard, 0 h from the face")]
        assert m.passed, (m.name, m.value)


def test_the_wall_pressures_follow_de_courcy_at_every_height(rep):
    for y in decourcy_reference():
        what = f"lj+adami: y = {1000 * y:g} mm vs De Courcy et al. (2024)"
        assert metric(rep, f"{what}: plateau error").passed
        # the running means within 0.1 rho g H of theirs over t sqrt(g/H) 2.5-6
        assert metric(rep, f"{what}: rms").value < 0.1
    # the rise near the bed (a slow ramp at 160 mm makes its 0.3 crossing a spike's)
    for y in (0.006, 0.03, 0.06):
        assert metric(rep, f"lj+adami: y = {1000 * y:g} mm vs De Courcy et al. (2024): "
                           "first rise").passed
