"""Scene config: the paper's values, derived numbers, LAMMPS variables, validation."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from seawall.model import physics
from seawall.run.runtime import repo_root
from seawall.run.wave_vars import LAMMPS_VAR_NAMES, lammps_vars
from seawall.scene import (Fluid, Scene, SceneError, derived, geometry, load_scene, scene_from_dict,
                           with_overrides)

SCENES = repo_root() / "inputs" / "scenes"

# ---------------------------------------------------------------------------------------------
# the paper scene
# ---------------------------------------------------------------------------------------------


def test_paper_scene_has_the_papers_values(paper_scene):
    s = paper_scene
    assert s.name == "seawall_paper"
    g = s.geometry
    assert (g.x_left, g.x0, g.L, g.x_toe, g.slope, g.ds) == (0.0, 1.6, 20.0, 1.6, 0.05, 3.0)
    assert s.paddle is not None
    assert (s.paddle.amplitude, s.paddle.lam, s.paddle.omega) == (0.5, -0.1, 10.0)
    assert (s.fluid.gamma, s.fluid.mach, s.fluid.v_max) == (7.0, 0.1, 15.0)
    assert s.time.t_end == 40.0
    assert s.walls.D is None and (s.walls.p1, s.walls.p2) == (12.0, 4.0)
    assert s.run.ranks == 2


def test_paper_derived_numbers(paper_scene):
    d = derived(paper_scene)
    assert d["x_wall"] == pytest.approx(21.6, abs=1e-12)
    assert d["y_wall_toe"] == pytest.approx(1.0, abs=1e-12)
    assert d["y_swl"] == pytest.approx(4.0, abs=1e-12)
    assert d["depth_paddle"] == pytest.approx(4.0, abs=1e-12)
    assert d["y_top"] == pytest.approx(12.0, abs=1e-12)
    assert d["c0"] == pytest.approx(150.0, rel=1e-12)
    assert d["mach"] == pytest.approx(0.1, rel=1e-12)
    dx = paper_scene.resolution.dx
    h = 1.3 * dx
    assert d["h"] == pytest.approx(h, rel=1e-12)
    assert d["cutoff"] == pytest.approx(2.0 * h, rel=1e-12)
    assert d["dt"] == pytest.approx(0.1 * h / (150.0 + 15.0), rel=1e-12)
    assert d["mass"] == pytest.approx(1000.0 * dx * dx, rel=1e-12)
    assert d["B"] == pytest.approx(150.0**2 * 1000.0 / 7.0, rel=1e-12)
    assert d["D"] == pytest.approx(5.0 * 9.81 * 4.0, rel=1e-12)
    assert d["r0"] == pytest.approx(dx, rel=1e-12)
    assert d["b_spacing"] == pytest.approx(0.5 * dx, rel=1e-12)
    assert d["probe_band"] == pytest.approx(2.0 * h + dx, rel=1e-12)
    assert d["probe_every"] == round(1.0 / (200.0 * d["dt"]))
    assert d["snapshot_every"] == round(1.0 / d["dt"])
    assert d["restart_every"] == round(5.0 / d["dt"])
    assert d["thermo_every"] == round(0.1 / d["dt"])
    assert (d["n_steps"] - 1) * d["dt"] < 40.0 <= d["n_steps"] * d["dt"] * (1 + 1e-9)
    for v in d.values():
        assert type(v) in (float, int)


def test_paper_particle_estimate_is_about_70000(paper_scene):
    counts = geometry.particle_counts(paper_scene)
    assert abs(counts["fluid"] - 70_000) / 70_000 < 0.01
    assert abs(counts["total"] - 70_000) / 70_000 < 0.10
    assert geometry.estimated_particle_count(paper_scene) == counts["total"]


def test_paper_lammps_vars(paper_scene):
    v = lammps_vars(paper_scene)
    assert tuple(v) == LAMMPS_VAR_NAMES
    assert set(v) == set(
        "dx hfac rho0 c0 visc g xleft x0 L xtoe slope ds wall_h paddle_h ytop paddle A lambda "
        "omega tstart D p1 p2 r0 bspace tend dt probe_every probe_band snap_every "
        "restart_every thermo_every fill adami vmax pairsph gauge_every walldump gauge_sel "
        "guard_mach kernel diffusion delta integrator guard_energy overtop paddle_table "
        "paddle_pmin paddle_absorb paddle_drift damp_len damp_rate".split())
    assert v["paddle_pmin"] == "0.0"  # no suction unless walls.paddle_suction says
    assert v["paddle_absorb"] == "0.0"  # no absorption unless paddle.absorb says
    assert v["damp_len"] == "0.0"  # no damping zone without [damping]
    # the stock scheme: LAMMPS' pair and fix sph, no diffusion
    assert (v["pairsph"], v["kernel"], v["integrator"], v["diffusion"]) == (
        "sph/taitwater", "lucy", "sph", "none")
    d = derived(paper_scene)
    assert v["paddle"] == "1"
    assert float(v["dt"]) == d["dt"]  # exact: repr round-trips
    assert float(v["D"]) == d["D"]
    assert float(v["ytop"]) == d["y_top"]
    assert float(v["hfac"]) == 1.3 and float(v["visc"]) == paper_scene.fluid.alpha
    assert (v["A"], v["lambda"], v["omega"]) == ("0.5", "-0.1", "10.0")
    assert v["probe_every"] == str(d["probe_every"])
    assert v["snap_every"] == str(d["snapshot_every"]) and v["tend"] == "40.0"
    assert float(v["vmax"]) / float(v["c0"]) == pytest.approx(paper_scene.fluid.mach)
    assert all(isinstance(x, str) and " " not in x for x in v.values())
    # the paper scene lets the guard pass its paddle-face jets up to c0 (seawall_paper.toml)
    assert v["guard_mach"] == "1.0"


def test_guard_speed_bound_defaults_to_half_c0_and_is_range_checked(paper_scene):
    plain = paper_scene.replace({"guard": None})
    assert plain.guard.speed_over_c0 == 0.5
    assert lammps_vars(plain)["guard_mach"] == "0.5"
    assert paper_scene.replace(speed_over_c0=0.75).guard.speed_over_c0 == 0.75
    for bad in (0.0, -0.5, 1.5):
        with pytest.raises(SceneError, match=r"guard\.speed_over_c0.*\(0, 1\]"):
            paper_scene.replace(speed_over_c0=bad)


def test_guard_energy_bound_defaults_to_a_hundredth_and_is_range_checked(paper_scene):
    assert paper_scene.guard.energy_rise == 0.01
    assert lammps_vars(paper_scene)["guard_energy"] == "0.01"
    assert paper_scene.replace(energy_rise=0.05).guard.energy_rise == 0.05
    for bad in (0.0, -0.01, 1.5):
        with pytest.raises(SceneError, match=r"guard\.energy_rise.*\(0, 1\]"):
            paper_scene.replace(energy_rise=bad)


# ---------------------------------------------------------------------------------------------
# the tank: no paddle
# ---------------------------------------------------------------------------------------------


def test_scene_without_paddle(tank_scene):
    assert tank_scene.paddle is None
    assert tank_scene.geometry.slope == 0.0
    v = lammps_vars(tank_scene)
    assert v["paddle"] == "0"
    assert float(v["A"]) == float(v["lambda"]) == float(v["omega"]) == float(v["tstart"]) == 0.0
    assert v["snap_every"] == "0" and v["restart_every"] == "0"
    assert "paddle" not in tank_scene.to_dict()


def test_defaults_fill_optional_tables_and_ints_become_floats(paper_dict):
    for key in ("walls", "run", "paddle"):
        del paper_dict[key]
    paper_dict["geometry"]["x_left"] = 0  # TOML integer
    del paper_dict["geometry"]["x_toe"]
    s = scene_from_dict(paper_dict)
    assert s.walls.p1 == 12.0 and s.walls.spacing_over_dx == 0.5 and s.run.ranks == 2
    assert type(s.geometry.x_left) is float
    assert s.geometry.x_toe == s.geometry.x0  # default: the slope starts at the paddle
    assert s.paddle is None


def test_c0_override_wins_and_mach_is_derived(paper_scene):
    s = paper_scene.replace(c0=300.0)
    d = derived(s)
    assert d["c0"] == 300.0 and d["mach"] == pytest.approx(0.05)
    assert d["dt"] == pytest.approx(physics.cfl_time_step(d["h"], 300.0, 15.0, 0.1))


def test_D_override(paper_scene):
    assert derived(paper_scene.replace(D=50.0))["D"] == 50.0


# ---------------------------------------------------------------------------------------------
# validation: each rule fires and names its dotted field
# ---------------------------------------------------------------------------------------------

BAD = [
    ("geometry.x_left", 1.2, "x0 - paddle.amplitude"),   # paddle stroke reaches x0 - A = 1.1
    ("geometry.L", 0.4, "excursion"),                    # wall inside the paddle's stroke
    ("geometry.L", -1.0, "> 0"),
    ("geometry.x_toe", 30.0, "x_wall"),
    ("geometry.x_toe", -1.0, "x_left"),
    ("geometry.slope", -0.05, "[0, 1]"),
    ("geometry.ds", 0.0, "> 0"),
    ("geometry.ds", 6.5, "wall_height"),
    ("geometry.wall_height", 11.5, "domain top"),         # crest at 12.5 > lid at 12
    ("geometry.paddle_height", 3.9, "still-water"),
    ("geometry.paddle_height", 12.5, "domain top"),
    ("geometry.headroom", 0.0, "> 0"),
    ("fluid.rho0", 1.0, "kg/m^3"),
    ("fluid.gamma", 7.1, "hard-codes"),
    ("fluid.mach", 0.35, "0.3"),
    ("fluid.mach", 0.0, "0.3"),
    ("fluid.v_max", float("nan"), "finite"),
    ("fluid.c0", 40.0, "Mach"),                           # 15/40 = 0.375
    ("fluid.c0", -1.0, "> 0"),
    ("fluid.alpha", -0.1, "[0, 1]"),
    ("fluid.g", 0.0, "(0, 100]"),
    ("resolution.dx", 0.4, "ds / 10"),
    ("resolution.dx", "0.03", "number"),
    ("resolution.h_over_dx", 0.5, "[1, 3]"),
    ("paddle.amplitude", 0.0, "> 0"),
    ("paddle.lam", 0.1, "< 0"),
    ("paddle.lam", 0.0, "never move"),
    ("paddle.omega", 0.0, "> 0"),
    ("paddle.t_start", 41.0, "t_end"),
    ("paddle.t_start", -1.0, ">= 0"),
    ("walls.D", -1.0, "> 0"),
    ("walls.p1", 4.0, "p1 > p2"),
    ("walls.p2", 0.0, "> 0"),
    ("walls.r0_over_dx", 0.4, "0.5 dx <= r0 <= 2h"),
    ("walls.r0_over_dx", 3.0, "0.5 dx <= r0 <= 2h"),     # 2h/dx = 2.6
    ("walls.spacing_over_dx", 1.5, "(0, 1]"),
    ("time.t_end", 0.0, "> 0"),
    ("time.cfl", 0.0, "(0, 1]"),
    ("time.cfl", 1.5, "(0, 1]"),
    ("output.probe_rate", 0.01, "1/t_end"),               # < 1/40 Hz
    ("output.probe_rate", 1e6, "1/dt"),                   # faster than the step
    ("output.probe_spacing", 0.0, "> 0"),
    ("output.probe_spacing", 3.5, "geometry.ds"),
    ("output.restart_interval", -1.0, ">= 0"),
    ("output.thermo_interval", -0.1, ">= 0"),
    ("run.ranks", 0, ">= 1"),
    ("run.ranks", 2.0, "integer"),
]


@pytest.mark.parametrize("key,value,rule", BAD, ids=[f"{k}={v!r}" for k, v, _ in BAD])
def test_each_rule_fires_and_names_the_field(paper_with, key, value, rule):
    with pytest.raises(SceneError) as info:
        paper_with({key: value})
    err = info.value
    assert isinstance(err, ValueError)
    assert err.fields == [key], str(err)  # exactly this problem, no cascade
    msg = str(err)
    assert key in msg and rule in msg and repr(value) in msg


def test_empty_name_rejected(paper_dict):
    paper_dict["name"] = " "
    with pytest.raises(SceneError) as info:
        scene_from_dict(paper_dict)
    assert info.value.fields == ["name"]


def test_many_problems_reported_together(paper_with):
    with pytest.raises(SceneError) as info:
        paper_with({"resolution.dx": 0.4, "time.cfl": 2.0, "fluid.gamma": 5.0,
                    "resolution.dxx": 1.0, "run.ranks": 0})
    err = info.value
    assert sorted(err.fields) == sorted(["resolution.dx", "time.cfl", "fluid.gamma",
                                         "resolution.dxx", "run.ranks"])
    assert "5 problems" in str(err)
    for f in err.fields:
        assert f in str(err)


def test_unknown_keys_rejected_with_suggestion(paper_dict):
    paper_dict["geometry"]["slop"] = 0.05
    paper_dict["paddel"] = {"amplitude": 0.5}
    with pytest.raises(SceneError) as info:
        scene_from_dict(paper_dict)
    assert info.value.fields == ["paddel", "geometry.slop"]
    assert "did you mean 'slope'" in str(info.value)
    assert "did you mean 'paddle'" in str(info.value)


def test_missing_required_field_and_non_table(paper_dict):
    del paper_dict["geometry"]["ds"]
    paper_dict["time"] = 40.0
    with pytest.raises(SceneError) as info:
        scene_from_dict(paper_dict)
    fields = info.value.fields
    assert "geometry.ds" in fields and "time" in fields and "time.t_end" in fields
    assert "required" in str(info.value)


def test_direct_construction_validates(paper_scene):
    with pytest.raises(SceneError) as info:
        dataclasses.replace(paper_scene, fluid=Fluid(v_max=15.0, alpha=0.1, gamma=5.0))
    assert info.value.fields == ["fluid.gamma"]
    with pytest.raises(SceneError) as info:
        Scene(name="x", geometry=None, fluid=paper_scene.fluid,
              resolution=paper_scene.resolution, time=paper_scene.time,
              output=paper_scene.output)
    assert info.value.fields == ["geometry"]


def test_scene_is_frozen(paper_scene):
    with pytest.raises(dataclasses.FrozenInstanceError):
        paper_scene.resolution.dx = 0.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        paper_scene.name = "x"


# ---------------------------------------------------------------------------------------------
# round trip, overrides, files
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("which", ["paper_scene", "tank_scene"])
def test_to_dict_round_trips(request, which):
    s = request.getfixturevalue(which)
    d = s.to_dict()
    assert json.loads(json.dumps(d)) == d
    assert scene_from_dict(json.loads(json.dumps(d))) == s


def test_overrides_return_a_new_validated_scene(paper_scene):
    s = with_overrides(paper_scene, dx=0.05, t_end=10.0, ranks=4)
    assert (s.resolution.dx, s.time.t_end, s.run.ranks) == (0.05, 10.0, 4)
    assert paper_scene.resolution.dx == 0.0316  # untouched
    assert derived(s)["h"] == pytest.approx(0.065)
    assert s.replace({"resolution.dx": 0.04}).resolution.dx == 0.04
    assert paper_scene.replace(paddle=None).paddle is None
    assert paper_scene.replace(name="other").name == "other"


def test_overrides_revalidate(paper_scene):
    with pytest.raises(SceneError) as info:
        paper_scene.replace(**{"resolution.dx": 0.5, "time.cfl": 0.0})
    assert sorted(info.value.fields) == ["resolution.dx", "time.cfl"]
    with pytest.raises(SceneError) as info:
        paper_scene.replace(dxx=0.1)
    assert info.value.fields == ["dxx"] and "did you mean 'dx'" in str(info.value)


def test_load_scene_name_default_and_bad_toml(tmp_path, paper_scene):
    d = paper_scene.to_dict()
    del d["name"]
    lines = [f'description = "{d.pop("description")}"']
    for sec, table in d.items():
        lines.append(f"[{sec}]")
        lines += [f"{k} = {v!r}" for k, v in table.items()]
    p = tmp_path / "mine.toml"
    p.write_text("\n".join(lines) + "\n")
    s = load_scene(p)
    assert s.name == "mine"
    assert s.replace(name=paper_scene.name) == paper_scene

    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry\nx0 = 1\n")
    with pytest.raises(SceneError) as info:
        load_scene(bad)
    assert "not valid TOML" in str(info.value) and "bad.toml" in str(info.value)


def test_error_from_a_file_names_the_file(tmp_path):
    p = tmp_path / "broken.toml"
    p.write_text('name = "b"\n[resolution]\ndx = -1\n')
    with pytest.raises(SceneError) as info:
        load_scene(p)
    assert str(p) in str(info.value)
    assert "resolution.dx" in info.value.fields and "geometry.x0" in info.value.fields


def test_n_steps_is_ceil(paper_scene):
    for t_end in (5.0, 12.5, 40.0):
        d = derived(paper_scene.replace(t_end=t_end))
        assert d["n_steps"] == math.ceil(t_end / d["dt"] - 1e-6)


def test_water_column_and_explicit_probes(paper_with):
    s = paper_with({"geometry.fill_length": 5.0, "output.probe_heights": [0.16, 0.5, 1.0]})
    assert s.geometry.fill_length == 5.0
    assert s.output.probe_heights == (0.16, 0.5, 1.0)
    assert lammps_vars(s)["fill"] == "5.0"
    assert scene_from_dict(s.to_dict()) == s  # lists round-trip
    with pytest.raises(SceneError) as info:
        paper_with({"geometry.fill_length": 25.0, "output.probe_heights": [0.5, 0.2]})
    assert sorted(info.value.fields) == ["geometry.fill_length", "output.probe_heights"]
    with pytest.raises(SceneError) as info:
        paper_with({"output.probe_heights": [0.5, "high"]})
    assert info.value.fields == ["output.probe_heights"]


def test_probe_band_default_and_override(paper_with):
    s = paper_with({"resolution.dx": 0.1})
    assert derived(s)["probe_band"] == pytest.approx(2 * 0.13 + 0.1)
    wide = paper_with({"resolution.dx": 0.1, "output.probe_band": 0.8})
    assert lammps_vars(wide)["probe_band"] == "0.8"
    with pytest.raises(SceneError) as info:
        paper_with({"resolution.dx": 0.1, "output.probe_band": 0.2})
    assert info.value.fields == ["output.probe_band"]


def test_kernel_choice_is_checked_and_reaches_the_pair_style(paper_scene):
    assert paper_scene.resolution.kernel == "lucy"
    assert lammps_vars(paper_scene)["pairsph"] == "sph/taitwater"
    assert lammps_vars(paper_scene.replace({"resolution.kernel": "cubic"}))["pairsph"] == \
        "sph/taitwater/cubic"
    with pytest.raises(SceneError, match=r"resolution\.kernel"):
        paper_scene.replace({"resolution.kernel": "wendland"})


def test_paddle_by_wave_height_and_period_uses_biesel_and_dispersion():
    """flume_biesel gives the paddle as H = 0.077 m, T = 1.6 s: A = S/2 with the Biesel stroke
    at the paddle's depth, omega = 2 pi / T; run.json and the -vars carry the resolved law."""
    from seawall.model import waves
    from seawall.scene import paddle_motion

    s = load_scene(SCENES / "flume_biesel.toml")
    A, omega = paddle_motion(s)
    k = waves.wavenumber(1.6, 0.5)
    assert omega == 2 * math.pi / 1.6
    assert 2 * A * waves.piston_height_to_stroke(k, 0.5) == pytest.approx(0.077, rel=1e-12)
    v = lammps_vars(s)
    assert float(v["A"]) == A and float(v["omega"]) == omega
    # the gauges sit at 1, 2 and 3 wavelengths from the paddle (to the 0.1 mm of the file)
    L = waves.wavelength(1.6, 0.5)
    assert np.allclose(np.array(s.output.gauges) - s.geometry.x0, [L, 2 * L, 3 * L], atol=1e-4)
    assert v["gauge_sel"].count("abs(x-") == 3 and " " not in v["gauge_sel"]


