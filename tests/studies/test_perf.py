"""seawall bench perf: the LAMMPS log parsers, the tuned inputs, the faster dump reader against
the one it replaced, and the bench machinery end to end on a tiny scene (no wall-clock
assertions: only that the report is complete and its ratios are sane)."""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from seawall.io.dump import LammpsDump
from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.run.pipeline import wave_input
from seawall.studies import perf as P
from testkit import SCENES
from testkit.logs import LOG
from testkit.dumps import lattice, write_dump, write_run_dir

def test_slowdown_of_a_whole_run_against_its_first_steps():
    s = P.slowdown(LOG, 2000)
    assert s["first_steps"] == 2000 and s["first_rate"] == pytest.approx(2000 / 1.25)
    assert s["mean_rate"] == pytest.approx(4000 / 3.25)
    assert s["factor"] == pytest.approx((4000 / 3.25) / (2000 / 1.25))
    with pytest.raises(ValueError, match="fewer than 5000 steps"):
        P.slowdown(LOG, 5000)


def test_tuned_input_changes_one_line_each(tmp_path):
    base = wave_input().read_text().splitlines()
    out = P.tuned_input(tmp_path / "w.in", skin=0.3, neigh_every=5, balance_every=100)
    new = out.read_text().splitlines()
    changed = [(a, b) for a, b in zip(base, new) if a != b]
    assert len(base) == len(new) and len(changed) == 3
    assert sorted(b for _, b in changed) == sorted([
        "neighbor     $(0.3*v_h) bin", "neigh_modify every 5 delay 0 check yes",
        'if "${balance} == 1" then "fix balance all balance 100 1.1 rcb"'])
    assert P.tuned_input(tmp_path / "same.in").read_text() == wave_input().read_text()
    with pytest.raises(ValueError, match="unknown tuning option 'cutoff'"):
        P.tuned_input(tmp_path / "x.in", cutoff=2)
    with pytest.raises(ValueError, match="skin must be a number > 0"):
        P.tuned_input(tmp_path / "x.in", skin=0)


def test_every_tuning_option_applies_to_wave_in(tmp_path):
    for name, (tune, _) in P.TUNING.items():
        P.tuned_input(tmp_path / "w.in", **tune)  # raises if wave.in lacks the line


# --- the dump reader: now against the reader it replaced -------------------------------------

def test_current_reader_reduces_exactly_as_the_baseline(tmp_path):
    write_run_dir(tmp_path / "run", n_frames=9)
    before = P.baseline_reducer()
    assert before.LammpsDump is not LammpsDump and before.reduce_run is not reduce_run
    a = read_results(before.reduce_run(tmp_path / "run", tmp_path / "before.h5"))
    b = read_results(reduce_run(tmp_path / "run", tmp_path / "now.h5"))
    for key in ("wall/pressure_shepard", "wall/pressure_alpha", "wall/kernel_sum",
                "wall/n_neighbours", "wall/valid", "wall/time", "wall/force_shepard",
                "surface/eta"):
        np.testing.assert_array_equal(a[key], b[key])
    # the baseline predates /surface/eta_body: written as NaN, the shape of eta
    assert a["surface/eta_body"].shape == b["surface/eta"].shape
    assert np.isnan(a["surface/eta_body"]).all() and np.isfinite(b["surface/eta_body"]).any()


@pytest.mark.parametrize("mode", ["raise", "stop"])
def test_padded_fields_take_the_whitespace_parser(tmp_path, mode):
    """Double spaces between fields or a leading blank (a dump_modify format with widths)
    read exactly as LAMMPS' single-space lines."""
    frames = [(0, lattice(n_columns=3)), (50, lattice(n_columns=2))]
    plain = write_dump(tmp_path / "plain.lammpstrj", frames)
    text = plain.read_text().splitlines(keepends=True)
    padded = "".join(" " + line.replace(" ", "  ") if line[:1].isdigit() and " " in line
                     and not line.startswith("ITEM") and len(line.split()) == 9 else line
                     for line in text)
    (tmp_path / "padded.lammpstrj").write_text(padded)
    a = list(LammpsDump(plain, on_corrupt=mode))
    b = list(LammpsDump(tmp_path / "padded.lammpstrj", on_corrupt=mode))
    assert len(a) == len(b) == 2
    for fa, fb in zip(a, b):
        for c in ("type", "x", "y", "c_rho"):
            np.testing.assert_array_equal(fa[c], fb[c])


