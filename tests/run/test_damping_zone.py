"""wave.in's damping zone (-var damp_len, damp_rate; a scene's [damping]): the fluid in
x0 + L - damp_len <= x <= x0 + L, and only there, feels -m rate s^2 v with
s = (x - x0 - L + damp_len) / damp_len."""

from __future__ import annotations

import contextlib
import os
import shutil

import numpy as np
import pytest

from seawall.run.wave_vars import lammps_vars
from seawall.scene import geometry, load_scene
from testkit import ROOT, SCENES
from testkit.lammps import new_lammps

LENGTH, RATE = 1.5, 7.0  # m, 1/s
VELOCITY = (0.4, -0.25)  # m/s, given to every fluid particle
SHORT_FLUME = {"resolution.dx": 0.05, "geometry.L": 4.0, "output.gauges": [1.0]}


@contextlib.contextmanager
def wave_in(scene, cwd):
    """LAMMPS in-process after the run directory's wave.in with the scene's -var values and
    run_steps 0 (set up, no step), in cwd."""
    shutil.copytree(ROOT / "inputs" / "wave", cwd / "wave")
    shutil.copyfile(ROOT / "inputs" / "wave.in", cwd / "wave.in")
    args = [a for k, v in {**lammps_vars(scene), "wavedir": "wave", "run_steps": "0"}.items()
            for a in ("-var", k, v)]
    here = os.getcwd()
    os.chdir(cwd)
    lmp = new_lammps(args)
    try:
        lmp.file("wave.in")
        yield lmp
    finally:
        lmp.close()
        os.chdir(here)


def by_id(lmp, name: str) -> np.ndarray:
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
    return np.array(lmp.numpy.extract_atom(name), copy=True)[np.argsort(ids)]


@pytest.fixture(scope="module")
def forces(tmp_path_factory):
    """(scene, x, v, mass, f with the zone, f without) of the fluid of a 4 m flume_biesel at
    dx = 0.05 m, every particle moving at VELOCITY: `run 0` with the zone, then without."""
    scene = load_scene(SCENES / "flume_biesel.toml").replace(
        {**SHORT_FLUME, "damping.length": LENGTH, "damping.rate": RATE})
    with wave_in(scene, tmp_path_factory.mktemp("damping")) as lmp:
        lmp.command(f"velocity fluid set {VELOCITY[0]} {VELOCITY[1]} 0.0 units box")
        lmp.command("run 0 post no")
        x, v, types, f_on = (by_id(lmp, n) for n in ("x", "v", "type", "f"))
        lmp.command("unfix damping")
        lmp.command("run 0 post no")
        f_off = by_id(lmp, "f")
        mass = np.array(lmp.numpy.extract_atom("mass"), copy=True)[types]
    fluid = types == geometry.FLUID
    return scene, x[fluid], v[fluid], mass[fluid], f_on[fluid], f_off[fluid]


def test_the_zone_adds_the_damping_force_and_nothing_else(forces):
    scene, x, v, m, f_on, f_off = forces
    start = geometry.x_wall(scene) - LENGTH
    inside = x[:, 0] >= start
    s = np.where(inside, np.clip((x[:, 0] - start) / LENGTH, 0.0, 1.0) ** 2, 0.0)
    expected = -m[:, None] * RATE * s[:, None] * v[:, :2]
    np.testing.assert_allclose(f_on[:, :2] - f_off[:, :2], expected, rtol=1e-12,
                               atol=1e-12 * np.abs(f_off).max())
    assert inside.sum() > 50 and (~inside).sum() > 50
    assert np.array_equal(f_on[~inside], f_off[~inside])  # bit for bit outside the zone
    assert np.allclose(v[:, :2], VELOCITY)  # the force is from the velocity given


def test_without_the_table_there_is_no_damping_fix(tmp_path):
    scene = load_scene(SCENES / "flume_biesel.toml").replace(SHORT_FLUME)
    with wave_in(scene, tmp_path) as lmp:
        assert not lmp.has_id("fix", "damping")
