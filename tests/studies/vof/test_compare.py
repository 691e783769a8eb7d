"""The SPH-vs-VOF comparison's metrics on synthetic results files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from seawall.io.results import write_results
from seawall.scene import geometry, load_scene
from seawall.studies.vof.compare import compare
from testkit import SCENES


def _synthetic(path, s, dp=0.0, deta=0.0, t_end=40.0):
    z = geometry.probe_heights(s)
    t = np.linspace(0.0, t_end, int(20 * t_end) + 1)
    hyd = geometry.hydrostatic_pressure(s, z)
    p = np.tile(hyd, (t.size, 1)) + dp * (hyd > 0)
    valid = np.tile(hyd > 0, (t.size, 1))
    p = np.where(valid, p, np.nan)
    f = np.trapezoid(np.nan_to_num(p), z, axis=1)
    nz = z.size
    wall = {"z": z, "time": t, "step": np.arange(t.size), "n_particles": np.zeros(t.size, int),
            "pressure_shepard": p, "pressure_alpha": p, "valid": valid,
            "kernel_sum": valid * 1.0, "wall_kernel_sum": np.zeros(valid.shape),
            "n_neighbours": valid.astype(int), "force_shepard": f,
            "force_alpha": f, "moment_shepard": f, "moment_alpha": f,
            "peak_pressure": hyd, "peak_time": np.zeros(nz), "peak_pressure_alpha": hyd,
            "peak_time_alpha": np.zeros(nz), "hydrostatic": hyd}
    ts = np.arange(0.0, t_end + 0.5, 1.0)
    xs = np.arange(s.geometry.x0 + 0.05, geometry.x_wall(s), 0.1)
    eta = geometry.y_swl(s) + 0.1 * np.sin(ts)[:, None] + deta + 0 * xs[None, :]
    surface = {"time": ts, "step": np.arange(ts.size), "x": xs, "eta": eta,
               "eta_body": eta}
    write_results(path, wall=wall, surface=surface, scene=s.to_dict(), attrs={"dt": 1e-4})
    return path


def test_compare_measures_known_offsets(tmp_path):
    s = load_scene(SCENES / "seawall_regular.toml")
    (tmp_path / "sph").mkdir()
    (tmp_path / "vof").mkdir()
    sph = _synthetic(tmp_path / "sph/results.h5", s)
    vof = _synthetic(tmp_path / "vof/results.h5", s, dp=1000.0, deta=0.02)
    c = compare(s, sph, vof, tmp_path / "figs")
    m = c.values()
    assert m["RMS eta SPH - VOF at x = 21.50 m (wall)"] == pytest.approx(0.02, abs=1e-9)
    assert m["RMS eta SPH - VOF at x = 11.60 m (mid-flume)"] == pytest.approx(0.02, abs=1e-9)
    wet = geometry.hydrostatic_pressure(s, geometry.probe_heights(s)) > 0
    for t in (10, 20, 30, 40):  # 1 kPa on the probes wet in both
        assert m[f"RMS p SPH (Shepard) - VOF, t = {t} s"] == pytest.approx(1.0)
        assert m[f"RMS p SPH (eq. 8) - VOF, mean over t = {t} -+ 0.5 s"] == pytest.approx(1.0)
    assert f"profile at 20 s: {wet.sum()} probes wet in both codes" in " ".join(c.notes)
    span = np.ptp(geometry.probe_heights(s)[wet])
    assert m["peak wall force, VOF"] - m["peak wall force, SPH Shepard"] == pytest.approx(
        span, rel=0.05)  # 1 kPa over the wet span
    assert m["RMS wall force SPH (Shepard) - VOF, 1 s means"] == pytest.approx(span, rel=0.05)
    assert all(Path(f).is_file() for f in c.figures)
    assert len(m) == len(c.metrics) and set(c.units().values()) == {"m", "kPa", "kN/m", "s"}


def test_compare_keeps_to_the_common_time_span(tmp_path):
    s = load_scene(SCENES / "seawall_regular.toml")
    (tmp_path / "sph").mkdir()
    (tmp_path / "vof").mkdir()
    sph = _synthetic(tmp_path / "sph/results.h5", s, t_end=21.0)  # a run stopped at 21 s
    vof = _synthetic(tmp_path / "vof/results.h5", s, dp=1000.0)
    c = compare(s, sph, vof, tmp_path / "figs")
    m = c.values()
    assert "RMS p SPH (Shepard) - VOF, t = 20 s" in m
    assert not any("t = 30 s" in k or "t = 40 s" in k for k in m)
    assert "mean wall force 5-21 s, VOF" in m
    assert any("overlap up to t = 21.00 s" in n for n in c.notes)
