"""A careless or hostile user: what `seawall run` / `prepare` refuse before LAMMPS starts, and
what they never touch (issue: nothing lost, nothing wrong with exit 0).

Every command here fails or finishes before an MPI rank is started, so each test takes well
under a second; a refusal that built the particles or started LAMMPS would hang it."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from seawall.cli import main
from seawall.run.budget import available_cores
from seawall.run.rundir import LOCK, RunDir
from testkit import SCENES

SMALL = str(SCENES / "seawall_small.toml")
PAPER = str(SCENES / "seawall_paper.toml")


def prepare(out, *extra, scene=SMALL) -> int:
    return main(["prepare", scene, "--out", str(out), *extra])


def snapshot(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def test_a_folder_that_is_no_run_directory_is_never_written(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    for name, text in (("log.lammps", "my own log"), ("wave.in", "my input"),
                       ("run.json", '{"mine": 1}'), ("notes.txt", "x")):
        (out / name).write_text(text)
    before = snapshot(out)
    for extra in ((), ("--overwrite",)):
        assert main(["run", SMALL, "--out", str(out), *extra]) == 2
        assert "not a seawall run directory" in capsys.readouterr().err
        assert prepare(out, *extra) == 2
    assert snapshot(out) == before


def test_a_run_of_another_scene_is_refused_and_overwrite_clears_only_its_files(tmp_path, capsys):
    out = tmp_path / "run"
    assert prepare(out) == 0
    for name in ("results.h5", "dump.wall.lammpstrj", "log.lammps", "log.lammps.1",
                 "wave.restart.1", "figures/wall_force.png", "wave/geometry.in"):
        (out / name).parent.mkdir(exist_ok=True)
        (out / name).write_text("old run")
    (out / "notes.txt").write_text("the user's")
    (out / "figures" / "mine.png").write_text("the user's")
    before = snapshot(out)
    # an edited copy of the scene with the same name, as a user makes them
    assert main(["prepare", SMALL, "--out", str(out), "--dx", "0.025"]) == 2
    err = capsys.readouterr().err
    assert "holds a run of scene 'seawall_small', not of this scene" in err and "--overwrite" in err
    assert snapshot(out) == before
    assert main(["prepare", SMALL, "--out", str(out), "--dx", "0.025", "--overwrite"]) == 0
    left = snapshot(out)
    assert set(left) == {"run.json", "notes.txt", "figures/mine.png"}
    assert json.loads(left["run.json"])["scene"]["resolution"]["dx"] == 0.025


def test_the_same_scene_again_starts_clean(tmp_path):
    """`make demo` twice: the second run of the same scene clears the first run's files, so
    a stale results.h5 or restart cannot be mistaken for the new run's."""
    out = tmp_path / "run"
    assert prepare(out) == 0
    (out / "results.h5").write_text("stale")
    (out / "wave.restart.2").write_text("stale")
    assert prepare(out) == 0
    assert set(snapshot(out)) == {"run.json"}


@pytest.mark.parametrize("name", ["../../x", "/tmp/x", "a/b", ".hidden", "", "x" * 101])
def test_a_scene_name_that_would_leave_runs_is_refused(tmp_path, monkeypatch, capsys, name):
    text = (SCENES / "seawall_small.toml").read_text().replace(
        'name = "seawall_small"', f"name = {json.dumps(name)}")
    scene = tmp_path / "s.toml"
    scene.write_text(text)
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(scene)]) == 2
    assert "name = " in capsys.readouterr().err
    assert not (tmp_path / "runs").exists() and not (tmp_path.parent / "x").exists()


