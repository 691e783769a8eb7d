"""A jonswap [paddle] end to end: the runner's table, wave.in's table form of fix wave/paddle,
the paddle's measured motion against the table, run.json's record and the reducer's
commanded position."""

from __future__ import annotations

import json

import numpy as np
import pytest

from seawall.io.paddle import read_paddle, read_paddle_table
from seawall.model import paddle_series as ps
from seawall.run.pipeline import run_scene
from seawall.run.rundir import PADDLE_TABLE, RunDir
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, load_scene
from seawall.scene.paddle import absorber_target, scene_series
from testkit import SCENES

T_END = 1.0  # s: the ramp (0.5 s here) and half a second of the sea state


@pytest.fixture(scope="module")
def table_run(tmp_path_factory):
    """seawall_jonswap shrunk to a second's run: a 4 m flat tank 1 m deep at dx = 0.1 m, the
    sea state scaled down with it."""
    scene = load_scene(SCENES / "seawall_jonswap.toml").replace({
        "geometry.L": 4.0, "geometry.slope": 0.0, "geometry.ds": 1.0, "geometry.wall_height": 2.0,
        "geometry.paddle_height": 2.0, "geometry.headroom": 1.5, "resolution.dx": 0.1,
        "paddle.Hs": 0.1, "paddle.Tp": 1.5, "paddle.ramp": 0.5, "paddle.n_components": 32,
        "paddle.duration": T_END, "paddle.absorb": False, "paddle.absorb_drift": None,
        "time.t_end": T_END, "output.snapshot_interval": 0.0, "output.restart_interval": 0.0,
        "output.gauges": None, "output.probe_rate": 20.0, "output.probe_spacing": 0.5,
        "run.ranks": 1})
    out = tmp_path_factory.mktemp("table_run")
    run_scene(scene, out, ranks=1, timeout=600)
    return scene, RunDir(out)


def test_the_runner_writes_the_table_and_passes_it(table_run):
    scene, rd = table_run
    t, x = read_paddle_table(rd / PADDLE_TABLE)
    series = scene_series(scene)
    np.testing.assert_array_equal(t, series.t)  # repr: the exact floats
    np.testing.assert_array_equal(x, series.x)
    v = lammps_vars(scene)
    assert v["paddle_table"] == PADDLE_TABLE and float(v["A"]) == np.abs(x).max()
    log = rd.log.read_text()
    assert f"fix pad paddle wave/paddle {scene.geometry.x0} table {PADDLE_TABLE}" in log


def test_the_paddle_follows_the_table(table_run):
    scene, rd = table_run
    t, x = read_paddle_table(rd / PADDLE_TABLE)
    pad = read_paddle(rd.paddle_dat)
    assert pad["time"][-1] == pytest.approx(T_END, abs=2e-3)
    x_ref = ps.table_position(pad["time"], t, x, scene.geometry.x0, scene.paddle.t_start)
    v_ref = ps.table_velocity(pad["time"], t, x, scene.paddle.t_start)
    # paddle.dat prints 12 significant digits
    np.testing.assert_allclose(pad["x_measured"], x_ref, rtol=0, atol=1e-11)
    np.testing.assert_allclose(pad["v_measured"], v_ref, rtol=0, atol=1e-11)
    assert np.abs(pad["x_measured"] - scene.geometry.x0).max() > 1e-3  # it did move


def test_run_json_records_the_form_seed_and_parameters(table_run):
    scene, rd = table_run
    rec = json.loads(rd.run_json.read_text())["derived"]["paddle"]
    assert rec["form"] == "jonswap" and rec["seed"] == 2024
    assert (rec["Hs"], rec["Tp"], rec["gamma"], rec["n_components"]) == (0.1, 1.5, 3.3, 32)
    assert rec["duration"] == T_END and rec["ramp"] == 0.5 and rec["table"] == PADDLE_TABLE
    x = read_paddle_table(rd / PADDLE_TABLE)[1]
    assert (rec["stroke_min"], rec["stroke_max"]) == (x.min(), x.max())


def test_the_reducer_gives_the_tables_commanded_position(table_run):
    from seawall.reduce.reduction import _paddle

    scene, rd = table_run
    d = json.loads(rd.run_json.read_text())["derived"]
    warnings: list[str] = []
    pad = _paddle(rd, d, warnings)
    assert warnings == []
    np.testing.assert_allclose(pad["x_commanded"], pad["x_measured"], rtol=0, atol=1e-11)


