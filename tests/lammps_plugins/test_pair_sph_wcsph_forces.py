"""pair sph/wcsph against stored reference values, in the spirit of LAMMPS' unittest/force-styles
YAML files: a small fixed configuration (pair_sph_wcsph_forces.json beside this file) and, per
case (the kernel/diffusion options the schemes use), the forces, drho, desph and the virial
stress on it, and the same from both of the style's loops:

* the blocked loop (no energy/virial tally: what a run's steps use), and
* the per-pair loop (taken when the step tallies a per-atom virial),

each against the reference to `epsilon`, and the two loops against each other to round-off.
Which loop ran is read back from the style (extract "sph/wcsph:blocked", a count).

Regenerate the reference (after a deliberate change of the physics; the values come from the
per-pair loop, which test_pair_sph_wcsph.py checks against stock sph/taitwater and an
independent numpy implementation):

    python tests/lammps_plugins/test_pair_sph_wcsph_forces.py --write
"""

from __future__ import annotations

import json
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
REFERENCE = HERE / "pair_sph_wcsph_forces.json"
sys.path.insert(0, str(HERE.parent))
from testkit.lammps import new_lammps  # noqa: E402

G = "gravity 0.0 -9.81 0.0"
# name: (dimension, newton, pair_style, pair_coeff lines[, mass of type 2 / mass of type 1])
CASES = {
    # pc-ddt's pair (the default scheme of the plugin pair)
    "lucy-fourtakas": (2, "on", f"sph/wcsph kernel lucy diffusion fourtakas delta 0.1 {G}",
                       ["* * 1000.0 20.0 0.02 0.104"]),
    "lucy-fourtakas-newton-off": (2, "off",
                                  f"sph/wcsph kernel lucy diffusion fourtakas delta 0.1 {G}",
                                  ["* * 1000.0 20.0 0.02 0.104"]),
    # type pairs that differ in alpha, ddt and mass (fluid and wall layers): the MIXED loop
    "lucy-fourtakas-mixed": (2, "on", f"sph/wcsph kernel lucy diffusion fourtakas delta 0.1 {G}",
                             ["1 1 1000.0 20.0 0.02 0.104", "1 2 1000.0 20.0 0.1 0.104 ddt no",
                              "2 2 1000.0 20.0 0.0 0.104 ddt no"], 1.3),
    # under pair hybrid as wave.in sets it: every type's rho0 and c0 from "* *", then the
    # type 2-2 pairs given to another style (this style's setflag keeps them): the MIXED loop
    "lucy-fourtakas-hybrid": (2, "on", f"hybrid sph/wcsph kernel lucy diffusion fourtakas delta 0.1 "
                              f"{G} zero 0.104",
                              ["* * sph/wcsph 1000.0 20.0 0.02 0.104",
                               "1 2 sph/wcsph 1000.0 20.0 0.0 0.104", "2 2 zero"], 1.3),
    # the paper's kernel
    "cubic-none": (2, "on", "sph/wcsph kernel cubic", ["* * 1000.0 20.0 0.1 0.104"]),
    # the paper scheme's pair: sph/wcsph kernel cubic under another name
    "taitwater-cubic": (2, "on", "sph/taitwater/cubic", ["* * 1000.0 20.0 0.1 0.104"]),
    "lucy-none": (2, "on", "sph/wcsph", ["* * 1000.0 20.0 0.1 0.104"]),
    "wendland-molteni": (2, "on", "sph/wcsph kernel wendland diffusion molteni delta 0.1",
                         ["* * 1000.0 20.0 0.05 0.104"]),
    "cubic-molteni-mixed": (2, "on", "sph/wcsph kernel cubic diffusion molteni delta 0.1",
                            ["1 1 1000.0 20.0 0.02 0.104", "1 2 1000.0 20.0 0.1 0.104 ddt no",
                             "2 2 1000.0 20.0 0.1 0.104"]),
    "wendland-fourtakas-3d": (3, "on", f"sph/wcsph kernel wendland diffusion fourtakas delta 0.1 {G}",
                              ["* * 1000.0 20.0 0.1 0.104"]),
    "lucy-molteni-3d": (3, "on", "sph/wcsph kernel lucy diffusion molteni delta 0.1",
                        ["* * 1000.0 20.0 0.1 0.104"]),
}
EPSILON = 5e-13    # relative to the largest magnitude of a quantity
ROUND_OFF = 5e-14  # blocked loop against per-pair loop, same measure


