"""inputs/wave.in by hand (its own defaults) and via Python (every value from the scene) agree.

Both run the file as its users do, whatever seawall.run.pipeline does today: by hand from a
checkout (``lmp -in inputs/wave.in``, the parts found in inputs/wave/), and as the run
directory holds it (wave.in and wave/*.in copied there, ``-var wavedir wave``).
"""

from __future__ import annotations

import re

import shutil
from pathlib import Path

import numpy as np
import pytest

from seawall.run.lammps import run_lammps
from seawall.run.log import parse_thermo
from seawall.run.wave_vars import lammps_vars
from seawall.scene import derived, geometry, load_scene
from testkit import ROOT, SCENES

WAVE_IN = ROOT / "inputs" / "wave.in"
PARTS = ROOT / "inputs" / "wave"
HAND_DX = 0.1  # wave.in's default: the paper scene at a coarse dx
TEXT_VARS = ("pairsph", "walldump", "gauge_sel", "kernel", "diffusion", "integrator",
             "paddle_table")  # not numbers


def checkout_layout(dest: Path) -> Path:
    """dest/inputs/wave.in and dest/inputs/wave/*.in, as in a checkout; returns the wave.in."""
    shutil.copytree(PARTS, dest / "inputs" / "wave")
    return Path(shutil.copyfile(WAVE_IN, dest / "inputs" / "wave.in"))


def run_dir_layout(dest: Path) -> Path:
    """dest/wave.in and dest/wave/*.in, as a run directory holds them; returns the wave.in."""
    shutil.copytree(PARTS, dest / "wave")
    return Path(shutil.copyfile(WAVE_IN, dest / "wave.in"))


def by_hand(cwd: Path, variables: dict, **kw):
    """`lmp -in inputs/wave.in -var ...` from a checkout (cwd): wave.in's default wavedir."""
    return run_lammps(input=checkout_layout(cwd), cwd=cwd, ranks=1, variables=variables, **kw)


def as_run_dir(cwd: Path, variables: dict, **kw):
    """wave.in as the pipeline runs it: its copy in the run directory, -var wavedir wave."""
    return run_lammps(input=run_dir_layout(cwd), cwd=cwd, ranks=1,
                      variables={**variables, "wavedir": "wave"}, **kw)


def read_resolved(path: Path) -> dict[str, str]:
    pairs = (line.split(None, 1) for line in path.read_text().splitlines() if line.strip())
    return {k: v.strip() for k, v in pairs}


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """The first 50 steps by hand and via Python, serial."""
    scene = load_scene(SCENES / "seawall_paper.toml").replace({"resolution.dx": HAND_DX})
    hand = tmp_path_factory.mktemp("hand")
    piped = tmp_path_factory.mktemp("python")
    by_hand(hand, {"run_steps": 50}, timeout=300)
    as_run_dir(piped, {**lammps_vars(scene), "run_steps": 50}, timeout=300)
    return scene, hand, piped


def test_wave_in_defaults_are_the_paper_scene_at_coarse_dx(two_runs):
    scene, hand, _ = two_runs
    resolved = read_resolved(hand / "resolved.vars")
    expected = lammps_vars(scene)
    for name, value in expected.items():
        if name in TEXT_VARS:
            assert resolved[name] == value
            continue
        assert float(resolved[name]) == pytest.approx(float(value), rel=1e-12, abs=1e-15), name
    assert int(resolved["nsteps"]) == derived(scene)["n_steps"]


def test_python_vars_reach_lammps_unchanged(two_runs):
    scene, _, piped = two_runs
    resolved = read_resolved(piped / "resolved.vars")
    for name, value in lammps_vars(scene).items():
        if name in TEXT_VARS:
            assert resolved[name] == value
            continue
        assert float(resolved[name]) == pytest.approx(float(value), rel=1e-15, abs=0), name


