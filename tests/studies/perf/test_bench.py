"""seawall bench perf end to end on a tiny scene (no wall-clock assertions: only that the
report is complete and its ratios are sane), and adding a measured whole run to its report."""

from __future__ import annotations

import json
import math
import re
import shutil

import pytest

from seawall.studies import perf as P
from testkit.logs import LOG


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
