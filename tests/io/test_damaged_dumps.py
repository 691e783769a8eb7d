"""Dumps of a run that went wrong: a guard-stopped run reduces up to its last frame; a dump cut
short loses only its last frame (a warning); a dump damaged in the middle is reduced up to the
frame before the damage, saved with a warning naming the file and the frame, and then reported
with an error naming both (DumpCorruptError; `seawall reduce` exits with 6)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from seawall.cli import main
from seawall.io.dump import DumpCorruptError, LammpsDump
from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.guards import GuardError
from seawall.run.pipeline import run_scene
from seawall.run.resume import trim_dump
from seawall.scene import load_scene
from testkit import SCENES
from testkit.dumps import write_run_dir

SMALL = SCENES / "seawall_small.toml"
WALL, SNAP = "dump.wall.lammpstrj", "dump.snap.lammpstrj"


@pytest.fixture(scope="module")
def stopped(tmp_path_factory):
    """seawall_small at CFL 0.4 (past its limit, tests/test_guards.py): the guard stops it at
    t ~ 0.14 s. Snapshots every 0.02 s so that the snapshot dump has several frames."""
    scene = load_scene(SMALL).replace({"time.cfl": 0.4, "time.t_end": 1.0,
                                       "output.snapshot_interval": 0.02, "run.ranks": 1})
    run_dir = tmp_path_factory.mktemp("stopped")
    with pytest.raises(GuardError) as info:
        run_scene(scene, run_dir, timeout=120)
    return run_dir, info.value.stop


@pytest.fixture
def damaged(stopped, tmp_path):
    """A fresh copy of the stopped run to damage."""
    run_dir = tmp_path / "run"
    shutil.copytree(stopped[0], run_dir)
    return run_dir


def frame_starts(path: Path) -> list[int]:
    return [m.start() for m in re.finditer(rb"ITEM: TIMESTEP\n", path.read_bytes())]


def test_guard_stopped_run_reduces_to_its_last_frame(stopped, tmp_path):
    run_dir, stop = stopped
    probe_every = int((run_dir / "resolved.vars").read_text().split("probe_every ")[1].split()[0])
    dump = LammpsDump(run_dir / WALL)
    # LAMMPS flushed every frame before it stopped, and the guard stopped it before the
    # output of the failing step: every frame up to the stop is there, complete
    assert not dump.truncated and dump.corrupt is None
    assert list(dump.steps) == list(range(0, stop.step, probe_every))
    res = read_results(reduce_run(run_dir, tmp_path / "results.h5"))
    assert list(res["wall/step"]) == list(dump.steps) and res.warnings == []
    assert np.isfinite(res["wall/force_shepard"]).all()
    assert res["surface/step"][-1] < stop.step


def test_dump_cut_inside_its_last_frame_keeps_the_frames_before(damaged):
    path = damaged / WALL
    starts = frame_starts(path)
    data = path.read_bytes()
    path.write_bytes(data[:starts[-1] + (len(data) - starts[-1]) // 2])  # SIGKILL mid-frame
    res = read_results(reduce_run(damaged))
    assert res["wall/time"].size == len(starts) - 1
    assert any(w.startswith(f"{WALL}: truncated dump: frame {len(starts) - 1}")
               for w in res.warnings), res.warnings


def damage_frame(path: Path, k: int, how: str) -> None:
    """Damage frame k of a dump: drop an atom line, break its header, garble a number, or write
    a NaN density."""
    data = path.read_bytes()
    starts = frame_starts(path) + [len(data)]
    frame = data[starts[k]:starts[k + 1]]
    lines = frame.split(b"\n")
    if how == "lost line":
        lines.pop(12)
    elif how == "header":
        lines[3] = b"12x"  # NUMBER OF ATOMS
    elif how == "garbled":
        lines[12] = lines[12].replace(b" ", b" abc ", 1)
    elif how == "nan density":
        fields = lines[12].split()
        fields[-1] = b"nan"
        lines[12] = b" ".join(fields)
    path.write_bytes(data[:starts[k]] + b"\n".join(lines) + data[starts[k + 1]:])


@pytest.mark.parametrize("how, reason", [
    ("lost line", "atom lines, header says"),
    ("header", "malformed frame header"),
    ("garbled", "atom lines do not parse"),
    ("nan density", "non-positive or NaN density"),
])
def test_damaged_middle_frame_is_named_and_the_frames_before_are_saved(damaged, how, reason):
    path = damaged / WALL
    n_frames = len(frame_starts(path))
    k = n_frames // 2
    steps = LammpsDump(path).steps
    damage_frame(path, k, how)
    with pytest.raises(DumpCorruptError) as info:
        reduce_run(damaged)
    err = info.value
    assert (err.filename, err.frame) == (path, k)
    assert str(err).startswith(f"{path}: frame {k} ") and reason in str(err)
    assert err.step in (None, steps[k])
    assert err.results_path == damaged / "results.h5"
    res = read_results(err.results_path)
    np.testing.assert_array_equal(res["wall/step"], steps[:k])
    assert any(w.startswith(f"{path}: frame {k} ") and reason in w for w in res.warnings)
    assert res["surface/time"].size > 1  # the undamaged snapshot dump is all there


def test_damaged_snapshot_dump_keeps_its_frames_before(damaged):
    path = damaged / SNAP
    steps = LammpsDump(path).steps
    assert len(steps) >= 3
    damage_frame(path, 2, "lost line")
    with pytest.raises(DumpCorruptError) as info:
        reduce_run(damaged)
    assert (info.value.filename, info.value.frame, info.value.step) == (path, 2, steps[2])
    res = read_results(info.value.results_path)
    np.testing.assert_array_equal(res["surface/step"], steps[:2])
    assert res["wall/time"].size == len(frame_starts(damaged / WALL))


def test_damage_in_the_first_frame_writes_nothing(damaged):
    damage_frame(damaged / WALL, 0, "garbled")
    with pytest.raises(DumpCorruptError, match="frame 0 .*atom lines do not parse"):
        reduce_run(damaged)
    assert not (damaged / "results.h5").exists()


def test_reader_stops_before_the_damage_or_raises_naming_it(damaged):
    path = damaged / WALL
    damage_frame(path, 3, "lost line")
    reader = LammpsDump(path, on_corrupt="stop")
    assert reader.n_frames == 3 and reader.corrupt.frame == 3 and not reader.truncated
    with pytest.raises(DumpCorruptError, match=r"frame 3 \(step \d+, byte \d+\) is corrupt"):
        list(LammpsDump(path))  # the default reader raises when it reaches the frame


def test_cli_reduce_names_file_and_frame(damaged, capsys):
    damage_frame(damaged / WALL, 5, "header")
    assert main(["reduce", str(damaged)]) == 6
    err = capsys.readouterr().err
    assert f"{damaged / WALL}: frame 5" in err and "malformed frame header" in err
    assert "frames before it are reduced and saved in" in err


def _damage_header(path: Path, frame: int, old: bytes, new: bytes) -> None:
    data = path.read_bytes()
    start = frame_starts(path)[frame]
    end = data.index(b"ITEM: ATOMS", start) + len(b"ITEM: ATOMS ") + 200
    head = data[start:end]
    assert old in head
    path.write_bytes(data[:start] + head.replace(old, new, 1) + data[end:])


@pytest.mark.parametrize("digit", [b"0", b"1"])
def test_a_step_that_does_not_increase_is_named_exit_6(tmp_path, capsys, digit):
    """One damaged digit in frame 5's step number (250 -> 050 or 150): the steps go back; the
    reducer names the frame, saves the frames before it and exits 6."""
    write_run_dir(tmp_path, n_frames=9)
    wall = tmp_path / "dump.wall.lammpstrj"
    _damage_header(wall, 5, b"TIMESTEP\n250\n", b"TIMESTEP\n" + digit + b"50\n")
    with pytest.raises(DumpCorruptError, match=r"frame 5 .*does not follow the step 200 of "
                                               r"frame 4 \(steps must increase\)"):
        LammpsDump(wall)
    assert main(["reduce", str(tmp_path)]) == 6
    err = capsys.readouterr().err
    assert "dump.wall.lammpstrj: frame 5" in err and "the 5 frames before it are reduced" in err
    res = read_results(tmp_path / "results.h5")
    assert res["wall/time"].size == 5 and np.all(np.diff(res["wall/time"]) > 0)


def test_a_damaged_atoms_line_is_a_damaged_file_for_reduce_plot_and_resume(tmp_path, capsys):
    write_run_dir(tmp_path, n_frames=6)
    wall = tmp_path / "dump.wall.lammpstrj"
    _damage_header(wall, 0, b"ITEM: ATOMS id type x", b"ITEM: ATOMS id tXpe x")
    for command in (["reduce", str(tmp_path)], ["plot", str(tmp_path)]):
        assert main(command) == 6, command
        err = capsys.readouterr().err
        assert "frame 0" in err and "lacks the columns ['type']" in err
    # a later frame's ATOMS line damaged: its columns differ from the first frame's
    write_run_dir(tmp_path / "b", n_frames=6)
    wall = tmp_path / "b" / "dump.wall.lammpstrj"
    _damage_header(wall, 3, b"ITEM: ATOMS id type x y", b"ITEM: ATOMS id type x yy")
    assert main(["reduce", str(tmp_path / "b")]) == 6
    assert "frame 3" in capsys.readouterr().err


def test_resume_refuses_a_dump_whose_steps_go_back(tmp_path):
    write_run_dir(tmp_path, n_frames=6)
    wall = tmp_path / "dump.wall.lammpstrj"
    _damage_header(wall, 4, b"TIMESTEP\n200\n", b"TIMESTEP\n100\n")
    with pytest.raises(DumpCorruptError, match="frame 4"):
        trim_dump(wall, 150)