def test_box_bounds_cache_keeps_each_frames_box(tmp_path):
    frames = [(i, lattice(n_columns=1), (0.0, -0.1 * i, 0.0), (3.0, 1.0 + i, 0.1))
              for i in range(3)] + [(3, lattice(n_columns=1), (0.0, 0.0, 0.0), (3.0, 1.0, 0.1))]
    r = LammpsDump(write_dump(tmp_path / "d.lammpstrj", frames))
    np.testing.assert_array_equal(r.box_lo[:, 1], [0.0, -0.1, -0.2, 0.0])
    np.testing.assert_array_equal(r.box_hi[:, 1], [1.0, 2.0, 3.0, 1.0])


def test_lean_copy_keeps_the_reduced_columns_text_for_text(tmp_path):
    full = write_dump(tmp_path / "full.lammpstrj", [(0, lattice(n_columns=3)),
                                                    (50, lattice(n_columns=0)),
                                                    (100, lattice(n_columns=2))])
    lean = P.lean_copy(full, tmp_path / "lean.lammpstrj")
    a, b = LammpsDump(full), LammpsDump(lean)
    assert b.file_columns == P.LEAN_COLUMNS and list(a.n_atoms) == list(b.n_atoms)
    np.testing.assert_array_equal(a.box_lo, b.box_lo)
    for fa, fb in zip(a, b):
        for c in ("type", "x", "y", "c_rho"):
            np.testing.assert_array_equal(fa[c], fb[c])
    assert lean.stat().st_size < 0.8 * full.stat().st_size


# --- the bench, end to end on a tiny scene ---------------------------------------------------

@pytest.fixture(scope="module")
def tiny_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("perf")
    tuning = dict(list(P.TUNING.items())[:2])
    report = P.perf(out, sizes=(0.03,), steps=100, warm=0.05, paper_dx=0.03, paper_steps=50,
                    tuning=tuning, scene_path="inputs/scenes/seawall_small.toml", repeats=1,
                    tuning_repeats=1, full_log=None, paper_run=out / "no_whole_run",
                    log=lambda msg: None)
    return out, report


def test_tiny_bench_report_has_every_field(tiny_report):
    out, report = tiny_report
    saved = json.loads((out / "perf.json").read_text())
    assert saved["sizes"].keys() == report["sizes"].keys() == {"0.03"}
    size = saved["sizes"]["0.03"]
    assert set(size["segments"]) == {"full_1", "pair_1", "full_2_rcb", "full_2_brick"}
    for seg in list(size["segments"].values()) + [size["warm_up"], saved["paper"]["segment"]]:
        assert seg["steps"] > 0 and seg["atoms"] > 0 and seg["steps_per_s"] > 0
        assert {"Pair", "Neigh", "Comm", "Modify", "Output"} <= set(seg["percent"])
        assert seg["neighbor_builds"] is not None and seg["neighbor_builds"] >= 0
    assert size["segments"]["full_1"]["steps"] == size["segments"]["pair_1"]["steps"] == 100
    for key in ("pipeline_vs_pair", "efficiency_rcb", "efficiency_brick"):
        assert math.isfinite(size[key]) and 0 < size[key] < 2, (key, size[key])
    r = size["reduction"]
    assert r["frames"] == 101 and r["particle_frames"] > 0  # a frame every step, both ends
    for key in ("pressures_before_rate", "pressures_now_rate", "reduce_run_before_rate",
                "reduce_run_now_rate", "analysis_only_rate"):
        assert math.isfinite(r[key]) and r[key] > 0
    assert [t["name"] for t in saved["tuning"]] == list(P.TUNING)[:2]
    assert saved["tuning"][0]["extra"]["vs_default"] == 1.0
    p = saved["paper"]
    assert p["nsteps"] == math.ceil(p["t_end"] / p["dt"] * (1 - 1e-9))
    assert 0 < p["slowdown"]["factor"] < 2 and p["time_to_solution_min"] > 0


