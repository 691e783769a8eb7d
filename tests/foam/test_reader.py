"""seawall.foam.reader: OpenFOAM output read back (synthetic files)."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.foam import reader as fr


def test_read_probes_drops_repeated_times(tmp_path):
    f = tmp_path / "p"
    f.write_text("# Probe 0 (1 2 0.5)\n# Probe 1 (1 3 0.5)\n#       Probe     0     1\n"
                 "#        Time\n0.1  10  20\n0.2  11  21\n0.2  12  22\n0.3  13  23\n")
    t, v = fr.read_probes(f)
    np.testing.assert_allclose(fr.probe_locations(f), [[1, 2, 0.5], [1, 3, 0.5]])
    np.testing.assert_allclose(t, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(v, [[10, 20], [12, 22], [13, 23]])


def test_read_internal_field_scalar_and_vector(tmp_path):
    (tmp_path / "a").write_text("FoamFile{}\ndimensions [0 0 0 0 0 0 0];\n\ninternalField   "
                                "nonuniform List<scalar> \n3\n(\n0.5\n1\n2e-3\n)\n;\n\n"
                                "boundaryField\n{\n    left { type zeroGradient; }\n}\n")
    np.testing.assert_allclose(fr.read_internal_field(tmp_path / "a"), [0.5, 1, 2e-3])
    (tmp_path / "C").write_text("internalField   nonuniform List<vector> \n2\n(\n(1 2 0.5)\n"
                                "(3 4 0.5)\n)\n;\nboundaryField\n{\n    x { value nonuniform "
                                "List<vector> 1((9 9 9)); }\n}\n")
    np.testing.assert_allclose(fr.read_internal_field(tmp_path / "C"), [[1, 2, .5], [3, 4, .5]])
    (tmp_path / "u").write_text("internalField   uniform 0;\n")
    with pytest.raises(ValueError, match="uniform internalField 0"):
        fr.read_internal_field(tmp_path / "u")


def test_surface_is_the_highest_half_crossing_per_column():
    edges = np.array([0.0, 1.0, 2.0, 3.0])
    x = np.array([0.5] * 4 + [1.5] * 4 + [2.5] * 4)
    y = np.array([0.5, 1.5, 2.5, 3.5] * 3)
    alpha = np.array([1, 0.7, 0.1, 0.0,      # crossing 1.5 + 0.2 / 0.6
                      0, 0, 0, 0,            # dry column
                      1, 0.2, 0.9, 0.0])     # a detached blob above: its crossing counts
    cols, eta, body = fr.surface_from_alpha(edges, x, y, alpha)
    np.testing.assert_allclose(cols, [0.5, 1.5, 2.5])
    assert eta[0] == pytest.approx(1.5 + 0.2 / 0.6)
    assert np.isnan(eta[1])
    assert eta[2] == pytest.approx(2.5 + 0.4 / 0.9)
    # the body's surface: the first crossing above the bed, the blob left out
    assert body[0] == pytest.approx(eta[0]) and np.isnan(body[1])
    assert body[2] == pytest.approx(0.5 + 0.5 / 0.8)


def test_front_is_the_first_half_crossing_from_the_column():
    x = np.array([0.5, 1.5, 2.5, 3.5])
    a = np.array([[1, 1, 0, 0], [1, 0.75, 0.25, 0.9], [0.2, 0, 0, 0], [1, 1, 1, 1]])
    f = fr.front_from_alpha(x, a)
    assert f[0] == pytest.approx(2.0) and f[1] == pytest.approx(2.0)
    assert np.isnan(f[2]) and f[3] == 3.5