@pytest.fixture(scope="module")
def absorbing_run(table_run, tmp_path_factory):
    """The same tank and sea state with active absorption (paddle.absorb), paddle.dat written
    every step (the probe rate 1 / dt)."""
    scene = table_run[0].replace({"paddle.absorb": True, "paddle.absorb_band": 0.4,
                                  "paddle.absorb_drift": 0.5})
    scene = scene.replace({"output.probe_rate": 1.0 / derived(scene)["dt"]})
    out = tmp_path_factory.mktemp("absorbing_run")
    run_scene(scene, out, ranks=1, timeout=600)
    return scene, RunDir(out)


def test_absorption_reaches_fix_wave_paddle_and_paddle_dat(absorbing_run):
    scene, rd = absorbing_run
    log = rd.log.read_text()
    h = scene.geometry.ds  # flat bed: the depth at the paddle
    line = (f"fix pad paddle wave/paddle {scene.geometry.x0} table {PADDLE_TABLE} start 0.0 "
            "absorb fluid ")
    args = [ln[len(line):].split() for ln in log.splitlines() if ln.startswith(line)]
    assert [arg[3] for arg in args] == ["drift"]
    assert [[float(a) for a in arg[:3] + arg[4:]] for arg in args] == [[h, scene.fluid.g, 0.4, 0.5]]
    rows = np.loadtxt(rd / PADDLE_TABLE, comments="#")
    np.testing.assert_array_equal(rows[:, 2], absorber_target(scene))
    pad = read_paddle(rd.paddle_dat)
    t, x = rows[:, 0], rows[:, 1]
    # the paddle = the table + the integral of the absorption velocity, u_c = -sqrt(g/h)
    # (eta_measured - eta_target); paddle.dat prints 12 significant digits
    x_tab = ps.table_position(pad["time"], t, x, scene.geometry.x0)
    np.testing.assert_allclose(pad["x_measured"], x_tab + pad["absorb_offset"], rtol=0,
                               atol=1e-11)
    # drift T: u_c = -sqrt(g/h) (err - mean) - offset / T with err = eta_measured - eta_target,
    # its running mean over T and the offset as the step finds them (paddle.dat's row before:
    # a row every step); the mean rebuilt from the rows by the fix's recurrence, which starts
    # at the first step (row 1: the set-up's row 0 does not update it)
    T, k = 0.5, np.sqrt(scene.fluid.g / h)
    err = pad["eta_measured"] - pad["eta_target"]
    mean = np.zeros_like(err)
    dt = np.diff(pad["time"])
    for i in range(2, err.size):
        mean[i] = mean[i - 1] + (err[i - 1] - mean[i - 1]) * dt[i - 1] / T
    u_c = -k * (err[1:] - mean[1:]) - pad["absorb_offset"][:-1] / T
    np.testing.assert_allclose(pad["v_measured"][1:] - ps.table_velocity(pad["time"][1:], t, x),
                               u_c, rtol=0, atol=1e-6 * np.abs(pad["v_measured"]).max())
    # the target: the same clamped spline through the table's third column
    np.testing.assert_allclose(pad["eta_target"],
                               ps.table_position(pad["time"], t, rows[:, 2], 0.0),
                               rtol=0, atol=1e-11)
    # it acted: the water in front of the paddle follows the target only roughly
    assert np.abs(pad["absorb_offset"]).max() > 1e-5
    # and eta_measured is the elevation there, not noise: it follows the target's sign
    assert np.corrcoef(pad["eta_measured"], pad["eta_target"])[0, 1] > 0.5
    rec = json.loads(rd.run_json.read_text())["derived"]["paddle"]
    assert rec["absorb"] is True and rec["absorb_band"] == 0.4 and rec["absorb_drift"] == 0.5


def test_the_paddle_without_absorption_writes_no_absorption_columns(table_run):
    pad = read_paddle(table_run[1].paddle_dat)
    assert "f_pad[3]" not in table_run[1].paddle_dat.read_text()
    assert np.isnan(pad["absorb_offset"]).all() and pad["absorb_offset"].shape == pad["x_measured"].shape


def test_results_h5_holds_the_absorption(absorbing_run):
    from seawall.io.results import read_results
    from seawall.reduce.reduction import reduce_run

    scene, rd = absorbing_run
    res = read_results(reduce_run(rd.path))
    pad = read_paddle(rd.paddle_dat)
    for name in ("eta_measured", "eta_target", "absorb_offset"):
        np.testing.assert_array_equal(res[f"paddle/{name}"], pad[name])
    np.testing.assert_allclose(res["paddle/x_measured"] - res["paddle/x_commanded"],
                               res["paddle/absorb_offset"], rtol=0, atol=1e-11)