@pytest.mark.parametrize("ranks", ["0", "-1", str(available_cores() + 1), "1000"])
def test_ranks_beyond_the_cores_or_below_one_are_refused(tmp_path, capsys, ranks):
    assert main(["run", SMALL, "--np", ranks, "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert "ranks" in err
    if int(ranks) > 0:
        assert f"{available_cores()} core" in err and "--oversubscribe" in err
    assert not (tmp_path / "run").exists()


def test_a_run_too_large_for_the_machine_is_refused_with_the_dx_that_fits(tmp_path, capsys):
    assert main(["run", PAPER, "--dx", "1e-4", "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert "resolution.dx = 0.0001 m gives ~" in err and "particles, more than the limit" in err
    assert "dx must be >= " in err and "--max-particles" in err
    assert not (tmp_path / "run").exists()
    # a lower limit refuses a run that fits the default: the limit is the user's to set
    assert main(["run", SMALL, "--max-particles", "100", "--out", str(tmp_path / "r")]) == 2
    assert "more than the limit of 100" in capsys.readouterr().err


@pytest.mark.parametrize("option, value, text", [
    ("--t-end", "1e6", "time.t_end = 1000000.0: needs 4.01655e+10 steps"),
    ("--dx", "1e-320", "resolution.dx = 1e-320: must be >= 1e-06 m"),
    ("--dx", "1e-5", "t_end must be <= 16.9196 s")])
def test_lengths_and_spacings_lammps_cannot_run_are_refused(tmp_path, capsys, option, value,
                                                            text):
    assert main(["run", PAPER, option, value, "--out", str(tmp_path / "run")]) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err
    assert not (tmp_path / "run").exists()


def test_a_live_run_holds_its_directory(tmp_path, capsys):
    out = tmp_path / "run"
    with RunDir(out).lock():
        assert prepare(out) == 8
        err = capsys.readouterr().err
        assert f"in use by another live run (pid {os.getpid()}" in err
        assert not (out / "run.json").exists()
    assert not (out / LOCK).exists()
    assert prepare(out) == 0


def test_a_lock_left_by_a_killed_run_is_taken_over(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    (out / LOCK).write_text(json.dumps({"pid": int(dead.stdout), "host": os.uname().nodename,
                                        "started": "then", "command": "seawall run"}))
    assert prepare(out) == 0
    assert not (out / LOCK).exists()


def test_inputs_that_are_no_scene_file_give_a_clean_error(tmp_path, capsys):
    garbage = tmp_path / "garbage.toml"
    garbage.write_bytes(bytes(range(256)) * 4)
    for scene, code in ((garbage, 2), (tmp_path, 2), (tmp_path / "missing.toml", 4)):
        assert main(["run", str(scene), "--out", str(tmp_path / "run")]) == code
        err = capsys.readouterr().err
        assert err.startswith("seawall: ") and "Traceback" not in err
    assert not (tmp_path / "run").exists()


def test_an_unwritable_run_directory_is_refused(tmp_path, capsys):
    assert prepare("/proc/seawall-run") == 2
    assert "cannot create the run directory /proc/seawall-run" in capsys.readouterr().err
    (tmp_path / "file").write_text("x")
    assert prepare(tmp_path / "file") == 2
    assert "is a file, not a folder" in capsys.readouterr().err


@pytest.mark.parametrize("text", ["", "{", "[1, 2]", '{"scene": {}}'])
def test_a_damaged_run_json_is_a_damaged_file_for_reduce_and_resume(tmp_path, capsys, text):
    (tmp_path / "run.json").write_text(text)
    (tmp_path / "wave.in").write_text("label resume\n")
    for command in (["reduce", str(tmp_path)], ["run", "--resume", str(tmp_path)]):
        assert main(command) == 6, command
        err = capsys.readouterr().err
        assert "run.json" in err and "Traceback" not in err


def test_an_unexpected_error_is_one_line_and_exit_1(monkeypatch, capsys):
    import seawall.cli as cli

    def boom(args):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(cli, "cmd_vars", boom)  # the parser is built by main, after this
    monkeypatch.delenv("SEAWALL_TRACEBACK", raising=False)
    assert cli.main(["vars", SMALL]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "internal error: ZeroDivisionError" in err
    monkeypatch.setenv("SEAWALL_TRACEBACK", "1")
    with pytest.raises(ZeroDivisionError):
        cli.main(["vars", SMALL])
