"""Schemes by name: a scene holds physics and dx; its scheme supplies the numerics it leaves
out, and a scene field overrides one of them."""

from __future__ import annotations

import pytest

from seawall.scene import SceneError, load_scene, scene_from_dict
from seawall.scene.schemes import DEFAULT_SCHEME, SCHEMED, SCHEMES
from testkit import SCENES

SHIPPED = sorted(SCENES.glob("*.toml"))


def value(scene, dotted):
    sec, key = dotted.split(".")
    return getattr(getattr(scene, sec), key)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
@pytest.mark.parametrize("name", list(SCHEMES))
def test_every_shipped_scene_runs_with_every_scheme(path, name):
    scene = load_scene(path).replace({"scheme.name": name})
    assert scene.scheme.name == name
    for dotted, attr in SCHEMED.items():
        if dotted in scene.defaulted:
            assert value(scene, dotted) == getattr(SCHEMES[name], attr), dotted


def test_a_scene_that_names_no_scheme_gets_the_default_and_keeps_it_out_of_its_dict():
    scene = load_scene(SCENES / "seawall_paper.toml")
    assert scene.scheme.name == DEFAULT_SCHEME
    assert scene.defaulted == frozenset(SCHEMED)  # the shipped scenes hold no numerics
    d = scene.to_dict()
    assert "alpha" not in d["fluid"] and "cfl" not in d["time"] and "kernel" not in d["resolution"]
    assert d["scheme"] == {"name": DEFAULT_SCHEME}
    assert scene_from_dict(d) == scene


def test_another_scheme_supplies_its_own_values_and_a_field_overrides_any_scheme():
    scene = load_scene(SCENES / "seawall_paper.toml")
    paper = scene.replace({"scheme.name": "paper"})
    assert paper.resolution.kernel == "cubic" and paper.scheme.integrator == "sph"
    new = scene.replace({"scheme.name": "pc-ddt"})
    assert (new.scheme.integrator, new.scheme.diffusion, new.walls.treatment) == (
        "pc", "fourtakas", "lj+adami")
    assert new.fluid.alpha == SCHEMES["pc-ddt"].alpha and new.time.cfl == SCHEMES["pc-ddt"].cfl
    mine = new.replace({"fluid.alpha": 0.05, "scheme.delta": 0.2})
    assert mine.fluid.alpha == 0.05 and mine.scheme.delta == 0.2
    assert "fluid.alpha" not in mine.defaulted and "scheme.delta" not in mine.defaulted
    # the override stays when the scheme changes; the rest follows the scheme
    back = mine.replace({"scheme.name": "stock"})
    assert back.fluid.alpha == 0.05 and back.scheme.integrator == "sph"
    assert mine.to_dict()["fluid"]["alpha"] == 0.05
    assert mine.replace({"fluid.alpha": None}).fluid.alpha == SCHEMES["pc-ddt"].alpha


@pytest.mark.parametrize("changes, field, words", [
    ({"scheme.name": "fast"}, "scheme.name", "must be one of 'paper', 'stock', 'pc-ddt'"),
    ({"scheme.delta": 0.0}, "scheme.delta", "must be in (0, 1]"),
    ({"scheme.integrator": "euler"}, "scheme.integrator", "must be one of"),
    ({"resolution.kernel": "wendland"}, "resolution.kernel", "needs a scheme with pair sph/wcsph"),
    ({"scheme.diffusion": "molteni"}, "scheme.diffusion", "needs a scheme with pair sph/wcsph"),
])
def test_bad_scheme_choices_are_named(changes, field, words):
    scene = load_scene(SCENES / "tank_hydrostatic.toml")
    with pytest.raises(SceneError) as info:
        scene.replace(changes)
    assert any(p.field == field and words in p.rule for p in info.value.problems), \
        info.value.problems


def test_wendland_and_diffusion_run_on_a_wcsph_scheme():
    scene = load_scene(SCENES / "tank_hydrostatic.toml").replace(
        {"scheme.name": "pc-ddt", "resolution.kernel": "wendland", "scheme.diffusion": "molteni"})
    assert scene.resolution.kernel == "wendland" and scene.scheme.diffusion == "molteni"


def test_a_scene_that_spells_out_its_schemes_values_is_the_same_scene():
    """A run.json written before the schemes holds every numerical value explicitly: it is
    the same scene as today's file (its run directory is its own, the VOF study reuses it)."""
    scene = load_scene(SCENES / "seawall_small.toml")
    spelled = scene_from_dict({**scene.to_dict(), "fluid": {**scene.to_dict()["fluid"],
                                                           "alpha": 0.1, "mach": 0.1},
                               "time": {**scene.to_dict()["time"], "cfl": 0.1}})
    assert spelled == scene and spelled.defaulted != scene.defaulted
    assert spelled.replace({"fluid.alpha": 0.05}) != scene
