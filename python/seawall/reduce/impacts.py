"""Per-wave wall loads from the wall force time series: peak, rise time, impulse, the pressure
profile at the peak, and over the run F_1/250 and p_max (:class:`WaveImpacts`).

Cutting the record into waves: by given boundary times (e.g. the zero down-crossings of
the incident eta at a gauge, moved by the travel time to the wall), or by the force itself:
the record is cut at its down-crossings about its mean (one per wave, as for a surface
elevation record) and each cut is moved to the lowest force between that down-crossing and
the next up-crossing, so that every load pulse lies whole inside one wave; with a
`min_period`, cuts closer than that to the one before are merged into the lower of them
(the ripples of an SPH force otherwise cut one wave into several).

Per wave, with F_s the still-water force [N/m]:

* peak force F_p = max F [N/m] (the total horizontal force) and its time;
* rise time [s]: from the last up-crossing of F_s + 0.1 (F_p - F_s) before the peak to the
  peak, divided by 0.9: the duration of a linear ramp from F_s to F_p with the same
  10 %-100 % time (for a linear rise it is the rise's duration);
* impulse [N s/m]: the integral of max(F - F_s, 0) over the wave (trapezoid rule), the
  impulse of the load above still water;
* the pressure profile at the peak's frame [Pa].

Over the run: F_1/250 [N/m], the force exceeded by one wave in 250: with 250 waves or more,
the empirical quantile of the peaks at exceedance probability 1/250 (Weibull plotting
positions k / (n + 1)); with fewer, a two-parameter Weibull distribution (Rayleigh is its
shape 2) fitted by maximum likelihood to the excess F_p - F_s of the peaks above still
water, at least 3 of them: an irregular sea has waves whose largest force stays below F_s
(a trough at the wall), which count as waves but not in the fit, so the fit's quantile is
taken at the exceedance n / n_above / 250 (1/250 of all the waves), plus F_s;
``F_1_250_method`` says which.  p_max
[Pa] is the largest pressure of the record (valid probes only), with its time and height.
"""

from __future__ import annotations

import math

import numpy as np
from MDAnalysis.analysis.results import Results

EXCEEDANCE = 1.0 / 250.0
RISE_LEVEL = 0.1
UNITS = {"wave_start": "s", "wave_end": "s", "peak_force": "N/m", "peak_time": "s",
         "rise_time": "s", "impulse": "N s/m", "peak_profile": "Pa", "z": "m",
         "F_1_250": "N/m", "n_waves": "1", "p_max": "Pa", "p_max_time": "s", "p_max_z": "m",
         "f_static": "N/m"}


