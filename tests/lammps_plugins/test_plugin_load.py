"""The plugin loads with `plugin load` and auto-loads from LAMMPS_PLUGIN_PATH; the demo runs."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from seawall.run.lammps import run_lammps
from seawall.run.log import parse_thermo
from seawall.run.runtime import executable, lammps_env, plugin_path
from testkit import ROOT

DEMO = ROOT / "inputs" / "plugin_demo.in"
PROBE = "units si\natom_style sph\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"


def lmp_stdin(script: str, env: dict[str, str]) -> str:
    proc = subprocess.run([executable("lmp"), "-log", "none", "-nocite"], input=script, text=True,
                          capture_output=True, env=env, timeout=60, check=False)
    return proc.stdout + proc.stderr


def env_without_plugin_path() -> dict[str, str]:
    env = lammps_env()
    env.pop("LAMMPS_PLUGIN_PATH")
    return env


def test_plugin_load_command_registers_both_styles():
    out = lmp_stdin(f"plugin load {plugin_path()}\nplugin list\n{PROBE}"
                    "fix p all wave/paddle 0.5 0.1 -1 4\n", env_without_plugin_path())
    assert "fix style plugin wave/paddle" in out, out
    assert "fix style plugin wall/sph/lj" in out, out
    assert "fix style plugin wave/damping" in out, out
    assert "ERROR" not in out, out


def test_auto_load_from_plugin_path():
    out = lmp_stdin(f"plugin list\n{PROBE}fix p all wave/paddle 0.5 0.1 -1 4\n", lammps_env())
    assert "fix style plugin wave/paddle" in out, out
    assert "ERROR" not in out, out
    # and without it the style is unknown: it really is the plugin that provides it
    out = lmp_stdin(f"{PROBE}fix p all wave/paddle 0.5 0.1 -1 4\n", env_without_plugin_path())
    assert "ERROR" in out and "wave/paddle" in out, out


@pytest.mark.mpi
def test_plugin_demo_runs_to_completion_on_2_ranks_without_lost_atoms(tmp_path):
    run = run_lammps(input=DEMO, cwd=tmp_path, ranks=2, timeout=300)
    log = run.log.read_text()
    assert "ERROR" not in log and "WARNING: Lost" not in log
    (thermo,) = parse_thermo(log)
    counts = thermo["Atoms"]
    assert len(counts) >= 5 and len(set(counts)) == 1, counts  # atom count constant every thermo line
    assert thermo["Step"][-1] == 4000
    assert "Total wall time" in log
