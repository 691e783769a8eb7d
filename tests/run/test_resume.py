"""Resume: a run killed with SIGKILL continues from its newest complete restart file
(`seawall run --resume RUN_DIR`) and reduces to the same wall pressures as an uninterrupted
run; the pieces (restart choice, cutting dumps and paddle.dat back) on their own."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from seawall.cli import main
from seawall.io.dump import LammpsDump
from seawall.io.paddle import read_paddle
from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.lammps import lammps_command
from seawall.run.log import parse_thermo
from seawall.run.pipeline import copy_inputs, run_scene, wave_input, write_run_json
from seawall.run.resume import (ResumeError, newest_restart, prepare_resume, probe_restart,
                                trim_dump, trim_paddle)
from seawall.run.rundir import RunDir
from seawall.run.runtime import lammps_env
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, load_scene
from testkit import SCENES
from testkit.dumps import lattice, write_dump

pytestmark = pytest.mark.heavy

SMALL = SCENES / "seawall_small.toml"
T_END, RESTART_DT, T_KILL = 1.5, 0.25, 0.9  # s: killed at 60 %, restarts at 0.25, 0.5, 0.75


def small_scene():
    return load_scene(SMALL).replace({"time.t_end": T_END, "output.restart_interval": RESTART_DT,
                                      "output.snapshot_interval": 0.25, "run.ranks": 1,
                                      "output.gauges": [1.0], "output.gauge_rate": 40.0})


def start_and_kill(scene, run_dir: Path, t_kill: float) -> float:
    """Start the run as run_scene does, in its own session; SIGKILL it (the whole process
    group: mpirun/lmp and its children) once log.lammps shows t >= t_kill. Returns that t."""
    run_dir.mkdir(parents=True)
    write_run_json(scene, run_dir)
    parts = copy_inputs(RunDir(run_dir))
    cmd = lammps_command(input=(run_dir / "wave.in").resolve(), ranks=scene.run.ranks,
                         variables={**lammps_vars(scene), **parts}, cwd=run_dir)
    with open(run_dir / "lammps.out", "w") as out:
        proc = subprocess.Popen(cmd, cwd=run_dir, env=lammps_env(), stdout=out,
                                stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.monotonic() + 120
    try:
        while True:
            time.sleep(0.02)
            log = run_dir / "log.lammps"
            blocks = parse_thermo(log.read_text()) if log.is_file() else []
            if blocks and blocks[-1]["Time"] and blocks[-1]["Time"][-1] >= t_kill:
                t = blocks[-1]["Time"][-1]
                break
            assert proc.poll() is None, "the run ended before it could be killed"
            assert time.monotonic() < deadline, "the run did not reach the kill time"
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    return t


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """seawall_small for 1.5 s uninterrupted, and killed at t >= 0.9 s then resumed."""
    scene = small_scene()
    whole = tmp_path_factory.mktemp("whole")
    run_scene(scene, whole, timeout=120)
    killed = tmp_path_factory.mktemp("killed") / "run"
    t_killed = start_and_kill(scene, killed, T_KILL)
    assert main(["run", "--resume", str(killed)]) == 0
    return scene, whole, killed, t_killed


def test_the_kill_hit_mid_run_and_the_resume_used_the_newest_restart(runs):
    scene, _, killed, t_killed = runs
    assert T_KILL <= t_killed < T_END
    assert "Loop time" not in (killed / "log.lammps.1").read_text()  # killed, not finished
    assert "Loop time" in (killed / "log.lammps").read_text()
    (resume,) = json.loads((killed / "run.json").read_text())["resumes"]
    d = derived(scene)
    assert resume["step"] % d["restart_every"] == 0
    assert t_killed - RESTART_DT < resume["time"] <= t_killed  # the newest one before the kill
    assert resume["previous_logs"] == ["log.lammps.1", "lammps.out.1"]


def test_frames_neither_missing_nor_twice(runs):
    _, whole, killed, _ = runs
    for name in ("dump.wall.lammpstrj", "dump.snap.lammpstrj", "dump.gauge.lammpstrj"):
        a, b = LammpsDump(whole / name), LammpsDump(killed / name)
        assert not b.truncated
        np.testing.assert_array_equal(b.steps, a.steps)
        assert np.all(np.diff(b.steps) > 0)
    pa, pb = read_paddle(whole / "paddle.dat"), read_paddle(killed / "paddle.dat")
    np.testing.assert_array_equal(pb["step"], pa["step"])
    # the paddle law goes on without a jump: the same positions and velocities at every row
    np.testing.assert_array_equal(pb["x_measured"], pa["x_measured"])
    np.testing.assert_array_equal(pb["v_measured"], pa["v_measured"])


def test_resumed_wall_pressure_equals_the_uninterrupted_run(runs):
    """Before the restart step the frames are the killed run's own, byte for byte, so the
    reduced numbers are identical. After it they differ by the restart's perturbation:
    LAMMPS re-computes forces and drho at the start of the resumed run from the end-of-step
    density, where the original step had used the mid-step density (fix sph integrates rho
    in two half steps); one step after a restart velocities differ by ~3e-4 m/s (0.16 % of
    the flow's peak speed) and densities by 7e-6 relative (measured on this scene). Measured
    here over the 0.75 s after the restart: wall force differences up to 1.0e-5 of the peak
    force (0.01 N/m of 978 N/m), probe pressures up to 0.1 Pa (3e-5 of rho0 g ds), time-mean
    force 3e-7 relative, the same wet/dry flags. The tolerances, 1e-3 of the peak force per
    frame, 3 Pa (1e-3 rho0 g ds) per probe and frame and 1e-5 on the time-mean force, leave
    a 30-100x margin for the chaotic growth of that perturbation and still fail for a lost,
    doubled or shifted frame (the force changes by ~1 % of its peak between frames) or a
    paddle restarted off its law."""
    scene, whole, killed, _ = runs
    a, b = read_results(reduce_run(whole)), read_results(reduce_run(killed))
    np.testing.assert_array_equal(b["wall/step"], a["wall/step"])
    np.testing.assert_array_equal(b["wall/time"], a["wall/time"])
    (resume,) = json.loads((killed / "run.json").read_text())["resumes"]
    before = a["wall/step"] < resume["step"]
    assert before.sum() > 10 and (~before).sum() > 10
    fa, fb = a["wall/force_shepard"], b["wall/force_shepard"]
    np.testing.assert_array_equal(fb[before], fa[before])
    peak = np.abs(fa).max()
    assert np.max(np.abs(fb - fa)) <= 1e-3 * peak
    assert abs(fb.mean() - fa.mean()) <= 1e-5 * abs(fa.mean())
    p_ref = scene.fluid.rho0 * scene.fluid.g * scene.geometry.ds
    pa, pb = a["wall/pressure_shepard"], b["wall/pressure_shepard"]
    np.testing.assert_array_equal(np.isnan(pb), np.isnan(pa))
    assert np.nanmax(np.abs(pb - pa)) <= 1e-3 * p_ref
    assert b.warnings == []


# --- the pieces --------------------------------------------------------------------------

def test_trim_dump_keeps_frames_before_the_step_and_drops_a_cut_frame(tmp_path):
    frames = [(s, lattice(n_columns=2)) for s in (0, 10, 20, 30)]
    path = write_dump(tmp_path / "d.lammpstrj", frames, truncate_last=200)  # 30 is cut
    assert trim_dump(path, 20) == 2
    assert list(LammpsDump(path).steps) == [0, 10]
    full = write_dump(tmp_path / "full.lammpstrj", frames[:2])
    assert path.read_bytes() == full.read_bytes()
    path = write_dump(tmp_path / "e.lammpstrj", frames, truncate_last=200)
    assert trim_dump(path, 100) == 3 and not LammpsDump(path).truncated
    assert trim_dump(tmp_path / "missing.lammpstrj", 10) == 0


def test_trim_dump_refuses_gzip(tmp_path):
    path = write_dump(tmp_path / "d.lammpstrj.gz", [(0, lattice(n_columns=2))])
    with pytest.raises(ResumeError, match="gzip"):
        trim_dump(path, 0)


def test_trim_paddle_keeps_header_and_rows_before_the_step(tmp_path):
    path = tmp_path / "paddle.dat"
    path.write_text("# Time-averaged data for fix padout\n# TimeStep v_t f_pad[1] f_pad[2]\n"
                    "0 0 1.6 0\n32 0.005 1.6001 0.02\n64 0.01 1.6004 0.04\n96 0.015 1.60")
    assert trim_paddle(path, 64) == 2
    assert path.read_text().splitlines()[-1] == "32 0.005 1.6001 0.02"
    path.write_text(path.read_text() + "\n64 0.01 1.6004 0.04\n96 0.015 1.60")
    assert trim_paddle(path, 1000) == 3  # the row cut short by the kill goes


@pytest.fixture(scope="module")
def two_restarts(tmp_path_factory):
    """A few hundred steps of seawall_small writing restarts at steps 100 and 200."""
    scene = load_scene(SMALL)
    run_dir = tmp_path_factory.mktemp("restarts")
    from seawall.run.lammps import run_lammps
    run_lammps(input=wave_input(), cwd=run_dir, ranks=1, timeout=120,
               variables={**lammps_vars(scene), "restart_every": 100, "run_steps": 200})
    return run_dir


def test_newest_readable_restart_is_chosen(two_restarts, tmp_path):
    info = newest_restart(two_restarts)
    assert (info.path.name, info.step) == ("wave.restart.2", 200)
    assert info.time == pytest.approx(200 * derived(load_scene(SMALL))["dt"], rel=1e-12)
    run_dir = tmp_path / "run"
    shutil.copytree(two_restarts, run_dir)
    newest = run_dir / "wave.restart.2"
    newest.write_bytes(newest.read_bytes()[:-1000])  # killed while LAMMPS wrote it
    assert probe_restart(newest) is None
    assert newest_restart(run_dir).path.name == "wave.restart.1"
    (run_dir / "wave.restart.1").unlink()
    with pytest.raises(ResumeError, match="wave.restart.2 cannot be read"):
        newest_restart(run_dir)


def test_nothing_to_resume_is_a_clear_error(tmp_path, capsys):
    with pytest.raises(ResumeError, match="no run.json"):
        prepare_resume(tmp_path)
    scene = small_scene()
    write_run_json(scene, tmp_path)
    shutil.copyfile(wave_input(), tmp_path / "wave.in")
    assert main(["run", "--resume", str(tmp_path)]) == 5
    assert "no complete restart file: there is none" in capsys.readouterr().err
    assert main(["run", str(SMALL), "--resume", str(tmp_path)]) == 2


def test_gauges_of_the_resumed_run_equal_the_uninterrupted_run(runs):
    _, whole, killed, _ = runs
    a, b = read_results(reduce_run(whole)), read_results(reduce_run(killed))
    np.testing.assert_array_equal(b["gauges/time"], a["gauges/time"])
    assert np.all(np.diff(b["gauges/time"]) > 0)
    np.testing.assert_allclose(b["gauges/eta"], a["gauges/eta"], atol=1e-3, equal_nan=True)


def test_a_finished_run_is_not_started_again(runs, capsys):
    _, whole, killed, _ = runs
    for run_dir in (whole, killed):  # marked finished in run.json, run or resumed
        log = (run_dir / "log.lammps").stat().st_mtime_ns
        assert main(["run", "--resume", str(run_dir)]) == 5
        assert "nothing to resume" in capsys.readouterr().err
        assert (run_dir / "log.lammps").stat().st_mtime_ns == log


def test_a_finished_run_without_the_mark_is_known_by_its_log(runs, tmp_path, capsys):
    """A run started by other means (seawall prepare + srun) has no mark: its log's last
    thermo step is the scene's last step."""
    _, whole, _, _ = runs
    copy = tmp_path / "copy"
    shutil.copytree(whole, copy)
    meta = json.loads((copy / "run.json").read_text())
    meta.pop("finished")
    (copy / "run.json").write_text(json.dumps(meta))
    assert main(["run", "--resume", str(copy)]) == 5
    assert "finished its run" in capsys.readouterr().err


@pytest.mark.parametrize("ranks", ["0", "-2", "100000"])
def test_resume_checks_the_ranks_like_run(runs, ranks, capsys):
    _, _, killed, _ = runs
    assert main(["run", "--resume", str(killed), "--np", ranks]) == 2
    assert "MPI ranks" in capsys.readouterr().err