def test_same_particles_and_same_first_50_steps(two_runs):
    _, hand, piped = two_runs
    (t_hand,) = parse_thermo((hand / "log.lammps").read_text())
    (t_piped,) = parse_thermo((piped / "log.lammps").read_text())
    assert t_hand["Step"][-1] == t_piped["Step"][-1] == 50
    assert t_hand["Atoms"] == t_piped["Atoms"]
    assert t_hand["Atoms"][0] > 7000
    for column in ("KinEng", "v_vmax_now", "c_rhomin", "c_rhomax", "v_xpad", "f_wall[1]", "f_wall[2]"):
        assert t_hand[column] == t_piped[column], column
    assert (hand / "dump.wall.lammpstrj").read_bytes() == (piped / "dump.wall.lammpstrj").read_bytes()


def read_snapshot_step0(path: Path):
    lines = path.read_text().splitlines()
    n = int(lines[3])
    cols = lines[8].split()[2:]
    data = [line.split() for line in lines[9:9 + n]]
    a = np.array(data, dtype=float)
    return {c: a[:, i] for i, c in enumerate(cols)}


def test_lammps_particles_are_exactly_the_python_geometry(two_runs):
    scene, _, piped = two_runs
    snap = read_snapshot_step0(piped / "dump.snap.lammpstrj")
    expected = {1: geometry.fluid_particles(scene), 2: geometry.boundary_particles(scene)["walls"],
                3: geometry.boundary_particles(scene)["paddle"]}
    for atom_type, xy in expected.items():
        mine = snap["type"] == atom_type
        got = np.column_stack([snap["x"][mine], snap["y"][mine]])
        assert len(got) == len(xy), atom_type
        order = lambda p: p[np.lexsort((p[:, 1], p[:, 0]))]  # noqa: E731
        np.testing.assert_allclose(order(got), order(xy), rtol=0, atol=1e-7)  # dump has 9 digits
    counts = geometry.particle_counts(scene)
    assert counts["total"] == len(snap["id"])


def particles_only(dest: Path) -> Path:
    """wave.in up to its particles (the -var list, checks.in, derived.in, geometry.in; what a
    fresh run has before its interactions), then every atom at full precision into
    particles.dump (run 0 for the density compute), in a run-directory layout."""
    head = WAVE_IN.read_text().split("label resume", 1)[0]
    run_dir_layout(dest)
    script = dest / "particles_only.in"
    script.write_text(head + "compute rho all sph/rho/atom\nthermo_style custom step atoms\nrun 0\n"
                      "write_dump all custom particles.dump id type x y z c_rho "
                      "modify format float %.17g\n")
    return script


def particles_of(scene, cwd: Path, ranks: int = 1) -> dict[str, np.ndarray]:
    """The atoms geometry.in makes for `scene`, by id: id, type, x, y, rho."""
    run_lammps(input=particles_only(cwd), cwd=cwd, ranks=ranks, timeout=300,
               variables={**lammps_vars(scene), "wavedir": "wave"})
    lines = (cwd / "particles.dump").read_text().splitlines()
    n = int(lines[3])
    cols = lines[8].split()[2:]
    rows = [line.split() for line in lines[9:9 + n]]
    data = {c: np.array([r[i] for r in rows], dtype=float) for i, c in enumerate(cols)}
    by_id = np.argsort(data["id"])
    return {c: v[by_id] for c, v in data.items()}


EXACT_SCENES = {  # every branch of geometry.in: slope from the paddle, flat then slope, no
    # paddle, a shorter fill (a water column), the Adami layers, 1/30 m (not a short decimal)
    "paper": ("seawall_paper.toml", {"resolution.dx": HAND_DX}),
    "small_toe_adami": ("seawall_small.toml", {"resolution.dx": 0.03, "geometry.x_toe": 1.0,
                                               "walls.treatment": "lj+adami"}),
    "tank_adami": ("tank_hydrostatic.toml", {"resolution.dx": 0.05, "walls.treatment": "lj+adami"}),
    "dambreak": ("dambreak_martin_moyce.toml", {"resolution.dx": 0.01}),
    "flume_1_30": ("flume_biesel.toml", {"resolution.dx": 1.0 / 30.0}),
}


