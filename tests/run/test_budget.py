"""seawall.run.budget: the cost of a run estimated before LAMMPS starts, and its limits."""

from __future__ import annotations

import pytest

from seawall.errors import InputError
from seawall.run import budget as B
from seawall.scene import derived, load_scene
from seawall.scene.geometry import particle_counts
from testkit import SCENES


@pytest.fixture(scope="module")
def paper():
    return load_scene(SCENES / "seawall_paper.toml").replace({"resolution.dx": 0.1})


def test_the_estimate_counts_what_lammps_creates(paper):
    b = B.estimate(paper, 2)
    assert b.exact and b.particles == particle_counts(paper)["total"]
    assert b.steps == derived(paper)["n_steps"] and b.dt == derived(paper)["dt"]
    assert b.memory == b.particles * B.BYTES_PER_PARTICLE + 2 * B.BYTES_PER_RANK
    assert b.wall_seconds == pytest.approx(b.particles * b.steps * B.CPU_PER_PARTICLE_STEP / 2)
    assert "7,892 particles" in b.describe() and "on 2 rank(s)" in b.describe()


def test_large_counts_come_from_the_areas_within_a_few_percent(paper, monkeypatch):
    exact = particle_counts(paper.replace({"resolution.dx": 0.05}))["total"]
    monkeypatch.setattr(B, "EXACT_COUNT_LIMIT", 0)
    rough, is_exact = B.particle_estimate(paper.replace({"resolution.dx": 0.05}))
    assert not is_exact and rough == pytest.approx(exact, rel=0.05)


def test_output_grows_with_the_snapshots_and_gauges(paper):
    base = B.estimate(paper.replace({"output.snapshot_interval": 0.0}), 1).dumps
    snaps = B.estimate(paper, 1).dumps
    gauges = B.estimate(paper.replace({"output.gauges": [5.0, 10.0]}), 1).dumps
    assert 0 < base < snaps < gauges


def test_check_refuses_beyond_each_limit_naming_what_to_change(paper, tmp_path, monkeypatch):
    b = B.estimate(paper, 2)
    B.check(paper, b, tmp_path)  # the demo fits this machine
    with pytest.raises(InputError, match=r"resolution.dx = 0.1 m gives 7,892 particles, more "
                                         r"than the limit of 1,000: dx must be >= 0.28"):
        B.check(paper, b, tmp_path, B.Limits(max_particles=1000))
    monkeypatch.setattr(B, "_available_memory", lambda: 50e6)
    with pytest.raises(InputError, match="needs ~87.9 MB of memory, more than 80% of the 50 MB"):
        B.check(paper, b, tmp_path)
    B.check(paper, b, tmp_path, B.Limits(check_memory=False))
    monkeypatch.setattr(B, "_free_disk", lambda path: 1e6)
    with pytest.raises(InputError, match=r"~163 MB of dumps .* more than 90% of its 1 MB"):
        B.check(paper, b, tmp_path, B.Limits(check_memory=False))


def test_free_disk_is_read_where_the_run_directory_will_be(tmp_path):
    assert B._free_disk(tmp_path / "not" / "yet") == B._free_disk(tmp_path) > 0


@pytest.mark.parametrize("ranks", [0, -3, 1.0, True, "2"])
def test_ranks_must_be_a_positive_integer(ranks):
    with pytest.raises(InputError, match="MPI ranks must be an integer >= 1"):
        B.check_ranks(ranks)


def test_ranks_beyond_the_cores_need_oversubscribe(monkeypatch):
    monkeypatch.setattr(B, "available_cores", lambda: 2)
    assert B.check_ranks(2) == 2
    with pytest.raises(InputError, match=r"= 3 MPI ranks is more than the 2 core\(s\)"):
        B.check_ranks(3)
    assert B.check_ranks(1000, oversubscribe=True) == 1000