def configuration(dim: int, seed: int = 17) -> dict:
    """A periodic box of a perturbed lattice (dx 0.04, support 2.6 dx), random velocities and
    densities; type 2 on every fifth site (the mixed cases give it other coefficients)."""
    rng = np.random.default_rng(seed + dim)
    n, dx = (10, 0.04) if dim == 2 else (5, 0.04)
    axes = [(np.arange(n) + 0.5) * dx] * dim
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dim)
    x = grid + rng.uniform(-0.15, 0.15, grid.shape) * dx
    v = rng.normal(0.0, 0.3, grid.shape)
    rho = 1000.0 * (1.0 + rng.uniform(-0.02, 0.02, len(x)))
    types = np.where(np.arange(len(x)) % 5 == 0, 2, 1)
    return {"dim": dim, "L": n * dx, "mass": 1000.0 * dx**dim,
            "type": types.tolist(), "x": x.tolist(), "v": v.tolist(), "rho": rho.tolist()}


def evaluate(cfg: dict, newton: str, pair_style: str, coeffs: list[str], tmp: Path,
             mass2: float = 1.0) -> dict:
    """{"blocked": ..., "per-pair": ...}: f, drho, desph (by atom id) and the virial of the
    configuration from each loop, at step 1 of dt = 0 (fix sph copies v into vest at set-up,
    the step sends vest to the ghosts): the step itself (no pairwise virial asked for: the
    blocked loop), then a set-up with a per-atom virial (the per-pair loop). The blocked loop's
    stress: None with newton off (a global virial is pairwise there too)."""
    dim, L = cfg["dim"], cfg["L"]
    zhi = L if dim == 3 else 0.05
    zlo = 0.0 if dim == 3 else -0.05
    lmp = new_lammps()
    try:
        lmp.commands_string(f"""
            dimension {dim}
            units si
            newton {newton}
            atom_style sph
            atom_modify map array
            boundary p p p
            region box block 0 {L!r} 0 {L!r} {zlo} {zhi!r} units box
            create_box 2 box
            mass 1 {cfg['mass']!r}
            mass 2 {mass2 * cfg['mass']!r}
        """)
        for k, (t, xi, vi, ri) in enumerate(zip(cfg["type"], cfg["x"], cfg["v"], cfg["rho"])):
            z = xi[2] if dim == 3 else 0.0
            lmp.command(f"create_atoms {t} single {xi[0]!r} {xi[1]!r} {z!r} units box")
            vz = f" vz {vi[2]!r}" if dim == 3 else ""
            lmp.command(f"set atom {k + 1} vx {vi[0]!r} vy {vi[1]!r}{vz} sph/rho {ri!r}")
        lmp.command(f"pair_style {pair_style}")
        for c in coeffs:
            lmp.command(f"pair_coeff {c}")
        # with newton off a global virial is pairwise: asked for only with the per-atom one (a
        # dump on a step makes LAMMPS ask every compute for that step)
        vir = "compute vir all pressure NULL virial"
        lmp.commands_string(f"""
            neighbor 0.01 bin
            fix s all sph
            timestep 0.0
            {vir if newton == "on" else ""}
            thermo_style custom step
            run 0
        """)
        out, count = {}, [lmp.extract_pair("sph/wcsph:blocked")]
        for loop in ("blocked", "per-pair"):
            dump = tmp / f"{loop}.txt"
            if loop == "blocked":
                # the step's force call tallies no pairwise virial
                lmp.commands_string(f"""
                    compute sph all property/atom drho desph
                    dump d all custom 1 {dump} id fx fy fz c_sph[1] c_sph[2]
                    dump_modify d format float %.17g sort id
                    thermo_style custom step {"c_vir[*]" if newton == "on" else ""}
                    run 1 post no
                    undump d
                """)
            else:
                # the same state again with a per-atom virial asked for: set-up only
                lmp.commands_string(f"""
                    {vir if newton == "off" else ""}
                    compute sa all stress/atom NULL virial
                    dump d all custom 1 {dump} id fx fy fz c_sph[1] c_sph[2] c_sa[1]
                    dump_modify d format float %.17g sort id
                    thermo_style custom step c_vir[*]
                    run 0
                """)
            count.append(lmp.extract_pair("sph/wcsph:blocked"))
            stress = None
            if loop == "per-pair" or newton == "on":
                # pressure x volume: the pair's virial sum [energy]
                stress = np.array([lmp.extract_compute("vir", 0, 1)[k] for k in range(6)]) * \
                    float(lmp.get_thermo("vol"))
            a = _dump_frames(dump)[1]
            out[loop] = {"f": a[:, 1:1 + dim], "drho": a[:, 4], "desph": a[:, 5],
                         "stress": stress}
    finally:
        lmp.close()
    # run 1: its set-up and the step (a global virial by F.r: the blocked loop); run 0: the
    # per-pair loop. With newton off LAMMPS asks for thermo's pressure, a pairwise virial
    # there, on every step with a dump: the per-pair loop throughout
    if newton == "on":
        assert count[1] - count[0] == 2 and count[2] == count[1], \
            f"force calls in the blocked loop: {count} (wanted +2, then +0)"
    else:
        assert count[2] == count[0], f"force calls in the blocked loop: {count} (wanted none)"
        del out["blocked"]
    return out