@pytest.mark.parametrize("case", sorted(EXACT_SCENES))
def test_lammps_particles_are_bit_equal_to_the_python_geometry(tmp_path, case):
    """geometry.in puts every particle where seawall.scene.geometry does, to the last bit, with
    the hydrostatic density of its height; ids follow the creation order: the fluid column by
    column from the paddle, each column from the bed up."""
    name, replace = EXACT_SCENES[case]
    scene = load_scene(SCENES / name).replace(replace)
    atoms = particles_of(scene, tmp_path)
    assert np.array_equal(atoms["id"], np.arange(1, len(atoms["id"]) + 1))
    bound = geometry.boundary_particles(scene)
    expected = {geometry.FLUID: geometry.fluid_particles(scene), geometry.BOUNDARY: bound["walls"],
                geometry.PADDLE: bound["paddle"],
                geometry.WALL_LAYER: bound.get("wall_layers", np.empty((0, 2))),
                geometry.PADDLE_LAYER: bound.get("paddle_layers", np.empty((0, 2)))}
    assert len(atoms["id"]) == sum(len(xy) for xy in expected.values())
    by_position = lambda p: p[np.lexsort((p[:, 1], p[:, 0]))]  # noqa: E731
    for atom_type, xy in expected.items():
        mine = atoms["type"] == atom_type
        got = np.column_stack([atoms["x"][mine], atoms["y"][mine]])
        assert got.shape == xy.shape, atom_type
        assert np.array_equal(by_position(got), by_position(xy)), atom_type
    fluid = atoms["type"] == geometry.FLUID
    x, y = atoms["x"][fluid], atoms["y"][fluid]
    assert np.all(np.diff(x) >= 0) and np.all((np.diff(x) > 0) | (np.diff(y) > 0))
    # the hydrostatic start: the Tait EOS inverted for rho0 g (still-water level - y)
    d = derived(scene)
    B = d["c0"] ** 2 * scene.fluid.rho0 / 7.0
    rho = scene.fluid.rho0 * (1.0 + scene.fluid.rho0 * scene.fluid.g
                              * (geometry.y_swl(scene) - y) / B) ** (1.0 / 7.0)
    np.testing.assert_allclose(atoms["c_rho"][fluid], rho, rtol=1e-13, atol=0)
    assert np.all(atoms["c_rho"][~fluid] == scene.fluid.rho0)


@pytest.mark.mpi
def test_two_ranks_make_the_same_atoms_with_the_same_ids(tmp_path):
    name, replace = EXACT_SCENES["small_toe_adami"]
    scene = load_scene(SCENES / name).replace(replace)
    one = particles_of(scene, tmp_path / "np1")
    two = particles_of(scene, tmp_path / "np2", ranks=2)
    for column in ("id", "type", "x", "y", "c_rho"):
        assert np.array_equal(one[column], two[column]), column


def test_the_set_up_runs_the_same_commands_at_any_resolution(tmp_path):
    """No loop over columns or particles: the particles are a fixed number of create_atoms
    calls, so the set-up's command count (LAMMPS echoes each one in log.lammps) does not grow
    with the particle count (per-particle create_atoms took minutes on 2 ranks of a busy
    machine at paper resolution; results/setup.md)."""
    scene = load_scene(SCENES / "seawall_paper.toml")
    executed = {}
    for dx in (0.1, 0.05):
        cwd = tmp_path / f"dx{dx}"
        atoms = particles_of(scene.replace({"resolution.dx": dx}), cwd)
        log = (cwd / "log.lammps").read_text().splitlines()
        executed[dx] = ([line for line in log if line.startswith("create_atoms")],
                        len(log), len(atoms["id"]))
    (calls_coarse, lines_coarse, n_coarse), (calls_fine, lines_fine, n_fine) = executed.values()
    assert n_fine > 3.5 * n_coarse
    assert len(calls_coarse) == len(calls_fine) <= 12
    assert abs(lines_fine - lines_coarse) <= 5  # the same commands, a few lines of messages


