"""results.h5: layout, units, metadata, round trip through reduce_run."""

import json

import h5py
import numpy as np
import pytest

from seawall.io import results as res
from seawall.model.paddle import paddle_position
from seawall.reduce.reduction import reduce_run
from testkit.dumps import PARAMS, write_run_dir

P = PARAMS


@pytest.fixture
def run_dir(tmp_path):
    write_run_dir(tmp_path / "run", n_frames=8)
    return tmp_path / "run"


def test_reduced_run_has_the_layout(run_dir):
    out = reduce_run(run_dir)
    assert out == run_dir / "results.h5"
    assert res.check_layout(out) == []
    res.assert_layout(out)
    with h5py.File(out) as f:
        for key, (units, _d, _n) in res.LAYOUT.items():
            assert f[key].attrs["units"] == units
            assert f[key].attrs["description"]
        assert f["wall/pressure_shepard"].shape == (8, len(P_probe(run_dir)))
        assert f["wall/valid"].dtype == bool
        assert f["paddle"].attrs["present"] and f["surface"].attrs["present"]
        # the synthetic snapshots have no paddle particles: present, x_paddle NaN
        assert f["paddle_gap"].attrs["present"] and np.isnan(f["paddle_gap/x_paddle"][()]).all()


def P_probe(run_dir):
    return json.loads((run_dir / "run.json").read_text())["derived"]["probe_heights"]


def test_root_metadata(run_dir):
    r = res.read_results(reduce_run(run_dir))
    meta = json.loads((run_dir / "run.json").read_text())
    assert r.scene == meta["scene"]
    for key in ("seawall", "lammps", "numpy", "MDAnalysis", "h5py", "python"):
        assert key in r.versions
    assert r.versions["run"] == meta["versions"]
    assert r.attrs["created"].endswith("+00:00")
    assert r.attrs["kernel"] == "lucy" and r.attrs["alpha_cut"] == 2.0
    assert r.attrs["support"] == pytest.approx(2 * P["h"])
    assert r.warnings == []


def test_contents_round_trip(run_dir):
    r = res.read_results(reduce_run(run_dir))
    np.testing.assert_allclose(r["wall/z"], P_probe(run_dir))
    np.testing.assert_allclose(r["wall/time"], np.arange(8) * 50 * P["dt"])
    assert r.units["wall/pressure_alpha"] == "Pa"
    assert r.units["wall/moment_alpha"] == "N m/m"
    assert r.units["surface/eta"] == "m"
    # hydrostatic reference and a wet interior probe near it
    z = r["wall/z"]
    np.testing.assert_allclose(r["wall/hydrostatic"], P["rho0"] * P["g"] * np.maximum(0.5 - z, 0))
    # the level in frame 0 is 0.46 m: interior probe at 0.2 m within 1e-3
    i = np.argmin(np.abs(z - 0.2))
    assert r["wall/pressure_shepard"][0, i] == pytest.approx(P["rho0"] * P["g"] * 0.26, rel=1e-3)
    # the commanded paddle motion is eq. (6) with the run's law
    law = json.loads((run_dir / "run.json").read_text())["derived"]["paddle"]
    np.testing.assert_allclose(r["paddle/x_commanded"],
                               paddle_position(r["paddle/time"], law["x0"], law["amplitude"],
                                               law["lam"], law["omega"], law["t_start"]))
    np.testing.assert_allclose(r["paddle/x_measured"], r["paddle/x_commanded"], atol=1e-9)
    assert r["surface/eta"].shape == (r["surface/time"].size, r["surface/x"].size)
    assert np.nanmax(r["surface/eta"]) == pytest.approx(0.5)


def test_run_without_paddle_or_snapshot(tmp_path):
    write_run_dir(tmp_path, n_frames=3, paddle=False, snapshot=False, gz=True)
    out = reduce_run(tmp_path)
    assert res.check_layout(out) == []
    r = res.read_results(out)
    assert not r.present["paddle"] and not r.present["surface"] and r.present["wall"]
    assert r["paddle/time"].size == 0 and r["surface/eta"].shape == (0, 0)
    assert r["wall/time"].size == 3
    assert r.attrs["wall_dump"] == "dump.wall.lammpstrj.gz"


