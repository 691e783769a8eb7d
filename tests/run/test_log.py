"""seawall.run.log: the timer breakdown of each run, memory, the total wall time, the guard's
summary and the thermo blocks of a LAMMPS log."""

from __future__ import annotations

import math

import pytest

from seawall.run.log import (guard_summary, last_timing, parse_memory, parse_thermo,
                             parse_timing, total_wall_time)
from testkit.logs import LOG, SECOND_RUN


def test_breakdown_of_a_log():
    (t,) = parse_timing(LOG)
    assert (t.loop_time, t.procs, t.steps, t.atoms) == (3.25, 2, 4000, 7694)
    assert t.steps_per_s == pytest.approx(4000 / 3.25)
    assert list(t.percent) == ["Pair", "Neigh", "Comm", "Output", "Modify", "Other"]
    assert t.percent["Pair"] == 67.69 and t.percent["Other"] == 2.38
    assert t.seconds["Comm"] == 0.3 and t.seconds["Other"] == 0.0775  # avg over ranks
    assert sum(t.percent.values()) == pytest.approx(99.99)
    assert (t.neighbor_builds, t.dangerous_builds) == (235, 0)
    assert t.cpu_use == 98.1


def test_breakdown_of_each_run_in_a_log(tmp_path):
    runs = parse_timing(LOG + SECOND_RUN)
    assert [r.steps for r in runs] == [4000, 100]
    assert runs[1].percent == {"Pair": 80.0, "Other": 20.0}
    assert runs[1].dangerous_builds is None  # "not checked"
    assert runs[1].cpu_use is None
    assert runs[0].percent["Modify"] == 10.77  # the second run's rows stay in the second
    (tmp_path / "log.lammps").write_text(LOG + SECOND_RUN)
    assert last_timing(tmp_path / "log.lammps").steps == 100


def test_breakdown_errors(tmp_path):
    assert parse_timing("no run here") == []
    (tmp_path / "log.lammps").write_text("ERROR: Lost atoms\n")
    with pytest.raises(ValueError, match="no 'Loop time of' line"):
        last_timing(tmp_path / "log.lammps")
    broken = LOG.replace("Neigh   | 0.3        | 0.31", "Neigh   | 0.3 0.31")
    with pytest.raises(ValueError, match="Neigh .*expected 6 '\\|' fields"):
        parse_timing(broken)


def test_memory_wall_time_and_thermo():
    log = ("Per MPI rank memory allocation (min/avg/max) = 6.09 | 6.09 | 6.09 Mbytes\n"
           "Per MPI rank memory allocation (min/avg/max) = 7.1 | 7.3 | 7.5 Mbytes\n")
    assert parse_memory(log) == 7.5 and math.isnan(parse_memory(LOG))
    assert total_wall_time(LOG) == 4
    assert total_wall_time(LOG.replace("0:00:04", "1:02:03")) == 3723
    assert total_wall_time(LOG.split("Total wall time")[0]) is None
    (block,) = parse_thermo(LOG)
    assert block == {"Step": [0, 1000, 2000, 4000], "Time": [0, 0.1, 0.2, 0.4],
                     "CPU": [0, 0.5, 1.25, 3.25]}


def test_guard_summary():
    line = ("sph/guard: 5 checks every 5 steps up to t = 0.2, step 20: no problem found; "
            "max |v| = 1.5 at t = 0.15, rho in [990.5, 1010.25]")
    s = guard_summary("x\n" + line + "\n")
    assert (s.max_speed, s.t_max_speed, s.rho_min, s.rho_max) == (1.5, 0.15, 990.5, 1010.25)
    assert math.isnan(s.noise_peak) and math.isnan(s.t_noise_peak)
    s = guard_summary(line + ", rms(rho/rho0 - 1) peak 0.004 at t = 0.18")
    assert (s.noise_peak, s.t_noise_peak) == (0.004, 0.18)
    assert guard_summary(LOG) is None
