"""The plugin gives the same answer on 1 and 2 MPI ranks, with atoms crossing the rank cut."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from seawall.run.lammps import run_lammps
from testkit import INPUTS, ROOT

DEMO = ROOT / "inputs" / "plugin_demo.in"


def read_dump(path: Path) -> np.ndarray:
    """write_dump rows: id proc x y vx vy."""
    return np.loadtxt(path, skiprows=9, ndmin=2)


def run_pair(tmp_path: Path, script: Path, variables: dict, split_var: str | None = None):
    """Run `script` on 1 and 2 ranks; rows keyed by initial position (ids depend on the ranks)."""
    out = {}
    for np_ in (1, 2):
        cwd = tmp_path / f"np{np_}"
        extra = {split_var: int(np_ > 1)} if split_var else {}
        run_lammps(input=script, cwd=cwd, ranks=np_, variables={**variables, **extra}, timeout=300)
        start, end = read_dump(cwd / "start.dump"), read_dump(cwd / "end.dump")
        order = np.lexsort((start[:, 2], start[:, 3]))
        out[np_] = (start[order], end[order])
    return out


@pytest.mark.mpi
@pytest.mark.parametrize("newton", ["on", "off"])
def test_wall_only_same_positions_on_1_and_2_ranks(tmp_path, newton):
    # newton on: a pair with a ghost fluid atom is on one rank, its force reverse-communicated;
    # off: on both ranks, and only the fluid atom's owner acts on it
    runs = run_pair(tmp_path, INPUTS / "wall_mpi.in", {"newton": newton})
    (s1, e1), (s2, e2) = runs[1], runs[2]
    np.testing.assert_array_equal(s1[:, 2:], s2[:, 2:])
    fluid = s2[:, 3] > 0.01
    crossed = int(np.count_nonzero(s2[fluid, 1] != e2[fluid, 1]))
    assert crossed > 0, "no particle changed rank: the test would not exercise ghosts"
    assert np.all(e2[fluid, 5] > 0)  # all rebounded
    np.testing.assert_allclose(e2[:, 2:4], e1[:, 2:4], rtol=0, atol=1e-10)
    np.testing.assert_allclose(e2[:, 4:6], e1[:, 4:6], rtol=0, atol=1e-10)


@pytest.mark.mpi
def test_sph_demo_agrees_on_1_and_2_ranks_after_200_steps(tmp_path):
    runs = run_pair(tmp_path, INPUTS / "demo_split.in",
                    {"demo": DEMO, "steps": 0, "nsteps": 200, "balance": 0}, split_var="split")
    (s1, e1), (s2, e2) = runs[1], runs[2]
    np.testing.assert_array_equal(s1[:, 2:4], s2[:, 2:4])
    crossed = int(np.count_nonzero(s2[:, 1] != e2[:, 1]))
    assert crossed > 10, crossed
    assert len(np.unique(e2[:, 1])) == 2
    np.testing.assert_allclose(e2[:, 2:4], e1[:, 2:4], rtol=0, atol=1e-8)
    np.testing.assert_allclose(e2[:, 4:6], e1[:, 4:6], rtol=0, atol=1e-8)
