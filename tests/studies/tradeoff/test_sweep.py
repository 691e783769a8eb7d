"""Running the sweep: the cost read from the LAMMPS log, a quick real sweep (two dx levels of
the dam-break front, seconds of CPU) whose error must fall from coarse to fine, a dead
worker, and the command line."""

from __future__ import annotations

import csv
import math

from seawall.run.log import parse_memory
from seawall.studies import tradeoff as T
from seawall.studies.tradeoff import sweep as S


def test_loop_totals_and_memory():
    log = ("Per MPI rank memory allocation (min/avg/max) = 6.09 | 6.09 | 6.09 Mbytes\n"
           "Loop time of 3.5 on 1 procs for 1000 steps with 1470 atoms\n"
           "Per MPI rank memory allocation (min/avg/max) = 7.5 | 7.5 | 7.5 Mbytes\n"
           "Loop time of 1.5 on 1 procs for 500 steps with 1470 atoms\n")
    assert S.loop_totals(log) == (5.0, 1, 1500, 1470)
    assert parse_memory(log) == 7.5
    assert math.isnan(S.loop_totals("")[0]) and math.isnan(parse_memory(""))


def test_quick_sweep_runs_and_the_front_error_falls_with_dx(tmp_path):
    paths, rows = T.tradeoff("quick", tmp_path / "runs", tmp_path, workers=2)
    with open(paths[0], newline="") as fh:
        reader = csv.DictReader(fh)
        assert reader.fieldnames == T.CSV_COLUMNS
        recs = list(reader)
    assert len(recs) == 2 and all(r["status"] == "ok" for r in recs)
    coarse, fine = sorted(rows, key=lambda r: r.H_over_dx)
    assert fine.err_front < coarse.err_front < 0.2
    assert 0 < coarse.err_front_self < 0.2 and math.isnan(fine.err_front_self)  # vs the finest
    assert fine.particles > 2.5 * coarse.particles and fine.steps > 1.9 * coarse.steps
    for r in rows:
        assert r.cpu_time_s > 0 and r.particle_steps_per_s > 0 and r.maxrss_mb > 10
        assert r.lammps_mem_mb > 0 and r.cost_per_sim_s_per_10k > 0
    assert "## Convergence order" in paths[1].read_text()


def test_cli_bench_tradeoff_passes_size_and_directories(monkeypatch, tmp_path, capsys,
                                                        row):
    from seawall.cli import main

    seen = {}

    def fake(size, out, results, workers):
        seen.update(size=size, out=out, results=results, workers=workers)
        return [tmp_path / "tradeoff.csv"], [row(H=20, err_front=0.07)]

    monkeypatch.setattr(T, "tradeoff", fake)
    assert main(["bench", "tradeoff", "--size", "quick", "--out", str(tmp_path),
                 "--workers", "1"]) == 0
    assert seen == {"size": "quick", "out": str(tmp_path), "results": str(tmp_path),
                    "workers": 1}
    out = capsys.readouterr().out
    assert "front" in out and "0.07" in out and "tradeoff.csv" in out
    assert main(["bench", "tradeoff"]) == 0 and seen["results"] == "results"


def test_a_dead_worker_is_an_error_row_and_the_sweep_goes_on(monkeypatch, tmp_path):
    calls = []

    def fake_spawn(cmd):
        calls.append(cmd)
        return -15  # killed, no row written

    monkeypatch.setattr(S, "_spawn", fake_spawn)
    rows = T.run_points([T.Point("front", 20), T.Point("front", 40)], tmp_path, workers=2)
    assert len(calls) == 2 and [r.status for r in rows] == ["error", "error"]
    assert rows[0].detail == "worker exited with code -15" and rows[1].H_over_dx == 40
