"""The overtopping case's analysis on synthetic records: incident waves of known Hm0 at the
gauges and a count behind the wall that rises at a known discharge."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.model import eurotop, spectra, waves
from seawall.scene import derived, load_scene
from seawall.scene.paddle import settings
from seawall.studies.validation.overtopping import FLUMES, flume_metrics
from seawall.studies.validation.sea_state import windows
from testkit import SCENES


@pytest.mark.parametrize("label,name,foreshore", FLUMES)
def test_flume_metrics_measure_q_and_take_eurotop_for_the_incident_waves(label, name,
                                                                         foreshore):
    scene = load_scene(SCENES / f"{name}.toml")
    w, d = windows(scene), derived(scene)
    s = settings(scene.paddle, scene.time.t_end)
    hm0 = 0.8 * s["Hs"]
    f, a = spectra.components(hm0, s["Tp"], s["gamma"], 64)
    phase = spectra.random_phases(64, 5)
    t = np.arange(0.0, scene.time.t_end, 1.0 / scene.output.gauge_rate)
    x = np.asarray(scene.output.gauges)
    eta = np.zeros((t.size, x.size))
    for fi, ai, pi in zip(f, a, phase):
        k = waves.wavenumber(1 / fi, w["h_toe"], scene.fluid.g)
        eta += ai * np.cos(2 * np.pi * fi * t[:, None] - k * x + pi)
    q_true = 4.0e-4  # m^3/s/m
    t_ot = np.arange(0.0, scene.time.t_end, 0.02)
    count = np.floor(q_true * t_ot / scene.resolution.dx ** 2)
    res = {"gauges/time": t, "gauges/eta": eta, "gauges/x": x,
           "overtopping/time": t_ot, "overtopping/count": count}
    metrics, note, series = flume_metrics(scene, res, label, foreshore)
    by = {m.name.split(",")[0].split(" (")[0]: m for m in metrics}
    q = next(m for m in metrics if m.name.startswith(f"{label}: q measured"))
    assert q.value == pytest.approx(1e3 * q_true, rel=0.02)  # the count's dx^2 steps
    hm0_m = by[f"{label}: Hm0 incident at the wall"].value
    assert hm0_m == pytest.approx(4 * np.sqrt(np.sum(a ** 2) / 2), rel=0.05)
    Rc = d["y_crest"] - d["y_swl"]
    tm10 = by[f"{label}: Tm-1"].value
    lo, mean, hi = eurotop.q_band(hm0_m, Rc, scene.geometry.ds, tm10, foreshore=foreshore)
    assert q.passed == (lo <= q_true <= hi)
    eq = next(m for m in metrics if m.name.startswith(f"{label}: EurOtop"))
    assert eq.value == pytest.approx(1e3 * mean, rel=1e-12)
    assert ("impulsive" in note) and (("non-impulsive" in note) != foreshore)
