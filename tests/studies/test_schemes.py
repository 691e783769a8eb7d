"""studies.schemes: the wall-pressure noise measure the scheme comparison reports."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.studies.schemes import noise


def test_noise_is_the_ringing_about_the_running_mean_not_the_waves():
    t = np.arange(0.0, 40.0, 0.005)
    waves = 2e4 * np.sin(2 * np.pi * t / 8.0) ** 2         # a wave's pressure, seconds long
    ringing = 3e3 * np.sin(2 * np.pi * t * 7.0)            # sound at 7 Hz, rms 2.1 kPa
    p = np.column_stack([waves, waves + ringing])
    assert noise(t, p[:, :1]) < 0.02 * 2e4  # what the running mean leaves of the wave (~1 %)
    both = noise(t, p)
    assert both == pytest.approx(3e3 / np.sqrt(2) / np.sqrt(2), rel=0.1)  # half the samples ring


def test_noise_counts_wet_samples_after_the_start_only():
    t = np.arange(0.0, 20.0, 0.01)
    p = np.where(t[:, None] < 5.0, 1e6 * np.sin(50 * t)[:, None], 0.0) * np.ones((1, 3))
    p[::3, 1] = np.nan  # a probe that keeps falling dry
    assert noise(t, p) < 1e-6  # the start-up ringing before 5 s does not count
    assert np.isnan(noise(t, np.full((t.size, 2), np.nan)))
