"""The stability-envelope benchmark's cells are valid scenes and its map draws (no LAMMPS here;
the guard stops themselves are tested in test_guards.py)."""

from __future__ import annotations

import math

import pytest

from seawall.studies import envelope as E


@pytest.mark.parametrize("parameter", list(E.SWEEPS))
def test_every_cell_is_a_valid_scene(parameter):
    for value in E.SWEEPS[parameter]:
        s = E.cell_scene(parameter, value)
        assert s.run.ranks == 1 and s.time.t_end == E.T_END
        assert s.output.snapshot_interval == 0.0 and s.output.restart_interval == 0.0
        assert s.guard.speed_over_c0 == 0.5  # the default guard, not the paper scene's 1.0
    s = E.cell_scene(parameter, E.SWEEPS[parameter][-1])
    expected = {"amplitude_factor": ("paddle", "amplitude", 0.5 * E.SWEEPS[parameter][-1]),
                "omega": ("paddle", "omega", 15.0), "dx": ("resolution", "dx", 0.1),
                "cfl": ("time", "cfl", 0.5), "mach": ("fluid", "mach", 0.2)}[parameter]
    assert getattr(getattr(s, expected[0]), expected[1]) == expected[2]


def test_the_map_draws_stable_and_stopped_cells(tmp_path):
    nan = math.nan
    cells = [E.Cell("cfl", 0.1, "stable", 8.0, 20.0, 900.0, 1100.0, 1.0, 0.5, 0.004, 0.03, "", 1.0),
             E.Cell("cfl", 0.2, "noise", 0.6, nan, nan, nan, nan, nan, nan, nan, "rms", 1.0),
             E.Cell("cfl", 0.5, "speed", 0.05, nan, nan, nan, nan, nan, nan, nan, "|v| = 90", 1.0),
             E.Cell("mach", 0.1, "stable", 8.0, 20.0, 900.0, 1100.0, 1.0, 0.5, 0.004, 0.03, "",
                    1.0)]
    png = E.plot_envelope(cells, tmp_path / "map.png", "envelope, first 8 s")
    assert png.stat().st_size > 5000


def test_a_scheme_sets_the_baseline_and_every_cell():
    """With --scheme the baseline's CFL and Mach numbers are the scheme's, and every cell runs
    that scheme; the swept value still wins over it."""
    from seawall.scene.schemes import scheme

    s = scheme("pc-ddt-wendland")
    assert E.baseline(E.paper_scene("pc-ddt-wendland"))["cfl"] == s.cfl != \
        E.baseline(E.paper_scene())["cfl"]
    cell = E.cell_scene("cfl", 0.4, scheme="pc-ddt-wendland")
    assert (cell.scheme.name, cell.time.cfl, cell.fluid.alpha) == ("pc-ddt-wendland", 0.4, s.alpha)
    assert E.cell_scene("omega", 5.0, scheme="pc-ddt-wendland").time.cfl == s.cfl


def test_the_csv_reads_back_into_cells(tmp_path):
    from seawall.studies.report import write_csv

    nan = math.nan
    cells = [E.Cell("cfl", 0.4, "stable", 8.0, 16.2, 975.1, 1020.7, 1.0, 0.33, 0.0024, 0.006,
                    "", 18.3, 0.364),
             E.Cell("cfl", 0.5, "density", 8.0, nan, nan, nan, nan, nan, nan, nan,
                    "rho = 463 outside [500, 1500]", 16.2, 0.455)]
    back = E.read_cells(write_csv(tmp_path / "envelope.csv", cells))
    assert back[0] == cells[0]
    assert (back[1].status, back[1].detail, back[1].c0_dt_over_h) == ("density", cells[1].detail,
                                                                      0.455)
    assert math.isnan(back[1].max_speed)


def test_the_stable_courant_number_of_the_cfl_sweep():
    nan = math.nan
    row = [E.Cell("cfl", v, st, 8.0, nan, nan, nan, nan, nan, nan, nan, "", 1.0, k)
           for v, st, k in ((0.25, "stable", 0.227), (0.3, "stable", 0.273),
                            (0.4, "noise", 0.364), (0.5, "speed", 0.455))]
    other = E.Cell("mach", 0.2, "noise", 1.0, nan, nan, nan, nan, nan, nan, nan, "", 1.0, 0.9)
    assert E.stable_courant(row + [other]) == (0.273, 0.364)
    assert all(math.isnan(x) for x in E.stable_courant([other]))


def test_noise_excess_removes_the_hydrostatic_part():
    """A still tank's rms(rho/rho0 - 1) is its hydrostatic compression: excess 0."""
    scene = E.cell_scene("cfl", 0.1)
    from seawall.run.guards import hydrostatic_noise
    from seawall.scene import derived

    d = derived(scene)
    assert hydrostatic_noise(scene) == pytest.approx(scene.fluid.g * d["y_swl"] / d["c0"] ** 2)
    assert E.noise_excess(scene, hydrostatic_noise(scene)) == pytest.approx(0.0, abs=1e-15)
    assert E.noise_excess(scene, hydrostatic_noise(scene) + 0.01) == pytest.approx(0.01 / d["mach"])


def test_a_cell_reads_its_run(monkeypatch, tmp_path):
    """A stable cell takes the guard's summary and the thermo's atoms and kinetic energy; a
    stopped one the guard's cause and time (the runs replaced by their outcome)."""
    from seawall.studies.harness import Outcome

    def stable(scene, run_dir):
        run_dir.mkdir(parents=True)
        (run_dir / "log.lammps").write_text(
            "   Step Time Atoms KinEng\n 0 0 100 0\n 10 4 100 8\n 20 8 99 2\n"
            "Loop time of 1.0 on 1 procs for 20 steps with 99 atoms\n"
            "sph/guard: 3 checks every 10 steps up to t = 8, step 20: no problem found; "
            "max |v| = 12.5 at t = 6, rho in [950, 1100], rms(rho/rho0 - 1) peak 0.02 at t = 7\n")
        return Outcome("ok", 8.0, "", 3.0)

    monkeypatch.setattr(E, "run_case", stable)
    c = E.run_cell("cfl", 0.1, tmp_path)
    assert (c.status, c.time, c.max_speed, c.rho_min, c.rho_max) == ("stable", 8.0, 12.5, 950,
                                                                      1100)
    assert (c.atoms_kept, c.ke_end_over_max, c.noise_peak, c.wall_time) == (0.99, 0.25, 0.02, 3.0)
    assert c.noise_excess_mach == pytest.approx(E.noise_excess(E.cell_scene("cfl", 0.1), 0.02))
    monkeypatch.setattr(E, "run_case", lambda scene, run_dir: Outcome("speed", 0.6, "|v|", 1.0))
    c = E.run_cell("cfl", 0.5, tmp_path)
    assert (c.status, c.time, c.detail) == ("speed", 0.6, "|v|") and math.isnan(c.max_speed)
