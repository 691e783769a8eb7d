"""WallPressure's two ways through a LammpsDump and its two implementations give the same
numbers, bit for bit: the batched sums (the reader's batches, no per-frame Python) and the
frame-by-frame loop of AnalysisBase (verbose=True, a Universe); the C selection and pair
loop of seawall.reduce.fastsums (the Lucy kernel) and the numpy code (SEAWALL_WALL_SUMS=numpy,
the other kernels); with and without the wall-layer particles (wall_type)."""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest

from seawall.io import fastparse
from seawall.io.dump import DumpCorruptError, LammpsDump
from seawall.reduce import fastsums
from seawall.reduce.wall_pressure import WallPressure
from seawall.scene.geometry import BOUNDARY, WALL_LAYER
from testkit import DATA
from testkit.dumps import PARAMS, concat, lattice, probe_heights, write_dump
from testkit.native import restore_native, switch_native

P = PARAMS
FIELDS = ("step", "n_particles", "kernel_sum", "wall_kernel_sum", "n_neighbours", "valid",
          "pressure_shepard",
          "pressure_alpha", "force_shepard", "force_alpha", "moment_shepard",
          "peak_pressure", "peak_time")


@pytest.fixture
def sums(monkeypatch):
    """Switch WallPressure's sums between the C loops ("c") and numpy ("numpy")."""
    yield lambda mode: switch_native(monkeypatch, fastsums, mode)
    restore_native(monkeypatch, fastsums)


def test_the_library_is_built():
    assert fastsums.LIBRARY.is_file(), f"{fastsums.LIBRARY} missing: run `make setup`"


def bits(a):
    a = np.asarray(a)
    return a.view(np.int64) if a.dtype == np.float64 else a


def assert_same(a, b):
    for name in FIELDS:
        assert np.array_equal(bits(a[name]), bits(b[name])), name


def layer(n_columns, x_wall, rng):
    """Wall-layer particles (type 4) behind the face: a lattice with jittered densities, in
    columns from x_wall back."""
    atoms = lattice(n_columns=n_columns, x_wall=x_wall, atom_type=WALL_LAYER)
    atoms["rho"] = atoms["rho"] * (1 + rng.normal(0, 1e-3, atoms["x"].size))
    return atoms


def noisy_frames(n_frames=40, seed=3):
    """Frames of a lattice near the wall, jittered, with boundary atoms (type 2) and wall
    layers (type 4) behind the face, the atoms of the three kinds mixed in the file; a frame
    without atoms, one with only boundary atoms, one with only wall layers and one with
    fluid but no wall layers."""
    rng = np.random.default_rng(seed)
    frames = []
    for i in range(n_frames):
        fluid = lattice(n_columns=5, y_top=0.4 + 0.1 * rng.random())
        fluid["x"] = fluid["x"] + rng.normal(0, 2e-3, fluid["x"].size)
        fluid["y"] = fluid["y"] + rng.normal(0, 2e-3, fluid["x"].size)
        fluid["rho"] = fluid["rho"] * (1 + rng.normal(0, 1e-3, fluid["x"].size))
        wall = lattice(n_columns=1, x_wall=P["x_wall"] + 4 * P["dx"], atom_type=BOUNDARY)
        layers = layer(3, P["x_wall"] + 3 * P["dx"], rng)
        atoms = concat(fluid, wall, layers)
        order = rng.permutation(atoms["x"].size)  # LAMMPS writes the kinds interleaved
        frames.append((i * 10, {k: v[order] for k, v in atoms.items()}))
    frames[7] = (70, lattice(n_columns=0))
    frames[8] = (80, lattice(n_columns=2, x_wall=P["x_wall"] + 3 * P["dx"], atom_type=2))
    frames[9] = (90, layer(3, P["x_wall"] + 3 * P["dx"], rng))
    frames[10] = (100, lattice(n_columns=5))
    return frames


def wall_pressure(path, kernel="lucy", **kw):
    return WallPressure(path, P["x_wall"], probe_heights(), rho0=P["rho0"], c0=P["c0"],
                        h=P["h"], mass=P["mass"], dt=P["dt"], kernel=kernel, y_swl=P["y_swl"],
                        **kw)


