"""The flume case's decay analysis: heights that fall as Lamb's viscous decay give back their
viscosity (no LAMMPS; the case itself runs in test_validate.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seawall.scene import derived
from seawall.studies.validation.common import case_scene
from seawall.studies.validation.flume import flume_decay


def test_flume_decay_reads_a_viscous_decay_back():
    """Heights that fall exactly as Lamb's viscous decay with the artificial viscosity's nu
    give back that nu and its ratio per wavelength; the target's nu loses 5 % over 3 L."""
    from seawall.model import physics, waves

    scene = case_scene("flume", "ci")
    d, p = derived(scene), scene.paddle
    depth = scene.geometry.ds
    L = waves.wavelength(p.period, depth)
    nu = physics.artificial_viscosity_nu(scene.fluid.alpha, d["c0"], d["cutoff"])
    ell = waves.viscous_decay_length(nu, p.period, depth)
    x = np.array(scene.output.gauges)
    measured = list(zip(x, p.wave_height * np.exp(-(x - x[0]) / ell)))
    m = {k.name.split(" (")[0].split(",")[0]: k.value
         for k in flume_decay(scene, measured, depth, L, "")}
    assert m["equivalent viscosity of that decay"] == pytest.approx(nu, rel=1e-9)
    assert m["measured height ratio per wavelength"] == pytest.approx(math.exp(-L / ell), rel=1e-9)
    assert m["its bulk decay alone: height ratio per wavelength"] == pytest.approx(
        math.exp(-L / ell), rel=1e-12)
    nu_target = m["viscosity that loses 5 % over 3 L"]
    assert math.exp(-3 * L / waves.viscous_decay_length(nu_target, p.period, depth)) == \
        pytest.approx(0.95, rel=1e-12)


def test_flume_decay_without_artificial_viscosity():
    """alpha = 0: the decay still gives its viscosity, the artificial viscosity's own is 0 and
    keeps the whole height."""
    from seawall.model import waves

    scene = case_scene("flume", "ci").replace({"fluid.alpha": 0.0})
    p, depth = scene.paddle, scene.geometry.ds
    L = waves.wavelength(p.period, depth)
    ell = waves.viscous_decay_length(1e-3, p.period, depth)
    x = np.array(scene.output.gauges)
    measured = list(zip(x, p.wave_height * np.exp(-(x - x[0]) / ell)))
    m = {k.name.split(" (")[0].split(",")[0]: k.value
         for k in flume_decay(scene, measured, depth, L, "")}
    assert m["equivalent viscosity of that decay"] == pytest.approx(1e-3, rel=1e-9)
    assert m["artificial viscosity as a shear viscosity"] == 0.0
    assert m["its bulk decay alone: height ratio per wavelength"] == 1.0
