"""Geometry: bed, still water, probes, areas and particle counts on simple inputs."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.scene import geometry as G


def test_bed_height_flat_then_slope_then_clipped(paper_scene):
    x = np.array([[0.0, 1.0, 1.6], [2.6, 11.6, 30.0]])
    y = G.bed_height(paper_scene, x)
    assert y.shape == x.shape
    np.testing.assert_allclose(y, [[0.0, 0.0, 0.0], [0.05, 0.5, 1.0]], atol=1e-12)
    assert G.x_wall(paper_scene) == pytest.approx(21.6)


def test_bed_with_toe_before_paddle(paper_with):
    s = paper_with({"geometry.x_toe": 0.6})
    assert float(G.bed_height(s, 1.6)) == pytest.approx(0.05)
    assert float(G.still_water_depth(s, 1.6)) == pytest.approx(s.geometry.ds + 0.05 * 20.0)


def test_still_water_depth(paper_scene, tank_scene):
    np.testing.assert_allclose(G.still_water_depth(paper_scene, [1.6, 11.6, 21.6]),
                               [4.0, 3.5, 3.0], atol=1e-12)
    np.testing.assert_allclose(G.still_water_depth(tank_scene, [0.1, 1.0, 2.1]), 0.5)
    assert G.y_swl(paper_scene) == pytest.approx(4.0)


def test_probe_heights_monotone_inside_the_wall(paper_scene):
    y = G.probe_heights(paper_scene)
    toe, crest = 1.0, 7.0
    assert len(y) == 60
    assert np.all(np.diff(y) > 0)
    np.testing.assert_allclose(np.diff(y), 0.1, atol=1e-12)
    assert y[0] == pytest.approx(toe + 0.05) and y[-1] == pytest.approx(crest - 0.05)
    assert np.all((y > toe) & (y < crest))
    pts = G.probe_points(paper_scene)
    assert pts.shape == (60, 2) and np.all(pts[:, 0] == G.x_wall(paper_scene))


def test_probe_heights_leftover_strip(paper_with):
    s = paper_with({"geometry.wall_height": 3.95, "output.probe_spacing": 0.5})
    y = G.probe_heights(s)
    np.testing.assert_allclose(y, 1.0 + 0.25 + 0.5 * np.arange(7))
    assert y[-1] < 1.0 + 3.95


def test_hydrostatic_pressure(paper_scene):
    rho_g = 1000.0 * 9.81
    y = np.array([0.0, 1.0, 2.5, 4.0, 5.0])
    np.testing.assert_allclose(G.hydrostatic_pressure(paper_scene, y),
                               rho_g * np.array([4.0, 3.0, 1.5, 0.0, 0.0]), rtol=1e-12)
    # at the wall toe: rho0 g ds
    assert float(G.hydrostatic_pressure(paper_scene, 1.0)) == pytest.approx(rho_g * 3.0)


def test_bed_polyline(paper_scene, paper_with):
    x, y = G.bed_polyline(paper_scene)
    np.testing.assert_allclose(x, [0.0, 1.6, 21.6])
    np.testing.assert_allclose(y, [0.0, 0.0, 1.0], atol=1e-12)
    x, y = G.bed_polyline(paper_with({"geometry.x_toe": 0.0, "geometry.x_left": 0.0}))
    np.testing.assert_allclose(x, [0.0, 21.6])
    np.testing.assert_allclose(y, [0.0, 1.08], atol=1e-12)


def test_fluid_area_exact_and_numeric(paper_scene, tank_scene, paper_with):
    assert G.fluid_area(paper_scene) == pytest.approx(70.0, rel=1e-12)
    assert G.fluid_area(tank_scene) == pytest.approx(1.0, rel=1e-12)
    s = paper_with({"geometry.x_toe": 0.6})
    x = np.linspace(s.geometry.x0, G.x_wall(s), 200_001)
    numeric = np.trapezoid(G.still_water_depth(s, x), x)
    assert G.fluid_area(s) == pytest.approx(numeric, rel=1e-9)
    # flat for 10 m, then sloping: the lid comes down to 11.5 m, so does the paddle
    s = paper_with({"geometry.x_toe": 11.6, "geometry.paddle_height": 11.0})
    x = np.linspace(s.geometry.x0, G.x_wall(s), 200_001)
    assert G.fluid_area(s) == pytest.approx(np.trapezoid(G.still_water_depth(s, x), x), rel=1e-9)


def test_particle_counts(tank_scene):
    c = G.particle_counts(tank_scene)
    # 99 columns (x0 + dx .. x_wall - dx) x 25 rows (r0 = dx above the bed .. still water 0.5 m)
    assert c["fluid"] == 99 * 25
    # no paddle: the paddle face is a fixed wall; walls = flat bed 0 .. 0.1 m (10) + bed under
    # the water 2 m (201) + seawall 1 m (100) + end wall 1 m (100) + paddle face 1 m (100)
    assert (c["walls"], c["paddle"]) == (10 + 201 + 100 + 100 + 100, 0)
    assert c["total"] == c["fluid"] + c["walls"]
    assert G.particle_counts(tank_scene, dx=0.04)["fluid"] == 49 * 12


def test_fluid_particles_follow_the_bed(paper_scene):
    xy = G.fluid_particles(paper_scene)
    dx = paper_scene.resolution.dx
    above = (xy[:, 1] - G.bed_height(paper_scene, xy[:, 0])) / np.sqrt(1 + 0.05**2)
    assert above.min() == pytest.approx(dx, rel=1e-9)  # the bottom row sits at r0 = dx (normal)
    assert xy[:, 1].max() <= G.y_swl(paper_scene) + 1e-9
    assert xy[:, 0].min() == pytest.approx(paper_scene.geometry.x0 + dx)
    assert G.x_wall(paper_scene) - xy[:, 0].max() >= dx * (1 - 1e-6)


def test_dx_for_particle_count(paper_scene, tank_scene):
    dx = G.dx_for_particle_count(paper_scene, 70_000)
    assert dx == pytest.approx(np.sqrt(70.0 / 70_000))
    # dx from the area; the columns leave a dx gap at paddle and wall and r0 at the bed: -0.7 %
    assert G.particle_counts(paper_scene, dx)["fluid"] == pytest.approx(70_000, rel=0.01)
    dx_t = G.dx_for_particle_count(tank_scene, 10_000, include_boundary=True)
    assert G.estimated_particle_count(tank_scene, dx_t) == pytest.approx(10_000, rel=0.02)
    assert dx_t > G.dx_for_particle_count(tank_scene, 10_000)  # fewer fluid, room for walls
    with pytest.raises(ValueError):
        G.dx_for_particle_count(paper_scene, 0)


def test_paper_dx_matches_the_papers_count(paper_scene):
    # the chosen dx is dx_for_particle_count(70,000) to 3 significant figures
    assert paper_scene.resolution.dx == pytest.approx(
        G.dx_for_particle_count(paper_scene, 70_000), rel=2e-3)
