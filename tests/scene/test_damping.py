"""[damping]: the passive damping zone in front of the far wall; its rules name the field and
the allowed range, and it reaches wave.in as damp_len and damp_rate."""

from __future__ import annotations

import pytest

from seawall.run.wave_vars import lammps_vars
from seawall.scene import SceneError, load_scene, scene_from_dict
from seawall.scene.sections import DAMPING_RATE
from testkit import SCENES


@pytest.fixture(scope="module")
def flume():
    """flume_biesel (flat, x0 = 0.3 m, L = 16 m, gauges up to x = 9.53 m, dx = 0.025 m)."""
    return load_scene(SCENES / "flume_biesel.toml")


def problems(scene, changes) -> dict[str, str]:
    with pytest.raises(SceneError) as info:
        scene.replace(changes)
    return {p.field: p.rule for p in info.value.problems}


def test_a_scene_without_the_table_has_no_zone(flume):
    assert flume.damping is None
    assert "damping" not in flume.to_dict()
    v = lammps_vars(flume)
    assert v["damp_len"] == "0.0"


def test_the_zone_reaches_wave_in_and_round_trips(flume):
    s = flume.replace({"damping.length": 5.0})
    assert s.damping.length == 5.0 and s.damping.rate == DAMPING_RATE
    v = lammps_vars(s)
    assert (v["damp_len"], v["damp_rate"]) == ("5.0", repr(DAMPING_RATE))
    again = scene_from_dict(s.to_dict())
    assert again == s and again.damping == s.damping
    assert lammps_vars(s.replace({"damping.rate": 3}))["damp_rate"] == "3.0"
    assert s.replace({"damping": None}).damping is None


@pytest.mark.parametrize("changes,field,rule", [
    ({"damping.length": 0.0}, "damping.length", "must be > 0"),
    ({"damping.length": 0.09}, "damping.length", "must be >= 4 resolution.dx = 0.1 m"),
    ({"damping.length": 16.0}, "damping.length", "the zone must start beyond the paddle"),
    ({"damping.length": 7.0}, "output.gauges", "must lie before the damping zone, which "
     "starts at x0 + L - damping.length = 9.3 m"),
    ({"damping.length": 5.0, "damping.rate": 0.0}, "damping.rate", "must be in (0, 100] 1/s"),
    ({"damping.length": 5.0, "damping.rate": 101.0}, "damping.rate", "must be in (0, 100]"),
    ({"damping.rate": 5.0}, "damping.length", "required (missing)"),
])
def test_a_bad_damping_field_is_named_with_its_rule(flume, changes, field, rule):
    got = problems(flume, changes)
    assert list(got) == [field] and rule in got[field], got


def test_an_unknown_damping_key_is_named(flume):
    got = problems(flume, {"damping": {"length": 5.0, "lenght": 4.0}})
    assert "damping.lenght" in got and "unknown key" in got["damping.lenght"]
