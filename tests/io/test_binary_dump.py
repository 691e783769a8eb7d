"""LammpsDump reads LAMMPS binary dumps (output.wall_dump = "binary") exactly like the text
dump of the same frames, on 1 and 2 ranks (one chunk per rank), and treats a cut or damaged
binary file like a text one: the frames before stay readable."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest

from seawall.io.dump import DumpCorruptError, LammpsDump
from seawall.reduce.wall_pressure import WallPressure
from seawall.run.lammps import run_lammps
from seawall.run.rundir import RunDir
from testkit import INPUTS, SCENES

INPUT = INPUTS / "binary_dump.in"
COLUMNS = ("id", "type", "x", "y", "z", "c_rho")


@pytest.fixture(scope="module", params=[1, 2], ids=["1rank", "2ranks"])
def dumps(request, tmp_path_factory):
    cwd = tmp_path_factory.mktemp(f"bin{request.param}")
    run_lammps(input=INPUT, cwd=cwd, ranks=request.param, timeout=120)
    return request.param, cwd / "d.bin", cwd / "d.lammpstrj"


def test_binary_frames_equal_the_text_frames(dumps):
    ranks, binary, text = dumps
    b, t = LammpsDump(binary, dt=0.5, columns=COLUMNS), LammpsDump(text, dt=0.5, columns=COLUMNS)
    assert b.binary and not t.binary
    assert b.n_frames == t.n_frames == 4
    assert list(b.steps) == list(t.steps) == [0, 10, 20, 30]
    assert list(b.n_atoms) == list(t.n_atoms) == [100] * 4
    assert all(len(c) == ranks for c in b._chunks)
    np.testing.assert_array_equal(b.box_lo, t.box_lo)
    np.testing.assert_array_equal(b.box_hi, t.box_hi)
    np.testing.assert_array_equal(b.times, t.times)
    for fb, ft in zip(b, t):
        for c in COLUMNS:
            np.testing.assert_array_equal(fb[c], ft[c])
    assert set(np.unique(b[0]["type"])) == {1.0, 2.0}
    sub = b[1:3]
    assert [f.step for f in sub] == [10, 20]


def test_wall_pressure_reads_binary_like_text(dumps):
    _, binary, text = dumps
    kw = dict(rho0=1000.0, c0=10.0, h=0.13, mass=10.0, dt=1.0, fluid_type=None)
    probes = np.linspace(0.05, 0.95, 10)
    pb = WallPressure(binary, 0.95, probes, **kw).run().results
    pt = WallPressure(text, 0.95, probes, **kw).run().results
    np.testing.assert_array_equal(pb.pressure_shepard, pt.pressure_shepard)
    np.testing.assert_array_equal(pb.kernel_sum, pt.kernel_sum)
    assert np.isfinite(pb.pressure_shepard).any()


def test_a_binary_file_cut_inside_a_frame_keeps_the_frames_before(dumps, tmp_path):
    _, binary, _ = dumps
    data = binary.read_bytes()
    starts = LammpsDump(binary, columns=())._offsets
    for cut in (int(starts[3]) + 10, int(starts[3]) + 300, len(data) - 8):
        path = tmp_path / f"cut{cut}.bin"
        path.write_bytes(data[:cut])
        d = LammpsDump(path, columns=("x",))
        assert d.n_frames == 3 and d.truncated, cut
        assert "truncated" in d.warnings[0]
        assert len(list(d)) == 3


def test_a_damaged_binary_frame_is_named_or_stops_the_index(dumps, tmp_path):
    _, binary, _ = dumps
    data = bytearray(binary.read_bytes())
    starts = LammpsDump(binary, columns=())._offsets
    bad = bytearray(data)
    bad[int(starts[2]):int(starts[2]) + 8] = struct.pack("<q", 7)  # not the magic string
    path = tmp_path / "bad.bin"
    path.write_bytes(bytes(bad))
    with pytest.raises(DumpCorruptError, match=r"frame 2.*malformed binary frame header"):
        LammpsDump(path, columns=())
    stopped = LammpsDump(path, columns=("x",), on_corrupt="stop")
    assert stopped.n_frames == 2 and stopped.corrupt is not None
    # a chunk count that does not match the header's atoms x columns
    wrong = bytearray(data)
    d = LammpsDump(binary, columns=())
    (offset, count) = d._chunks[1][0]
    wrong[offset - 4:offset] = struct.pack("<i", count - 6)
    path.write_bytes(bytes(wrong))
    with pytest.raises(DumpCorruptError, match=r"frame 1.*chunks hold"):
        LammpsDump(path, columns=())


def test_find_dump_finds_the_binary_wall_dump(tmp_path):
    assert RunDir(tmp_path).find_dump("dump.wall.lammpstrj") is None
    (tmp_path / "dump.wall.bin").write_bytes(b"")
    assert RunDir(tmp_path).find_dump("dump.wall.lammpstrj") == tmp_path / "dump.wall.bin"


def test_a_run_with_the_binary_wall_dump_reduces_like_the_text_run(tmp_path):
    """wave.in writes dump.wall.bin for output.wall_dump = "binary"; reduce_run finds it and
    gives the text run's wall pressures (the text holds 9 digits: ~1e-3 Pa apart)."""
    from seawall.io.results import read_results
    from seawall.reduce.reduction import reduce_run
    from seawall.run.pipeline import run_scene
    from seawall.scene import load_scene

    base = load_scene(SCENES / "tank_hydrostatic.toml")
    base = base.replace({"resolution.dx": 0.05, "time.t_end": 0.05, "output.probe_rate": 400.0})
    out = {}
    for fmt in ("text", "binary"):
        run_dir = tmp_path / fmt
        run_scene(base.replace({"output.wall_dump": fmt}), run_dir, ranks=1, timeout=300)
        names = {p.name for p in run_dir.glob("dump.wall.*")}
        assert names == {"dump.wall.bin" if fmt == "binary" else "dump.wall.lammpstrj"}
        out[fmt] = read_results(reduce_run(run_dir))
    t, b = out["text"], out["binary"]
    np.testing.assert_array_equal(t["wall/time"], b["wall/time"])
    np.testing.assert_array_equal(t["wall/valid"], b["wall/valid"])
    assert np.asarray(t["wall/valid"]).any()
    np.testing.assert_allclose(b["wall/pressure_shepard"], t["wall/pressure_shepard"],
                               rtol=0, atol=1e-2, equal_nan=True)