def test_scene_without_paddle_or_snapshots_emits_no_such_commands(tmp_path):
    """Model only what the scene requires: the tank has no paddle and asks for no snapshots."""
    scene = load_scene(SCENES / "tank_hydrostatic.toml")
    assert lammps_vars(scene)["paddle"] == "0" and lammps_vars(scene)["snap_every"] == "0"
    as_run_dir(tmp_path, {**lammps_vars(scene), "run_steps": 5}, timeout=120)
    executed = (tmp_path / "log.lammps").read_text().splitlines()
    assert not [line for line in executed if line.startswith(("fix pad ", "fix padout "))]
    assert not [line for line in executed if line.startswith("dump snap ")]
    assert any(line.startswith("dump    wall ") or line.startswith("dump wall ") for line in executed)
    assert not (tmp_path / "paddle.dat").exists() and not (tmp_path / "dump.snap.lammpstrj").exists()
    # the paddle column is a fixed wall (type 2), and type 3 is empty
    counts = geometry.particle_counts(scene)
    assert counts["paddle"] == 0
    log = "\n".join(executed)
    assert f"{counts['walls']} atoms in group walls" in log and "0 atoms in group paddle" in log


@pytest.mark.parametrize("treatment", ["lj", "lj+adami"])
def test_cubic_kernel_scene_runs_the_cubic_pair_style(tmp_path, treatment):
    """resolution.kernel = "cubic" puts pair sph/taitwater/cubic on every SPH type pair (also
    the Adami wall layers); the tank at rest stays at rest for 300 steps."""
    scene = load_scene(SCENES / "tank_hydrostatic.toml").replace(
        {"resolution.kernel": "cubic", "walls.treatment": treatment})
    assert lammps_vars(scene)["pairsph"] == "sph/taitwater/cubic"
    as_run_dir(tmp_path, {**lammps_vars(scene), "run_steps": 300}, timeout=300)
    executed = (tmp_path / "log.lammps").read_text().splitlines()
    assert "pair_style   hybrid sph/taitwater/cubic zero" in "\n".join(executed)
    coeffs = [line for line in executed if line.startswith("pair_coeff") and "sph/" in line]
    assert coeffs and all("sph/taitwater/cubic" in line for line in coeffs)
    thermo = parse_thermo("\n".join(executed))[-1]
    assert thermo["Atoms"][-1] == thermo["Atoms"][0]
    # at rest: the peak speed stays a small fraction of sqrt(g H) (settling of the lattice)
    H = scene.geometry.ds
    assert float(np.max(thermo["v_vmax_now"])) < 0.1 * np.sqrt(scene.fluid.g * H)


@pytest.mark.parametrize("treatment", ["lj", "lj+adami"])
def test_a_pc_ddt_scene_runs_pair_sph_wcsph_and_fix_sph_integrate(tmp_path, treatment):
    """scheme pc-ddt: pair sph/wcsph with the Fourtakas diffusion (gravity from the scene) on
    every SPH type pair, fix sph/integrate pc defined before fix sph/wall/pressure; with the
    scheme's own walls (lj+adami) the tank at rest stays at rest for 300 steps at its larger
    CFL number. (With LJ walls only, its low viscosity lets the start lattice's settling
    against the walls reach 0.55 m/s at 0.2 s before it decays: not this scheme's walls.)"""
    scene = load_scene(SCENES / "tank_hydrostatic.toml").replace(
        {"scheme.name": "pc-ddt", "walls.treatment": treatment})
    v = lammps_vars(scene)
    assert (v["pairsph"], v["integrator"], v["diffusion"]) == ("sph/wcsph", "pc", "fourtakas")
    as_run_dir(tmp_path, {**v, "run_steps": 300}, timeout=300)
    executed = (tmp_path / "log.lammps").read_text().splitlines()
    text = "\n".join(executed)
    assert re.search(r"^pair_style   hybrid sph/wcsph kernel lucy diffusion fourtakas delta 0\.1 "
                     r"gravity 0\.0 -9\.81(00+\d*)? 0\.0 zero \S+$", text, re.M), text
    coeffs = [line for line in executed if line.startswith("pair_coeff") and "sph/" in line]
    assert coeffs and all("sph/wcsph" in line for line in coeffs)
    fixes = [line.split()[1] for line in executed if line.startswith("fix ")]
    assert "fix integrate fluid sph/integrate scheme pc" in text
    if treatment == "lj+adami":
        assert fixes.index("integrate") < fixes.index("adami")
    thermo = parse_thermo(text)[-1]
    assert thermo["Atoms"][-1] == thermo["Atoms"][0]
    if treatment == "lj+adami":
        assert float(np.max(thermo["v_vmax_now"])) < 0.1 * np.sqrt(scene.fluid.g
                                                                  * scene.geometry.ds)


