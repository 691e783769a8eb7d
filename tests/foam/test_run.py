"""seawall.foam.run: OpenFOAM missing says how to install it; small interFoam runs reduce to the
SPH layout (they need OpenFOAM v1912 and skip without it)."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from seawall.foam import reader
from seawall.foam import run as frun
from seawall.io.results import check_layout, read_results
from seawall.scene import geometry
from testkit import SCENES


def _foam_available() -> bool:
    try:
        frun.foam_env()
    except frun.FoamMissing:
        return False
    return True


needs_foam = pytest.mark.skipif(not _foam_available(),
                                reason="OpenFOAM v1912 not installed (make foam-setup as root)")


def test_missing_bashrc_says_how_to_install(monkeypatch, tmp_path):
    monkeypatch.setenv("SEAWALL_FOAM_BASHRC", str(tmp_path / "nowhere" / "bashrc"))
    with pytest.raises(frun.FoamMissing, match=r"apt-get install -y openfoam"):
        frun.foam_env()


def test_cli_without_openfoam_on_path_exits_7_with_the_hint(tmp_path):
    # a PATH with the shell tools the bashrc needs but no OpenFOAM binaries
    fake = tmp_path / "bin"
    fake.mkdir()
    for tool in ("bash", "env", "dirname", "basename", "cat", "sed", "grep", "uname", "id"):
        if shutil.which(tool):
            (fake / tool).symlink_to(shutil.which(tool))
    env = dict(os.environ, PATH=str(fake), PYTHONPATH=str(Path(frun.__file__).parents[2]))
    out = subprocess.run([sys.executable, "-m", "seawall.cli", "foam",
                          str(SCENES / "dambreak_martin_moyce.toml"), "--out",
                          str(tmp_path / "case")], env=env, capture_output=True, text=True)
    assert out.returncode == 7, out.stderr
    assert "apt-get install -y openfoam" in out.stderr
    if frun.foam_bashrc().is_file():  # installed, but not on this PATH
        assert "OpenFOAM tools not on PATH: blockMesh, setFields, interFoam" in out.stderr
    assert not (tmp_path / "case" / "log.interFoam").exists()


def test_cli_foam_needs_a_scene_or_report(capsys):
    from seawall.cli import main

    assert main(["foam"]) == 2
    assert "give a scene file, or --report" in capsys.readouterr().err


@needs_foam
def test_small_paddle_case_runs_and_reduces_to_the_sph_layout(tmp_path, scene):
    from seawall.reduce.figures import plot_run

    s = scene("seawall_small", **{"resolution.dx": 0.03, "time.t_end": 1.0})
    run = frun.run_foam(s, tmp_path / "case")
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
def test_small_dambreak_front_advances_from_the_column(tmp_path, scene):
    s = scene("dambreak_martin_moyce", **{"resolution.dx": 0.05, "time.t_end": 0.3})
    frun.run_foam(s, tmp_path / "case")
    t, x = reader.front_series(tmp_path / "case", s)
    a = s.geometry.fill_length
    assert x[0] == pytest.approx(a, abs=0.05)
    assert x[-1] > 2.0 * a  # Martin & Moyce: Z = 2.9 at T = t sqrt(2g/a) = 2.4
    assert np.all(np.diff(x[np.isfinite(x)]) > -0.05)


def test_a_failed_tool_raises_with_its_log_tail(tmp_path):
    log = [f"line {k}" for k in range(40)] + ["--> FOAM FATAL ERROR: cannot open file"]
    script = tmp_path / "tool.sh"
    script.write_text("#!/bin/sh\n" + "".join(f"echo '{line}'\n" for line in log))
    script.chmod(0o755)
    with pytest.raises(frun.FoamError, match="FOAM FATAL ERROR") as info:
        frun._run_tool([str(script)], tmp_path, dict(os.environ), "tool")
    err = info.value
    assert err.returncode == 0 and err.command == [str(script)]  # FOAM FATAL with exit 0
    assert err.log_tail.splitlines() == log[-frun.LOG_TAIL_LINES:]
    assert (tmp_path / "log.tool").read_text().splitlines() == log
