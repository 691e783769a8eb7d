"""Whole runs from their logs: the slow-down against the first steps, the measured time to
solution of a finished run, stopped and resumed or not."""

from __future__ import annotations

import pytest

from seawall.run.log import parse_timing
from seawall.studies import perf as P
from testkit import SCENES
from testkit.logs import LOG


def test_slowdown_of_a_whole_run_against_its_first_steps():
    s = P.slowdown(LOG, 2000)
    assert s["first_steps"] == 2000 and s["first_rate"] == pytest.approx(2000 / 1.25)
    assert s["mean_rate"] == pytest.approx(4000 / 3.25)
    assert s["factor"] == pytest.approx((4000 / 3.25) / (2000 / 1.25))
    with pytest.raises(ValueError, match="fewer than 5000 steps"):
        P.slowdown(LOG, 5000)


def _whole_run(tmp_path):
    """A run directory with run.json of the hydrostatic tank and LOG ending at its last step."""
    from seawall.run.pipeline import write_run_json
    from seawall.scene import derived, load_scene

    scene = load_scene(SCENES / "tank_hydrostatic.toml")
    d = derived(scene)
    run = tmp_path / "run"
    run.mkdir()
    write_run_json(scene, run)  # as `seawall run` writes it
    whole = LOG.replace("for 4000 steps", f"for {d['n_steps']} steps").replace(
        "      4000   0.4            3.25", f"{d['n_steps']:10d}   0.4            3.25")
    return scene, d, run, whole


def test_measured_run_reads_a_whole_run_only(tmp_path):
    """measured_run: the wall time of a finished run of the same scene from t = 0; None for a
    stopped, partial or other-scene run."""
    scene, d, run, whole = _whole_run(tmp_path)
    (run / "log.lammps").write_text(whole.replace("Total wall time: 0:00:04",
                                                  "Total wall time: 1:02:03"))
    m = P.measured_run(run, scene)
    assert m["wall_s"] == 3723 and m["steps"] == d["n_steps"] and m["loop_s"] == 3.25
    assert m["paused_s"] == 0.0 and m["longest_thermo_interval_s"] == 2.0
    assert (m["lammps_calls"], m["redone_steps"], m["redone_s"]) == (1, 0, 0.0)
    assert (m["disturbed_intervals"], m["disturbed_s"]) == (0, 0.0)
    assert m["run_dir"] == str(run)  # outside the checkout: as given
    # the loop time per eighth of the simulated time, from the thermo columns Time and CPU
    assert m["interval_s"] == pytest.approx(0.05)
    assert m["cost_per_interval_s"] == pytest.approx([0.25, 0.25, 0.375, 0.375] + [0.5] * 4)
    assert m["last_call"] == {"steps": d["n_steps"], "percent": parse_timing(whole)[0].percent,
                              "neighbor_builds": 235, "dangerous_builds": 0}
    # a thermo interval 1000x the others: a paused machine, reported with its excess
    paused = whole.replace(f"{d['n_steps']:10d}   0.4            3.25",
                           f"{d['n_steps']:10d}   0.4            1001.25")
    (run / "log.lammps").write_text(paused)
    m = P.measured_run(run, scene)
    assert m["longest_thermo_interval_s"] == 1000.0 and m["median_thermo_interval_s"] == 0.75
    assert m["paused_s"] == pytest.approx(1000.0 - 20 * 0.75)
    assert (m["thermo_intervals"], m["disturbed_intervals"]) == (3, 1)
    assert m["disturbed_s"] == pytest.approx(1000.0 - 0.75)
    (run / "log.lammps").write_text(whole)
    assert P.measured_run(run, scene.replace({"resolution.dx": 0.01})) is None  # other scene
    (run / "log.lammps").write_text(whole.split("Total wall time")[0])  # stopped: no total
    assert P.measured_run(run, scene) is None
    (run / "log.lammps").write_text(LOG)  # 4000 steps: not the whole run
    assert P.measured_run(run, scene) is None
    assert P.measured_run(tmp_path / "missing", scene) is None


def test_measured_run_adds_the_calls_of_a_resumed_run(tmp_path):
    """A run killed at step 2000 and resumed from its restart at step 1000: the killed call
    counts with its last thermo line's elapsed time, 1000 steps are made twice."""
    scene, d, run, whole = _whole_run(tmp_path)
    killed = LOG.split("      4000")[0]          # thermo to step 2000 (1.25 s), no total
    (run / "log.lammps.1").write_text(killed)
    resumed = whole.replace("         0   0              0\n", "").replace(
        "      1000   0.1            0.5", "      1000   0.1            0")
    (run / "log.lammps").write_text(resumed)
    m = P.measured_run(run, scene)
    assert (m["lammps_calls"], m["logs"]) == (2, ["log.lammps.1", "log.lammps"])
    assert m["redone_steps"] == 1000
    assert m["wall_s"] == pytest.approx(4 + 1.25) and m["loop_s"] == pytest.approx(3.25 + 1.25)
    assert m["redone_s"] == pytest.approx(1.25 - 0.5)  # steps 1000-2000 of the killed call
    # each stretch of simulated time costs what the call that made it first took: t 0-0.1 s
    # from the killed call, the rest from the resumed one; together the loop time counted once
    assert m["cost_per_interval_s"] == pytest.approx([0.25, 0.25, 0.625, 0.625] + [0.5] * 4)
    assert sum(m["cost_per_interval_s"]) == pytest.approx(m["loop_s"] - m["redone_s"])
    # a resumed call that starts after the killed one's last step leaves a hole: not whole
    (run / "log.lammps.1").write_text(killed.split("      2000")[0])  # thermo to step 1000
    (run / "log.lammps").write_text(resumed.replace("      1000   0.1            0",
                                                    "      1500   0.1            0"))
    assert P.measured_run(run, scene) is None
    # a first call that does not start at step 0 is not a whole run either
    (run / "log.lammps.1").unlink()
    assert P.measured_run(run, scene) is None