def test_gauges_dump_only_the_bands_around_each_gauge(tmp_path):
    """output.gauges: wave.in dumps the fluid within 2h + dx of each gauge x, every
    gauge_every steps (dump.gauge.lammpstrj), and nothing else."""
    from seawall.io.dump import LammpsDump

    scene = load_scene(SCENES / "tank_hydrostatic.toml").replace(
        {"output.gauges": [0.6, 1.4], "output.gauge_rate": 100.0})
    d = derived(scene)
    as_run_dir(tmp_path, {**lammps_vars(scene), "run_steps": 3 * d["gauge_every"]}, timeout=120)
    dump = LammpsDump(tmp_path / "dump.gauge.lammpstrj", dt=d["dt"], columns=("type", "x"))
    assert dump.n_frames == 4  # steps 0, 1, 2, 3 x gauge_every
    for fr in dump:
        x = fr["x"]
        near = np.minimum(np.abs(x - 0.6), np.abs(x - 1.4))
        assert np.all(near < d["gauge_halfwidth"]) and np.all(fr["type"] == 1)
        # every fluid column within the band: (2 x 2 halfwidth / dx) columns x 25 rows
        assert len(x) >= 0.9 * 2 * (2 * d["gauge_halfwidth"] / scene.resolution.dx) * 25
    dump.close()


# ---------------------------------------------------------------------------------------------
# wave/checks.in: a -var that makes no physical sense stops the run with one line naming it
# ---------------------------------------------------------------------------------------------

