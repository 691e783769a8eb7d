"""WallPressure and the dump reader on synthetic dumps (tests/dumps.py)."""

import gzip
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

from seawall.io.dump import DumpCorruptError, LammpsDump
from seawall.io.paddle import read_paddle
from seawall.reduce.reduction import reduce_run
from seawall.reduce.surface import body_top, free_surface, paddle_gap
from seawall.reduce.wall_pressure import WallPressure, still_water_wall_kernel_sum
from testkit import ROOT
from testkit.dumps import (COLUMNS, PARAMS, WALL_COLUMNS, concat, lattice, probe_heights,
                           write_dump, write_run_dir)

P = PARAMS
SUPPORT = 2 * P["h"]  # 0.052 m
Y = np.array(probe_heights())  # 0, 0.01, ..., 0.60 m
# Probes used for the hydrostatic checks: at least one support 2h away from the bed
# (y = 0) and from the free surface (y = 0.5): 0.06 <= y <= 0.44 m.
INTERIOR = (Y >= P["y_bed"] + SUPPORT) & (Y <= P["y_swl"] - SUPPORT)


def wall_pressure(dump, probe_y=Y, **kw):
    args = dict(rho0=P["rho0"], c0=P["c0"], h=P["h"], mass=P["mass"], dt=P["dt"],
                y_swl=P["y_swl"], y_wall_toe=P["y_bed"])
    args.update(kw)
    return WallPressure(dump, P["x_wall"], probe_y, **args)


def hydrostatic(y, level=P["y_swl"]):
    return P["rho0"] * P["g"] * np.maximum(level - np.asarray(y), 0.0)


@pytest.fixture
def lattice_dump(tmp_path):
    return write_dump(tmp_path / "lat.lammpstrj", [(0, lattice()), (100, lattice())])


# --- the estimators on a hydrostatic lattice ---------------------------------------------

@pytest.mark.parametrize("kernel", ["lucy", "cubic"])
def test_shepard_is_hydrostatic_away_from_surface_and_bed(lattice_dump, kernel):
    r = wall_pressure(lattice_dump, kernel=kernel).run().results
    assert r.pressure_shepard.shape == (2, Y.size)
    rel = r.pressure_shepard[:, INTERIOR] / hydrostatic(Y[INTERIOR]) - 1.0
    assert np.all(r.valid[:, INTERIOR])
    # brief: within 1 %; measured: max |rel| = 4.2e-5 (Lucy), 3.7e-5 (cubic)
    assert np.max(np.abs(rel)) < 1e-3
    np.testing.assert_allclose(r.hydrostatic, hydrostatic(Y))


def test_alpha_cut_bias_at_the_wall_lucy(lattice_dump):
    """Eq. (8) with alpha_cut = 2 at the wall: measured -49 % (Lucy, h = 1.3 dx).

    The first fluid column sits dx from the wall, so the fluid fills much less than half of
    the support: kernel sum 0.254 instead of 0.5.  alpha_cut * S - 1 predicts the bias.
    """
    r = wall_pressure(lattice_dump).run().results
    bias = r.pressure_alpha[:, INTERIOR] / hydrostatic(Y[INTERIOR]) - 1.0
    assert -0.500 < bias.min() and bias.max() < -0.480, (bias.min(), bias.max())
    assert bias.mean() == pytest.approx(-0.491, abs=0.002)
    s_ref = still_water_wall_kernel_sum("lucy", P["h"], P["dx"])
    assert s_ref == pytest.approx(0.2551, abs=2e-4)
    assert bias.mean() == pytest.approx(2 * s_ref - 1, abs=0.003)
    # the kernel sum itself at interior wall probes
    assert np.all((r.kernel_sum[:, INTERIOR] > 0.252) & (r.kernel_sum[:, INTERIOR] < 0.257))


def test_alpha_cut_bias_at_the_wall_cubic(lattice_dump):
    r = wall_pressure(lattice_dump, kernel="cubic").run().results
    bias = r.pressure_alpha[:, INTERIOR] / hydrostatic(Y[INTERIOR]) - 1.0
    assert -0.535 < bias.min() and bias.max() < -0.515, (bias.min(), bias.max())


