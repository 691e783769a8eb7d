"""[paddle] forms: eq. (6), regular, JONSWAP and a record; one problem per bad field, each
naming the field and its rule; the table a table form drives the paddle with."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model import paddle_series as ps
from seawall.model import waves
from seawall.model.absorber import band_reading
from seawall.run.pipeline import paddle_record
from seawall.run.wave_vars import lammps_vars
from seawall.scene import SceneError, load_scene
from seawall.scene.paddle import paddle_form, scene_series
from testkit import SCENES

JONSWAP = SCENES / "seawall_jonswap.toml"


@pytest.fixture(scope="module")
def jonswap():
    """seawall_jonswap without its absorption (the forms' tests; absorption's own below)."""
    return load_scene(JONSWAP).replace({"paddle.absorb": None, "paddle.absorb_drift": None})


def problems(scene, changes) -> dict[str, str]:
    with pytest.raises(SceneError) as info:
        scene.replace(changes)
    return {p.field: p.rule for p in info.value.problems}


def test_forms_are_told_by_the_fields_given(jonswap):
    assert paddle_form(jonswap.paddle) == "jonswap"
    assert paddle_form(load_scene(SCENES / "seawall_paper.toml").paddle) == "eq6"
    assert paddle_form(load_scene(SCENES / "flume_biesel.toml").paddle) == "regular"


def test_jonswap_scene_drives_the_table_form(jonswap):
    v = lammps_vars(jonswap)
    series = scene_series(jonswap)
    assert v["paddle_table"] == "paddle.table" and (v["lambda"], v["omega"]) == ("0.0", "0.0")
    assert float(v["A"]) == np.abs(series.x).max()
    assert series.t[-1] == jonswap.paddle.duration
    short = jonswap.replace({"paddle.duration": None, "time.t_end": 50.0, "paddle.t_start": 2.0})
    assert scene_series(short).t[-1] == 48.0  # the default duration: t_end - t_start
    # the scene file's comment quotes the stroke range
    assert (round(series.x.min(), 2), round(series.x.max(), 2)) == (-0.42, 0.48)


def test_a_regular_scene_keeps_its_law_and_no_table():
    s = load_scene(SCENES / "flume_biesel.toml")
    assert lammps_vars(s)["paddle_table"] == "none"
    rec = paddle_record(s)
    assert rec["form"] == "regular"
    assert rec["amplitude"] == pytest.approx(
        0.5 * waves.piston_stroke(s.paddle.wave_height, s.paddle.period, _depth(s)), rel=1e-12)


def _depth(scene) -> float:
    from seawall.scene import geometry
    return float(geometry.still_water_depth(scene, scene.geometry.x0))


@pytest.mark.parametrize("changes, field, rule", [
    ({"paddle.Hs": 0.0}, "paddle.Hs", "must be > 0 m"),
    ({"paddle.Tp": -5.0}, "paddle.Tp", "must be > 0 s"),
    ({"paddle.jonswap_gamma": 0.5}, "paddle.jonswap_gamma", "must be in [1, 7]"),
    ({"paddle.jonswap_gamma": 8.0}, "paddle.jonswap_gamma", "must be in [1, 7]"),
    ({"paddle.seed": None}, "paddle.seed", "required with paddle.Hs (the jonswap form)"),
    ({"paddle.seed": -1}, "paddle.seed", "must be >= 0"),
    ({"paddle.seed": 1.5}, "paddle.seed", "must be an integer"),
    ({"paddle.n_components": 0}, "paddle.n_components", "must be in [1, 4096]"),
    ({"paddle.ramp": -1.0}, "paddle.ramp", "must be >= 0 s"),
    ({"paddle.ramp": 40.0}, "paddle.ramp", "ramp = 40.0 s must be <= duration / 2 = 30.0 s"),
    ({"paddle.duration": 0.0}, "paddle.duration", "must be > 0 s"),
    ({"paddle.amplitude": 0.5}, "paddle.amplitude", "must not be given with paddle.Hs"),
    ({"paddle.lam": -0.1}, "paddle.lam", "must not be given with paddle.Hs"),
    ({"paddle.Tp": None}, "paddle.Tp", "required with paddle.Hs"),
    # Hs = 3 m asks for 1.79 m of stroke, more than the 1.6 m behind the paddle
    ({"paddle.Hs": 3.0}, "geometry.x_left",
     "must be < geometry.x0 - the largest |paddle displacement| A = -0.19"),
])
def test_a_bad_jonswap_field_is_named_with_its_rule(jonswap, changes, field, rule):
    found = problems(jonswap, changes)
    assert field in found and rule in found[field], found


def write_record(path, t, y):
    path.write_text("# t [s]  value [m]\n" + "".join(f"{float(a)!r} {float(b)!r}\n" for a, b in zip(t, y)))
    return str(path)


def series_scene(jonswap, path, kind=None, ramp=None):
    paddle = {"series_file": str(path), "t_start": 0.0}
    if kind:
        paddle["series_kind"] = kind
    if ramp is not None:
        paddle["ramp"] = ramp
    return jonswap.replace({"paddle": paddle})


def test_a_displacement_record_is_the_table_as_given(jonswap, tmp_path):
    t = np.linspace(0.0, 30.0, 601)
    x = 0.2 * np.sin(2 * np.pi * t / 4.0) * np.sin(np.pi * t / 30.0)
    s = series_scene(jonswap, write_record(tmp_path / "x.txt", t, x))
    series = scene_series(s)
    np.testing.assert_array_equal(series.x, x)
    assert float(lammps_vars(s)["A"]) == np.abs(x).max()
    rec = paddle_record(s)
    assert rec["form"] == "series" and rec["series_kind"] == "displacement"
    assert len(rec["series_sha256"]) == 64


def test_an_elevation_record_becomes_biesel_stroke(jonswap, tmp_path):
    H, T = 0.4, 4.0
    t = np.arange(0.0, 40.0, 0.05)  # ten whole periods
    path = write_record(tmp_path / "eta.txt", t, 0.5 * H * np.cos(2 * np.pi * t / T))
    series = scene_series(series_scene(jonswap, path, "elevation", ramp=4.0))
    mid = (series.t > 4.0) & (series.t < 36.0)
    A = 0.5 * waves.piston_stroke(H, T, _depth(jonswap))
    np.testing.assert_allclose(series.x[mid], A * np.sin(2 * np.pi * series.t[mid] / T),
                               rtol=0, atol=1e-12)


def test_load_scene_reads_a_record_relative_to_the_scene_file(jonswap, tmp_path):
    t = np.linspace(0.0, 10.0, 101)
    write_record(tmp_path / "rec.txt", t, 0.1 * np.sin(np.pi * t / 10.0))
    text = JONSWAP.read_text()
    head, rest = text.split("[paddle]", 1)
    rest = rest.split("[walls]", 1)[1]
    (tmp_path / "scene.toml").write_text(head + '[paddle]\nseries_file = "rec.txt"\n\n[walls]'
                                         + rest)
    s = load_scene(tmp_path / "scene.toml")
    assert s.paddle.series_file == str(tmp_path / "rec.txt")
    np.testing.assert_array_equal(scene_series(s).t, t)


@pytest.mark.parametrize("rows, rule", [
    ("0 0\n1 0.1\n1 0.2\n", "row 3 has time 1.0 s, not after the time 1.0 s"),
    ("0 0\n1 nan\n", "row 2 has value nan, which is not a finite number"),
    ("0 0\n", "has 1 rows; it needs at least 2"),
    ("0 0 0\n1 0 0\n", "has 3 columns; it needs 2"),
    ("0 0\n1 abc\n", "is not a table of numbers"),
    ("0 0.05\n1 0.1\n", "the displacement starts at 0.05 m: it must start at 0"),
    ("0 0\n5 2.0\n10 0\n", None),  # 2 m of stroke: beyond the 1.6 m behind the paddle
])
def test_a_bad_record_is_named(jonswap, tmp_path, rows, rule):
    path = tmp_path / "bad.txt"
    path.write_text(rows)
    found = problems(jonswap, {"paddle": {"series_file": str(path)}})
    if rule is None:
        assert "must be < geometry.x0 - the largest |paddle displacement| A = -0.4 m" in \
            found["geometry.x_left"], found
        return
    assert rule in found["paddle.series_file"], found


def test_a_missing_record_and_a_bad_kind_are_named(jonswap, tmp_path):
    found = problems(jonswap, {"paddle": {"series_file": str(tmp_path / "none.txt")}})
    assert "cannot read" in found["paddle.series_file"], found
    found = problems(jonswap, {"paddle": {"series_file": "x", "series_kind": "speed"}})
    assert "must be one of 'displacement', 'elevation'" in found["paddle.series_kind"], found
    found = problems(jonswap, {"paddle": {"series_file": "x", "Hs": 0.5}})
    # two forms at once: the JONSWAP fields select the form, the record's are refused
    assert "must not be given with paddle.Hs (the jonswap form)" in found["paddle.series_file"]


def test_the_eq6_form_still_needs_its_fields():
    paper = load_scene(SCENES / "seawall_paper.toml")
    found = problems(paper, {"paddle.lam": None})
    assert "required with paddle.amplitude (the eq6 form)" in found["paddle.lam"], found
    found = problems(paper, {"paddle.Hs": 0.5})
    assert "must not be given with paddle.Hs" in found["paddle.amplitude"], found


def test_table_position_and_velocity_follow_the_series(jonswap):
    series = scene_series(jonswap)
    t = series.t[::37]
    np.testing.assert_allclose(ps.table_position(t, series.t, series.x), series.x[::37],
                               rtol=0, atol=1e-15)


# ---- active absorption (paddle.absorb) ------------------------------------------------------

def test_the_jonswap_scene_absorbs():
    assert load_scene(JONSWAP).paddle.absorb is True


def test_absorption_adds_the_target_elevation_and_the_band(jonswap, tmp_path):
    from seawall.io.paddle import read_paddle_table
    from seawall.run.pipeline import write_paddle_table
    from seawall.run.rundir import RunDir

    s = jonswap.replace({"paddle.absorb": True})
    v = lammps_vars(s)
    assert float(v["paddle_absorb"]) == 0.5 * _depth(s)  # the default band: half the depth
    assert float(lammps_vars(jonswap)["paddle_absorb"]) == 0.0
    assert float(lammps_vars(s.replace({"paddle.absorb_band": 0.8}))["paddle_absorb"]) == 0.8
    assert lammps_vars(s)["paddle_drift"] == "0.0"
    assert lammps_vars(s.replace({"paddle.absorb_drift": 50.0}))["paddle_drift"] == "50.0"
    rec = paddle_record(s)
    assert rec["absorb"] is True and rec["absorb_band"] == 0.5 * _depth(s)
    write_paddle_table(s, RunDir(tmp_path))
    rows = np.loadtxt(tmp_path / "paddle.table", comments="#")
    series = scene_series(s)
    # the target as the absorber's bands read it (repr: the exact floats)
    reading = band_reading(series.t, series.eta, w=0.5 * _depth(s), depth=_depth(s),
                           g=s.fluid.g)
    np.testing.assert_array_equal(rows[:, 2], reading)
    assert 1.05 < reading.std() / series.eta.std() < 1.2  # the high side: seawall.model.absorber
    np.testing.assert_array_equal(read_paddle_table(tmp_path / "paddle.table")[1], series.x)
    write_paddle_table(jonswap, RunDir(tmp_path))  # without absorption: two columns
    assert np.loadtxt(tmp_path / "paddle.table", comments="#").shape[1] == 2


def test_a_regular_paddle_with_absorption_runs_its_law_from_a_table():
    s = load_scene(SCENES / "flume_biesel.toml").replace({"paddle.absorb": True})
    v, series = lammps_vars(s), scene_series(s)
    assert v["paddle_table"] == "paddle.table" and v["omega"] == "0.0"
    A, omega = 0.5 * waves.piston_stroke(s.paddle.wave_height, s.paddle.period, _depth(s)), \
        2 * np.pi / s.paddle.period
    from seawall.model.paddle import paddle_position
    np.testing.assert_allclose(series.x, paddle_position(series.t, 0.0, A, s.paddle.lam, omega),
                               rtol=0, atol=1e-15)
    assert series.t[-1] == s.time.t_end and np.diff(series.t).max() <= s.paddle.period / 32 + 1e-12
    # linear theory after the ramp: the target is H/2 cos(omega t), the velocity's phase
    late = series.t > 10.0
    np.testing.assert_allclose(series.eta[late], 0.5 * s.paddle.wave_height
                               * np.cos(omega * series.t[late]), rtol=0,
                               atol=1e-4 * s.paddle.wave_height)
    rec = paddle_record(s)
    assert rec["form"] == "regular" and rec["table"] == "paddle.table" and rec["absorb"]


@pytest.mark.parametrize("changes,field,rule", [
    ({"paddle.absorb_band": 0.5}, "paddle.absorb_band", "only with paddle.absorb = true"),
    ({"paddle.absorb": True, "paddle.absorb_band": 0.0}, "paddle.absorb_band", "must be > 0 m"),
    ({"paddle.absorb": True, "paddle.absorb_band": 0.15}, "paddle.absorb_band",
     "must be in [2 resolution.dx, geometry.L / 4] = [0.2, 5] m"),
    ({"paddle.absorb": True, "paddle.absorb_band": 5.5}, "paddle.absorb_band",
     "must be in [2 resolution.dx, geometry.L / 4]"),
    ({"paddle.absorb": 1}, "paddle.absorb", "must be true or false"),
    ({"paddle.absorb_drift": 20.0}, "paddle.absorb_drift", "only with paddle.absorb = true"),
    ({"paddle.absorb": True, "paddle.absorb_drift": -1.0}, "paddle.absorb_drift",
     "must be > 0 s"),
])
def test_a_bad_absorption_field_is_named_with_its_rule(jonswap, changes, field, rule):
    got = problems(jonswap, changes)
    assert list(got) == [field] and rule in got[field], got


def test_a_displacement_record_cannot_absorb(jonswap, tmp_path):
    rec = tmp_path / "x.txt"
    rec.write_text("0 0\n1 0.01\n2 0\n")
    got = problems(jonswap, {"paddle.Hs": None, "paddle.Tp": None, "paddle.jonswap_gamma": None,
                             "paddle.seed": None, "paddle.n_components": None,
                             "paddle.duration": None, "paddle.ramp": None,
                             "paddle.series_file": str(rec), "paddle.absorb": True})
    assert list(got) == ["paddle.absorb"] and "series_kind = \"elevation\"" in got["paddle.absorb"]