# (name, a bad value, words of its rule) for every check; against wave.in's own defaults (the
# paper scene at dx 0.1 m: x0 1.6, A 0.5, L 20, ds 3, still water at 4 m, h 0.13 m, tend 40)
BAD_VARS = [
    ("dx", "0", "must be >= 1e-06 m"), ("dx", "-0.1", "must be >= 1e-06 m"),
    ("dx", "1e-7", "must be >= 1e-06 m"),
    ("hfac", "0.5", "must be in [1, 3]"),
    ("L", "0", "must be > 0 m"), ("L", "0.4", "must be > A = 0.5 m"),
    ("slope", "-0.05", "must be in [0, 1]"),
    ("ds", "0", "must be > 0 m"),
    ("wall_h", "2.0", "must be > ds = 3.0 m"),
    ("paddle_h", "0", "must be > 0 m"),
    ("headroom", "-1", "must be > 0 m"),
    ("xtoe", "30", "must be in [xleft, x0 + L] = [0.0, 21.6] m"),
    ("fill", "25", "must be in (0, L = 20.0] m"), ("fill", "0", "must be in (0, L"),
    ("ytop", "3.0", "must be > the still-water level 4 m"),
    ("rho0", "1", "must be in [100, 20000] kg/m^3"),
    ("vmax", "0", "must be > 0 m/s"),
    ("c0", "-150", "must be >= vmax / 0.3 = 50 m/s"), ("c0", "40", "Mach vmax / c0 <= 0.3"),
    ("visc", "-0.1", "must be in [0, 1]"),
    ("g", "0", "must be in (0, 100] m/s^2"),
    ("paddle", "2", "must be 0 (a fixed wall at x0) or 1"),
    ("A", "0", "must be > 0 m"), ("A", "-0.5", "must be > 0 m"),
    ("lambda", "0", "must be < 0 1/s"), ("lambda", "0.1", "must be < 0 1/s"),
    ("omega", "-10", "must be > 0 rad/s"),
    ("tstart", "-1", "must be in [0, tend = 40.0) s"), ("tstart", "50", "[0, tend = 40.0) s"),
    ("xleft", "1.2", "must be < x0 - A = 1.1 m"),
    ("D", "-5", "must be > 0 m^2/s^2, or -1"), ("D", "0", "must be > 0 m^2/s^2"),
    ("p2", "0", "must be > 0"),
    ("p1", "3", "must be > p2 = 4.0"),
    ("r0", "0.01", "must be in [dx/2, 2h] = [0.05, 0.26] m"), ("r0", "0.5", "[dx/2, 2h]"),
    ("bspace", "0.2", "must be in (0, dx = 0.1] m"), ("bspace", "0", "(0, dx = 0.1] m"),
    ("integrator", "euler", "must be sph, pc, symplectic or verlet"),
    ("kernel", "gauss", "must be lucy, cubic or wendland"),
    ("diffusion", "strong", "must be none, molteni or fourtakas"),
    ("diffusion", "fourtakas", "must be none with pairsph = sph/taitwater"),
    ("kernel", "wendland", "must be lucy or cubic with pairsph = sph/taitwater"),
    ("delta", "0", "must be in (0, 1]"),
    ("adami", "2", "must be 0 (LJ walls only) or 1"),
    ("tend", "0", "must be > 0 s"), ("tend", "-40", "must be > 0 s"),
    ("cfl", "-0.1", "must be in (0, 1]"), ("cfl", "2", "must be in (0, 1]"),
    ("dt", "-0.001", "must be > 0 s, or -1"), ("dt", "0", "must be > 0 s"),
    ("probe_rate", "0", "must be > 0 Hz"),
    ("snap_dt", "-1", "must be >= 0 s"),
    ("restart_dt", "-5", "must be >= 0 s"),
    ("thermo_dt", "0", "must be > 0 s"),
    ("probe_every", "0", "must be >= 1 steps"),
    ("probe_band", "0.1", "must be >= the kernel support 2h = 0.26 m"),
    ("snap_every", "-2", "must be >= 0 steps"),
    ("restart_every", "-2", "must be >= 0 steps"),
    ("thermo_every", "-2", "must be >= 0 steps"),
    ("gauge_every", "-1", "must be >= 0 steps"),
    ("overtop", "2", "must be 0 (off) or 1"),
    ("overtop_deleted", "-1", "must be a whole number >= 0"),
    ("paddle_absorb", "-1", "must be >= 0 m"), ("paddle_absorb", "0.5", "must be 0 unless"),
    ("paddle_drift", "-1", "must be >= 0 s"), ("paddle_drift", "5", "must be 0 without absorption"),
    ("damp_len", "-1", "must be in [0, L = 20.0) m"), ("damp_len", "20", "[0, L = 20.0) m"),
    ("damp_rate", "0", "must be in (0, 100] 1/s"),
    ("paddle_pmin", "10", "must be in (-B, 0] Pa"), ("paddle_pmin", "-1e9", "must be in (-B, 0] Pa"),
    ("overtop_deleted", "2.5", "must be a whole number >= 0"),
    ("balance", "2", "must be 0 (brick) or 1"),
    ("run_steps", "-2", "must be >= 0 steps, or -1"),
    ("guard", "-1", "must be 0 (off) or 1 (on)"),
    ("guard_every", "0", "must be >= 1 steps"),
    ("guard_k", "0", "must be > 0"),
    ("guard_mach", "1.5", "must be in (0, 1]"), ("guard_mach", "0", "must be in (0, 1]"),
    ("guard_tol", "-0.5", "must be > 0 m, or -1"),
    ("guard_noise", "0", "must be > 0"),
    ("guard_energy", "0", "must be in (0, 1]"), ("guard_energy", "2", "must be in (0, 1]"),
]
# index variables of wave.in without a range check, and why
UNCHECKED = {
    "x0": "any position: the tank's parts are placed relative to it",
    "pairsph": "a pair style name: LAMMPS names an unknown one",
    "walldump": "a file name", "gauge_sel": "an atom-style condition: LAMMPS parses it",
    "restart": "a file name: wave.in stops on one that does not exist",
    "paddle_table": "none or a file name: wave.in stops on one that does not exist",
    "wavedir": "a folder: LAMMPS names a part it cannot open",
}