class WaveImpacts:
    """Per-wave peak force, rise time, impulse and pressure profile (module docstring).

    Parameters (SI units)
    ----------
    time : frame times [s], increasing, uniformly or not.
    force : horizontal wall force per metre [N/m] at each time.
    pressure : [time, z] wall pressures [Pa] (NaN: dry), or None.
    z : probe heights [m] of `pressure`'s columns, or None.
    f_static : still-water force [N/m] (the base of rise times and impulses).
    boundaries : times [s] that cut the record into waves, or None (cut by the force's own
        down-crossings, module docstring).
    t_from : ignore the record before this time [s] (the ramp-up of the paddle).
    min_period : shortest wave [s] for the cuts made from the force (e.g. half the paddle
        period), or None (every down-crossing cuts).
    """

    def __init__(self, time, force, pressure=None, z=None, *, f_static=0.0, boundaries=None,
                 t_from=None, min_period=None):
        t, F = np.asarray(time, float), np.asarray(force, float)
        if t.ndim != 1 or t.shape != F.shape or t.size < 3:
            raise ValueError("time and force must be 1-D records of the same length (>= 3)")
        if not np.all(np.diff(t) > 0):
            raise ValueError("time must be increasing")
        if not np.all(np.isfinite(F)):
            raise ValueError("force holds NaN or inf")
        if not math.isfinite(f_static):
            raise ValueError(f"f_static = {f_static!r} N/m must be finite")
        keep = t >= (t[0] if t_from is None else float(t_from))
        if keep.sum() < 3:
            raise ValueError(f"t_from = {t_from} s leaves fewer than 3 frames of the record")
        self.time, self.force = t[keep], F[keep]
        self.pressure = None
        if pressure is not None:
            p = np.asarray(pressure, float)
            if p.ndim != 2 or p.shape[0] != t.size or z is None or len(z) != p.shape[1]:
                raise ValueError("pressure must be [time, z] with z the heights of its columns")
            self.pressure, self.z = p[keep], np.asarray(z, float)
        else:
            self.z = np.zeros(0)
        self.f_static = float(f_static)
        self.boundaries = None if boundaries is None else np.sort(np.asarray(boundaries, float))
        if min_period is not None and not (math.isfinite(min_period) and min_period > 0):
            raise ValueError(f"min_period = {min_period!r} s must be > 0")
        self.min_period = min_period
        self.results = Results()

    def run(self) -> "WaveImpacts":
        t, Fs = self.time, self.f_static
        cuts = (self._force_cuts() if self.boundaries is None
                else np.searchsorted(t, self.boundaries))
        cuts = np.unique(cuts[(cuts >= 0) & (cuts < t.size)])
        r = self.results
        # each wave: the frames from one cut to the next, both included
        rows = [self._wave(a, b + 1) for a, b in zip(cuts[:-1], cuts[1:])]
        names = ("wave_start", "wave_end", "peak_force", "peak_time", "rise_time", "impulse")
        for k, name in enumerate(names):
            r[name] = np.array([row[k] for row in rows], dtype=float)
        nz = self.z.size
        r.peak_profile = np.array([row[6] for row in rows]).reshape(len(rows), nz)
        r.z = self.z
        r.n_waves = len(rows)
        r.f_static = Fs
        r.F_1_250, r.F_1_250_method = f_one_in(r.peak_force, Fs)
        if self.pressure is not None and np.any(np.isfinite(self.pressure)):
            i, j = np.unravel_index(np.nanargmax(self.pressure), self.pressure.shape)
            r.p_max, r.p_max_time, r.p_max_z = float(self.pressure[i, j]), float(t[i]), float(self.z[j])
        else:
            r.p_max = r.p_max_time = r.p_max_z = math.nan
        r.units = dict(UNITS)
        return self

    def _force_cuts(self) -> np.ndarray:
        """Frame indices of the cuts: the lowest force between each down-crossing about the
        mean and the next up-crossing."""
        e = self.force - self.force.mean()
        down = np.nonzero((e[:-1] > 0) & (e[1:] <= 0))[0] + 1
        up = np.nonzero((e[:-1] <= 0) & (e[1:] > 0))[0] + 1
        # a record that starts (ends) below its mean starts (ends) between two waves
        cuts = [0] if e[0] <= 0 else []
        for d in down:
            nxt = up[up > d]
            end = nxt[0] if nxt.size else e.size
            cuts.append(d + int(np.argmin(self.force[d:end])))
        if self.min_period is not None:
            kept = []
            for c in cuts:
                # the record's start is a cut of its own, not one of a close pair
                if kept and kept[-1] != 0 and self.time[c] - self.time[kept[-1]] < self.min_period:
                    if self.force[c] < self.force[kept[-1]]:
                        kept[-1] = c
                    continue
                kept.append(c)
            cuts = kept
        return np.asarray(cuts, dtype=int)

    def _wave(self, a, b):
        t, F, Fs = self.time[a:b], self.force[a:b], self.f_static
        k = int(np.argmax(F))
        Fp, tp = float(F[k]), float(t[k])
        rise = math.nan
        if Fp > Fs:
            level = Fs + RISE_LEVEL * (Fp - Fs)
            below = np.nonzero(F[:k] <= level)[0]
            if below.size:
                i = below[-1]  # F[i] <= level < F[i + 1]
                t_level = t[i] + (level - F[i]) / (F[i + 1] - F[i]) * (t[i + 1] - t[i])
                rise = (tp - t_level) / (1.0 - RISE_LEVEL)
        impulse = float(_excess_integral(t, F - Fs))
        profile = (self.pressure[a + k] if self.pressure is not None else np.zeros(0))
        return float(t[0]), float(t[-1]), Fp, tp, rise, impulse, profile


def _excess_integral(t, g):
    """Integral of max(g, 0) dt, exact for g linear between samples (the crossings of 0 are
    interpolated)."""
    total = 0.0
    for i in range(t.size - 1):
        g0, g1, dt = g[i], g[i + 1], t[i + 1] - t[i]
        if g0 >= 0 and g1 >= 0:
            total += 0.5 * (g0 + g1) * dt
        elif g0 > 0 or g1 > 0:
            pos = max(g0, g1)
            total += 0.5 * pos * dt * pos / (abs(g0) + abs(g1))
    return total


def f_one_in(peaks, f_static=0.0, exceedance: float = EXCEEDANCE) -> tuple[float, str]:
    """(the force exceeded by a fraction `exceedance` of the waves [N/m], the estimator):
    "empirical" with at least 1/exceedance peaks, "weibull" (a two-parameter Weibull fit to
    the peaks above f_static, 3 or more of them), NaN and "none" otherwise (module
    docstring)."""
    peaks = np.asarray(peaks, float)
    n = peaks.size
    if n >= 1.0 / exceedance:
        return float(np.quantile(peaks, 1.0 - exceedance, method="weibull")), "empirical"
    excess = peaks - f_static
    excess = excess[excess > 0]
    if excess.size < 3:
        return math.nan, "none"
    from scipy.stats import weibull_min

    shape, _, scale = weibull_min.fit(excess, floc=0.0)
    p = exceedance * n / excess.size  # of the waves above still water
    return float(f_static + scale * (-math.log(p)) ** (1.0 / shape)), "weibull"


def f_one_in_spread(peaks, f_static=0.0, exceedance: float = EXCEEDANCE, *,
                    resamples: int = 400, seed: int = 0) -> float:
    """The sampling error [N/m] of :func:`f_one_in` from this record's waves: the standard
    deviation of the estimate over bootstrap resamples of the peaks (drawn with replacement,
    numpy default_rng(seed)); NaN where fewer than 3 of the resamples give a value."""
    peaks = np.asarray(peaks, float)
    rng = np.random.default_rng(seed)
    values = [f_one_in(rng.choice(peaks, peaks.size), f_static, exceedance)[0]
              for _ in range(resamples)]
    values = np.asarray([v for v in values if math.isfinite(v)])
    return float(values.std(ddof=1)) if values.size >= 3 else math.nan