def test_check_layout_finds_problems(run_dir, tmp_path):
    out = reduce_run(run_dir)
    with h5py.File(out, "a") as f:
        del f["wall/force_alpha"]
        f["wall/z"].attrs["units"] = "mm"
        del f["surface/eta"].attrs["description"]
        del f.attrs["scene_json"]
    problems = res.check_layout(out)
    assert any("force_alpha missing" in p for p in problems)
    assert any("/wall/z units 'mm'" in p for p in problems)
    assert any("surface/eta has no description" in p for p in problems)
    assert any("scene_json" in p for p in problems)
    with pytest.raises(ValueError, match="not a seawall-results file"):
        res.assert_layout(out)


def test_check_layout_finds_shape_mismatch(run_dir):
    out = reduce_run(run_dir)
    with h5py.File(out, "a") as f:
        data = f["wall/kernel_sum"][()]
        del f["wall/kernel_sum"]
        ds = f.create_dataset("wall/kernel_sum", data=data[:-1])
        ds.attrs["units"] = "1"
        ds.attrs["description"] = "x"
    assert any("kernel_sum shape" in p for p in res.check_layout(out))


def test_write_results_rejects_incomplete_wall(tmp_path):
    with pytest.raises(ValueError, match="wall data lacks"):
        res.write_results(tmp_path / "x.h5", wall={"z": np.zeros(3)})
    with pytest.raises(ValueError, match="wall data is required"):
        res.write_results(tmp_path / "x.h5", wall=None)
    assert not (tmp_path / "x.h5").exists()


def test_wall_units_match_layout():
    units = res.wall_units()
    assert units["pressure_shepard"] == "Pa" and units["force_shepard"] == "N/m"
    assert set(units) == {k.split("/")[1] for k in res.LAYOUT if k.startswith("wall/")}


def test_reduce_run_needs_run_json(tmp_path):
    with pytest.raises(FileNotFoundError, match="run.json"):
        reduce_run(tmp_path)
    (tmp_path / "run.json").write_text(json.dumps({"scene": {}, "derived": {"rho0": 1000}}))
    with pytest.raises(ValueError, match="lacks"):
        reduce_run(tmp_path)


def test_write_results_rejects_wrong_shapes_and_leaves_no_file(run_dir, tmp_path):
    r = res.read_results(reduce_run(run_dir))
    wall = {k.split("/", 1)[1]: v for k, v in r.items() if k.startswith("wall/")}
    wall["z"] = wall["z"][:, None]
    out = tmp_path / "bad.h5"
    with pytest.raises(ValueError, match="wall/z must be 1-D"):
        res.write_results(out, wall=wall)
    assert not out.exists() and not (tmp_path / "bad.h5.tmp").exists()


def test_a_paddle_without_absorption_data_gets_nan_and_other_gaps_are_refused(run_dir, tmp_path):
    r = res.read_results(reduce_run(run_dir))
    wall = {k.split("/", 1)[1]: v for k, v in r.items() if k.startswith("wall/")}
    paddle = {k.split("/", 1)[1]: v for k, v in r.items() if k.startswith("paddle/")}
    for name in ("eta_measured", "eta_target", "absorb_offset"):
        del paddle[name]
    out = res.write_results(tmp_path / "a.h5", wall=wall, paddle=paddle)
    back = res.read_results(out)
    assert np.isnan(back["paddle/absorb_offset"]).all()
    assert back["paddle/absorb_offset"].shape == back["paddle/time"].shape
    del paddle["x_measured"]
    with pytest.raises(ValueError, match=r"paddle data lacks \['x_measured'\]"):
        res.write_results(tmp_path / "b.h5", wall=wall, paddle=paddle)
