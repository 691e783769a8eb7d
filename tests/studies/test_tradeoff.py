"""The trade study's machinery: Pareto front, convergence order, preset choice, CSV/Markdown/PNG
on synthetic rows; the sweep's points are valid scenes; and a quick real sweep (two dx levels of
the dam-break front, ~10 CPU s) whose error must fall from coarse to fine."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from seawall.studies import tradeoff as T


def row(case="front", H=40.0, kernel="lucy", h=1.3, cfl=0.1, mach=0.1, cpu=10.0, status="ok",
        **err) -> T.Row:
    dx = 0.6 / H
    r = T.Row(case, H, dx, h, kernel, cfl, mach, 0.4, 1000, status, 0.4, "", cpu, cpu, 100,
              1e6, 50.0, cpu, 100.0, 6.0, 0.1)
    for k, v in err.items():
        setattr(r, k, v)
    return r


# ---- Pareto front ------------------------------------------------------------------------

def test_pareto_front_keeps_exactly_the_non_dominated_points():
    cost = [1, 2, 3, 4, 2.5, 5]
    err = [0.5, 0.2, 0.3, 0.1, 0.2, 0.1]
    # (3, .3) is dominated by (2, .2); (2.5, .2) by (2, .2); (5, .1) by (4, .1)
    assert T.pareto_front(cost, err).tolist() == [True, True, False, True, False, False]


def test_pareto_front_random_points_match_the_definition():
    rng = np.random.default_rng(3)
    c, e = rng.random(60), rng.random(60)
    mask = T.pareto_front(c, e)
    for i in range(60):
        dominated = any(c[j] <= c[i] and e[j] <= e[i] and (c[j] < c[i] or e[j] < e[i])
                        for j in range(60))
        assert mask[i] == (not dominated)
    front = np.argsort(c[mask])
    assert np.all(np.diff(e[mask][front]) < 0)  # along the front, more cost buys less error


def test_pareto_front_ignores_nan_and_duplicates_stay():
    mask = T.pareto_front([1, 1, 0.5, 2], [0.2, 0.2, math.nan, 0.1])
    assert mask.tolist() == [True, True, False, True]  # equal points do not dominate each other
    with pytest.raises(ValueError, match="same shape"):
        T.pareto_front([1, 2], [1])


# ---- convergence order -------------------------------------------------------------------

@pytest.mark.parametrize("order", [1.0, 1.5, 2.0])
def test_convergence_order_recovers_a_power_law(order):
    dx = np.array([0.03, 0.015, 0.0075, 0.00375])
    rng = np.random.default_rng(0)
    err = 2.0 * dx ** order * np.exp(0.02 * rng.standard_normal(4))
    p, c = T.convergence_order(dx, err)
    assert p == pytest.approx(order, abs=0.05)
    assert c == pytest.approx(2.0, rel=0.2)


def test_convergence_order_skips_nan_and_needs_two_levels():
    p, _ = T.convergence_order([0.1, 0.05, 0.025], [0.4, math.nan, 0.025])
    assert p == pytest.approx(2.0)
    with pytest.raises(ValueError, match="2 distinct dx"):
        T.convergence_order([0.1, 0.05], [0.1, math.nan])


def test_order_table_uses_the_base_scheme_levels_only():
    rows = [row(H=H, err_front=0.3 / H) for H in (20, 40, 80)]
    rows.append(row(H=160, cfl=0.05, err_front=1.0))  # off the base scheme: not in the fit
    (o,) = [o for o in T.order_table(rows) if o["kernel"] == "lucy"]
    assert o["order"] == pytest.approx(1.0) and o["levels"] == [20, 40, 80]


# ---- presets -----------------------------------------------------------------------------

def test_choose_presets_from_the_front():
    e = "err_front_self"
    rows = [row(H=20, cpu=1, **{e: 0.12}), row(H=20, h=1.6, cpu=1.5, **{e: 0.08}),
            row(H=20, h=1.0, cpu=0.5, **{e: 0.05}),         # h/dx below the reducer's limit
            row(H=40, cpu=8, **{e: 0.045}), row(H=40, kernel="cubic", cpu=9, **{e: 0.04}),
            row(H=40, kernel="cubic", cfl=0.05, cpu=18, **{e: 0.038}),  # within 10 %: dearer
            row(H=40, cfl=0.2, cpu=4, **{e: 0.01}),          # outside PRESET_LIMITS
            row(H=80, cpu=60, **{e: 0.02}), row(H=80, kernel="cubic", cpu=70, **{e: 0.03}),
            row(H=80, cpu=1, status="speed", **{e: 0.001}),  # a guard stop
            row(H=160, cpu=900, err_front=0.001)]  # the reference: no self error, no preset
    p = T.choose_presets(rows)
    assert (p["draft"].H_over_dx, p["draft"].h_over_dx) == (20, 1.6)
    assert (p["standard"].H_over_dx, p["standard"].kernel) == (40, "cubic")
    assert (p["fine"].H_over_dx, p["fine"].kernel, p["fine"].cpu_time_s) == (80, "lucy", 60)


def test_choose_presets_needs_a_candidate():
    with pytest.raises(ValueError, match="no stable surge-front point"):
        T.choose_presets([row(case="p1", err_p1_rise=0.1), row(status="speed"),
                          row(err_front=0.02)])  # no err_front_self: not a candidate


# ---- seawall self-convergence ------------------------------------------------------------

def test_seawall_errors_against_the_finest_lucy_run():
    rows = [row("seawall", H, seawall_force_peak=1000 + 4000 / H, seawall_force_mean=600.0)
            for H in (10, 20, 40)]
    rows.append(row("seawall", 20, kernel="cubic", seawall_force_peak=1100.0,
                    seawall_force_mean=630.0))
    T.seawall_self_errors(rows)
    assert T.reference_row(rows) is rows[2] and math.isnan(rows[2].err_seawall_peak)
    assert rows[0].err_seawall_peak == pytest.approx(1400 / 1100 - 1)
    assert rows[3].err_seawall_mean == pytest.approx(0.05)


# ---- files -------------------------------------------------------------------------------

def test_csv_round_trip_and_missing_columns(tmp_path):
    rows = [row(H=20, err_front=0.1), row("p1", 40, "cubic", status="speed", err_p1_rise=0.2)]
    path = T.write_csv(rows, tmp_path / "t.csv")
    back = T.read_csv(path)
    assert [(r.case, r.kernel, r.status, r.particles) for r in back] == \
        [("front", "lucy", "ok", 1000), ("p1", "cubic", "speed", 1000)]
    assert back[0].err_front == pytest.approx(0.1) and math.isnan(back[0].err_hydro)
    text = path.read_text().splitlines()
    (tmp_path / "bad.csv").write_text("\n".join([text[0].replace(",err_front", "")] + text[1:]))
    with pytest.raises(ValueError, match="err_front"):
        T.read_csv(tmp_path / "bad.csv")


def test_render_writes_table_and_plot(tmp_path):
    rows = [row(H=H, kernel=k, cpu=H ** 2 / 100, err_front=0.05,
                front_Z=";".join(f"{z * (1 + 2 / H):.7g}" for z in (1.2, 2.0, 3.0)))
            for H in (20, 40, 80, 160) for k in T.KERNELS]
    rows += [row("p1", 40, err_p1_rise=0.1, err_p1_plateau=0.2),
             row("hydrostatic", 40, err_hydro=0.3), row(H=40, cfl=0.2, status="speed"),
             row("seawall", 20, seawall_force_peak=900.0, seawall_force_mean=600.0),
             row("seawall", 40, seawall_force_peak=1000.0, seawall_force_mean=620.0)]
    csv_path = T.write_csv(rows, tmp_path / "tradeoff.csv")
    md, png = T.render(csv_path, "a note")
    text = md.read_text()
    assert "a note" in text and "| draft | 20 |" in text and "| standard | 40 |" in text
    assert "| fine | 80 |" in text and "Richardson on Z(T)" in text
    assert "**speed** at" in text and "| reference |" in text
    assert png.stat().st_size > 20000
    assert T.read_csv(csv_path)[-2].err_seawall_peak == pytest.approx(0.1)


# ---- the sweep ---------------------------------------------------------------------------

@pytest.mark.parametrize("size", ["quick", "full"])
def test_every_sweep_point_is_a_valid_scene(size):
    points = T.sweep_points(size)
    assert len(set(points)) == len(points)
    for p in points:
        s = T.point_scene(p)
        assert s.resolution.dx == pytest.approx(s.geometry.ds / p.H_over_dx)
        assert (s.resolution.h_over_dx, s.resolution.kernel, s.time.cfl, s.fluid.mach) == \
            (p.h_over_dx, p.kernel, p.cfl, p.mach)
        assert s.run.ranks == 1 and s.output.snapshot_interval == 0.0


def test_full_sweep_covers_the_axes():
    pts = T.sweep_points("full")
    front = [p for p in pts if p.case == "front"]
    assert {p.H_over_dx for p in front} == {20, 40, 80, 160}
    assert {p.h_over_dx for p in front} == {1.0, 1.3, 1.6}
    assert {p.kernel for p in pts} == set(T.KERNELS)
    assert {p.cfl for p in front} >= {0.05, 0.1} and {p.mach for p in front} == {0.05, 0.1, 0.2}
    assert {p.case for p in pts} == set(T.CASES)
    with pytest.raises(ValueError, match="'quick' or 'full'"):
        T.sweep_points("huge")


def test_parse_loop_and_memory():
    log = ("Per MPI rank memory allocation (min/avg/max) = 6.09 | 6.09 | 6.09 Mbytes\n"
           "Loop time of 3.5 on 1 procs for 1000 steps with 1470 atoms\n"
           "Per MPI rank memory allocation (min/avg/max) = 7.5 | 7.5 | 7.5 Mbytes\n"
           "Loop time of 1.5 on 1 procs for 500 steps with 1470 atoms\n")
    assert T.parse_loop(log) == (5.0, 1, 1500, 1470)
    assert T.parse_memory(log) == 7.5
    assert math.isnan(T.parse_loop("")[0]) and math.isnan(T.parse_memory(""))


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


def test_cli_bench_tradeoff_passes_size_and_directories(monkeypatch, tmp_path, capsys):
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


def test_richardson_order_of_a_known_sequence():
    x = np.linspace(0, 1, 7)
    exact = np.sin(x)
    sols = [exact + 0.3 * h ** 1.7 * (1 + x) for h in (0.1, 0.05, 0.025)]
    assert T.richardson_order(*sols) == pytest.approx(1.7)
    with pytest.raises(ValueError, match="distinct"):
        T.richardson_order(exact, exact, exact)


def test_front_self_errors_and_richardson_in_the_order_table():
    z_exact = np.array([1.2, 1.8, 2.5, 3.1])

    def curve(H):
        return ";".join(f"{z:.7g}" for z in z_exact * (1 + 8.0 / H ** 2))

    rows = [row(H=H, err_front=0.05, front_Z=curve(H)) for H in (20, 40, 80, 160)]
    T.front_self_errors(rows)
    assert math.isnan(rows[-1].err_front_self)  # the reference
    want = np.mean((8 / 20 ** 2 - 8 / 160 ** 2) / (1 + 8 / 160 ** 2))
    assert rows[0].err_front_self == pytest.approx(want, rel=1e-5)
    table = T.order_table(rows)
    rich = [o for o in table if o["metric"] == "Richardson on Z(T)"]
    assert [o["levels"] for o in rich] == [[20, 40, 80], [40, 80, 160]]
    assert all(o["order"] == pytest.approx(2.0, abs=0.01) for o in rich)
    (against_exp,) = [o for o in table if o["metric"] == "err_front"]
    assert against_exp["order"] == pytest.approx(0.0, abs=1e-9)  # constant: no convergence


def test_a_dead_worker_is_an_error_row_and_the_sweep_goes_on(monkeypatch, tmp_path):
    calls = []

    def fake_spawn(cmd):
        calls.append(cmd)
        return -15  # killed, no row written

    monkeypatch.setattr(T, "_spawn", fake_spawn)
    rows = T.run_points([T.Point("front", 20), T.Point("front", 40)], tmp_path, workers=2)
    assert len(calls) == 2 and [r.status for r in rows] == ["error", "error"]
    assert rows[0].detail == "worker exited with code -15" and rows[1].H_over_dx == 40