def test_tiny_bench_markdown(tiny_report):
    out, _ = tiny_report
    md = (out / "perf.md").read_text()
    for heading in ("## Summary", "## Full pipeline against the stock pair-only loop",
                    "## Reduction throughput", "## Tuning", "## Time to solution"):
        assert heading in md
    assert "**extrapolated**" in md and "nan" not in md.lower()
    summary = md.split("## Summary")[1].split("##")[0]
    assert len(re.findall(r"^\| ", summary, re.M)) == 2 + 6  # header, rule, 6 measures
    assert "| reduction, binary dump" in summary  # the same frames as dump.wall.bin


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
    assert m["last_call"] == {"steps": d["n_steps"], "percent": P.parse_timing(whole)[0].percent,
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


def test_record_measured_adds_a_whole_run_to_a_report(tiny_report, tmp_path):
    """`seawall bench perf --record-run`: a finished whole run of the report's paper scene
    becomes the measured row; a run that is not one is refused with its path."""
    from seawall.run.pipeline import write_run_json
    from seawall.scene import derived

    out, _ = tiny_report
    results = tmp_path / "results"
    results.mkdir()
    for name in ("perf.json", "perf.md"):
        shutil.copy(out / name, results / name)
    run = tmp_path / "paper_full"
    run.mkdir()
    with pytest.raises(ValueError, match="no finished whole run"):
        P.record_measured(results, run, log=lambda msg: None)
    scene = P.paper_scene("inputs/scenes/seawall_small.toml", 0.03)
    write_run_json(scene, run)
    n = derived(scene)["n_steps"]
    (run / "log.lammps").write_text(
        LOG.replace("for 4000 steps", f"for {n} steps")
        .replace("      4000   0.4            3.25", f"{n:10d}   0.4            3.25")
        .replace("Total wall time: 0:00:04", "Total wall time: 0:02:05"))
    m = P.record_measured(results, run, log=lambda msg: None)
    assert m["wall_s"] == 125 and json.loads((results / "perf.json").read_text())[
        "paper"]["measured"]["wall_s"] == 125
    summary = (results / "perf.md").read_text().split("## Summary")[1].split("##")[0]
    assert len(re.findall(r"^\| ", summary, re.M)) == 2 + 7  # + the measured row
    assert "**measured**" in summary and "2 min" in summary and "as run" not in summary
    # stopped at step 2000 and resumed from step 1000: the steps 1000-2000 (0.75 s of the
    # first call) are counted once in the summary, the time as run is given next to it
    whole = (run / "log.lammps").read_text()
    (run / "log.lammps.1").write_text(LOG.split("      4000")[0])
    (run / "log.lammps").write_text(
        whole.replace("         0   0              0\n", "").replace(
            "      1000   0.1            0.5", "      1000   0.1            0")
        .replace("Total wall time: 0:02:05", "Total wall time: 0:03:00"))
    m = P.record_measured(results, run, log=lambda msg: None)
    assert m["wall_s"] == pytest.approx(181.25) and m["redone_s"] == pytest.approx(0.75)
    md = (results / "perf.md").read_text()
    summary = md.split("## Summary")[1].split("##")[0]
    assert "3 min (3 min as run, 1,000 steps made twice)" in summary
    assert "without them **3.0 min**" in md
    # the cost of each eighth of the simulated time and the final call's profile
    assert ("- LAMMPS loop time per 0.05 s simulated, in order: "
            "0.25 / 0.25 / 0.625 / 0.625 / 0.5 / 0.5 / 0.5 / 0.5 s") in md
    assert (f"- timer breakdown of the final call ({n:,} steps): Pair 67.7 %, Neigh 9.5 %"
            in md) and "235 neighbour builds, 0 dangerous" in md
    with pytest.raises(ValueError, match="no perf report"):
        P.record_measured(tmp_path / "empty", run, log=lambda msg: None)


def test_record_run_cli_refuses_a_missing_report(tmp_path, capsys):
    from seawall.cli import main

    assert main(["bench", "perf", "--record-run", "--results", str(tmp_path / "none"),
                 "--paper-run", str(tmp_path / "run")]) == 2
    assert "no perf report" in capsys.readouterr().err
