"""The comparison's runs: reused only for their scene; their costs from the logs."""

from __future__ import annotations

import json

import pytest

from seawall.scene import load_scene
from seawall.studies.vof import runs
from testkit import SCENES


def test_a_run_is_reused_only_for_its_scene(tmp_path):
    s = load_scene(SCENES / "seawall_paper.toml").replace({"resolution.dx": 0.1})
    old = s.to_dict()
    old["resolution"]["kernel"] = "lucy"  # a run written before the schemes: numerics explicit
    (tmp_path / "run.json").write_text(json.dumps({"scene": old}))
    assert runs.same_scene(tmp_path, s)
    assert not runs.same_scene(tmp_path, s.replace({"resolution.dx": 0.2}))
    assert not runs.same_scene(tmp_path / "nothing", s)


def test_wall_time_parsers(tmp_path):
    (tmp_path / "log.lammps").write_text("Loop time of 408.799 on 2 procs for 507693 steps with "
                                         "7694 atoms\n\n99.1% CPU use with 2 MPI tasks x 1\n")
    assert runs.sph_wall_time(tmp_path) == {"loop_time_s": 408.799, "ranks": 2, "steps": 507693,
                                          "cpu_use_percent": 99.1}
    (tmp_path / "foam.json").write_text('{"mesh": {"n_cells": 10}, "np": 1, '
                                        '"load_average_start": [1, 2, 3]}')
    (tmp_path / "log.interFoam").write_text("Time = 0.1\nPhase-1 volume fraction = 0.25  Min(a"
                                            "lpha.water) = 0\n\nExecutionTime = 1.5 s  ClockT"
                                            "ime = 2 s\n\nTime = 0.2\nPhase-1 volume fracti"
                                            "on = 0.26  Min\nExecutionTime = 2.5 s  ClockTime"
                                            " = 4 s\n")
    assert runs.vof_volume_change(tmp_path) == pytest.approx(0.04)
    v = runs.vof_wall_time(tmp_path)
    assert v["steps"] == 2 and v["execution_time_s"] == 2.5 and v["clock_time_s"] == 4.0
