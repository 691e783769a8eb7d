"""fix sph/integrate with pair sph/wcsph in the flume (paddle, LJ + Adami walls, guard, rcb
balance): a run continued from a restart file takes the same steps as one that never stopped,
and 1 rank = 2 ranks to round-off."""

from __future__ import annotations

import numpy as np
import pytest
from testkit.scheme import FLUME, mpirun, read_dump, run_file


# Two set-ups: the moving paddle with LJ walls, and Adami wall layers (diffusion on fluid-wall
# pairs too) with the paddle at rest. Not both at once: fix sph/wall/pressure starts the
# paddle's acceleration from 0 after read_restart (its backward difference is not in the
# restart file), which changes the paddle layers' density in the first force by ~0.4 kg/m^3.
SETUPS = {"paddle+lj": {"adami": 0}, "adami": {"adami": 1, "A": 0.0}}


def restart_pair(tmp_path, scheme: str, n: int, setup: dict) -> tuple[np.ndarray, np.ndarray]:
    """(uninterrupted 2n steps, n steps + write_restart + read_restart + n steps) dumps."""
    whole, first, second = tmp_path / "whole.dump", tmp_path / "first.dump", tmp_path / "second.dump"
    rfile = tmp_path / "flume.restart"
    v = {"scheme": scheme, **setup}
    run_file(FLUME, {**v, "nsteps": 2 * n, "out": whole}).close()
    run_file(FLUME, {**v, "nsteps": n, "out": first, "save": 1, "restart_out": rfile}).close()
    run_file(FLUME, {**v, "nsteps": n, "out": second, "restart": rfile}).close()
    return read_dump(whole), read_dump(second)


def worst(a: np.ndarray, b: np.ndarray) -> dict:
    """Largest differences of x, v (relative to the largest speed) and rho (relative)."""
    vmax = np.max(np.abs(a[:, 4:6]))
    return {"x": float(np.max(np.abs(a[:, 2:4] - b[:, 2:4]))),
            "v": float(np.max(np.abs(a[:, 4:6] - b[:, 4:6])) / vmax),
            "rho": float(np.max(np.abs(a[:, 6] / b[:, 6] - 1.0)))}


# n odd for symplectic (the restart falls inside a two-step cycle), not a multiple of the
# Euler interval (40) for verlet
@pytest.mark.parametrize("setup", sorted(SETUPS))
@pytest.mark.parametrize("scheme, n", [("pc", 60), ("symplectic", 61), ("verlet", 57)])
def test_restart_continues_the_run_to_round_off(tmp_path, scheme, n, setup):
    whole, resumed = restart_pair(tmp_path, scheme, n, SETUPS[setup])
    np.testing.assert_array_equal(whole[:, 0], resumed[:, 0])
    d = worst(whole, resumed)
    assert d["x"] < 1e-12 and d["v"] < 1e-10 and d["rho"] < 1e-13, (scheme, d)
    assert np.max(np.abs(whole[:, 4:6])) > 0.05  # the water moves (paddle, settling)
    assert not np.array_equal(whole[:, 2:4], read_dump(tmp_path / "first.dump")[:, 2:4])


def test_fix_sph_does_not_continue_its_run_the_same_way(tmp_path):
    # LAMMPS' fix sph keeps no state: after read_restart its first force sees vest = v, not
    # the extrapolated velocity the uninterrupted run had, so the test above has teeth
    whole, resumed = restart_pair(tmp_path, "sph", 60, SETUPS["paddle+lj"])
    d = worst(whole, resumed)
    assert d["v"] > 1e-7, d


def by_initial_position(start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Rows of `end` ordered by the initial position of their atom (create_atoms numbers atoms
    differently on 1 and 2 ranks)."""
    pos = {int(r[0]): (round(r[2], 9), round(r[3], 9)) for r in start}
    keys = np.array([pos[int(i)] for i in end[:, 0]])
    return end[np.lexsort((keys[:, 0], keys[:, 1]))]


@pytest.mark.mpi
def test_one_rank_equals_two_ranks_with_rcb_balance(tmp_path):
    # pc + Fourtakas diffusion, paddle, LJ + Adami walls, guard; comm_style tiled with fix
    # balance rcb every 50 steps: atoms move between ranks with their fix state
    out = {}
    for nr in (1, 2):
        cwd = tmp_path / f"np{nr}"
        mpirun(nr, FLUME, {"scheme": "pc", "nsteps": 400, "out": "end.dump", "dump0": 1}, cwd)
        start, end = read_dump(cwd / "start.dump"), read_dump(cwd / "end.dump")
        out[nr] = (start, by_initial_position(start, end))
    (s1, one), (s2, two) = out[1], out[2]
    assert len(one) == len(two) and len(np.unique(two[:, 1])) == 2
    ranks_then = dict(zip(s2[:, 0].astype(int), s2[:, 1]))
    moved = sum(ranks_then[int(r[0])] != r[1] for r in two)
    assert moved >= 5, moved  # atoms changed rank (balance, flow) and took their state along
    d = worst(one, two)
    assert d["x"] < 1e-10 and d["v"] < 1e-8 and d["rho"] < 1e-11, d
