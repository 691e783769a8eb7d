"""WallPressure with wall particles that carry the fluid's pressure (the Adami layers of
walls.treatment lj+adami): the Shepard sum interpolates the pressure on the face from both
sides, and a probe is wet where the fluid fills its share of the support the wall leaves, so
the probe at the bed-wall corner reads the pressure there too."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model.physics import hydrostatic_density
from seawall.reduce.wall_pressure import WallPressure
from seawall.scene.geometry import WALL_LAYER
from testkit.dumps import PARAMS as P
from testkit.dumps import concat, lattice, write_dump

Z = np.round(np.arange(0.005, 0.6, 0.01), 10)  # from dx/4 above the bed up past the surface


def layers(n=3):
    """Wall layers on the fluid's lattice behind the face (x >= x_wall) and under the bed, with
    the extrapolated (hydrostatic) density of the fluid next to them."""
    dx = P["dx"]
    xs = P["x_wall"] + dx * np.arange(n)
    ys = P["y_bed"] + dx * (np.arange(-n, 40) + 0.5)
    wall = np.array([(x, y) for x in xs for y in ys])
    bed = np.array([(P["x_wall"] - dx * (i + 1), P["y_bed"] - dx * (k + 0.5))
                    for i in range(10) for k in range(n)])
    xy = np.vstack([wall, bed])
    depth = np.maximum(P["y_swl"] - xy[:, 1], 0.0)
    rho = hydrostatic_density(depth, P["rho0"], P["c0"], P["g"], P["gamma"])
    return {"x": xy[:, 0], "y": xy[:, 1], "rho": rho, "type": np.full(len(xy), WALL_LAYER)}


def run(tmp_path, atoms, **kw):
    path = write_dump(tmp_path / "d.lammpstrj", [(0, atoms), (10, atoms)])
    wp = WallPressure(path, P["x_wall"], Z, rho0=P["rho0"], c0=P["c0"], h=P["h"], mass=P["mass"],
                      dt=P["dt"], y_swl=P["y_swl"], y_wall_toe=P["y_bed"], **kw)
    return wp.run().results


def test_the_layers_complete_the_support_from_the_corner_to_the_surface(tmp_path):
    atoms = concat(lattice(), layers())
    with_walls = run(tmp_path, atoms, wall_type=WALL_LAYER)
    fluid_only = run(tmp_path, atoms)
    hyd = P["rho0"] * P["g"] * np.maximum(P["y_swl"] - Z, 0.0)
    wet = Z < P["y_swl"] - P["dx"]
    assert with_walls.valid[:, wet].all() and not with_walls.valid[:, Z > P["y_swl"] + P["dx"]].any()
    err = np.abs(with_walls.pressure_shepard[0, wet] - hyd[wet]) / (P["rho0"] * P["g"] * P["y_swl"])
    assert err.max() < 0.01  # also at the corner probe, a quarter dx above the bed
    # the fluid alone leaves the corner probe dry (a quarter of the support)
    assert not fluid_only.valid[0, 0] and with_walls.valid[0, 0]
    assert with_walls.wall_kernel_sum[0, 0] > 0.6 and fluid_only.wall_kernel_sum.max() == 0.0
    # eq. (8) sums the fluid only, whatever the walls
    both = with_walls.valid & fluid_only.valid
    assert both.sum() > 10
    np.testing.assert_array_equal(with_walls.pressure_alpha[both], fluid_only.pressure_alpha[both])


def test_without_wall_particles_in_the_dump_nothing_changes(tmp_path):
    atoms = lattice()
    a, b = run(tmp_path, atoms), run(tmp_path, atoms, wall_type=WALL_LAYER)
    for key in ("pressure_shepard", "pressure_alpha", "valid", "kernel_sum", "force_shepard"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))


@pytest.mark.parametrize("bad", [1, 0, -4, "4", 2.5])
def test_wall_type_must_be_another_atom_type(tmp_path, bad):
    with pytest.raises(ValueError, match="wall_type must be a LAMMPS atom type"):
        run(tmp_path, lattice(), wall_type=bad)


def test_a_layer_with_a_bad_density_is_a_damaged_frame(tmp_path):
    from seawall.io.dump import DumpCorruptError

    wall = layers()
    wall["rho"][5] = np.nan
    with pytest.raises(DumpCorruptError, match="NaN density"):
        run(tmp_path, concat(lattice(), wall), wall_type=WALL_LAYER)