def test_alpha_cut_scales_linearly(lattice_dump):
    r2 = wall_pressure(lattice_dump, alpha_cut=2.0).run().results
    r4 = wall_pressure(lattice_dump, alpha_cut=4.0).run().results
    np.testing.assert_allclose(r4.pressure_alpha, 2 * r2.pressure_alpha, rtol=1e-12)
    np.testing.assert_array_equal(r4.pressure_shepard, r2.pressure_shepard)


def test_force_and_moment_integrate_the_valid_probes(lattice_dump):
    r = wall_pressure(lattice_dump).run().results
    wet_hydro = np.where(r.valid[0], hydrostatic(Y), 0.0)
    f_ref = np.trapezoid(wet_hydro, Y)
    m_ref = np.trapezoid(wet_hydro * Y, Y)
    assert r.force_shepard[0] == pytest.approx(f_ref, rel=1e-3)
    assert r.moment_shepard[0] == pytest.approx(m_ref, rel=1e-3)
    # The two bed probes (y = 0, 0.01 m: a quarter support of fluid) and the top ones are
    # dry, so the force over the probes falls short of rho0 g d^2 / 2 = 1226 N/m by ~6 %.
    full = 0.5 * P["rho0"] * P["g"] * P["y_swl"] ** 2
    assert 0.93 * full < r.force_shepard[0] < 0.95 * full
    assert not r.valid[0, 0] and not r.valid[0, 1] and r.valid[0, 2]
    # alpha estimator: the same integral of a field that is ~49 % low
    assert r.force_alpha[0] == pytest.approx(0.5 * f_ref, rel=0.03)
    assert r.moment_alpha[0] < r.moment_shepard[0]


def test_dry_probes_above_the_water_are_invalid(lattice_dump):
    r = wall_pressure(lattice_dump).run().results
    above = Y >= P["y_swl"] + SUPPORT
    assert above.sum() >= 5
    assert not r.valid[:, above].any()
    assert np.all(np.isnan(r.pressure_shepard[:, above]))
    assert np.all(np.isnan(r.pressure_alpha[:, above]))
    assert np.all(r.kernel_sum[:, above] == 0) and np.all(r.n_neighbours[:, above] == 0)
    # wet/dry edge: 0.48 m (1 dx below the surface) wet, 0.49 m dry (kernel sum 0.19)
    assert r.valid[0, Y == 0.48].all() and not r.valid[0, Y == 0.49].any()
    assert np.all(np.isnan(r.peak_pressure[above])) and np.all(np.isnan(r.peak_time[above]))
    assert np.all(np.isfinite(r.force_shepard)) and np.all(np.isfinite(r.force_alpha))


def test_units_and_time(lattice_dump):
    wp = wall_pressure(lattice_dump).run()
    r = wp.results
    np.testing.assert_allclose(r.time, [0.0, 100 * P["dt"]])
    np.testing.assert_array_equal(r.step, [0, 100])
    assert r.units["pressure_shepard"] == "Pa" and r.units["force_alpha"] == "N/m"
    assert r.units["moment_shepard"] == "N m/m" and r.units["time"] == "s"
    for key in ("z", "time", "pressure_shepard", "pressure_alpha", "valid", "kernel_sum",
                "n_neighbours", "force_shepard", "force_alpha", "moment_shepard",
                "moment_alpha", "peak_pressure", "peak_time", "hydrostatic"):
        assert key in r and key in r.units
    assert "sum_pvw" not in r


def test_peak_pressure_and_time(tmp_path):
    levels = [0.40, 0.46, 0.42]  # highest water (highest pressure) in the middle frame
    frames = [(i * 10, lattice(y_top=lv)) for i, lv in enumerate(levels)]
    r = wall_pressure(write_dump(tmp_path / "d.lammpstrj", frames)).run().results
    sel = Y <= 0.3
    assert np.all(r.peak_time[sel & (Y >= 0.06)] == pytest.approx(10 * P["dt"]))
    np.testing.assert_allclose(r.peak_pressure[sel & (Y >= 0.06)],
                               hydrostatic(Y[sel & (Y >= 0.06)], 0.46), rtol=1e-3)


# --- box bounds: MDAnalysis shifts them, the result must not move -------------------------

BOX_FAR = ((-37.25, -4.125, -0.01), (P["x_wall"] + 0.1, 1.0, 0.01))


