"""seawall.foam.case: the case files interFoam reads, built from a scene."""

from __future__ import annotations

import re

import numpy as np
import pytest

from seawall.foam import case as fc
from seawall.foam import mesh as fm
from seawall.model.paddle import paddle_position, paddle_velocity
from seawall.scene import geometry


def test_paddle_table_is_the_derivative_of_eq6(scene):
    s = scene("seawall_paper")
    tab = fc.paddle_table(s, t_end=10.0)
    p = s.paddle
    assert tab[-1, 0] >= 10.0
    np.testing.assert_array_equal(tab[:, 1], paddle_velocity(tab[:, 0], p.amplitude, p.lam,
                                                              p.omega, p.t_start))
    # integrating the table (what the inflow displaces) gives the eq. (6) stroke
    x = s.geometry.x0 + np.concatenate([[0], np.cumsum(np.diff(tab[:, 0])
                                                        * 0.5 * (tab[1:, 1] + tab[:-1, 1]))])
    ref = paddle_position(tab[:, 0], s.geometry.x0, p.amplitude, p.lam, p.omega, p.t_start)
    assert np.max(np.abs(x - ref)) < 1e-3 * p.amplitude


def test_case_files(tmp_path, scene):
    s = scene("seawall_regular")
    m = fc.build_case(s, tmp_path)
    assert fc.max_time_step(s) == pytest.approx(3.4 / 100, rel=1e-6)  # T / 100 > 1 / probe_rate
    assert fc.max_time_step(scene("dambreak_buchner")) == pytest.approx(1 / 500)
    ctrl = (tmp_path / "system/controlDict").read_text()
    assert float(re.search(r"maxDeltaT\s+([0-9.e-]+);", ctrl).group(1)) == pytest.approx(0.034)
    assert "endTime         40;" in ctrl
    probes = re.search(r"wallProbes.*?probeLocations\s*\((.*?)\n\s*\);", ctrl, re.S).group(1)
    pts = np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", probes)])
    # the wall faces (0.1 m cells = the probe spacing: the faces are the SPH probes)
    np.testing.assert_allclose(pts[:, 1], geometry.probe_heights(s), atol=1e-9)
    assert np.all(pts[:, 0] == geometry.x_wall(s))
    edges = fm.layer_edges(s, m, geometry.x_wall(s))
    assert edges[0] == pytest.approx(1.0) and edges[-1] == pytest.approx(12.0)
    assert np.all(np.diff(edges) > 0) and np.diff(edges).max() < 4.5 * 0.1
    box = re.search(r"box \(([^)]*)\) \(([^)]*)\)", (tmp_path / "system/setFieldsDict")
                    .read_text()).group(2).split()
    assert float(box[1]) == pytest.approx(geometry.y_swl(s))
    u = (tmp_path / "0/U").read_text()
    assert "variableHeightFlowRateInletVelocity" in u
    rows = re.search(r"flowRate\s+table\s*\((.*?)\n\s*\);", u, re.S).group(1)
    q = np.array([[float(v) for v in t.split()] for t in re.findall(r"\(([^()]+)\)", rows)])
    tab = fc.paddle_table(s)
    np.testing.assert_allclose(q, np.column_stack([tab[:, 0], tab[:, 1] * 4.0]), atol=1e-8)
    assert "value 4" in (tmp_path / "constant/hRef").read_text()
    assert "rho             1000;" in (tmp_path / "constant/transportProperties").read_text()
    assert m.n_cells > 0