@pytest.mark.parametrize("changes, field, words", [
    ({"paddle.amplitude": 0.05}, "paddle.amplitude", "must not be given with paddle.wave_height"),
    ({"paddle.period": None}, "paddle.period", "required with paddle.wave_height"),
    ({"paddle.wave_height": -0.1}, "paddle.wave_height", "must be > 0 m"),
    ({"output.gauges": [20.0]}, "output.gauges", "between the paddle's excursion"),
    ({"output.gauges": [6.0, 3.0]}, "output.gauges", "must increase"),
    ({"output.gauge_rate": 1e6}, "output.gauge_rate", "at most one per step"),
    # a stroke that cannot be computed is a problem, not a crash
    ({"paddle.period": 1e-200}, "geometry.x_left", "it cannot be computed"),
    ({"geometry.x0": "x"}, "geometry.x0", "must be a number"),
    ({"time.t_end": 1e9}, "time.t_end", "more than the 2,147,483,647 LAMMPS runs at once"),
    ({"resolution.dx": 1e-7}, "resolution.dx", "must be >= 1e-06 m"),
])
def test_bad_wave_paddle_and_gauges_are_named(changes, field, words):
    s = load_scene(SCENES / "flume_biesel.toml")
    with pytest.raises(SceneError) as info:
        s.replace(changes)
    assert any(p.field == field and words in p.rule for p in info.value.problems), \
        info.value.problems


