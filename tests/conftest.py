"""Shared fixtures: the project's scene files (no LAMMPS needed), and the rule that only tests
marked ``mpi`` start LAMMPS on more than one rank (two ranks that busy-poll on a core another
process also uses crawl: such tests are kept to those that check MPI)."""

from __future__ import annotations

import copy

import pytest

import seawall.run.lammps as lammps_runner
from seawall.scene import Scene, load_scene, scene_from_dict
from testkit import SCENES


def pytest_collection_modifyitems(items):
    """The modules marked ``heavy`` first (a stable sort): `make test` hands whole files to its
    workers in collection order (--dist loadfile --no-loadscope-reorder), and a long file
    started last keeps one worker running alone."""
    items.sort(key=lambda item: item.get_closest_marker("heavy") is None)


@pytest.fixture(autouse=True)
def _one_rank_unless_marked_mpi(request, monkeypatch):
    if request.node.get_closest_marker("mpi") is not None:
        return
    command = lammps_runner.lammps_command

    def one_rank(*args, ranks: int = 1, **kwargs):
        if ranks > 1:
            pytest.fail(f"{request.node.nodeid} starts LAMMPS on {ranks} ranks: mark it "
                        f"@pytest.mark.mpi if it checks MPI, else run it on 1 rank",
                        pytrace=False)
        return command(*args, ranks=ranks, **kwargs)

    monkeypatch.setattr(lammps_runner, "lammps_command", one_rank)


@pytest.fixture(scope="session")
def paper_scene() -> Scene:
    """inputs/scenes/seawall_paper.toml, loaded and validated."""
    return load_scene(SCENES / "seawall_paper.toml")


@pytest.fixture(scope="session")
def tank_scene() -> Scene:
    """inputs/scenes/tank_hydrostatic.toml (no paddle, flat bed)."""
    return load_scene(SCENES / "tank_hydrostatic.toml")


@pytest.fixture
def paper_dict(paper_scene) -> dict:
    """A fresh, mutable nested dict of the paper scene (Scene.to_dict)."""
    return copy.deepcopy(paper_scene.to_dict())


@pytest.fixture
def paper_with(paper_dict):
    """paper_with({"resolution.dx": 0.05, ...}) -> Scene: the paper scene with dotted keys
    set in its dict, built by scene_from_dict (so it validates; raises SceneError)."""

    def build(changes: dict) -> Scene:
        d = copy.deepcopy(paper_dict)
        for key, value in changes.items():
            sec, _, k = key.partition(".")
            d.setdefault(sec, {})[k] = value
        return scene_from_dict(d)

    return build
