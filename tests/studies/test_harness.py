"""The study harness: Metric and CaseReport, run_case's outcomes (a guard stop and a failed
LAMMPS call are results), and the one running mean."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seawall.run.guards import GuardError, GuardStop
from seawall.run.lammps import LammpsError
from seawall.scene import load_scene
from seawall.studies import harness as H
from testkit import SCENES


def test_metric_values_are_floats_and_passed_is_a_bool():
    m = H.Metric("err", np.float32(2.5), "%", "< 3 %", np.bool_(True))
    assert type(m.value) is float and m.passed is True
    assert H.Metric("a / dx", 40, "-").passed is None
    with pytest.raises(AttributeError):
        m.value = 1.0  # frozen


def test_case_report_add_values_units():
    rep = H.CaseReport("front", "Front", "dambreak_martin_moyce.toml")
    rep.add("err", 4.0, "%", "<= 5 %", True)
    rep.add("a / dx", 40, "-")
    assert rep.values() == {"err": 4.0, "a / dx": 40.0}
    assert rep.units() == {"err": "%", "a / dx": "-"}
    assert [m.passed for m in rep.metrics] == [True, None]


def _scene():
    return load_scene(SCENES / "tank_hydrostatic.toml").replace({"time.t_end": 0.5})


def test_run_case_ok_guard_stop_and_error(monkeypatch, tmp_path):
    import seawall.run.pipeline as pipeline

    calls = []
    monkeypatch.setattr(pipeline, "run_scene",
                        lambda scene, run_dir, **kw: calls.append((run_dir, kw)))
    ok = H.run_case(_scene(), tmp_path / "a")
    assert (ok.status, ok.t_reached, ok.detail, ok.ok) == ("ok", 0.5, "", True)
    # a study reruns into its own folder: a case of another size replaces the old run
    assert calls == [(tmp_path / "a", {"overwrite": True})] and ok.wall_time >= 0

    stop = GuardStop("speed", 0.21, 2100, 7, 1.0, 0.5, "|v| = 5.1 > vmax = 4.5", {"speed": 1},
                     "sph/guard: speed ...")

    def guard(scene, run_dir, **kw):
        raise GuardError("stopped", stop=stop, returncode=1, log_tail="", command=[])

    monkeypatch.setattr(pipeline, "run_scene", guard)
    out = H.run_case(_scene(), tmp_path / "b")
    assert (out.status, out.t_reached, out.detail, out.ok) == \
        ("speed", 0.21, "|v| = 5.1 > vmax = 4.5", False)

    def fails(scene, run_dir, **kw):
        raise LammpsError("LAMMPS exited with code 1 in x\ncommand: lmp", returncode=1,
                          log_tail="ERROR: Lost atoms", command=["lmp"])

    monkeypatch.setattr(pipeline, "run_scene", fails)
    out = H.run_case(_scene(), tmp_path / "c")
    assert out.status == "error" and math.isnan(out.t_reached)
    assert out.detail == "LAMMPS exited with code 1 in x"


def test_running_mean_centred_windows_skip_dry_samples():
    t = np.arange(10) * 0.1
    p = np.arange(10.0)
    m = H.running_mean(t, p, 0.3)  # 3 samples
    np.testing.assert_allclose(m[1:-1], p[1:-1])
    assert m[0] == pytest.approx(0.5) and m[-1] == pytest.approx(8.5)  # cut at the ends
    q = p.copy()
    q[4:6] = np.nan
    m = H.running_mean(t, q, 0.3)
    assert m[3] == pytest.approx(2.5) and m[6] == pytest.approx(6.5)  # the wet ones
    assert np.isnan(m[4]) and np.isnan(m[5])  # fewer than half of the window wet
    assert np.isnan(H.running_mean(t, np.where(t < 0.55, np.nan, p), 0.3)[5])  # 1 of 3 wet
    two = H.running_mean(t, np.column_stack([p, 2 * p]), 0.3)  # along axis 0
    np.testing.assert_allclose(two[:, 1], 2 * two[:, 0])


def test_running_mean_full_windows():
    t = np.arange(8) * 0.5
    p = np.array([1.0, 3.0, 2.0, 6.0, 4.0, 0.0, 5.0, 7.0])
    m = H.running_mean(t, p, 1.0, full_windows=True, min_finite=1.0)  # 2 samples
    np.testing.assert_allclose(m, np.convolve(p, np.ones(2) / 2, mode="valid"), rtol=1e-15)
    p[3] = np.nan
    m = H.running_mean(t, p, 1.0, full_windows=True, min_finite=1.0)
    assert np.isnan(m[2]) and np.isnan(m[3]) and np.isfinite(m[[0, 1, 4, 5, 6]]).all()


def test_scene_changes_reads_integers_numbers_and_words():
    got = H.scene_changes(["resolution.kernel=wendland", "resolution.h_over_dx=2",
                           "geometry.wall_height=2.4", "run.ranks=1"])
    assert got == {"resolution.kernel": "wendland", "resolution.h_over_dx": 2,
                   "geometry.wall_height": 2.4, "run.ranks": 1}
    assert type(got["run.ranks"]) is int and type(got["geometry.wall_height"]) is float
    # an integer for a float field is that float
    scene = load_scene(SCENES / "flume_biesel.toml").replace(
        {k: got[k] for k in ("resolution.h_over_dx", "run.ranks")})
    assert scene.resolution.h_over_dx == 2.0 and scene.run.ranks == 1


def test_scene_changes_reads_booleans_and_none():
    got = H.scene_changes(["paddle.absorb=false", "paddle.absorb_drift=none",
                           "damping.length=True"])
    assert got == {"paddle.absorb": False, "paddle.absorb_drift": None, "damping.length": True}
    scene = load_scene(SCENES / "seawall_jonswap.toml").replace(
        {k: got[k] for k in ("paddle.absorb", "paddle.absorb_drift")})
    assert scene.paddle.absorb is False and scene.paddle.absorb_drift is None
