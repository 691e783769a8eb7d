"""inputs/wave/output.in counts the water that comes over the seawall crest (overtopping.dat),
lets it out behind the wall, and the reducer turns the count into a volume: a miniature flume
with its crest 2 cm above still water, overtopped by the third wave."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from seawall.io.dump import LammpsDump
from seawall.io.overtopping import read_overtopping
from seawall.reduce.overtopping import Overtopping
from seawall.run.lammps import run_lammps
from seawall.run.log import parse_thermo
from seawall.run.rundir import OVERTOPPING_DAT, SNAP_DUMP
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, load_scene
from testkit import ROOT, SCENES

pytestmark = pytest.mark.heavy

# seawall_small (crest 0.3 m above still water) with a 2 cm freeboard and a stroke of 0.15 m
LOW_CREST = {"geometry.wall_height": 0.32, "paddle.amplitude": 0.15, "paddle.omega": 6.0,
             "resolution.dx": 0.03, "time.t_end": 4.0, "output.restart_interval": 0.0,
             "output.snapshot_interval": 4.0}


def run_dir(cwd, variables):
    shutil.copytree(ROOT / "inputs" / "wave", cwd / "wave")
    shutil.copyfile(ROOT / "inputs" / "wave.in", cwd / "wave.in")
    return run_lammps(input=cwd / "wave.in", cwd=cwd, ranks=1,
                      variables={**variables, "wavedir": "wave"}, timeout=600)


def test_the_count_behind_the_wall_is_the_water_over_the_crest(tmp_path):
    scene = load_scene(SCENES / "seawall_small.toml").replace(LOW_CREST)
    d = derived(scene)
    # run to the last count and snapshot there, to compare the two
    steps = d["n_steps"] - d["n_steps"] % d["probe_every"]
    run_dir(tmp_path, {**lammps_vars(scene), "run_steps": steps, "snap_every": steps})
    ot = read_overtopping(tmp_path / OVERTOPPING_DAT)
    assert ot["step"][0] == 0 and np.all(np.diff(ot["step"]) == d["probe_every"])
    assert ot["step"][-1] == steps
    # the count never falls, some came over, and the outlet let it out
    assert np.all(np.diff(ot["count"]) >= 0) and np.all(np.diff(ot["deleted"]) >= 0)
    assert ot["count"][0] == 0 and ot["count"][-1] > 0 and ot["deleted"][-1] > 0
    # the last count is what the outlet let out plus the fluid behind the face in the last
    # snapshot (written after that step's deletions)
    snap = LammpsDump(tmp_path / SNAP_DUMP, dt=d["dt"], columns=("type", "x", "y"))
    last = snap[snap.n_frames - 1]
    fluid = last["type"] == 1
    behind = last["x"][fluid] > d["x_wall"] + 0.5 * scene.resolution.dx  # past guard_tol
    assert last.step == ot["step"][-1]
    assert behind.sum() + ot["deleted"][-1] == ot["count"][-1]
    snap.close()
    # nothing else went: the atoms at the end are those at the start less the let out (the
    # guard's lost check and thermo_modify lost error would have stopped the run otherwise)
    thermo = parse_thermo((tmp_path / "log.lammps").read_text())[-1]
    assert thermo["Atoms"][-1] == thermo["Atoms"][0] - ot["deleted"][-1]
    res = Overtopping(ot["time"], ot["count"], dx=scene.resolution.dx).run().results
    assert res.volume[-1] == pytest.approx(ot["count"][-1] * 0.03 ** 2)
    assert res.event_volume.sum() == pytest.approx(res.volume[-1])


def test_overtop_0_writes_no_count(tmp_path):
    scene = load_scene(SCENES / "seawall_small.toml")
    run_dir(tmp_path, {**lammps_vars(scene), "overtop": "0", "run_steps": 0})
    assert not (tmp_path / OVERTOPPING_DAT).exists()
    run_dir(tmp_path / "on", {**lammps_vars(scene), "run_steps": 0})
    assert read_overtopping(tmp_path / "on" / OVERTOPPING_DAT)["count"].tolist() == [0]


def test_a_resumed_run_goes_on_counting_from_the_outlet(tmp_path):
    """A run stopped after water came over (run_steps short of the end), resumed from its
    restart: the rows up to the restart step are the stopped run's (the resumed one writes the
    restart step again with the same count), and the count goes on from the outlet's tally
    (-var overtop_deleted), within a few particles of the uninterrupted run (the restart
    perturbs the flow slightly: tests/run/test_resume.py)."""
    from seawall.cli import main
    from seawall.run.pipeline import copy_inputs, run_scene, write_run_json
    from seawall.run.rundir import RunDir

    scene = load_scene(SCENES / "seawall_small.toml").replace(
        {**LOW_CREST, "output.restart_interval": 0.25, "run.ranks": 1})
    d = derived(scene)
    whole = tmp_path / "whole"
    run_scene(scene, whole, timeout=300)
    part = tmp_path / "part"
    part.mkdir()
    write_run_json(scene, part)
    parts = copy_inputs(RunDir(part))
    # past the 3.75 s restart; the first water comes over at 3.57 s
    stop = 15 * d["restart_every"] + d["restart_every"] // 2
    run_lammps(input=part / "wave.in", cwd=part, ranks=1,
               variables={**lammps_vars(scene), **parts, "run_steps": stop}, timeout=300)
    assert main(["run", "--resume", str(part)]) == 0
    a, b = read_overtopping(whole / OVERTOPPING_DAT), read_overtopping(part / OVERTOPPING_DAT)
    np.testing.assert_array_equal(b["step"], a["step"])
    (resume,) = __import__("json").loads((part / "run.json").read_text())["resumes"]
    upto = a["step"] <= resume["step"]
    assert resume["overtop_deleted"] == a["deleted"][upto][-1] > 0  # overtopped before S
    np.testing.assert_array_equal(b["count"][upto], a["count"][upto])
    np.testing.assert_array_equal(b["deleted"][upto], a["deleted"][upto])
    assert np.all(np.diff(b["count"]) >= 0) and np.all(np.diff(b["deleted"]) >= 0)
    assert abs(int(b["count"][-1]) - int(a["count"][-1])) <= max(3, 0.05 * a["count"][-1])