def test_paddle_law_needs_amplitude_and_omega_together(paper_scene):
    with pytest.raises(SceneError) as info:
        paper_scene.replace({"paddle.omega": None})
    assert [p.field for p in info.value.problems] == ["paddle.omega"]
    assert "required with paddle.amplitude" in info.value.problems[0].rule


def test_gauge_rate_is_only_checked_with_gauges(paper_scene):
    """A run shorter than one gauge period is fine without gauges, refused with them."""
    short = paper_scene.replace({"time.t_end": 0.01})
    assert short.output.gauges is None
    with pytest.raises(SceneError) as info:
        short.replace({"output.gauges": [10.0]})
    assert [p.field for p in info.value.problems] == ["output.gauge_rate"]


def test_binary_wall_dump_needs_no_restarts(paper_scene):
    assert lammps_vars(paper_scene)["walldump"] == "dump.wall.lammpstrj"
    binary = paper_scene.replace({"output.wall_dump": "binary", "output.restart_interval": 0.0})
    assert lammps_vars(binary)["walldump"] == "dump.wall.bin"
    with pytest.raises(SceneError, match=r"output.wall_dump.*restart_interval = 0") as exc:
        paper_scene.replace({"output.wall_dump": "binary", "output.restart_interval": 1.0})
    assert "append" in str(exc.value)
    with pytest.raises(SceneError, match="output.wall_dump"):
        paper_scene.replace({"output.wall_dump": "hdf5"})
