"""The run guard as inputs/wave.in sets it up: the bounds of seawall.run.guards.guard_settings,
runs past the stability limit stopped, the CLI reporting the guard's line first, a violent
paddle run that the guard lets through (the plugin's own checks: test_guards.py)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from seawall.cli import main
from seawall.io.paddle import read_paddle
from seawall.run.guards import GuardError, guard_settings
from seawall.run.lammps import LammpsError, run_lammps
from seawall.run.log import parse_thermo
from seawall.run.pipeline import run_scene, wave_input
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, load_scene
from testkit import SCENES

pytestmark = pytest.mark.heavy


def read_resolved(path: Path) -> dict[str, str]:
    pairs = (line.split(None, 1) for line in path.read_text().splitlines() if line.strip())
    return {k: v.strip() for k, v in pairs}


def test_wave_in_gives_the_guard_the_bounds_of_guard_settings(tmp_path):
    scene = load_scene(SCENES / "seawall_small.toml")
    run_lammps(input=wave_input(), cwd=tmp_path, ranks=1,
               variables={**lammps_vars(scene), "run_steps": 10}, timeout=120)
    resolved = read_resolved(tmp_path / "resolved.vars")
    expected = guard_settings(scene)
    assert set(expected) <= set(resolved)
    for name, value in expected.items():
        assert float(resolved[name]) == pytest.approx(value, rel=1e-12), name
    d = derived(scene)
    assert expected["guard_vmax"] == pytest.approx(0.5 * d["c0"])
    assert expected["guard_rhomax"] == pytest.approx(1000.0 * (1 + 50 * d["mach"] ** 2))
    assert expected["guard_rhomin"] == pytest.approx(1000.0 * (1 - 50 * d["mach"] ** 2))
    assert expected["guard_tol"] == pytest.approx(0.5 * scene.resolution.dx)
    # checks at the start, at step 10 (every 10) and 10 is also the last, thermo step
    assert re.search(r"sph/guard: 2 checks every 10 steps up to t = \S+, step 10: no problem "
                     r"found; max \|v\| = ", (tmp_path / "log.lammps").read_text())


# seawall_small over 1 s (3 s at 0.1) at CFL numbers 0.1 ... 1.0, the guard at wave.in's bounds
# (here |v| <= 7.5 m/s, rho in [500, 1500]): 0.1 and 0.15 run cleanly (|v| <= 0.79 m/s, rho in
# [970, 1089]); 0.2 and 0.3 turn noisy (|v| up to 4-5 m/s, rho in [659, 1274]) but stay inside
# the bounds; 0.4 blows up: |v| = 16.7 m/s at t = 0.137 s; 0.5 at 0.060 s, 0.6 at 0.043 s,
# 0.7 at 0.028 s, 0.8 at 0.020 s, 1.0 at 0.019 s (|v| = 1189 m/s), all stopped for speed.
CFL_PAST_LIMIT = 0.4


def test_a_run_past_the_cfl_limit_stops_with_the_guard(tmp_path):
    scene = load_scene(SCENES / "seawall_small.toml").replace(
        {"time.cfl": CFL_PAST_LIMIT, "time.t_end": 1.0, "run.ranks": 1})
    with pytest.raises(GuardError) as info:
        run_scene(scene, tmp_path, timeout=120)
    stop = info.value.stop
    assert stop.cause in ("speed", "density", "nonfinite", "noise"), stop.line
    assert 0.0 < stop.time < 1.0 and stop.step == round(stop.time / derived(scene)["dt"])
    assert str(info.value).startswith(f"{stop.line}\nLAMMPS exited with code 1")
    assert isinstance(info.value, LammpsError) and info.value.returncode != 0


def test_a_run_just_past_the_stability_limit_is_stopped_for_noise(tmp_path):
    """The envelope's CFL 0.2 cell (paper scene, dx 0.2 m) passes every per-particle bound (its
    worst particle reaches 35 m/s < 0.5 c0 = 75 m/s (the envelope's cells keep the default
    speed bound) and rho in [689, 1184] inside [500, 1500])
    but fills the fluid with density noise: the noise bound stops it within its first second;
    the CFL 0.1 cell runs that second cleanly, well below the bound."""
    from seawall.studies.envelope import cell_scene

    bad = cell_scene("cfl", 0.2, t_end=1.0)
    with pytest.raises(GuardError) as info:
        run_scene(bad, tmp_path / "cfl0.2", timeout=300)
    stop = info.value.stop
    assert stop.cause == "noise" and 0.0 < stop.time < 1.0, stop.line
    bound = guard_settings(bad)["guard_noise_rms"]
    assert f"> noise bound {bound:.6g}" in stop.line
    good = cell_scene("cfl", 0.1, t_end=1.0)
    run_scene(good, tmp_path / "cfl0.1", timeout=300)
    seen = re.search(r"rms\(rho/rho0 - 1\) peak (\S+) at t", (tmp_path / "cfl0.1" / "log.lammps").read_text())
    assert seen and 0.0 < float(seen.group(1)) < 0.5 * guard_settings(good)["guard_noise_rms"]


def test_cli_run_reports_the_guard_first(tmp_path, capsys):
    scene_file = tmp_path / "unstable.toml"
    text = (SCENES / "seawall_small.toml").read_text()
    scene_file.write_text(re.sub(r"(?m)^\[time\]$", f"[time]\ncfl = {CFL_PAST_LIMIT}", text))
    assert load_scene(scene_file).time.cfl == CFL_PAST_LIMIT
    assert main(["run", str(scene_file), "--t-end", "1.0", "--np", "1",
                 "--out", str(tmp_path / "run")]) == 3
    err = capsys.readouterr().err
    line = next(x for x in err.splitlines() if x.startswith("seawall: "))
    assert re.match(r"seawall: sph/guard: (speed|density|nonfinite|noise) at t = \S+ s, step \d+: "
                    r"atom \d+ at \(", line), line


def test_double_paddle_amplitude_runs_without_penetration(tmp_path):
    """The paper scene with A = 1.0 m (twice the paper's) at dx = 0.2 m for 8 s: the stroke has
    grown to 1 - exp(-0.8) = 55 % of A, +-0.55 m (more than the paper's paddle reaches in its
    40 s), at up to 5.5 m/s. The guard is on (every 10 steps and every output step) and finds
    nothing: no fluid below the bed, behind the seawall or behind the paddle (nor a bad density
    or speed)."""
    scene = load_scene(SCENES / "seawall_paper.toml").replace(
        {"resolution.dx": 0.2, "time.t_end": 8.0, "paddle.amplitude": 1.0, "run.ranks": 1,
         "output.snapshot_interval": 0.0, "output.restart_interval": 0.0})
    run = run_scene(scene, tmp_path, timeout=300)
    log = (tmp_path / "log.lammps").read_text()
    n_steps = derived(scene)["n_steps"]
    checks = re.search(rf"sph/guard: (\d+) checks every 10 steps up to t = \S+, "
                       rf"step {n_steps}: no problem found", log)
    assert checks and int(checks.group(1)) > n_steps // 10
    x = read_paddle(tmp_path / "paddle.dat")["x_measured"]
    assert x.max() - x.min() > 1.0  # the stroke did grow past +-0.5 m
    (thermo,) = parse_thermo(log)
    assert thermo["Step"][-1] == n_steps and run.run_dir == tmp_path
