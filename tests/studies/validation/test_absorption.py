"""The absorption case's analysis on synthetic gauge records: a wave group travelling
towards the paddle and the paddle's answer of a known reflection coefficient."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model import waves
from seawall.scene import load_scene
from seawall.studies.validation.absorption import F_BAND, paddle_split, window
from testkit import SCENES


@pytest.fixture(scope="module")
def scene():
    return load_scene(SCENES / "flume_absorption.toml")


def test_the_window_opens_after_the_paddles_group_and_closes_before_its_answer_returns(scene):
    t0, t1 = window(scene)
    g = scene.geometry
    x = np.asarray(scene.output.gauges) - g.x0
    h, grav = g.ds, scene.fluid.g
    # the group (8 s) has passed the far gauge even at the slow edge of the band
    assert t0 >= scene.paddle.duration + x.max() / waves.group_velocity(
        scene.paddle.Tp / F_BAND[1], h, grav)
    # the wave reflected by the far wall is not yet at the far gauge at the peak's speed
    assert t0 < (2 * g.L - x.max()) / waves.group_velocity(scene.paddle.Tp, h, grav)
    assert t1 <= scene.time.t_end and t1 - t0 > 3 * scene.paddle.Tp


@pytest.mark.parametrize("kr", [0.0, 0.05, 0.3, 1.0])
def test_paddle_split_returns_the_ratio_of_the_leaving_to_the_arriving_wave(scene, kr):
    t0, t1 = window(scene)
    rate = scene.output.gauge_rate
    t = np.arange(0.0, scene.time.t_end, 1.0 / rate)
    n = int(((t >= t0) & (t <= t1)).sum())
    x = np.asarray(scene.output.gauges)
    h = scene.geometry.ds
    rng = np.random.default_rng(3)
    eta = np.zeros((t.size, x.size))
    fp = 1.0 / scene.paddle.Tp
    t_first = t[t >= t0][0]
    for j in range(1, n // 2):  # FFT bins of the window: no leakage between frequencies
        f = j * rate / n
        if not F_BAND[0] * fp < f < F_BAND[1] * fp:
            continue
        k = waves.wavenumber(1.0 / f, h, scene.fluid.g)
        a, phi, psi = 0.01 * np.exp(-((f / fp - 1.0) / 0.3) ** 2), *rng.uniform(0, 6.3, 2)
        w = 2 * np.pi * f * (t[:, None] - t_first)
        eta += a * np.cos(w + k * x + phi) + kr * a * np.cos(w - k * x + psi)
    res = {"gauges/time": t, "gauges/eta": eta, "gauges/x": x,
           "paddle/absorb_offset": np.zeros(3)}
    out = paddle_split(scene, res)
    assert out["Kr"] == pytest.approx(kr, abs=1e-9)
    np.testing.assert_allclose(out["Kr_f"], kr, atol=1e-9)
    assert 0.0 < out["Kr_theory"] < 0.1 and out["offset_max"] == 0.0
