"""`seawall validate --size ci`, the hydrostatic tank with the lj+adami walls (the default
scheme): the wall pressure of the Shepard probes on the face within the 2 % target."""

from __future__ import annotations

import pytest

from testkit.validation import check_outputs, ci_case, metric

pytestmark = pytest.mark.heavy


@pytest.fixture(scope="module")
def ci(tmp_path_factory):
    rep = ci_case(tmp_path_factory, "hydrostatic", "lj+adami")
    return {rep.name: rep}


def test_outputs_are_written(ci):
    check_outputs(ci)


def test_the_wall_layers_hold_the_hydrostatic_pressure(ci):
    hydro = ci["hydrostatic"]
    assert metric(hydro, "lj+adami: kinetic energy").value < 0.5  # decays: measured 0.35
    shepard = metric(hydro, "lj+adami: max |p - rho g (H - z)| / rho g H at 3 s, Shepard, 0 h")
    assert shepard.value < 2.0, shepard  # the target; measured 0.82 % (2.64 % before the
    # lj+adami lattice met the scene's lines)
