"""Per-wave impact statistics on synthetic force records whose answers are known exactly:
trains of triangular pulses on a still-water force, with set peaks, rise times and decays."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seawall.reduce.impacts import WaveImpacts, f_one_in, f_one_in_spread

DT = 0.001
FS = 40_000.0  # N/m, still-water force


def pulse_train(pulses, period=2.0, t_end=None):
    """F(t) = FS + triangles (peak P above FS, rise tr, decay td) starting at k period + 0.5."""
    t_end = t_end or period * len(pulses)
    t = np.round(np.arange(0, t_end + DT / 2, DT), 9)
    F = np.full_like(t, FS)
    for k, (P, tr, td) in enumerate(pulses):
        t0 = k * period + 0.5
        up = (t >= t0) & (t <= t0 + tr)
        down = (t > t0 + tr) & (t <= t0 + tr + td)
        F[up] += P * (t[up] - t0) / tr
        F[down] += P * (1 - (t[down] - t0 - tr) / td)
    return t, F


PULSES = [(20_000.0, 0.05, 0.2), (150_000.0, 0.01, 0.05), (60_000.0, 0.2, 0.4),
          (5_000.0, 0.1, 0.1), (90_000.0, 0.02, 0.3)]


def test_peaks_rise_times_impulses_and_profiles_of_a_pulse_train():
    t, F = pulse_train(PULSES)
    z = np.array([0.5, 1.5, 2.5])
    shape = np.array([1.0, 2.0, np.nan])  # a dry top probe
    p = F[:, None] * shape[None, :] / 1000.0
    r = WaveImpacts(t, F, p, z, f_static=FS).run().results
    assert r.n_waves == len(PULSES)
    P, tr, td = (np.array(c) for c in zip(*PULSES))
    np.testing.assert_allclose(r.peak_force, FS + P, rtol=1e-12)
    np.testing.assert_allclose(r.peak_time, np.arange(5) * 2.0 + 0.5 + tr, atol=1e-9)
    np.testing.assert_allclose(r.rise_time, tr, rtol=1e-9)
    np.testing.assert_allclose(r.impulse, P * (tr + td) / 2, rtol=1e-9)  # triangle areas
    np.testing.assert_allclose(r.peak_profile[:, :2], (FS + P)[:, None] * shape[:2] / 1000.0)
    assert np.all(np.isnan(r.peak_profile[:, 2]))
    assert r.p_max == pytest.approx((FS + 150_000.0) * 2.0 / 1000.0)
    assert (r.p_max_time, r.p_max_z) == (pytest.approx(2.51), 1.5)
    # every wave holds its whole pulse and the waves tile the record
    assert np.all(r.wave_start < r.peak_time - tr)
    assert np.all(r.wave_end >= r.peak_time + td - 1e-9)
    np.testing.assert_allclose(r.wave_start[1:], r.wave_end[:-1])
    assert r.units["impulse"] == "N s/m" and r.units["F_1_250"] == "N/m"


def test_given_boundaries_cut_the_same_waves():
    t, F = pulse_train(PULSES)
    r = WaveImpacts(t, F, f_static=FS, boundaries=np.r_[np.arange(5) * 2.0 + 0.2, 9.9]).run().results
    assert r.n_waves == 5
    np.testing.assert_allclose(r.impulse, [P * (a + b) / 2 for P, a, b in PULSES], rtol=1e-9)
    np.testing.assert_allclose(r.wave_start, np.arange(5) * 2.0 + 0.2)
    # t_from drops the first wave
    r = WaveImpacts(t, F, f_static=FS, t_from=2.1).run().results
    np.testing.assert_allclose(r.peak_force, FS + np.array([P for P, _, _ in PULSES[1:]]))


def test_min_period_merges_the_cuts_of_a_rippled_force():
    # a 25 Hz ripple of 3 kN/m on the train cuts every wave into many; with half the 2 s
    # period as the shortest wave the five pulses come back whole
    t, F = pulse_train(PULSES)
    F = F + 3000.0 * np.sin(2 * np.pi * 25 * t)
    assert WaveImpacts(t, F, f_static=FS).run().results.n_waves > len(PULSES)
    r = WaveImpacts(t, F, f_static=FS, min_period=1.0).run().results
    assert r.n_waves == 5
    P = np.array([p for p, _, _ in PULSES])
    np.testing.assert_allclose(r.peak_force, FS + P, atol=3000.0)
    with pytest.raises(ValueError, match="min_period = 0"):
        WaveImpacts(t, F, min_period=0)


def test_f_1_250_empirical_with_250_waves_or_more():
    # peaks 1 .. 1000: Weibull plotting position p = k/1001, p = 0.996 at k = 996.996
    peaks = np.arange(1, 1001, dtype=float)
    value, method = f_one_in(peaks)
    assert method == "empirical" and value == pytest.approx(996.996, rel=1e-9)


def test_f_1_250_from_a_weibull_fit_with_fewer_waves():
    # 100 peaks at the plotting-position quantiles of a Weibull (shape 1.6, scale 30 kN/m)
    # above FS: the fit recovers it, F_1/250 = FS + 30e3 (ln 250)^(1/1.6) = FS + 73.43 kN/m
    k, lam, n = 1.6, 30_000.0, 100
    p = (np.arange(1, n + 1) - 0.5) / n
    peaks = FS + lam * (-np.log1p(-p)) ** (1 / k)
    value, method = f_one_in(peaks, FS)
    assert method == "weibull"
    assert value == pytest.approx(FS + lam * math.log(250) ** (1 / k), rel=0.03)
    # Rayleigh peaks (shape 2): F_1/250 = FS + sigma sqrt(2 ln 250)
    sigma = 20_000.0
    peaks = FS + sigma * np.sqrt(-2 * np.log1p(-p))
    value, _ = f_one_in(peaks, FS)
    assert value == pytest.approx(FS + sigma * math.sqrt(2 * math.log(250)), rel=0.03)
    assert f_one_in([1.0, 2.0]) == (pytest.approx(math.nan, nan_ok=True), "none")


def test_f_1_250_counts_the_waves_below_still_water_but_fits_those_above():
    # the 100 Weibull peaks above and 25 waves whose force stays below still water: 1/250 of
    # the 125 waves is 1/200 of those above
    k, lam, n = 1.6, 30_000.0, 100
    p = (np.arange(1, n + 1) - 0.5) / n
    above = FS + lam * (-np.log1p(-p)) ** (1 / k)
    peaks = np.concatenate([FS - np.linspace(100.0, 2000.0, 25), above])
    value, method = f_one_in(peaks, FS)
    assert method == "weibull"
    assert value == pytest.approx(FS + lam * math.log(200) ** (1 / k), rel=0.03)
    assert value < f_one_in(above, FS)[0]  # more waves, the same largest: a lower 1/250
    assert f_one_in(np.r_[FS - 1.0, FS + 1.0, FS + 2.0], FS)[1] == "none"  # 2 above


def test_bad_records_are_refused():
    t = np.arange(10.0)
    with pytest.raises(ValueError, match="same length"):
        WaveImpacts(t, np.zeros(9))
    with pytest.raises(ValueError, match="NaN"):
        WaveImpacts(t, np.r_[np.zeros(9), np.nan])
    with pytest.raises(ValueError, match="t_from = 8.5 s leaves fewer than 3"):
        WaveImpacts(t, np.zeros(10), t_from=8.5)
    with pytest.raises(ValueError, match=r"pressure must be \[time, z\]"):
        WaveImpacts(t, np.zeros(10), np.zeros((10, 2)), [1.0])


def test_the_spread_of_f_1_250_shrinks_with_more_waves():
    # Weibull peaks (shape 1.6, 30 kN/m above FS): 4x the waves, about half the spread
    rng = np.random.default_rng(2)
    few = FS + 30_000.0 * rng.weibull(1.6, 40)
    many = FS + 30_000.0 * rng.weibull(1.6, 160)
    s_few, s_many = (f_one_in_spread(p, FS, resamples=100) for p in (few, many))
    assert 0.3 < s_many / s_few < 0.8
    assert s_few == f_one_in_spread(few, FS, resamples=100)  # seeded: the same resamples
    assert math.isnan(f_one_in_spread([FS + 1.0, FS + 2.0], FS))
