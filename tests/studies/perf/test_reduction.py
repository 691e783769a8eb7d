"""The reduction throughput's readers: the faster dump reader against the one it replaced
(the stored baseline), the dump forms it reads, the lean copy."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.io.dump import LammpsDump
from seawall.io.results import read_results
from seawall.reduce.reduction import reduce_run
from seawall.studies import perf as P
from testkit.dumps import lattice, write_dump, write_run_dir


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
