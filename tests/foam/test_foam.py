"""seawall.foam: the interFoam (VOF) case built from a scene, its reduction to the SPH results
layout, and the SPH-vs-VOF comparison metrics.  The runs need OpenFOAM v1912 and skip
without it; the rest uses synthetic files."""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seawall.foam import case as fc
from seawall.io.results import check_layout, read_results, write_results
from seawall.model.paddle import paddle_position, paddle_velocity
from seawall.scene import derived, geometry, load_scene
from seawall.studies import vof as fr
from testkit import SCENES


def _foam_available() -> bool:
    try:
        fc.foam_env()
    except fc.FoamMissing:
        return False
    return True


needs_foam = pytest.mark.skipif(not _foam_available(),
                                reason="OpenFOAM v1912 not installed (make foam-setup as root)")


def scene(name, **changes):
    s = load_scene(SCENES / f"{name}.toml")
    return s.replace(changes) if changes else s


# ------------------------------------------------------------------------------------------
# the mesh and the case files
# ------------------------------------------------------------------------------------------

def test_paper_mesh_has_grid_lines_on_still_water_and_crest_and_probe_sized_wall_cells():
    s = scene("seawall_paper", **{"resolution.dx": 0.1})
    m = fc.plan_mesh(s)
    assert m.xs == (1.6, 21.6) and m.nx == (200,)
    assert m.levels == ("bed", "swl", "crest", "top")
    # at the wall: 3 m of water and 3 m of wall above it in 0.1 m cells = the probe spacing
    assert m.ny[:2] == (30, 30)
    assert m.grading[:2] == (1.0, 1.0)
    first = fc._first_cell(12.0 - 7.0, m.ny[2], m.grading[2])
    assert first <= 1.05 * 0.1 and fc._first_cell(5.0, m.ny[2] - 1, m.grading[2]) > 1.05 * 0.1
    assert m.n_cells == 200 * (60 + m.ny[2])


def test_dambreak_mesh_breaks_at_the_column_edge():
    s = scene("dambreak_buchner", **{"resolution.dx": 0.02})
    m = fc.plan_mesh(s)
    assert m.xs == pytest.approx((0.02, 1.22, 3.24))
    assert m.nx == (60, 101)
    assert m.levels[-1] == "top"


def _vertices(text):
    block = text[text.index("vertices"):text.index("blocks")]
    return np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", block)])


def test_block_mesh_bottom_follows_the_bed_and_names_the_patches():
    # the bed rises less, the lid comes down to 11.83 m: the paddle must stay below it
    s = scene("seawall_paper", **{"resolution.dx": 0.1, "geometry.x_toe": 5.0,
                                  "geometry.paddle_height": 11.0})
    m = fc.plan_mesh(s)
    assert m.xs == (1.6, 5.0, 21.6)
    text = fc.block_mesh_dict(s, m)
    v = _vertices(text)
    assert len(v) == 2 * len(m.xs) * len(m.levels)
    for x in m.xs:
        col = v[(v[:, 0] == x) & (v[:, 2] == 0)]
        assert col[:, 1].min() == pytest.approx(float(geometry.bed_height(s, x)))
        assert col[:, 1].max() == pytest.approx(derived(s)["y_top"])
    assert text.count("hex (") == (len(m.xs) - 1) * (len(m.levels) - 1)
    for patch, kind in (("paddle", "patch"), ("seawall", "wall"), ("bed", "wall"),
                        ("atmosphere", "patch"), ("frontAndBack", "empty")):
        assert re.search(rf"{patch}\s*{{\s*type {kind};", text)


def test_paddle_table_is_the_derivative_of_eq6():
    s = scene("seawall_paper")
    tab = fc.paddle_table(s, t_end=10.0)
    p = s.paddle
    assert tab[-1, 0] >= 10.0
    np.testing.assert_array_equal(tab[:, 1], paddle_velocity(tab[:, 0], p.amplitude, p.lam,
                                                              p.omega, p.t_start))
    # integrating the table (what the inflow displaces) gives the eq. (6) stroke
    x = s.geometry.x0 + np.concatenate([[0], np.cumsum(np.diff(tab[:, 0])
                                                        * 0.5 * (tab[1:, 1] + tab[:-1, 1]))])
    ref = paddle_position(tab[:, 0], s.geometry.x0, p.amplitude, p.lam, p.omega, p.t_start)
    assert np.max(np.abs(x - ref)) < 1e-3 * p.amplitude


