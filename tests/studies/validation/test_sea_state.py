"""The sea-state case's analysis on a synthetic record: the paddle's components, shoaled by
linear theory, travelling to the toe gauges with their group velocity and reflected there."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model import paddle_series as ps
from seawall.model import spectra, waves
from seawall.scene import load_scene
from seawall.scene.paddle import settings
from seawall.studies.validation.sea_state import fit_tp, shoaling, toe_metrics, windows
from testkit import SCENES


@pytest.fixture(scope="module")
def scene():
    return load_scene(SCENES / "seawall_jonswap.toml")


def test_fit_tp_finds_the_peak_of_a_jonswap_spectrum_between_bins():
    f = np.arange(1, 60) / 35.0  # a 35 s record's bins: 0.171, 0.2, 0.229 Hz near 0.2
    for gamma in (1.0, 3.3, 7.0):
        for tp in (4.6, 5.0, 5.3):
            s = 3.0 * spectra.jonswap(f, 1.0, tp, gamma)
            assert fit_tp(f, s, gamma, 4.0) == pytest.approx(tp, rel=1e-3)


def test_shoaling_is_one_at_one_depth_and_grows_into_shallower_water(scene):
    assert shoaling(scene, 4.0, 4.0) == pytest.approx(1.0, abs=1e-12)
    assert shoaling(scene, 4.0, 3.0) > 1.0


def linear_record(scene, reflection: float) -> dict:
    """results.h5's gauge data of the scene's paddle components, shoaled by linear theory,
    travelling to the gauges with their group velocity, reflected there by `reflection`."""
    g, w = scene.geometry, windows(scene)
    s = settings(scene.paddle, scene.time.t_end)
    f, a = spectra.components(s["Hs"], s["Tp"], s["gamma"], s["n_components"])
    phase = spectra.random_phases(s["n_components"], s["seed"])
    t = np.arange(0.0, scene.time.t_end, 1.0 / scene.output.gauge_rate)
    x = np.asarray(scene.output.gauges)
    eta = np.zeros((t.size, x.size))
    grav = scene.fluid.g
    for fi, ai, pi in zip(f, a, phase):
        k = waves.wavenumber(1 / fi, w["h_toe"], grav)
        ks = np.sqrt(waves.group_velocity(1 / fi, w["h_paddle"], grav)
                     / waves.group_velocity(1 / fi, w["h_toe"], grav))
        lag = (x - g.x0) / (0.5 * (waves.group_velocity(1 / fi, w["h_paddle"], grav)
                                   + waves.group_velocity(1 / fi, w["h_toe"], grav)))
        env = ps.taper(t[:, None] - lag, s["ramp"], s["duration"]) * (t[:, None] >= lag)
        om = 2 * np.pi * fi
        # the wave leaving the paddle at phase pi reaches x with k (x - x0) of phase
        eta += ks * ai * env * (np.cos(om * t[:, None] - k * (x - g.x0) + pi)
                                + reflection * np.cos(om * t[:, None] + k * (x - g.x0) + pi + 1.0))
    return {"gauges/time": t, "gauges/eta": eta, "gauges/x": x,
            "paddle/absorb_offset": np.zeros(2)}


def by_start(metrics):
    return lambda start: next(m for m in metrics if m.name.startswith(start))


def test_toe_metrics_find_the_shoaled_target_in_a_linear_record(scene, tmp_path):
    metrics = toe_metrics(scene, linear_record(scene, 0.4), tmp_path / "fig.png")
    metric = by_start(metrics)
    hm0 = metric("Hm0 incident at the toe / target")
    assert abs(hm0.value) < 2.0 and hm0.passed  # %: the window's leakage, not the physics
    tp = metric("peak period (JONSWAP fit)")
    # the periodograms of two windows of the same waves differ bin by bin: a few %
    assert abs(tp.value) < 4.0 and tp.passed
    kr = metric("Kr at the toe")
    # leakage between the bins of a 35 s window mixes the two directions a little
    assert kr.value == pytest.approx(0.4, abs=0.05)
    assert kr.target == "" and kr.passed is None  # the seawall's Kr is a result, no target
    assert (tmp_path / "fig.png").is_file()


def test_the_calibration_flume_is_read_without_shoaling_and_scores_its_zone(tmp_path):
    """jonswap_calibration as the case runs it (300 s): flat, so the target is the
    realisation itself; a small and a large reflection put the damping zone's Kr on either
    side of its target."""
    scene = load_scene(SCENES / "jonswap_calibration.toml").replace(
        {"time.t_end": 300.0, "paddle.duration": 300.0, "output.gauge_rate": 10.0})
    assert windows(scene)["h_toe"] == windows(scene)["h_paddle"] == 4.0
    for reflection, passed in ((0.03, True), (0.3, False)):
        metric = by_start(toe_metrics(scene, linear_record(scene, reflection),
                                      tmp_path / "fig.png", where="at the gauges (no seawall)",
                                      reflector="the damping zone", kr_target=0.1))
        hm0 = metric("Hm0 incident at the gauges (no seawall) / target")
        assert abs(hm0.value) < 2.0 and hm0.passed
        assert "shoaling 1.0000 (4 m -> 4 m)" in metric("target: ").name
        kr = metric("Kr at the gauges (no seawall) (the damping zone)")
        assert kr.value == pytest.approx(reflection, abs=0.05)
        assert kr.target == "< 0.1" and kr.passed is passed
