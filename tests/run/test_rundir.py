"""seawall.run.rundir: the run directory's files by name, run.json read into typed values."""

from __future__ import annotations

import json

import pytest

from seawall.run.rundir import RunDir


def test_run_logs_lists_kept_logs_in_the_order_written(tmp_path):
    for name in ("log.lammps.10", "log.lammps.2", "log.lammps.1", "log.lammps.bak", "lammps.out.1"):
        (tmp_path / name).write_text("")
    rd = RunDir(tmp_path)
    assert [p.name for p in rd.run_logs()] == ["log.lammps.1", "log.lammps.2", "log.lammps.10",
                                               "log.lammps"]
    assert [p.name for p in rd.run_logs("lammps.out")] == ["lammps.out.1", "lammps.out"]


def test_keep_logs_takes_the_first_number_free_for_both_logs(tmp_path):
    (tmp_path / "log.lammps").write_text("new")
    (tmp_path / "lammps.out").write_text("new out")
    (tmp_path / "lammps.out.1").write_text("old out")
    assert RunDir(tmp_path).keep_logs() == 2
    assert (tmp_path / "log.lammps.2").read_text() == "new"
    assert (tmp_path / "lammps.out.2").read_text() == "new out"
    assert not (tmp_path / "log.lammps").exists()


def test_find_dump_prefers_the_plain_file_then_gzip_then_binary(tmp_path):
    rd = RunDir(tmp_path)
    assert rd.find_dump("dump.wall.lammpstrj") is None
    (tmp_path / "dump.wall.bin").write_bytes(b"")
    assert rd.find_dump("dump.wall.lammpstrj") == tmp_path / "dump.wall.bin"
    (tmp_path / "dump.wall.lammpstrj.gz").write_bytes(b"")
    assert rd.find_dump("dump.wall.lammpstrj") == tmp_path / "dump.wall.lammpstrj.gz"
    (tmp_path / "dump.snap.lammpstrj.bin").write_bytes(b"")
    assert rd.find_dump("dump.snap.lammpstrj") is None  # only the wall dump has a binary form


def test_read_meta_gives_typed_values_and_names_what_is_missing(tmp_path):
    rd = RunDir(tmp_path)
    with pytest.raises(FileNotFoundError, match="no run.json"):
        rd.read_meta()
    derived = {k: 1.0 for k in ("rho0", "c0", "gamma", "g", "h", "mass", "dt", "x_wall",
                                "y_wall_toe", "y_swl", "dx")}
    rd.write_meta({"scene": {"time": {"t_end": 2}, "run": {"ranks": 3},
                             "output": {"gauges": [1, 2.5]}},
                   "derived": derived, "lammps_vars": {"dx": "0.1"}, "versions": {}})
    with pytest.raises(ValueError, match="lacks \\['probe_heights'\\]"):
        rd.read_meta()
    rd.write_meta({**json.loads(rd.run_json.read_text()),
                   "derived": {**derived, "probe_heights": [0.5]}})
    meta = rd.read_meta()
    assert (meta.t_end, meta.ranks, meta.gauges) == (2.0, 3, (1.0, 2.5))
    assert meta.lammps_vars == {"dx": "0.1"} and meta.resumes == ()
    assert not (tmp_path / "run.json.tmp").exists()