@pytest.mark.parametrize("wall_type", [None, WALL_LAYER])
@pytest.mark.parametrize("kernel", ["lucy", "cubic", "wendland"])
def test_batched_sums_are_the_frame_by_frame_sums(sums, tmp_path, kernel, wall_type):
    path = write_dump(tmp_path / "d.lammpstrj", noisy_frames())
    sums("numpy")
    kw = {"wall_type": wall_type}
    reference = wall_pressure(path, kernel, **kw).run(verbose=True).results  # AnalysisBase's
    for mode in ("numpy", "c"):
        sums(mode)
        assert_same(wall_pressure(path, kernel, **kw).run().results, reference)
        assert_same(wall_pressure(path, kernel, **kw).run(verbose=True).results, reference)
        assert_same(wall_pressure(LammpsDump(path, dt=P["dt"], batch_atoms=7), kernel, **kw)
                    .run().results, reference)
    assert reference.n_particles[7] == 0 and reference.n_particles[8] == 0
    assert reference.n_particles[9] == 0 and reference.n_particles[10] > 0
    assert reference.valid.any() and (~reference.valid).any()
    wks = reference.wall_kernel_sum
    if wall_type is None:
        assert not wks.any()
    else:  # the layers reach the probes, in every frame that has them
        assert (wks[[9]] > 0).any() and not wks[[7, 8, 10]].any()
        assert (wks.max(axis=1) > 0).sum() == len(wks) - 3


def test_the_wall_layers_change_the_pressure_the_same_way(sums, tmp_path):
    """C and numpy with wall_type: the Shepard pressure takes the layers in, eq. (8) not."""
    path = write_dump(tmp_path / "d.lammpstrj", noisy_frames(n_frames=16))
    runs = {}
    for mode in ("numpy", "c"):
        sums(mode)
        for wall_type in (None, WALL_LAYER):
            runs[mode, wall_type] = wall_pressure(path, wall_type=wall_type).run().results
    assert_same(runs["c", WALL_LAYER], runs["numpy", WALL_LAYER])
    assert_same(runs["c", None], runs["numpy", None])
    a, b = runs["c", None], runs["c", WALL_LAYER]
    both = a.valid & b.valid
    assert both.sum() > 10
    assert not np.array_equal(a.pressure_shepard[both], b.pressure_shepard[both])
    assert np.array_equal(bits(a.pressure_alpha[both]), bits(b.pressure_alpha[both]))


def test_frame_selections_and_processes(sums, tmp_path):
    path = write_dump(tmp_path / "d.lammpstrj", noisy_frames(n_frames=30))
    sums("numpy")
    full = wall_pressure(path).run(verbose=True).results
    sums("c")
    part = wall_pressure(path).run(start=3, stop=29, step=4).results
    for name in ("kernel_sum", "n_neighbours", "pressure_shepard", "step"):
        assert np.array_equal(bits(part[name]), bits(full[name][3:29:4])), name
    picked = wall_pressure(path).run(frames=[2, 5, 6, 20]).results
    assert np.array_equal(bits(picked.kernel_sum), bits(full.kernel_sum[[2, 5, 6, 20]]))
    two = wall_pressure(path).run(backend="multiprocessing", n_workers=2).results
    assert_same(two, full)


def test_a_run_s_dump_reduces_to_the_same_bits(sums, tmp_path, monkeypatch):
    """The stored dam-break dump (LAMMPS' own lines, gzip and plain), with the C parser and
    with loadtxt, the C sums and numpy's."""
    src = DATA / "dambreak_p1" / "dump.wall.lammpstrj.gz"
    plain = tmp_path / "dump.wall.lammpstrj"
    plain.write_bytes(gzip.decompress(src.read_bytes()))
    d = json.loads((DATA / "dambreak_p1" / "run.json").read_text())["derived"]
    runs = {}
    for parser in ("numpy", "c"):
        if parser == "numpy":
            monkeypatch.setenv(fastparse.ENV, "numpy")
        else:
            monkeypatch.delenv(fastparse.ENV, raising=False)
        fastparse.reset()
        for mode in ("numpy", "c"):
            sums(mode)
            for path in (src, plain):
                runs[parser, mode, path.name] = WallPressure(
                    path, d["x_wall"], d["probe_heights"], rho0=d["rho0"], c0=d["c0"],
                    gamma=d["gamma"], h=d["h"], mass=d["mass"], dt=d["dt"]).run()
    monkeypatch.delenv(fastparse.ENV, raising=False)
    fastparse.reset()
    reference = runs["numpy", "numpy", src.name].results
    assert reference.n_neighbours.sum() > 1000
    for key, wp in runs.items():
        assert_same(wp.results, reference)