def test_case_files(tmp_path):
    s = scene("seawall_regular")
    m = fc.build_case(s, tmp_path)
    assert fc.max_time_step(s) == pytest.approx(3.4 / 100, rel=1e-6)  # T / 100 > 1 / probe_rate
    assert fc.max_time_step(scene("dambreak_buchner")) == pytest.approx(1 / 500)
    ctrl = (tmp_path / "system/controlDict").read_text()
    assert float(re.search(r"maxDeltaT\s+([0-9.e-]+);", ctrl).group(1)) == pytest.approx(0.034)
    assert "endTime         40;" in ctrl
    probes = re.search(r"wallProbes.*?probeLocations\s*\((.*?)\n\s*\);", ctrl, re.S).group(1)
    pts = np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", probes)])
    # the wall faces (0.1 m cells = the probe spacing: the faces are the SPH probes)
    np.testing.assert_allclose(pts[:, 1], geometry.probe_heights(s), atol=1e-9)
    assert np.all(pts[:, 0] == geometry.x_wall(s))
    edges = fc.layer_edges(s, m, geometry.x_wall(s))
    assert edges[0] == pytest.approx(1.0) and edges[-1] == pytest.approx(12.0)
    assert np.all(np.diff(edges) > 0) and np.diff(edges).max() < 4.5 * 0.1
    box = re.search(r"box \(([^)]*)\) \(([^)]*)\)", (tmp_path / "system/setFieldsDict")
                    .read_text()).group(2).split()
    assert float(box[1]) == pytest.approx(geometry.y_swl(s))
    u = (tmp_path / "0/U").read_text()
    assert "variableHeightFlowRateInletVelocity" in u
    rows = re.search(r"flowRate\s+table\s*\((.*?)\n\s*\);", u, re.S).group(1)
    q = np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", rows)])
    tab = fc.paddle_table(s)
    np.testing.assert_allclose(q, np.column_stack([tab[:, 0], tab[:, 1] * 4.0]), atol=1e-8)
    assert "value 4" in (tmp_path / "constant/hRef").read_text()
    assert "rho             1000;" in (tmp_path / "constant/transportProperties").read_text()
    assert m.n_cells > 0


# ------------------------------------------------------------------------------------------
# reading OpenFOAM output (synthetic files)
# ------------------------------------------------------------------------------------------