def index_variables(text: str) -> list[str]:
    return [line.split()[1] for line in text.splitlines()
            if line.startswith("variable ") and line.split()[2] == "index"]


def test_every_var_of_wave_in_is_checked_or_says_why_not():
    checks = (PARTS / "checks.in").read_text()
    checked = {line.split("ERROR: wave.in: ", 1)[1].split()[0]
               for line in checks.splitlines() if line.startswith("if ") and "ERROR: wave.in: " in line}
    assert checked == {name for name, _, _ in BAD_VARS}  # each check is tried below
    assert checked | set(UNCHECKED) == set(index_variables(WAVE_IN.read_text()))


def test_every_var_is_listed_at_the_top_of_wave_in_with_its_meaning():
    """wave.in's list is complete: every -var of the pipeline and of a run by hand is declared
    there with a comment; the parts declare none of their own."""
    from seawall.run.wave_vars import LAMMPS_VAR_NAMES

    listed = {line.split()[1]: line.partition("#")[2].strip()
              for line in WAVE_IN.read_text().splitlines()
              if line.startswith("variable ") and line.split()[2] == "index"}
    assert set(LAMMPS_VAR_NAMES) <= set(listed)
    assert [name for name, meaning in listed.items() if not meaning] == []
    for part in PARTS.glob("*.in"):
        assert index_variables(part.read_text()) == [], part.name


@pytest.mark.parametrize("name,value,rule", BAD_VARS, ids=[f"{n}={v}" for n, v, _ in BAD_VARS])
def test_a_bad_var_stops_wave_in_with_one_line_naming_it(tmp_path, name, value, rule):
    from seawall.run.guards import first_error_line
    from seawall.run.lammps import LammpsError

    with pytest.raises(LammpsError) as info:
        by_hand(tmp_path, {"run_steps": 0, name: value}, timeout=60)
    assert info.value.returncode == 1
    log = (tmp_path / "log.lammps").read_text()
    line = first_error_line(log)
    assert line is not None and line.startswith(f"ERROR: wave.in: {name} = {value} must be "), line
    assert rule in line, line
    assert [x for x in log.splitlines() if x.startswith("ERROR")] == [line]  # one line
    assert "Created" not in log  # stopped before the box and the atoms


def checks_only(dest: Path) -> Path:
    """wave.in up to its checks (its own -var list, then wave/checks.in), in a run-directory
    layout: what a scene's values meet before anything else runs."""
    head = WAVE_IN.read_text().split("include ${wavedir}/checks.in", 1)[0]
    run_dir_layout(dest)
    script = dest / "checks_only.in"
    script.write_text(head + "include ${wavedir}/checks.in\nprint 'wave.in: all checks passed'\n")
    return script


@pytest.mark.parametrize("scene_file", sorted(p.name for p in SCENES.glob("*.toml")))
def test_no_check_fires_on_a_shipped_scene(tmp_path, scene_file):
    from seawall.run.pipeline import write_paddle_table
    from seawall.run.rundir import RunDir

    scene = load_scene(SCENES / scene_file)
    write_paddle_table(scene, RunDir(tmp_path))  # a jonswap or series scene's table
    run_lammps(input=checks_only(tmp_path), cwd=tmp_path, ranks=1, timeout=60,
               variables={**lammps_vars(scene), "wavedir": "wave"})
    log = (tmp_path / "log.lammps").read_text()
    assert "\nwave.in: all checks passed" in log
    assert not [x for x in log.splitlines() if x.startswith("ERROR")]


def test_no_check_fires_on_wave_in_s_own_defaults(tmp_path):
    run_lammps(input=checks_only(tmp_path), cwd=tmp_path, ranks=1, timeout=60,
               variables={"wavedir": "wave"})
    assert "\nwave.in: all checks passed" in (tmp_path / "log.lammps").read_text()
