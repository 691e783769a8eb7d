"""seawall.foam.mesh: the block mesh of the flume on the bed."""

from __future__ import annotations

import re

import numpy as np
import pytest

from seawall.foam import mesh as fm
from seawall.scene import derived, geometry


def test_paper_mesh_has_grid_lines_on_still_water_and_crest_and_probe_sized_wall_cells(scene):
    s = scene("seawall_paper", **{"resolution.dx": 0.1})
    m = fm.plan_mesh(s)
    assert m.xs == (1.6, 21.6) and m.nx == (200,)
    assert m.levels == ("bed", "swl", "crest", "top")
    # at the wall: 3 m of water and 3 m of wall above it in 0.1 m cells = the probe spacing
    assert m.ny[:2] == (30, 30)
    assert m.grading[:2] == (1.0, 1.0)
    first = fm._first_cell(12.0 - 7.0, m.ny[2], m.grading[2])
    assert first <= 1.05 * 0.1 and fm._first_cell(5.0, m.ny[2] - 1, m.grading[2]) > 1.05 * 0.1
    assert m.n_cells == 200 * (60 + m.ny[2])


def test_dambreak_mesh_breaks_at_the_column_edge(scene):
    s = scene("dambreak_buchner", **{"resolution.dx": 0.02})
    m = fm.plan_mesh(s)
    assert m.xs == pytest.approx((0.02, 1.22, 3.24))
    assert m.nx == (60, 101)
    assert m.levels[-1] == "top"


def _vertices(text):
    block = text[text.index("vertices"):text.index("blocks")]
    return np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", block)])


def test_block_mesh_bottom_follows_the_bed_and_names_the_patches(scene):
    # the bed rises less, the lid comes down to 11.83 m: the paddle must stay below it
    s = scene("seawall_paper", **{"resolution.dx": 0.1, "geometry.x_toe": 5.0,
                                  "geometry.paddle_height": 11.0})
    m = fm.plan_mesh(s)
    assert m.xs == (1.6, 5.0, 21.6)
    text = fm.block_mesh_dict(s, m)
    v = _vertices(text)
    assert len(v) == 2 * len(m.xs) * len(m.levels)
    for x in m.xs:
        col = v[(v[:, 0] == x) & (v[:, 2] == 0)]
        assert col[:, 1].min() == pytest.approx(float(geometry.bed_height(s, x)))
        assert col[:, 1].max() == pytest.approx(derived(s)["y_top"])
    assert text.count("hex (") == (len(m.xs) - 1) * (len(m.levels) - 1)
    for patch, kind in (("paddle", "patch"), ("seawall", "wall"), ("bed", "wall"),
                        ("atmosphere", "patch"), ("frontAndBack", "empty")):
        assert re.search(rf"{patch}\s*{{\s*type {kind};", text)