@pytest.mark.parametrize("kind", [1, BOUNDARY, WALL_LAYER])
def test_a_bad_density_names_the_same_frame(sums, tmp_path, kind):
    """An atom of any type with a density not > 0 (numpy's check covers them all)."""
    frames = noisy_frames(n_frames=14)
    atoms = frames[11][1]
    atoms["rho"][np.flatnonzero(atoms["type"] == kind)[4]] = -1.0
    frames[12][1]["rho"][0] = np.nan  # a later one does not matter
    path = write_dump(tmp_path / "d.lammpstrj", frames)
    messages = set()
    for mode in ("numpy", "c"):
        sums(mode)
        for verbose in (False, True):
            for wall_type in (None, WALL_LAYER):
                with pytest.raises(DumpCorruptError) as info:
                    wall_pressure(path, wall_type=wall_type).run(verbose=verbose)
                assert info.value.frame == 11 and info.value.step == 110
                messages.add(str(info.value))
    assert len(messages) == 1


def numpy_pairs(slot, x, y, vol, pv, probe_y, x_wall, R, nf):
    """WallPressure's numpy pair code, on its own (the reference of the C loop)."""
    from seawall.model.kernels import kernel_w

    nz = probe_y.size
    ddx = x_wall - x
    chord = np.sqrt(np.maximum(R * R - ddx * ddx, 0.0))
    lo = np.searchsorted(probe_y, y - chord, "right")
    hi = np.searchsorted(probe_y, y + chord, "left")
    counts = np.maximum(hi - lo, 0)
    k = np.repeat(np.arange(x.size), counts)
    j = np.arange(counts.sum()) + np.repeat(lo - (np.cumsum(counts) - counts), counts)
    ddy = probe_y[j] - y[k]
    r = np.sqrt(ddx[k] * ddx[k] + ddy * ddy)
    w = kernel_w("lucy", r, R / 2.0, 2)
    row = slot[k] * nz + j
    return (np.bincount(row, weights=vol[k] * w, minlength=nf * nz).reshape(nf, nz),
            np.bincount(row[r < R], minlength=nf * nz).reshape(nf, nz),
            np.bincount(row, weights=pv[k] * w, minlength=nf * nz).reshape(nf, nz))


def test_the_c_pair_loop_is_numpy_s_bit_for_bit(sums):
    """Random particles around the wall, some exactly a support away, some on a probe's
    height, some with y = NaN or infinite (no pairs), many in the same bins."""
    from seawall.model.kernels import lucy_norm

    sums("c")
    rng = np.random.default_rng(11)
    n, nf, R, x_wall = 20000, 50, 0.052, 2.0
    probe_y = np.sort(rng.uniform(0.0, 1.0, 80))
    x = x_wall - rng.uniform(-0.01, R * 1.2, n)
    y = rng.uniform(-0.1, 1.1, n)
    x[:50] = x_wall - R
    y[50:100] = probe_y[rng.integers(0, 80, 50)]
    y[100:103] = (np.nan, np.inf, -np.inf)
    slot = np.sort(rng.integers(0, nf, n))
    vol, pv = rng.uniform(3e-4, 5e-4, n), rng.normal(0.0, 2e3, n)
    want = numpy_pairs(slot, x, y, vol, pv, probe_y, x_wall, R, nf)
    got = (np.zeros((nf, probe_y.size)), np.zeros((nf, probe_y.size), dtype=np.int64),
           np.zeros((nf, probe_y.size)))
    fastsums.wall_sums_lucy(slot, x, y, vol, pv, probe_y, x_wall=x_wall, support=R,
                            norm=lucy_norm(R, 2), kernel_sum=got[0], n_neighbours=got[1],
                            sum_pvw=got[2])
    for a, b in zip(got, want):
        assert np.array_equal(bits(a), bits(b))
    assert got[1].sum() > 10000
    alone = (np.zeros((nf, probe_y.size)), np.zeros((nf, probe_y.size)))  # no count
    fastsums.wall_sums_lucy(slot, x, y, vol, pv, probe_y, x_wall=x_wall, support=R,
                            norm=lucy_norm(R, 2), kernel_sum=alone[0], n_neighbours=None,
                            sum_pvw=alone[1])
    assert np.array_equal(bits(alone[0]), bits(want[0]))
    assert np.array_equal(bits(alone[1]), bits(want[2]))
    with pytest.raises(ValueError):
        fastsums.wall_sums_lucy(slot, x[:-1], y, vol, pv, probe_y, x_wall=x_wall, support=R,
                                norm=1.0, kernel_sum=got[0], n_neighbours=got[1],
                                sum_pvw=got[2])