def test_read_probes_drops_repeated_times(tmp_path):
    f = tmp_path / "p"
    f.write_text("# Probe 0 (1 2 0.5)\n# Probe 1 (1 3 0.5)\n#       Probe     0     1\n"
                 "#        Time\n0.1  10  20\n0.2  11  21\n0.2  12  22\n0.3  13  23\n")
    t, v = fc.read_probes(f)
    np.testing.assert_allclose(fc.probe_locations(f), [[1, 2, 0.5], [1, 3, 0.5]])
    np.testing.assert_allclose(t, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(v, [[10, 20], [12, 22], [13, 23]])


def test_read_internal_field_scalar_and_vector(tmp_path):
    (tmp_path / "a").write_text("FoamFile{}\ndimensions [0 0 0 0 0 0 0];\n\ninternalField   "
                                "nonuniform List<scalar> \n3\n(\n0.5\n1\n2e-3\n)\n;\n\n"
                                "boundaryField\n{\n    left { type zeroGradient; }\n}\n")
    np.testing.assert_allclose(fc.read_internal_field(tmp_path / "a"), [0.5, 1, 2e-3])
    (tmp_path / "C").write_text("internalField   nonuniform List<vector> \n2\n(\n(1 2 0.5)\n"
                                "(3 4 0.5)\n)\n;\nboundaryField\n{\n    x { value nonuniform "
                                "List<vector> 1((9 9 9)); }\n}\n")
    np.testing.assert_allclose(fc.read_internal_field(tmp_path / "C"), [[1, 2, .5], [3, 4, .5]])
    (tmp_path / "u").write_text("internalField   uniform 0;\n")
    with pytest.raises(ValueError, match="uniform internalField 0"):
        fc.read_internal_field(tmp_path / "u")


def test_surface_is_the_highest_half_crossing_per_column():
    edges = np.array([0.0, 1.0, 2.0, 3.0])
    x = np.array([0.5] * 4 + [1.5] * 4 + [2.5] * 4)
    y = np.array([0.5, 1.5, 2.5, 3.5] * 3)
    alpha = np.array([1, 0.7, 0.1, 0.0,      # crossing 1.5 + 0.2 / 0.6
                      0, 0, 0, 0,            # dry column
                      1, 0.2, 0.9, 0.0])     # a detached blob above: its crossing counts
    cols, eta, body = fc.surface_from_alpha(edges, x, y, alpha)
    np.testing.assert_allclose(cols, [0.5, 1.5, 2.5])
    assert eta[0] == pytest.approx(1.5 + 0.2 / 0.6)
    assert np.isnan(eta[1])
    assert eta[2] == pytest.approx(2.5 + 0.4 / 0.9)
    # the body's surface: the first crossing above the bed, the blob left out
    assert body[0] == pytest.approx(eta[0]) and np.isnan(body[1])
    assert body[2] == pytest.approx(0.5 + 0.5 / 0.8)


def test_front_is_the_first_half_crossing_from_the_column():
    x = np.array([0.5, 1.5, 2.5, 3.5])
    a = np.array([[1, 1, 0, 0], [1, 0.75, 0.25, 0.9], [0.2, 0, 0, 0], [1, 1, 1, 1]])
    f = fc.front_from_alpha(x, a)
    assert f[0] == pytest.approx(2.0) and f[1] == pytest.approx(2.0)
    assert np.isnan(f[2]) and f[3] == 3.5


# ------------------------------------------------------------------------------------------
# OpenFOAM missing
# ------------------------------------------------------------------------------------------

def test_missing_bashrc_says_how_to_install(monkeypatch, tmp_path):
    monkeypatch.setenv("SEAWALL_FOAM_BASHRC", str(tmp_path / "nowhere" / "bashrc"))
    with pytest.raises(fc.FoamMissing, match=r"apt-get install -y openfoam"):
        fc.foam_env()


def test_cli_without_openfoam_on_path_exits_7_with_the_hint(tmp_path):
    # a PATH with the shell tools the bashrc needs but no OpenFOAM binaries
    fake = tmp_path / "bin"
    fake.mkdir()
    for tool in ("bash", "env", "dirname", "basename", "cat", "sed", "grep", "uname", "id"):
        if shutil.which(tool):
            (fake / tool).symlink_to(shutil.which(tool))
    env = dict(os.environ, PATH=str(fake), PYTHONPATH=str(Path(fc.__file__).parents[2]))
    out = subprocess.run([sys.executable, "-m", "seawall.cli", "foam",
                          str(SCENES / "dambreak_martin_moyce.toml"), "--out",
                          str(tmp_path / "case")], env=env, capture_output=True, text=True)
    assert out.returncode == 7, out.stderr
    assert "apt-get install -y openfoam" in out.stderr
    if fc.foam_bashrc().is_file():  # installed, but not on this PATH
        assert "OpenFOAM tools not on PATH: blockMesh, setFields, interFoam" in out.stderr
    assert not (tmp_path / "case" / "log.interFoam").exists()


def test_cli_foam_needs_a_scene_or_report(capsys):
    from seawall.cli import main

    assert main(["foam"]) == 2
    assert "give a scene file, or --report" in capsys.readouterr().err


# ------------------------------------------------------------------------------------------
# the comparison metrics (synthetic results files)
# ------------------------------------------------------------------------------------------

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
            "kernel_sum": valid * 1.0, "n_neighbours": valid.astype(int), "force_shepard": f,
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
    s = scene("seawall_regular")
    (tmp_path / "sph").mkdir()
    (tmp_path / "vof").mkdir()
    sph = _synthetic(tmp_path / "sph/results.h5", s)
    vof = _synthetic(tmp_path / "vof/results.h5", s, dp=1000.0, deta=0.02)
    c = fr.compare(s, sph, vof, tmp_path / "figs")
    m = c.metrics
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


def test_compare_keeps_to_the_common_time_span(tmp_path):
    s = scene("seawall_regular")
    (tmp_path / "sph").mkdir()
    (tmp_path / "vof").mkdir()
    sph = _synthetic(tmp_path / "sph/results.h5", s, t_end=21.0)  # a run stopped at 21 s
    vof = _synthetic(tmp_path / "vof/results.h5", s, dp=1000.0)
    c = fr.compare(s, sph, vof, tmp_path / "figs")
    assert "RMS p SPH (Shepard) - VOF, t = 20 s" in c.metrics
    assert not any("t = 30 s" in k or "t = 40 s" in k for k in c.metrics)
    assert "mean wall force 5-21 s, VOF" in c.metrics
    assert any("overlap up to t = 21.00 s" in n for n in c.notes)


def test_a_run_is_reused_only_for_its_scene(tmp_path):
    import json

    s = scene("seawall_paper", **{"resolution.dx": 0.1})
    old = s.to_dict()
    del old["resolution"]["kernel"]  # a run written before the field existed (default lucy)
    (tmp_path / "run.json").write_text(json.dumps({"scene": old}))
    assert fr._same_scene(tmp_path, s)
    assert not fr._same_scene(tmp_path, s.replace({"resolution.dx": 0.2}))
    assert not fr._same_scene(tmp_path / "nothing", s)


def test_wall_time_parsers(tmp_path):
    (tmp_path / "log.lammps").write_text("Loop time of 408.799 on 2 procs for 507693 steps with "
                                         "7694 atoms\n\n99.1% CPU use with 2 MPI tasks x 1\n")
    assert fr.sph_wall_time(tmp_path) == {"loop_time_s": 408.799, "ranks": 2, "steps": 507693,
                                          "cpu_use_percent": 99.1}
    (tmp_path / "foam.json").write_text('{"mesh": {"n_cells": 10}, "np": 1, '
                                        '"load_average_start": [1, 2, 3]}')
    (tmp_path / "log.interFoam").write_text("Time = 0.1\nPhase-1 volume fraction = 0.25  Min(a"
                                            "lpha.water) = 0\n\nExecutionTime = 1.5 s  ClockT"
                                            "ime = 2 s\n\nTime = 0.2\nPhase-1 volume fracti"
                                            "on = 0.26  Min\nExecutionTime = 2.5 s  ClockTime"
                                            " = 4 s\n")
    assert fr.vof_volume_change(tmp_path) == pytest.approx(0.04)
    v = fr.vof_wall_time(tmp_path)
    assert v["steps"] == 2 and v["execution_time_s"] == 2.5 and v["clock_time_s"] == 4.0


# ------------------------------------------------------------------------------------------
# small interFoam runs (OpenFOAM present)
# ------------------------------------------------------------------------------------------

@needs_foam
def test_small_paddle_case_runs_and_reduces_to_the_sph_layout(tmp_path):
    from seawall.reduce.figures import plot_run

    s = scene("seawall_small", **{"resolution.dx": 0.03, "time.t_end": 1.0})
    run = fc.run_foam(s, tmp_path / "case")
    assert check_layout(run.results) == []
    r = read_results(run.results)
    assert r.attrs["solver"] == "interFoam"
    # the inflow the solver applied displaces eq. (6)'s stroke (the table is its derivative)
    err = np.abs(r["paddle/x_measured"] - r["paddle/x_commanded"])
    assert err.max() < 0.02 * s.paddle.amplitude
    assert np.abs(r["paddle/v_measured"]).max() > 0.5 * s.paddle.amplitude * s.paddle.omega \
        * (1 - math.exp(s.paddle.lam * 1.0))
    # at rest the wall carries hydrostatic pressure (p = 0 on the still surface: hRef = y_swl)
    z, hyd = r["wall/z"], r["wall/hydrostatic"]
    deep = z < geometry.y_swl(s) - 0.03
    first = r["wall/pressure_shepard"][0]
    np.testing.assert_allclose(first[deep], hyd[deep], rtol=0.03, atol=20.0)
    assert not r["wall/valid"][0][z > geometry.y_swl(s) + 0.05].any()
    # the free surface starts on the still-water level
    assert r["surface/time"][0] == 0.0
    np.testing.assert_allclose(r["surface/eta"][0], geometry.y_swl(s), atol=0.25 * 0.03)
    names = {p.name for p in plot_run(run.case)}
    assert {"fig3_paddle.png", "fig7_profiles.png", "wall_force.png"} <= names


@needs_foam
def test_small_dambreak_front_advances_from_the_column(tmp_path):
    s = scene("dambreak_martin_moyce", **{"resolution.dx": 0.05, "time.t_end": 0.3})
    fc.run_foam(s, tmp_path / "case")
    t, x = fc.front_series(tmp_path / "case", s)
    a = s.geometry.fill_length
    assert x[0] == pytest.approx(a, abs=0.05)
    assert x[-1] > 2.0 * a  # Martin & Moyce: Z = 2.9 at T = t sqrt(2g/a) = 2.4
    assert np.all(np.diff(x[np.isfinite(x)]) > -0.05)