def _dump_frames(path: Path) -> dict[int, np.ndarray]:
    lines = path.read_text().split("\n")
    frames, k = {}, 0
    while k < len(lines) and lines[k].startswith("ITEM: TIMESTEP"):
        step, n = int(lines[k + 1]), int(lines[k + 3])
        frames[step] = np.array([[float(w) for w in ln.split()] for ln in lines[k + 9:k + 9 + n]])
        k += 9 + n
    return frames


def relerr(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.fixture(scope="module")
def reference() -> dict:
    return json.loads(REFERENCE.read_text())


@pytest.fixture(scope="module")
def evaluated(reference, tmp_path_factory) -> dict:
    """Both loops' values of every case (one LAMMPS run per case)."""
    out = {}
    for name, (dim, newton, style, coeffs, *m2) in CASES.items():
        stored = reference["cases"][name]
        assert stored["pair_style"] == style and stored["pair_coeff"] == coeffs and \
            stored["newton"] == newton, f"{name}: the stored case is not this one (regenerate)"
        out[name] = evaluate(reference["config"][str(dim)], newton, style, coeffs,
                             tmp_path_factory.mktemp(name), *m2)
    return out


@pytest.mark.parametrize("loop", ["blocked", "per-pair"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_matches_the_stored_reference(reference, evaluated, name, loop):
    if loop not in evaluated[name]:
        pytest.skip("newton off: the step goes through the per-pair loop (see evaluate)")
    got, stored = evaluated[name][loop], reference["cases"][name]
    for key in ("f", "drho", "desph", "stress"):
        if got[key] is None:
            continue
        err = relerr(got[key], stored[key])
        assert err < reference["epsilon"], (name, loop, key, err)


@pytest.mark.parametrize("name", sorted(CASES))
def test_blocked_loop_equals_per_pair_loop_to_round_off(evaluated, name):
    if "blocked" not in evaluated[name]:
        pytest.skip("newton off: the step goes through the per-pair loop (see evaluate)")
    a, b = evaluated[name]["blocked"], evaluated[name]["per-pair"]
    for key in ("f", "drho", "desph", "stress"):
        if a[key] is None:
            continue
        assert relerr(a[key], b[key]) < ROUND_OFF, (name, key, relerr(a[key], b[key]))


def test_the_cases_differ_from_each_other(reference):
    # a reference that did not depend on kernel, diffusion or type mix would pass for the
    # wrong reason (newton off must give the same numbers as on, sph/taitwater/cubic those of
    # sph/wcsph kernel cubic: left out)
    cases = {k: v for k, v in reference["cases"].items()
             if "newton-off" not in k and k != "taitwater-cubic"}
    names = sorted(cases)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if cases[a]["dim"] == cases[b]["dim"]:
                assert relerr(cases[a]["drho"], cases[b]["drho"]) > 1e-3, (a, b)


def test_sph_taitwater_cubic_is_sph_wcsph_kernel_cubic(reference):
    a, b = reference["cases"]["taitwater-cubic"], reference["cases"]["cubic-none"]
    for key in ("f", "drho", "desph", "stress"):
        assert a[key] == b[key], key


def test_newton_off_gives_newton_on(reference):
    on, off = reference["cases"]["lucy-fourtakas"], reference["cases"]["lucy-fourtakas-newton-off"]
    for key in ("f", "drho", "desph"):
        assert relerr(off[key], on[key]) < 1e-13, key


def write_reference() -> None:
    configs = {str(d): configuration(d) for d in (2, 3)}
    cases = {}
    for name, (dim, newton, style, coeffs, *m2) in CASES.items():
        with tempfile.TemporaryDirectory() as tmp:
            got = evaluate(configs[str(dim)], newton, style, coeffs, Path(tmp), *m2)["per-pair"]
        cases[name] = {"dim": dim, "newton": newton, "pair_style": style, "pair_coeff": coeffs,
                       **{k: np.asarray(got[k]).tolist() for k in ("f", "drho", "desph", "stress")}}
    REFERENCE.write_text(json.dumps({
        "description": "pair sph/wcsph reference values (per-pair loop), "
                       "tests/lammps_plugins/test_pair_sph_wcsph_forces.py --write",
        "epsilon": EPSILON, "config": configs, "cases": cases}, indent=1) + "\n")
    print(f"wrote {REFERENCE}: {len(cases)} cases")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit(__doc__)
    write_reference()