def test_box_lower_bound_far_from_zero_gives_same_result(tmp_path):
    near = write_dump(tmp_path / "near.lammpstrj", [(0, lattice(), (0, 0, -0.01), (3, 1, 0.01))])
    far = write_dump(tmp_path / "far.lammpstrj", [(0, lattice(), *BOX_FAR)])
    a = wall_pressure(near).run().results
    b = wall_pressure(far).run().results
    np.testing.assert_array_equal(a.pressure_shepard, b.pressure_shepard)
    np.testing.assert_array_equal(a.kernel_sum, b.kernel_sum)
    assert LammpsDump(far).box_lo[0] == pytest.approx(BOX_FAR[0])


def test_universe_input_adds_the_box_lower_bounds_back(tmp_path):
    mda = pytest.importorskip("MDAnalysis")
    far = write_dump(tmp_path / "far.lammpstrj", [(0, lattice(), *BOX_FAR),
                                                  (50, lattice(y_swl=0.45), *BOX_FAR)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "Guessed all Masses", "no dt information"
        u = mda.Universe(str(far), format="LAMMPSDUMP", additional_columns=["c_rho"])
        # MDAnalysis really moves the box corner to the origin (so this test can fail):
        assert u.trajectory.ts.positions[:, 0].min() == pytest.approx(
            P["x_wall"] - 10 * P["dx"] - BOX_FAR[0][0], abs=1e-4)
        res_u = wall_pressure(u).run().results
    res_p = wall_pressure(far).run().results
    np.testing.assert_array_equal(res_u.valid, res_p.valid)
    # float32 positions and densities in MDAnalysis: agree to ~1e-5 relative
    np.testing.assert_allclose(res_u.pressure_shepard, res_p.pressure_shepard, rtol=2e-4)
    np.testing.assert_allclose(res_u.time, [0.0, 50 * P["dt"]])
    rel = res_u.pressure_shepard[0, INTERIOR] / hydrostatic(Y[INTERIOR]) - 1
    assert np.max(np.abs(rel)) < 1e-3


def test_universe_without_c_rho_is_rejected(tmp_path):
    mda = pytest.importorskip("MDAnalysis")
    path = write_dump(tmp_path / "d.lammpstrj", [(0, lattice())])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe(str(path), format="LAMMPSDUMP")
    with pytest.raises(ValueError, match="additional_columns"):
        wall_pressure(u)


# --- dynamic group: the atom count changes -------------------------------------------------

def test_variable_atom_count_across_frames(tmp_path):
    levels = [0.5, 0.3, 0.42, 0.18]
    frames = [(i * 20, lattice(y_top=lv, n_columns=3 + i)) for i, lv in enumerate(levels)]
    path = write_dump(tmp_path / "var.lammpstrj", frames)
    reader = LammpsDump(path, dt=P["dt"])
    assert list(reader.n_atoms) == [3 * 25, 4 * 15, 5 * 21, 6 * 9]
    r = wall_pressure(path).run().results
    np.testing.assert_array_equal(r.n_particles, reader.n_atoms)
    for i, lv in enumerate(levels):
        inner = (Y >= SUPPORT) & (Y <= lv - SUPPORT)
        rel = r.pressure_shepard[i, inner] / hydrostatic(Y[inner], lv) - 1
        assert np.max(np.abs(rel)) < 1e-3, (i, lv)
        assert not r.valid[i, Y >= lv].any()
        assert r.valid[i, inner].all()


def test_mdanalysis_cannot_read_a_varying_atom_count(tmp_path):
    """Why LammpsDump exists: if MDAnalysis learns this, reconsider the own reader.

    MDAnalysis 2.11 sizes frames by the first frame's atom count: a growing count raises,
    a shrinking one silently loses frames.
    """
    mda = pytest.importorskip("MDAnalysis")
    grow = write_dump(tmp_path / "grow.lammpstrj", [(0, lattice(y_top=0.3)), (1, lattice())])
    shrink = write_dump(tmp_path / "shrink.lammpstrj", [(0, lattice()), (1, lattice(y_top=0.3))])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe(str(grow), format="LAMMPSDUMP", additional_columns=["c_rho"])
        with pytest.raises(ValueError, match="Number of atoms"):
            for _ in u.trajectory:
                pass
        u = mda.Universe(str(shrink), format="LAMMPSDUMP", additional_columns=["c_rho"])
        assert u.trajectory.n_frames == 1
    assert LammpsDump(grow).n_frames == LammpsDump(shrink).n_frames == 2


def test_empty_frames_are_dry(tmp_path):
    empty = {"x": np.zeros(0), "y": np.zeros(0), "rho": np.zeros(0)}
    path = write_dump(tmp_path / "e.lammpstrj", [(0, lattice()), (1, empty), (2, lattice())])
    r = wall_pressure(path).run().results
    assert r.n_particles[1] == 0 and not r.valid[1].any()
    assert r.force_shepard[1] == 0.0
    np.testing.assert_array_equal(r.pressure_shepard[0], r.pressure_shepard[2])


def test_non_fluid_types_are_ignored(tmp_path):
    fluid = lattice()
    wall = lattice(x_wall=P["x_wall"] + 3 * P["dx"], n_columns=2, atom_type=2)
    wall["rho"] = np.full(wall["x"].size, 1100.0)  # would add large pressures if counted
    a = wall_pressure(write_dump(tmp_path / "f.lammpstrj", [(0, fluid)])).run().results
    b = wall_pressure(write_dump(tmp_path / "m.lammpstrj", [(0, concat(fluid, wall))])
                      ).run().results
    np.testing.assert_allclose(a.pressure_shepard, b.pressure_shepard, rtol=1e-12)
    c = wall_pressure(tmp_path / "m.lammpstrj", fluid_type=None).run().results
    assert np.nanmax(c.pressure_shepard - a.pressure_shepard) > 100.0


# --- truncation, compression, frame selection ----------------------------------------------

@pytest.mark.parametrize("cut", [25, 300, 3000])
def test_truncated_last_frame_keeps_the_frames_before(tmp_path, cut):
    # cut 25 bytes: inside the last atom line; 300: a few lines; 3000: tens of lines
    frames = [(i * 10, lattice()) for i in range(3)]
    path = write_dump(tmp_path / "t.lammpstrj", frames, truncate_last=cut)
    reader = LammpsDump(path, dt=P["dt"])
    assert reader.n_frames == 2 and reader.truncated
    assert "truncated" in reader.warnings[0]
    r = wall_pressure(reader).run().results
    assert r.pressure_shepard.shape == (2, Y.size)
    assert r.warnings and "frame 2" in r.warnings[0]
    rel = r.pressure_shepard[:, INTERIOR] / hydrostatic(Y[INTERIOR]) - 1
    assert np.max(np.abs(rel)) < 1e-3


def test_truncated_inside_a_header(tmp_path):
    path = write_dump(tmp_path / "t.lammpstrj", [(0, lattice()), (10, lattice())])
    with open(path, "ab") as fh:
        fh.write(b"ITEM: TIMESTEP\n20\nITEM: NUMBER OF ATOMS\n25")
    reader = LammpsDump(path)
    assert reader.n_frames == 2 and reader.truncated
    assert list(reader.steps) == [0, 10]


def test_complete_file_is_not_truncated(lattice_dump):
    reader = LammpsDump(lattice_dump)
    assert reader.n_frames == 2 and not reader.truncated and reader.warnings == []


def test_damaged_middle_frame_raises(tmp_path):
    text = write_dump(tmp_path / "ok.lammpstrj", [(0, lattice()), (1, lattice())]).read_bytes()
    first = text.index(b"ITEM: TIMESTEP", 10)
    bad = text[:first - 40] + text[first:]  # lose the end of frame 0's last line
    (tmp_path / "bad.lammpstrj").write_bytes(bad)
    reader = LammpsDump(tmp_path / "bad.lammpstrj")
    with pytest.raises(ValueError, match="atom lines"):
        list(reader)


def test_gzip_dump_reads_like_plain(tmp_path):
    frames = [(i * 10, lattice(y_top=0.5 - 0.02 * i)) for i in range(3)]
    plain = write_dump(tmp_path / "d.lammpstrj", frames)
    gz = write_dump(tmp_path / "d.lammpstrj.gz", frames)
    with gzip.open(gz) as fh:
        assert fh.read() == plain.read_bytes()
    a = wall_pressure(plain).run().results
    b = wall_pressure(gz).run().results
    np.testing.assert_array_equal(a.pressure_shepard, b.pressure_shepard)
    # a gzip stream cut off mid-way (no end-of-stream marker: gzip killed with the run)
    # keeps the complete frames; noisy densities so that the stream does not compress to
    # almost nothing
    rng = np.random.default_rng(0)
    noisy = [(s, dict(a, rho=a["rho"] + rng.random(a["x"].size))) for s, a in frames]
    data = gzip.compress(write_dump(tmp_path / "n.lammpstrj", noisy).read_bytes())
    (tmp_path / "cut.lammpstrj.gz").write_bytes(data[:-len(data) // 6])
    reader = LammpsDump(tmp_path / "cut.lammpstrj.gz")
    assert reader.n_frames == 2 and reader.truncated
    assert sum(fr.n_atoms for fr in reader) == frames[0][1]["x"].size + frames[1][1]["x"].size


def test_frame_selection_and_batches(tmp_path):
    frames = [(i * 10, lattice(y_top=0.5 - 0.02 * i, n_columns=2 + i % 3)) for i in range(7)]
    path = write_dump(tmp_path / "d.lammpstrj", frames)
    full = wall_pressure(path).run().results
    part = wall_pressure(path).run(start=2, stop=6, step=2).results
    picked = wall_pressure(path).run(frames=[1, 5, 6]).results
    np.testing.assert_array_equal(part.pressure_shepard, full.pressure_shepard[[2, 4]])
    np.testing.assert_array_equal(picked.kernel_sum, full.kernel_sum[[1, 5, 6]])
    np.testing.assert_array_equal(picked.time, full.time[[1, 5, 6]])
    # tiny parse and flush batches give the same answer
    reader = LammpsDump(path, dt=P["dt"], batch_atoms=1)
    tiny = wall_pressure(reader, flush_atoms=1).run().results
    np.testing.assert_allclose(tiny.pressure_shepard, full.pressure_shepard, rtol=1e-13)
    np.testing.assert_array_equal(tiny.n_neighbours, full.n_neighbours)
    # random access
    fr = reader[3]
    assert fr.step == 30 and fr.n_atoms == frames[3][1]["x"].size
    np.testing.assert_allclose(fr["x"], frames[3][1]["x"])


def test_multiprocessing_backend_matches_serial(tmp_path):
    frames = [(i * 10, lattice(y_top=0.5 - 0.01 * i)) for i in range(6)]
    path = write_dump(tmp_path / "d.lammpstrj", frames)
    serial = wall_pressure(path).run().results
    par = wall_pressure(path).run(backend="multiprocessing", n_workers=2).results
    for key in ("pressure_shepard", "pressure_alpha", "kernel_sum", "force_alpha", "time"):
        np.testing.assert_array_equal(par[key], serial[key])


def test_kernel_sum_matches_brute_force(tmp_path):
    rng = np.random.default_rng(3)
    n = 400
    atoms = {"x": P["x_wall"] - rng.random(n) * 0.1, "y": rng.random(n) * 0.5,
             "rho": 1000 + rng.random(n) * 20}
    path = write_dump(tmp_path / "r.lammpstrj", [(0, atoms)])
    r = wall_pressure(path).run().results
    from seawall.model.kernels import kernel_w
    from seawall.model.physics import tait_pressure
    d = np.hypot(P["x_wall"] - atoms["x"][None, :], Y[:, None] - atoms["y"][None, :])
    vw = P["mass"] / atoms["rho"] * kernel_w("lucy", d, P["h"])
    p = tait_pressure(atoms["rho"], P["rho0"], P["c0"])
    np.testing.assert_allclose(r.kernel_sum[0], vw.sum(axis=1), rtol=1e-6, atol=1e-12)
    np.testing.assert_array_equal(r.n_neighbours[0], (d < SUPPORT).sum(axis=1))
    ok = r.valid[0]
    assert ok.sum() > 10
    np.testing.assert_allclose(r.pressure_alpha[0, ok], 2 * (vw * p).sum(axis=1)[ok], rtol=1e-6)


# --- argument validation --------------------------------------------------------------------

@pytest.mark.parametrize("kw,match", [
    ({"rho0": 0.0}, "rho0"), ({"c0": -1.0}, "c0"), ({"h": float("nan")}, "h must"),
    ({"mass": 0}, "mass"), ({"dt": -1e-4}, "dt"), ({"kernel": "gaussian"}, "kernel"),
    ({"alpha_cut": 0.5}, r"alpha_cut must lie in \[1, 4\]"), ({"alpha_cut": 5}, "alpha_cut"),
    ({"gamma": 0.0}, r"gamma must lie in \[1, 15\]"), ({"g": -9.81}, "g must lie"),
    ({"wet_threshold": 0.0}, r"wet_threshold must lie in \(0, 1\)"),
    ({"wet_threshold": 0.3}, r"wet_threshold must lie in \(0, 0.255\)"),
    ({"y_swl": float("inf")}, "y_swl"), ({"fluid_type": 0}, "fluid_type"),
    ({"probe_y": [0.2, 0.1]}, "strictly increasing"), ({"probe_y": []}, "probe_y"),
    ({"probe_y": [[0.1]]}, "1-D"), ({"probe_y": [0.1, float("nan")]}, "finite"),
])
def test_bad_arguments_name_themselves(lattice_dump, kw, match):
    kw = dict(kw)
    probe_y = kw.pop("probe_y", Y)
    with pytest.raises(ValueError, match=match):
        wall_pressure(lattice_dump, probe_y=probe_y, **kw)


def test_bad_dump_arguments(tmp_path):
    with pytest.raises(ValueError, match="dump must be"):
        wall_pressure(42)
    with pytest.raises(FileNotFoundError):
        wall_pressure(tmp_path / "missing.lammpstrj")
    with pytest.raises(ValueError, match="x_wall"):
        WallPressure(tmp_path, "left", Y, rho0=1000, c0=30, h=0.026, mass=0.4, dt=1e-4)


def test_threshold_too_high_for_small_h(lattice_dump):
    # h = dx: the submerged wall kernel sum is 0.186 < 0.2 -> refuse rather than all-dry
    with pytest.raises(ValueError, match=r"0\.186"):
        wall_pressure(lattice_dump, h=P["dx"])
    r = wall_pressure(lattice_dump, h=P["dx"], wet_threshold=0.15).run().results
    assert r.valid[:, INTERIOR].all()


# --- run-directory helpers ------------------------------------------------------------------

def test_read_paddle(tmp_path):
    write_run_dir(tmp_path, n_frames=3)
    pad = read_paddle(tmp_path / "paddle.dat")
    assert pad["time"].shape == pad["x_measured"].shape == (15,)
    np.testing.assert_allclose(pad["time"], pad["step"] * P["dt"])
    assert pad["x_measured"][0] == pytest.approx(0.2)


def test_free_surface_of_still_water(tmp_path):
    write_run_dir(tmp_path, n_frames=4, snapshot_every=100)
    s = free_surface(tmp_path / "dump.snap.lammpstrj", P["dx"], P["x_wall"], P["dt"])
    assert s["eta"].shape == (2, s["x"].size)
    np.testing.assert_allclose(s["time"], [0.0, 100 * P["dt"]])
    wet = (s["x"] <= P["x_wall"] - P["dx"] + 1e-9) & (s["x"] >= P["x_wall"] - 90 * P["dx"] - 1e-9)
    np.testing.assert_allclose(s["eta"][:, wet], P["y_swl"], atol=1e-9)
    assert np.all(np.isnan(s["eta"][:, ~wet]))  # the bin at the wall and the dry bins
    np.testing.assert_allclose(np.diff(s["x"]), P["dx"])
    assert s["x"][-1] == pytest.approx(P["x_wall"])
    np.testing.assert_array_equal(s["eta_body"], s["eta"])  # no spray: the same surface


def _columns(n_bins, dx, top):
    """Bin index and height of a lattice of n_bins columns, one particle each dx, to `top`."""
    ys = np.arange(0.5 * dx, top, dx)
    return np.repeat(np.arange(n_bins), ys.size), np.tile(ys, n_bins)


def test_body_top_leaves_out_a_sheet_thrown_above_the_water():
    """Water to y = 1 m in 10 bins; a sheet at y = 3 m over bins 2-5 and a particle just
    within the reach (2h) above bin 7: the sheet is not the water's surface, the particle is
    part of it (it interacts with the water below)."""
    dx, reach = 0.05, 2.6 * 0.05
    b, y = _columns(10, dx, 1.0)
    top = y.max()
    b = np.r_[b, [2, 3, 4, 5], 7]
    y = np.r_[y, [3.0] * 4, top + 0.9 * reach]
    body = body_top(b, y, 10, reach)
    np.testing.assert_allclose(body[[0, 1, 2, 3, 4, 5, 6, 8, 9]], top)
    assert body[7] == pytest.approx(top + 0.9 * reach)
    assert np.all(np.isnan(body_top(b, y, 12, reach)[10:]))  # empty bins
    assert np.isnan(body_top(np.zeros(0, int), np.zeros(0), 3, reach)).all()


def test_body_top_looks_across_the_neighbouring_bins():
    """A bin one particle wide can have a gap of more than 2h inside the water; its
    neighbours bridge it. Alone (half = 0) the bin would stop at the gap."""
    dx, reach = 0.05, 2.6 * 0.05
    b, y = _columns(5, dx, 1.0)
    hole = (b == 2) & (y > 0.4) & (y < 0.6)  # 0.2 m = 4 dx without a particle in bin 2
    b, y = b[~hole], y[~hole]
    np.testing.assert_allclose(body_top(b, y, 5, reach), y.max())
    assert body_top(b, y, 5, reach, half=0)[2] == pytest.approx(0.375)


def test_paddle_gap_measures_the_water_standing_off_the_paddle(tmp_path):
    """A paddle column at x_p with the fill dx in front of it, except a band at mid-depth
    where the first three columns are gone (the water has left the paddle by 4 dx) and the top
    band whose only fluid lies beyond the reach; a second snapshot has no paddle."""
    dx, xp = P["dx"], 0.3
    fluid = lattice(x_wall=xp + 21 * dx, n_columns=20, y_top=0.48)  # columns xp + dx .. xp + 20 dx
    away = (fluid["y"] >= 0.16) & (fluid["y"] < 0.24) & (fluid["x"] < xp + 3.5 * dx)
    keep = ~away & (fluid["y"] < 0.40)
    fluid = {k: v[keep] for k, v in fluid.items()}
    fluid = concat(fluid, {"x": np.array([xp + 1.2]), "y": np.array([0.45]),
                           "rho": np.array([1000.0]), "type": np.array([1])})  # beyond 1 m
    ys = np.arange(1, 30) * 0.5 * dx
    pad = {"x": np.full(ys.size, xp), "y": ys, "rho": np.full(ys.size, 1000.0),
           "type": np.full(ys.size, 3)}
    behind = {"x": np.array([xp - 0.5 * dx]), "y": np.array([0.05]), "rho": np.array([1000.0]),
              "type": np.array([1])}  # fluid behind the face is not the gap's business
    write_dump(tmp_path / "snap", [(0, concat(fluid, pad, behind)), (100, fluid)])
    g = paddle_gap(tmp_path / "snap", dx, 0.48, P["dt"])
    height = 4 * dx
    np.testing.assert_allclose(g["y"], height * (np.arange(6) + 0.5))
    np.testing.assert_allclose(g["time"], [0.0, 100 * P["dt"]])
    assert g["x_paddle"][0] == pytest.approx(xp) and np.isnan(g["x_paddle"][1])
    expected = np.array([dx, dx, 4 * dx, dx, dx, np.nan])  # band [0.16, 0.24): 4 dx; top: none
    np.testing.assert_allclose(g["gap"][0], expected, rtol=1e-9)
    assert np.all(np.isnan(g["gap"][1]))
    with pytest.raises(ValueError, match="band_dx"):
        paddle_gap(tmp_path / "snap", dx, 0.48, P["dt"], band_dx=0)
    with pytest.raises(ValueError, match="y_top"):
        paddle_gap(tmp_path / "snap", dx, -1.0, P["dt"])


def test_reduce_run_records_truncation(tmp_path):
    write_run_dir(tmp_path, n_frames=5, truncate_last=40)
    from seawall.io.results import read_results
    res = read_results(reduce_run(tmp_path))
    assert res["wall/time"].size == 4
    assert any("truncated" in w for w in res.warnings)


@pytest.mark.slow
def test_throughput(tmp_path):
    """~1e6 particle-frames (2000 frames x 500 atoms, 301 probes): report and bound it."""
    base = lattice(n_columns=4, y_top=2.5)
    rng = np.random.default_rng(0)
    frames = []
    for i in range(2000):
        a = dict(base)
        a["x"] = base["x"] + rng.normal(0, 1e-3, base["x"].size)
        a["y"] = base["y"] + rng.normal(0, 1e-3, base["x"].size)
        frames.append((i * 50, a))
    path = write_dump(tmp_path / "big.lammpstrj", frames, fmt="%g")
    y = np.arange(0.0, 3.0, 0.01)
    rates = {}
    for backend, n in (("serial", 1), ("multiprocessing", 2)):
        t0, c0 = time.perf_counter(), time.process_time()
        wp = wall_pressure(path, probe_y=y, y_swl=2.5).run(backend=backend, n_workers=n)
        pf = wp.results.n_particles.sum()
        rates[backend] = pf / (time.perf_counter() - t0)
        if backend == "serial":
            rates["serial per CPU second"] = pf / (time.process_time() - c0)
    print({k: f"{v:.3g} particle-frames/s" for k, v in rates.items()})
    # CPU time, so that other work on the machine does not fail the test; measured on an
    # idle 2-core machine: serial 1.4e6/s, 2 processes 1.9e6/s (wall clock, this dump)
    assert rates["serial per CPU second"] > 8e5


def test_paddle_dat_with_run_together_columns_is_refused(tmp_path):
    # fix ave/time ... format %.12g (no leading space) writes "001.60" for 0 0 1.6 0
    (tmp_path / "paddle.dat").write_text("# fix padout\n# TimeStep v_t f_pad[1] f_pad[2]\n"
                                         "001.60\n630.00491.60001 0.0049\n")
    with pytest.raises(ValueError, match="leading space"):
        read_paddle(tmp_path / "paddle.dat")


def test_reduce_run_in_two_processes_matches_serial(tmp_path):
    from seawall.io.results import read_results
    write_run_dir(tmp_path / "a", n_frames=6)
    one = read_results(reduce_run(tmp_path / "a"))
    two = read_results(reduce_run(tmp_path / "a", tmp_path / "two.h5", n_workers=2))
    for key in ("wall/pressure_shepard", "wall/force_alpha", "wall/valid", "wall/time"):
        np.testing.assert_array_equal(one[key], two[key])


def test_wall_dump_columns_of_wave_in_reduce_like_the_snapshot_columns(tmp_path):
    """wave.in's near-wall dump (WALL_COLUMNS, in its output part) and a dump with every column give the same
    pressures: the reader picks the columns by name."""
    import re

    output_in = (ROOT / "inputs" / "wave" / "output.in").read_text()
    (line,) = re.findall(r"^dump +wall .*$", output_in, re.M)
    assert tuple(line.split()[6:]) == WALL_COLUMNS
    atoms = lattice(n_columns=4)
    out = {}
    for name, cols in (("wide", COLUMNS), ("wall", WALL_COLUMNS)):
        path = write_dump(tmp_path / f"{name}.lammpstrj", [(0, atoms), (50, atoms)],
                          columns=cols)
        out[name] = wall_pressure(path).run().results.pressure_shepard
    assert np.isfinite(out["wall"]).any()
    np.testing.assert_array_equal(out["wide"], out["wall"])


def test_lammps_header_variants(tmp_path):
    """Box lines as LAMMPS writes them (%-.16e, ff/pp flags) and a triclinic box."""
    text = ("ITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff pp\n"
            "-2.0000000000000001e-01 2.1800000000000001e+01\n"
            "-2.0000000000000001e-01 1.2000000000000000e+01\n"
            "-5.0000000000000003e-02 5.0000000000000003e-02\n"
            "ITEM: ATOMS id type x y z vx vy vz c_rho\n"
            "6772 1 21.3 1.08512492 0 0 0 0 1001.26607\n"
            "6802 1 21.4 1.09012492 0 0 0 0 1001.2639\n"
            "ITEM: TIMESTEP\n8\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
            "0 10 0.5\n-1 4 0\n-0.1 0.1 0\n"
            "ITEM: ATOMS id type x y z vx vy vz c_rho\n"
            "1 1 3.5 1.5 0 0 0 0 1000\n")
    (tmp_path / "d.lammpstrj").write_text(text)
    r = LammpsDump(tmp_path / "d.lammpstrj", dt=0.5)
    assert r.n_frames == 2 and list(r.steps) == [7, 8] and list(r.n_atoms) == [2, 1]
    np.testing.assert_allclose(r.box_lo[0], [-0.2, -0.2, -0.05])
    np.testing.assert_allclose(r.box_hi[1], [10, 4, 0.1])
    np.testing.assert_allclose(r.times, [3.5, 4.0])
    f0 = r[0]
    np.testing.assert_allclose(f0["c_rho"], [1001.26607, 1001.2639])
    np.testing.assert_allclose(f0["y"], [1.08512492, 1.09012492])
    with pytest.raises(DumpCorruptError, match=r"lacks the columns \[.c_p.\]"):
        LammpsDump(tmp_path / "d.lammpstrj", columns=("x", "c_p"))
