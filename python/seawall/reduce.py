"""Wall pressures from the near-wall LAMMPS dump: the paper's eq. (8) and a Shepard estimator.

The near-wall dump (``dump.wall.lammpstrj``, optionally ``.gz``, or the LAMMPS binary
``dump.wall.bin`` of ``output.wall_dump = "binary"``) holds the fluid atoms in a
band x >= x_wall - probe_band.  That group is dynamic, so the number of atoms changes from
frame to frame, which the MDAnalysis 2.11 LAMMPSDUMP reader cannot follow (it sizes frames by
the first one: a growing count raises "Number of atoms in trajectory changed", a shrinking
one silently loses frames); it also shifts every frame so that the box's lower corner is at
the origin, and reads float32.  :class:`LammpsDump` is therefore our own reader: it indexes
the frames once, reads only the columns asked for, parses many frames per call to
``numpy.loadtxt`` (a binary dump: ``numpy.frombuffer``, no parsing) and presents the small trajectory interface that
:class:`MDAnalysis.analysis.base.AnalysisBase` iterates over.  :class:`WallPressure` is an
AnalysisBase subclass over that reader; it also accepts an MDAnalysis Universe of a dump with
a constant atom count (the box lower bounds are then parsed from the dump and added back).

Per frame and probe j at (x_wall, y_j), with p_k = tait_pressure(rho_k) (eq. 4),
V_k = m / rho_k and W_jk = W(|r_j - r_k|, h) (Lucy with support 2h by default, the run's
kernel; or the eq. (2) cubic spline):

* kernel sum            S_j = sum_k V_k W_jk                         [1]
* alpha_cut estimator   p_alpha = alpha_cut sum_k p_k V_k W_jk       [Pa], eq. (8)
* Shepard estimator     p_shepard = sum_k p_k V_k W_jk / S_j          [Pa]

Eq. (8) as printed (sum_k p_k alpha_cut W) lacks the particle volume V_k = m/rho_k without
which it has units of Pa/m^2; it is the SPH interpolant eq. (1) of p, so V_k is kept here.

A probe is *valid* (wet) when S_j >= wet_threshold and it has at least one neighbour.  A wall
probe sees at most half a support, and the layer between the wall and the first fluid column
(dx from the wall) is empty, so deep in still water S_j is well below 1/2: 0.255 for Lucy
with h = 1.3 dx (:func:`still_water_wall_kernel_sum` computes it for any kernel, h, dx;
dx = sqrt(mass / rho0) in 2D).  At the free surface it falls to about half of that (0.128),
and to 0.19 half a particle spacing below it.  The default 0.2 is about 0.8 of the submerged
value at h = 1.3 dx: it keeps every probe whose support is essentially full and drops the
probes within about dx of the surface (where p < rho0 g dx anyway) together with the spray,
thin films and droplets that touch a probe above the surface, where a Shepard ratio of a
handful of particles is noise.  The threshold must lie below the submerged value, else every
probe is dry: WallPressure refuses such a threshold (for the default: h < 1.08 dx with Lucy,
h < 1.15 dx with the cubic spline).  The same criterion makes the probes within about dx of
the bed dry (the wall dump holds no bed particles: a quarter support of fluid), so the force
over the probes misses that strip (6 % of rho0 g d^2/2 on the 0.5 m test lattice).
Invalid probes carry NaN in the pressure arrays; the force and moment integrals take them
as p = 0 (dry).

The alpha_cut estimator is biased at the wall by alpha_cut * S - 1 in still water: with
alpha_cut = 2 and the submerged kernel sum above, -49 % for Lucy at h = 1.3 dx, -52 % for
the cubic spline (the paper's factor 2 assumes the fluid fills the half support right up to
the probe; 1/S = 3.9 would remove the bias).  The Shepard estimator has no such bias (4e-5
relative on a hydrostatic lattice).
"""

from __future__ import annotations

import gzip
import io
import json
import logging
import math
import os
import re
import struct
from pathlib import Path

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase
from MDAnalysis.analysis.results import ResultsGroup

from .kernels import check_kernel_name, kernel_w, support_radius
from .paddle import paddle_position
from .physics import STANDARD_GRAVITY, tait_pressure
from .scene import WALL_DUMP_FILES

log = logging.getLogger(__name__)

WALL_DUMP = WALL_DUMP_FILES["text"]  # or WALL_DUMP_FILES["binary"]: find_dump looks for both
SNAP_DUMP = "dump.snap.lammpstrj"
GAUGE_DUMP = "dump.gauge.lammpstrj"
PADDLE_DAT = "paddle.dat"
RUN_JSON = "run.json"
RESULTS_H5 = "results.h5"

FLUID, BOUNDARY, PADDLE = 1, 2, 3

_KEY = b"ITEM: TIMESTEP"
_CHUNK = 1 << 24


# --------------------------------------------------------------------------------------------
# The dump reader
# --------------------------------------------------------------------------------------------

class DumpFrame:
    """One frame of a LAMMPS text dump: the time-step object the analysis iterates over.

    Attributes: ``frame`` (index in the file), ``step`` (LAMMPS step), ``time`` (step * dt, s),
    ``n_atoms``, ``box_lo``/``box_hi`` (the dump's box bounds, m) and ``data``: column name ->
    float64 array in file order, unshifted (the coordinates are exactly what LAMMPS wrote).
    """

    __slots__ = ("frame", "step", "time", "n_atoms", "box_lo", "box_hi", "data")

    def __init__(self, frame, step, time, box_lo, box_hi, data, n_atoms):
        self.frame = frame
        self.step = step
        self.time = time
        self.box_lo = box_lo
        self.box_hi = box_hi
        self.data = data
        self.n_atoms = n_atoms

    def __getitem__(self, name):
        return self.data[name]

    def __repr__(self):
        return f"<DumpFrame {self.frame} step={self.step} n_atoms={self.n_atoms}>"


def _open_binary(path: Path):
    with open(path, "rb") as fh:
        magic = fh.read(2)
    if magic == b"\x1f\x8b":
        return gzip.open(path, "rb")
    return open(path, "rb")


def _read(fh, n: int) -> bytes:
    """fh.read(n), but keep what a cut-off gzip stream yields before it ends (EOFError)."""
    parts, left = [], n
    read1 = getattr(fh, "read1", fh.read)  # read() would drop the bytes before the error
    while left > 0:
        try:
            part = read1(left)
        except EOFError:  # "Compressed file ended before the end-of-stream marker"
            break
        if not part:
            break
        parts.append(part)
        left -= len(part)
    return b"".join(parts)


_HEADER = re.compile(rb"ITEM: TIMESTEP\n(\d+)\nITEM: NUMBER OF ATOMS\n(\d+)\n"
                     rb"ITEM: BOX BOUNDS[^\n]*\n([^\n]*)\n([^\n]*)\n([^\n]*)\n"
                     rb"ITEM: ATOMS ([^\n]*)\n")
_COLUMNS_CACHE: dict = {}
# box lines -> (lo, hi): a fixed box repeats the same three lines in every frame, and parsing
# them was a third of the index time; bounded, for shrink-wrapped boxes that change every frame
_BOX_CACHE: dict = {}
_BOX_CACHE_SIZE = 4096


def _parse_box(lines) -> tuple:
    box = _BOX_CACHE.get(lines)
    if box is None:
        lo, hi = [], []
        for line in lines:
            fields = line.split()
            lo.append(float(fields[0]))
            hi.append(float(fields[1]))
        if len(_BOX_CACHE) >= _BOX_CACHE_SIZE:
            _BOX_CACHE.clear()
        box = _BOX_CACHE[lines] = (tuple(lo), tuple(hi))
    return box


# LAMMPS binary dumps (``dump custom`` to a file ending in .bin): every frame starts with
# the magic string (int64 -10, "DUMPCUSTOM"), endian (int 1) and format revision (int 2),
# then ntimestep, natoms (int64), triclinic, 6 boundary flags (int), the box (6 doubles, 9
# with the tilt factors), nfield (int), the unit style (int length + chars), a time flag
# (char, + double), the column names (int length + chars) and the number of chunks (int);
# each chunk is an int count and that many doubles, nfield per atom (one chunk per rank).
_BIN_MAGIC = struct.pack("<q", -10) + b"DUMPCUSTOM"
_BIN_REVISION = 2


def _is_binary_dump(path: Path) -> bool:
    with open(path, "rb") as fh:
        return fh.read(len(_BIN_MAGIC)) == _BIN_MAGIC


def _parse_binary_header(buf, pos: int, size: int):
    """(step, natoms, lo, hi, columns, nfield, nchunk, end) of the binary frame header at
    `pos`, None if the file ends inside it; ValueError if it is not a frame header."""
    def take(fmt, at):
        n = struct.calcsize(fmt)
        if at + n > size:
            raise EOFError
        return struct.unpack_from(fmt, buf, at), at + n

    try:
        if pos + len(_BIN_MAGIC) > size:
            raise EOFError
        if buf[pos:pos + len(_BIN_MAGIC)] != _BIN_MAGIC:
            raise ValueError("no binary frame header (magic string) here")
        (endian, revision, step, natoms, triclinic), at = take("<iiqqi", pos + len(_BIN_MAGIC))
        if endian != 1 or revision != _BIN_REVISION:
            raise ValueError(f"endian flag {endian} / format revision {revision} (this reader: "
                             f"little-endian, revision {_BIN_REVISION})")
        if natoms < 0 or triclinic not in (0, 1):
            raise ValueError(f"natoms = {natoms}, triclinic = {triclinic}")
        at += 6 * 4  # boundary flags
        box, at = take("<9d" if triclinic else "<6d", at)
        (nfield, ulen), at = take("<ii", at)
        if nfield < 1 or not 0 <= ulen < 256:
            raise ValueError(f"nfield = {nfield}, unit-style length {ulen}")
        at += ulen
        (tflag,), at = take("<b", at)
        if tflag:
            at += 8
        (clen,), at = take("<i", at)
        if not 0 < clen < 1 << 16:
            raise ValueError(f"column-names length {clen}")
        if at + clen > size:
            raise EOFError
        columns = tuple(bytes(buf[at:at + clen]).decode("ascii").split())
        at += clen
        (nchunk,), at = take("<i", at)
    except EOFError:
        return None
    except (struct.error, UnicodeDecodeError) as exc:
        raise ValueError(str(exc)) from None
    if len(columns) != nfield or nchunk < 0:
        raise ValueError(f"{len(columns)} column names for nfield = {nfield}, {nchunk} chunks")
    lo, hi = (box[0], box[2], box[4]), (box[1], box[3], box[5])
    return step, natoms, lo, hi, columns, nfield, nchunk, at


def _parse_header(buf: bytes, start: int):
    """Parse the frame header at buf[start:].  None if buf ends inside it.

    The usual 9-line header is matched by one regular expression; anything else (or a
    header cut by the end of the buffer) goes through the line-by-line parser.
    """
    m = _HEADER.match(buf, start)
    if m is not None:
        try:
            step, n_atoms, b1, b2, b3, names = m.groups()
            lo, hi = _parse_box((b1, b2, b3))
            cols = _COLUMNS_CACHE.get(names)
            if cols is None:
                cols = _COLUMNS_CACHE.setdefault(
                    names, tuple(c.decode() for c in names.split()))
            return int(step), int(n_atoms), lo, hi, cols, m.end()
        except (ValueError, IndexError):
            pass  # let the general parser say what is wrong
    return _parse_header_lines(buf, start)


def _parse_header_lines(buf: bytes, start: int):
    """Line-by-line header parser (any ITEM order); None if buf ends inside the header.

    Returns (step, n_atoms, lo[3], hi[3], columns, end) with end the offset of the first atom
    line.  Raises ValueError for a complete but malformed header.
    """
    lines = []
    p = start
    while True:
        q = buf.find(b"\n", p)
        if q < 0:
            return None
        line = buf[p:q].strip()
        lines.append(line)
        p = q + 1
        if line.startswith(b"ITEM: ATOMS"):
            break
        if len(lines) > 16:
            raise ValueError("no 'ITEM: ATOMS' line within 16 lines of 'ITEM: TIMESTEP'")
    step = n_atoms = columns = None
    lo, hi = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    i = 0
    while i < len(lines):
        item = lines[i]
        if item == b"ITEM: TIMESTEP":
            step = int(lines[i + 1])
            i += 2
        elif item == b"ITEM: NUMBER OF ATOMS":
            n_atoms = int(lines[i + 1])
            i += 2
        elif item.startswith(b"ITEM: BOX BOUNDS"):
            for d in range(3):
                fields = lines[i + 1 + d].split()
                lo[d], hi[d] = float(fields[0]), float(fields[1])
            i += 4
        elif item.startswith(b"ITEM: ATOMS"):
            columns = tuple(c.decode() for c in item.split()[2:])
            i += 1
        else:
            raise ValueError(f"unexpected header line {item[:60]!r}")
    if step is None or n_atoms is None or columns is None or n_atoms < 0:
        raise ValueError("header lacks TIMESTEP, NUMBER OF ATOMS or ATOMS")
    return step, n_atoms, lo, hi, columns, p


class DumpCorruptError(ValueError):
    """A damaged dump frame before the last one (the last one cut short is only *truncated*).

    ``filename``, ``frame`` (index in the file), ``step`` (None if its header is unreadable),
    ``byte`` (offset of the frame in the file, decompressed for gzip; None if unknown) and
    ``reason`` say where and what; :func:`reduce_run` sets ``results_path`` when it saved the
    frames before this one.
    """

    def __init__(self, filename, frame: int, reason: str, *, step=None, byte=None):
        self.filename = Path(filename)
        self.frame, self.step, self.byte, self.reason = int(frame), step, byte, reason
        self.results_path = None
        where = ", ".join(p for p in (None if step is None else f"step {step}",
                                      None if byte is None else f"byte {byte}") if p)
        super().__init__(f"{self.filename}: frame {self.frame}{f' ({where})' if where else ''} "
                         f"is corrupt: {reason}")

    def __reduce__(self):  # picklable across the multiprocessing backend
        return (_corrupt_error, (str(self.filename), self.frame, self.reason, self.step,
                                 self.byte, self.results_path))


def _corrupt_error(filename, frame, reason, step, byte, results_path):
    err = DumpCorruptError(filename, frame, reason, step=step, byte=byte)
    err.results_path = results_path
    return err


class _DumpSlice:
    """The frames trajectory[sel] of a :class:`LammpsDump`: sized, lazily iterable."""

    def __init__(self, reader, indices):
        self._reader = reader
        self._indices = np.asarray(indices, dtype=np.int64)

    def __len__(self):
        return len(self._indices)

    def __iter__(self):
        return self._reader._iter_frames(self._indices)


class LammpsDump:
    """Reader of a LAMMPS text dump (plain or gzip) or binary dump (``dump custom`` to a .bin
    file; detected by its magic string) with a varying number of atoms per frame.

    Parameters
    ----------
    path : dump file (``.gz`` detected by its magic bytes).
    dt : time step [s]; frame time = step * dt.
    columns : the dump columns to parse (default type, x, y, c_rho); others are skipped.
    batch_atoms : about how many atom lines one ``numpy.loadtxt`` call parses.
    on_corrupt : "raise" (default) or "stop", for a damaged frame before the last one.

    A last frame cut short (a run stopped while writing) is dropped; ``truncated`` is then
    True and ``warnings`` says what was lost.  Every earlier frame stays readable.  A damaged
    frame before the last one (a malformed header, a wrong number of atom lines, an atom line
    that does not parse) raises :class:`DumpCorruptError` (a ValueError) naming the file and
    the frame: when the index is built (malformed header) or when the frame is read.  With
    on_corrupt="stop" the index also counts every frame's atom lines and ends before the first
    damaged frame instead; ``corrupt`` is then that DumpCorruptError (else None) and
    ``warnings`` says what was left out.  :meth:`keep_frames` cuts the index further (after a
    frame found damaged while reading).
    """

    transformations = ()  # what AnalysisBase looks at before a parallel run

    def __init__(self, path, dt: float = 1.0, columns=("type", "x", "y", "c_rho"),
                 batch_atoms: int = 400_000, on_corrupt: str = "raise"):
        self.filename = Path(path)
        if not self.filename.is_file():
            raise FileNotFoundError(f"dump file not found: {self.filename}")
        if not (float(dt) > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be a finite time step > 0 s, got {dt!r}")
        self.dt = float(dt)
        self.batch_atoms = int(batch_atoms)
        self.warnings: list[str] = []
        self.truncated = False
        if on_corrupt not in ("raise", "stop"):
            raise ValueError(f"on_corrupt must be 'raise' or 'stop', got {on_corrupt!r}")
        self.on_corrupt = on_corrupt
        self.corrupt: DumpCorruptError | None = None
        self._fh = None
        self._lines_checked = False  # every indexed frame's atom lines counted
        self.binary = _is_binary_dump(self.filename)
        self._chunks: list = []  # binary: per frame [(byte offset, doubles)] of its chunks
        if self.binary:
            self._index_binary()
        else:
            self._index()
        self.set_columns(columns)

    # -- indexing ------------------------------------------------------------------------
    def _index(self):
        recs = []
        stop = self.on_corrupt == "stop"
        corrupt = None  # (frame, reason, step, byte) of the first damaged frame (stop mode)
        lines = 0  # atom lines of the last indexed frame seen so far (stop mode)
        with _open_binary(self.filename) as fh:
            buf, base, i, eof = b"", 0, 0, False
            while True:
                j = buf.find(_KEY, i)
                if j >= 0:
                    try:
                        hdr = _parse_header(buf, j)
                    except (ValueError, IndexError) as exc:
                        hdr = exc
                    if stop and recs and hdr is not None:
                        # the previous frame ends here: did it have its atom lines?
                        lines += buf.count(b"\n", i, j)
                        if lines != recs[-1][3]:
                            k = len(recs) - 1
                            corrupt = (k, f"has {lines} atom lines, header says {recs[-1][3]}",
                                       recs[-1][2], recs[-1][0])
                            buf = buf[:j]
                            break
                        lines = 0
                        i = j
                    if hdr is None and not eof:
                        if stop:
                            lines += buf.count(b"\n", i, j)
                        base += j
                        buf, i = buf[j:], 0
                        chunk = _read(fh, _CHUNK)
                        eof = not chunk
                        buf += chunk
                        continue
                    if hdr is None:  # the file ends inside this header
                        self._truncate(f"frame {len(recs)} (header at byte {base + j}) is "
                                       f"incomplete at the end of the file and was dropped")
                        buf = buf[:j]  # the previous frame ends where this header starts
                        break
                    if isinstance(hdr, Exception):
                        if stop:
                            corrupt = (len(recs), f"malformed frame header: {hdr}", None,
                                       base + j)
                            buf = buf[:j]  # the previous frame ends where this header starts
                            break
                        raise DumpCorruptError(self.filename, len(recs),
                                               f"malformed frame header at byte {base + j}: {hdr}",
                                               byte=base + j) from hdr
                    step, n, lo, hi, cols, end = hdr
                    recs.append((base + j, base + end, step, n, lo, hi, cols))
                    i = end
                    continue
                if eof:
                    break
                keep = max(i, len(buf) - len(_KEY) + 1)
                if stop and recs:
                    lines += buf.count(b"\n", i, keep)
                base += keep
                buf, i = buf[keep:], 0
                chunk = _read(fh, _CHUNK)
                eof = not chunk
                buf += chunk
            file_end = base + len(buf)
        self._lines_checked = stop
        starts = [r[0] for r in recs]
        self._store_index(recs, starts[1:] + [file_end])
        if corrupt is not None:
            self._stop_before(*corrupt)
        elif recs and not self._frame_complete(len(recs) - 1, buf, base):
            k = len(recs) - 1
            self._truncate(f"frame {k} (step {self.steps[k]}) has fewer than its "
                           f"{self.n_atoms[k]} atom lines at the end of the file and was dropped")
            self.keep_frames(k)

    def _store_index(self, recs, ends, chunks=()):
        """The index arrays from recs = [(frame start, atom data start, step, natoms, box lo,
        box hi, columns)] and each frame's end byte."""
        if recs and len({r[6] for r in recs}) != 1:
            raise ValueError(f"{self.filename}: the ATOMS columns change between frames")
        self.file_columns = recs[0][6] if recs else ()
        self._offsets = np.array([r[0] for r in recs], dtype=np.int64)
        self._atoms_offsets = np.array([r[1] for r in recs], dtype=np.int64)
        self._ends = np.array(ends, dtype=np.int64)
        self.steps = np.array([r[2] for r in recs], dtype=np.int64)
        self.n_atoms = np.array([r[3] for r in recs], dtype=np.int64)
        self.box_lo = np.array([r[4] for r in recs], dtype=float).reshape(-1, 3)
        self.box_hi = np.array([r[5] for r in recs], dtype=float).reshape(-1, 3)
        self._chunks = list(chunks)

    def _stop_before(self, k, reason, step, byte):
        """on_corrupt="stop": frame k is damaged; keep the frames before it."""
        self.corrupt = DumpCorruptError(self.filename, k, reason, step=step, byte=byte)
        self.keep_frames(k, f"{self.corrupt}; the {k} frames before it are kept, the rest of "
                            f"the file is not read")

    def _index_binary(self):
        """The frame index of a LAMMPS binary dump (see _parse_binary_header): a header that
        does not parse, or chunks that do not hold natoms x nfield values, is a damaged frame
        (raised, or with on_corrupt="stop" the end of the index); a last frame the file ends
        inside is dropped as truncated."""
        import mmap

        recs, chunks, ends = [], [], []
        corrupt = None  # (frame, reason, step, byte)
        size = self.filename.stat().st_size
        with open(self.filename, "rb") as fh, \
                mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as buf:
            pos = 0
            while pos < size:
                k = len(recs)
                try:
                    hdr = _parse_binary_header(buf, pos, size)
                except ValueError as exc:
                    corrupt = (k, f"malformed binary frame header: {exc}", None, pos)
                    break
                if hdr is None:
                    self._truncate(f"frame {k} (header at byte {pos}) is incomplete at the "
                                   f"end of the file and was dropped")
                    break
                step, natoms, lo, hi, cols, nfield, nchunk, at = hdr
                parts, total, cut = [], 0, False
                for _ in range(nchunk):
                    if at + 4 > size:
                        cut = True
                        break
                    (count,) = struct.unpack_from("<i", buf, at)
                    if count < 0 or count % nfield:
                        break
                    if at + 4 + 8 * count > size:
                        cut = True
                        break
                    parts.append((at + 4, count))
                    total += count
                    at += 4 + 8 * count
                if cut:
                    self._truncate(f"frame {k} (step {step}) has fewer than its {natoms} atoms "
                                   f"at the end of the file and was dropped")
                    break
                if len(parts) != nchunk or total != natoms * nfield:
                    corrupt = (k, f"its chunks hold {total} values, the header says {natoms} "
                                  f"atoms x {nfield} columns", step, pos)
                    break
                recs.append((pos, parts[0][0] if parts else at, step, natoms, lo, hi, cols))
                chunks.append(parts)
                ends.append(at)
                pos = at
        if corrupt is not None and self.on_corrupt == "raise":
            k, reason, step, byte = corrupt
            raise DumpCorruptError(self.filename, k, reason, step=step, byte=byte)
        self._lines_checked = True
        self._store_index(recs, ends, chunks)
        if corrupt is not None:  # stop mode
            self._stop_before(*corrupt)

    def keep_frames(self, k: int, warning: str | None = None):
        """Keep only the first k frames in the index (and say why in ``warnings``)."""
        for name in ("_offsets", "_atoms_offsets", "_ends", "steps", "n_atoms",
                     "box_lo", "box_hi", "_chunks"):
            setattr(self, name, getattr(self, name)[:k])
        if warning:
            self.warnings.append(warning)
            log.warning(warning)

    def _truncate(self, message):
        self.truncated = True
        msg = f"{self.filename.name}: truncated dump: {message}"
        self.warnings.append(msg)
        log.warning(msg)

    def _frame_complete(self, k, tail=b"", tail_base=0) -> bool:
        # the end of the file is usually still in the index buffer `tail` (no second pass
        # over a gzip stream just to look at its last frame)
        start, end = int(self._atoms_offsets[k]), int(self._ends[k])
        if tail_base <= start and end - tail_base <= len(tail):
            block = tail[start - tail_base:end - tail_base]
        else:
            block = self._read_block(k)
        n = int(self.n_atoms[k])
        if n == 0:
            return block.strip() == b""
        if block.count(b"\n") != n or not block.endswith(b"\n"):
            return False
        last = block[block.rfind(b"\n", 0, len(block) - 1) + 1:]
        return len(last.split()) == len(self.file_columns)

    # -- columns and raw access ----------------------------------------------------------
    def set_columns(self, columns):
        columns = tuple(columns)
        missing = [c for c in columns if c not in self.file_columns]
        if missing and len(self):
            raise ValueError(f"{self.filename}: dump lacks columns {missing}; it has "
                             f"{list(self.file_columns)}")
        self.columns = columns
        self._usecols = tuple(self.file_columns.index(c) for c in columns) if len(self) else ()

    def _file(self):
        if self._fh is None:
            self._fh = _open_binary(self.filename)
        return self._fh

    def _read_block(self, k) -> bytes:
        fh = self._file()
        start, end = int(self._atoms_offsets[k]), int(self._ends[k])
        fh.seek(start)
        return _read(fh, end - start)

    def close(self):
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:  # pragma: no cover - interpreter shutdown
            pass

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_fh"] = None
        return state

    # -- trajectory interface ------------------------------------------------------------
    @property
    def n_frames(self) -> int:
        return len(self._offsets)

    def __len__(self):
        return self.n_frames

    @property
    def times(self):
        """Frame times step * dt [s]."""
        return self.steps * self.dt

    def check_slice_indices(self, start, stop, step):
        for name, v in (("start", start), ("stop", stop), ("step", step)):
            if v is not None and not isinstance(v, (int, np.integer)):
                raise TypeError(f"{name} must be an integer or None, got {v!r}")
        if step is not None and step <= 0:
            raise ValueError(f"step must be a positive integer, got {step}")
        return slice(start, stop, step).indices(self.n_frames)

    def __getitem__(self, sel):
        if isinstance(sel, (int, np.integer)):
            k = int(sel)
            if k < 0:
                k += self.n_frames
            if not 0 <= k < self.n_frames:
                raise IndexError(f"frame {sel} out of range (n_frames = {self.n_frames})")
            return next(self._iter_frames(np.array([k])))
        if isinstance(sel, slice):
            return _DumpSlice(self, np.arange(*self.check_slice_indices(sel.start, sel.stop,
                                                                        sel.step)))
        sel = np.asarray(sel)
        if sel.dtype == bool:
            if sel.shape != (self.n_frames,):
                raise IndexError("boolean frame mask must have one entry per frame")
            sel = np.flatnonzero(sel)
        sel = sel.astype(np.int64)
        sel = np.where(sel < 0, sel + self.n_frames, sel)
        if np.any((sel < 0) | (sel >= self.n_frames)):
            raise IndexError(f"frame index out of range (n_frames = {self.n_frames})")
        return _DumpSlice(self, sel)

    def __iter__(self):
        return self._iter_frames(np.arange(self.n_frames))

    def _iter_frames(self, indices):
        """Yield DumpFrames for `indices`, parsing up to batch_atoms lines per loadtxt call."""
        pos = 0
        total = len(indices)
        while pos < total:
            stop = pos + 1
            acc = int(self.n_atoms[indices[pos]])
            while stop < total and acc + self.n_atoms[indices[stop]] <= self.batch_atoms:
                acc += int(self.n_atoms[indices[stop]])
                stop += 1
            batch = indices[pos:stop]
            yield from self._parse_batch(batch)
            pos = stop

    def _parse_batch_binary(self, batch):
        fh = self._file()
        columns, usecols, dt = self.columns, list(self._usecols), self.dt
        lo, hi = self.box_lo, self.box_hi
        nfield = len(self.file_columns)
        k = 0
        while k < len(batch):  # one read per run of consecutive frames
            m = k
            while m + 1 < len(batch) and batch[m + 1] == batch[m] + 1:
                m += 1
            start = int(self._offsets[batch[k]])
            fh.seek(start)
            raw = _read(fh, int(self._ends[batch[m]]) - start)
            for f in batch[k:m + 1]:
                n = int(self.n_atoms[f])
                parts = [np.frombuffer(raw, dtype="<f8", count=c, offset=o - start)
                         for o, c in self._chunks[f]]
                flat = parts[0] if len(parts) == 1 else np.concatenate(parts or [np.empty(0)])
                table = flat.reshape(n, nfield)[:, usecols]  # a copy: writeable, own memory
                step = int(self.steps[f])
                yield DumpFrame(f, step, float(step * dt), lo[f], hi[f],
                                {c: table[:, i] for i, c in enumerate(columns)}, n)
            k = m + 1

    def _parse_batch(self, batch):
        fh = self._file()
        batch = [int(f) for f in batch]
        if self.binary:
            yield from self._parse_batch_binary(batch)
            return
        starts, ends = self._atoms_offsets[batch].tolist(), self._ends[batch].tolist()
        counts = self.n_atoms[batch].tolist()
        blocks = []
        k = 0
        while k < len(batch):  # one read per run of consecutive frames
            m = k
            while m + 1 < len(batch) and batch[m + 1] == batch[m] + 1:
                m += 1
            start = starts[k]
            fh.seek(start)
            raw = _read(fh, ends[m] - start)
            for n in range(k, m + 1):
                block = raw[starts[n] - start:ends[n] - start]
                if not self._lines_checked:  # (the stop-mode index has counted them)
                    n_lines = block.count(b"\n")
                    if n_lines != counts[n]:
                        f = batch[n]
                        raise DumpCorruptError(self.filename, f, f"has {n_lines} atom lines, "
                                               f"header says {counts[n]}",
                                               step=int(self.steps[f]),
                                               byte=int(self._offsets[f]))
                blocks.append(block)
            k = m + 1
        total = sum(counts)
        ncols = len(self.columns)
        if total == 0 or ncols == 0:
            table = np.empty((total, ncols))
        else:
            table = self._parse_lines(b"".join(blocks))
            if table is None:
                self._raise_unreadable(batch, blocks)
        columns, dt, lo, hi = self.columns, self.dt, self.box_lo, self.box_hi
        a = 0
        for f, n in zip(batch, counts):
            rows = table[a:a + n]
            a += n
            step = int(self.steps[f])
            yield DumpFrame(f, step, float(step * dt), lo[f], hi[f],
                            {c: rows[:, i] for i, c in enumerate(columns)}, n)

    def _parse_lines(self, text: bytes):
        """The atom lines `text` as a float table of the selected columns; None if one does
        not parse.  LAMMPS separates the fields by one space; numpy's loadtxt splits on that
        single character ~5 % faster than on any whitespace.  That fast path is taken only when
        the first line splits into exactly the file's columns that way (a file with padded
        fields takes the whitespace parser); loadtxt refuses a later line with another count,
        and both parsers convert the same field text, so the numbers are identical."""
        first = text[:text.find(b"\n")]
        fields = first.split(b" ")
        fast = len(fields) == len(self.file_columns) and all(fields)
        try:
            if fast:
                try:
                    return np.loadtxt(io.BytesIO(text), usecols=self._usecols, ndmin=2,
                                      dtype=float, comments=None, delimiter=" ")
                except ValueError:
                    pass  # e.g. a double space in a later line: let the general parser judge
            return np.loadtxt(io.BytesIO(text), usecols=self._usecols, ndmin=2, dtype=float,
                              comments=None)
        except ValueError:
            return None

    def _raise_unreadable(self, batch, blocks):
        """A batch did not parse: raise DumpCorruptError for its first unreadable frame."""
        for f, block in zip(batch, blocks):
            if not block.strip():
                continue
            try:
                np.loadtxt(io.BytesIO(block), usecols=self._usecols, ndmin=2, dtype=float,
                           comments=None)
            except ValueError as exc:
                raise DumpCorruptError(self.filename, int(f), f"atom lines do not parse: {exc}",
                                       step=int(self.steps[f]),
                                       byte=int(self._offsets[f])) from None
        raise DumpCorruptError(self.filename, int(batch[0]), "atom lines do not parse")


def find_dump(run_dir, name: str):
    """`name` or `name`.gz in run_dir, or for the near-wall dump its binary form; or None."""
    run_dir = Path(run_dir)
    names = [name, name + ".gz"]
    if name == WALL_DUMP:
        names.append(WALL_DUMP_FILES["binary"])
    for candidate in (run_dir / n for n in names):
        if candidate.is_file():
            return candidate
    return None


# --------------------------------------------------------------------------------------------
# The analysis
# --------------------------------------------------------------------------------------------

def _positive(name, value, unit):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number > 0 {unit}, got {value!r}") from None
    if not (v > 0 and math.isfinite(v)):
        raise ValueError(f"{name} must be finite and > 0 {unit}, got {value!r}")
    return v


def _finite(name, value, unit):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a finite number [{unit}], got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number [{unit}], got {value!r}")
    return v


def _is_universe(obj) -> bool:
    try:
        from MDAnalysis import Universe
    except ImportError:  # pragma: no cover
        return False
    return isinstance(obj, Universe)


def still_water_wall_kernel_sum(kernel: str, h: float, dx: float, n_offsets: int = 16) -> float:
    """Kernel sum S = sum V W at a wall probe under still water on the run's square lattice.

    Fluid columns at x_wall - dx, x_wall - 2 dx, ... and rows every dx, V = dx^2; S depends
    slightly on the probe's height relative to the rows, so it is averaged over `n_offsets`
    offsets.  1/S is the alpha_cut that would make eq. (8) unbiased at the wall.
    """
    h = _positive("h", h, "m")
    dx = _positive("dx", dx, "m")
    R = support_radius(h)
    n = int(math.ceil(R / dx)) + 1
    cols = dx * np.arange(1, n + 1)
    rows = dx * np.arange(-n, n + 1)
    total = 0.0
    for s in (np.arange(n_offsets) + 0.5) / n_offsets:
        xx, yy = np.meshgrid(cols, rows + s * dx)
        total += float(np.sum(kernel_w(kernel, np.hypot(xx, yy), h, 2))) * dx * dx
    return total / n_offsets


class WallPressure(AnalysisBase):
    """Pressure on the wall x = x_wall at probe heights, per dump frame (module docstring).

    Parameters (SI units)
    ----------
    dump : path of the near-wall dump, a :class:`LammpsDump`, or an MDAnalysis Universe of a
        LAMMPS dump with a constant atom count read with ``additional_columns=['c_rho']``.
    x_wall : x of the wall face [m]; probes sit at (x_wall, probe_y).
    probe_y : probe heights [m], strictly increasing, at least one.
    rho0 [kg/m^3], c0 [m/s], gamma [1, 1 <= gamma <= 15]: Tait EOS (physics.tait_pressure).
    h : smoothing length [m]; both kernels have support 2h (LAMMPS cutoff).
    mass : particle mass [kg per m of depth in 2D].
    dt : time step [s]; frame time = step * dt.
    kernel : 'lucy' (the run's, default) or 'cubic' (eq. 2).
    alpha_cut : eq. (8) factor, 1 <= alpha_cut <= 4; 2 (default) compensates a support cut
        in half by a straight wall.
    g : gravity [m/s^2], 0 <= g < 100; only for the hydrostatic reference.
    wet_threshold : kernel sum below which a probe is dry, 0 < wet_threshold < 1 (0.2).
    y_swl : still-water level [m] for the hydrostatic reference (None: reference is NaN).
    y_wall_toe : moment arm origin [m] (default: the lowest probe).
    fluid_type : LAMMPS atom type of the fluid (1); other types in the dump are ignored.
        None reads no type column (trust the dump to hold fluid only; ~10% faster).
    flush_atoms : near-wall particles gathered before one vectorised evaluation (memory).
    """

    # Frames are independent: run(backend="multiprocessing", n_workers=2) splits them across
    # processes (each reopens the dump) and _get_aggregator stacks the per-frame arrays.
    _analysis_algorithm_is_parallelizable = True

    @classmethod
    def get_supported_backends(cls):
        return ("serial", "multiprocessing", "dask")

    def _get_aggregator(self):
        stack = {name: ResultsGroup.ndarray_hstack for name in ("step", "n_particles")}
        stack.update({name: ResultsGroup.ndarray_vstack
                      for name in ("kernel_sum", "n_neighbours", "sum_pvw")})
        return ResultsGroup(lookup=stack)

    def _compute(self, indexed_frames, verbose=None, *, progressbar_kwargs=None):
        super()._compute(indexed_frames, verbose=verbose, progressbar_kwargs=progressbar_kwargs)
        self._flush()  # the frames still pending when this part of the trajectory ends
        return self

    def __init__(self, dump, x_wall, probe_y, *, rho0, c0, h, mass, dt, gamma=7.0,
                 kernel="lucy", alpha_cut=2.0, g=STANDARD_GRAVITY, wet_threshold=0.2,
                 y_swl=None, y_wall_toe=None, fluid_type=FLUID, flush_atoms=200_000,
                 verbose=False):
        self.flush_atoms = int(flush_atoms)
        self.x_wall = _finite("x_wall", x_wall, "m")
        probe_y = np.asarray(probe_y, dtype=float)
        if probe_y.ndim != 1 or probe_y.size < 1:
            raise ValueError("probe_y must be a 1-D sequence of at least one height [m]")
        if not np.all(np.isfinite(probe_y)):
            raise ValueError("probe_y must hold finite heights [m]")
        if probe_y.size > 1 and not np.all(np.diff(probe_y) > 0):
            raise ValueError("probe_y must be strictly increasing [m]")
        self.probe_y = probe_y
        self.rho0 = _positive("rho0", rho0, "kg/m^3")
        self.c0 = _positive("c0", c0, "m/s")
        self.gamma = _finite("gamma", gamma, "1")
        if not 1.0 <= self.gamma <= 15.0:
            raise ValueError(f"gamma must lie in [1, 15], got {gamma!r}")
        self.h = _positive("h", h, "m")
        self.support = support_radius(self.h)
        self.mass = _positive("mass", mass, "kg/m")
        self.dt = _positive("dt", dt, "s")
        try:
            self.kernel = check_kernel_name(kernel)
        except ValueError:
            raise ValueError(f"kernel must be 'lucy' or 'cubic', got {kernel!r}") from None
        self.alpha_cut = _finite("alpha_cut", alpha_cut, "1")
        if not 1.0 <= self.alpha_cut <= 4.0:
            raise ValueError(f"alpha_cut must lie in [1, 4] (2 = half support), got {alpha_cut!r}")
        self.g = _finite("g", g, "m/s^2")
        if not 0.0 <= self.g < 100.0:
            raise ValueError(f"g must lie in [0, 100) m/s^2, got {g!r}")
        self.wet_threshold = _finite("wet_threshold", wet_threshold, "1")
        if not 0.0 < self.wet_threshold < 1.0:
            raise ValueError(f"wet_threshold must lie in (0, 1), got {wet_threshold!r}")
        self.dx = math.sqrt(self.mass / self.rho0)  # 2D: m = rho0 dx^2 per unit depth
        self.still_water_kernel_sum = still_water_wall_kernel_sum(self.kernel, self.h, self.dx)
        if self.wet_threshold >= self.still_water_kernel_sum:
            raise ValueError(
                f"wet_threshold must lie in (0, {self.still_water_kernel_sum:.3f}): a wall probe "
                f"under still water has kernel sum {self.still_water_kernel_sum:.3f} for "
                f"kernel={self.kernel!r}, h/dx = {self.h / self.dx:.3g}, so {wet_threshold!r} "
                f"would mark every probe dry (try about 0.8 x that value)")
        self.y_swl = None if y_swl is None else _finite("y_swl", y_swl, "m")
        self.y_wall_toe = (float(probe_y[0]) if y_wall_toe is None
                           else _finite("y_wall_toe", y_wall_toe, "m"))
        if fluid_type is not None and (not isinstance(fluid_type, (int, np.integer))
                                       or fluid_type < 1):
            raise ValueError(f"fluid_type must be a positive LAMMPS atom type or None, "
                             f"got {fluid_type!r}")
        self.fluid_type = fluid_type

        self._universe = None
        columns = ("x", "y", "c_rho") if fluid_type is None else ("type", "x", "y", "c_rho")
        if isinstance(dump, (str, os.PathLike)):
            trajectory = LammpsDump(dump, dt=self.dt, columns=columns)
        elif isinstance(dump, LammpsDump):
            trajectory = dump
            trajectory.set_columns(columns)
        elif _is_universe(dump):
            trajectory = self._setup_universe(dump)
        else:
            raise ValueError(f"dump must be a dump file path, a LammpsDump or an MDAnalysis "
                             f"Universe, got {type(dump).__name__}")
        super().__init__(trajectory, verbose=verbose)

    def _setup_universe(self, u):
        traj = u.trajectory
        filename = getattr(traj, "filename", None)
        if type(traj).__name__ != "DumpReader" or filename is None:
            raise ValueError("dump Universe must come from a LAMMPS dump (format='LAMMPSDUMP')")
        if "c_rho" not in traj.ts.data:
            raise ValueError("dump Universe must be read with additional_columns=['c_rho']")
        # MDAnalysis moves each frame's box lower corner to the origin: take the bounds from
        # the file and add them back in _single_frame.
        index = LammpsDump(filename, dt=self.dt, columns=())
        if index.n_frames < traj.n_frames:
            raise ValueError("dump Universe has more frames than its file's index")
        self._box_lo = index.box_lo
        self._types = np.asarray(u.atoms.types).astype(int)
        self._universe = u
        return traj

    # -- per frame -----------------------------------------------------------------------
    def _frame_arrays(self, ts):
        """(step, atom types or None, x, y, rho) of a frame, unfiltered, unshifted [m]."""
        if self._universe is None:
            kind = ts.data["type"] if self.fluid_type is not None else None
            return ts.step, kind, ts.data["x"], ts.data["y"], ts.data["c_rho"]
        lo = self._box_lo[ts.frame]
        pos = ts.positions.astype(float)
        rho = np.asarray(ts.data["c_rho"], dtype=float)
        return (int(ts.data["step"]), self._types, pos[:, 0] + lo[0], pos[:, 1] + lo[1], rho)

    def _prepare(self):
        nf, nz = self.n_frames, self.probe_y.size
        r = self.results
        r.step = np.zeros(nf, dtype=np.int64)
        r.n_particles = np.zeros(nf, dtype=np.int64)
        r.kernel_sum = np.zeros((nf, nz))
        r.n_neighbours = np.zeros((nf, nz), dtype=np.int64)
        r.sum_pvw = np.zeros((nf, nz))  # sum p V W [Pa], consumed by _conclude
        self._pending, self._pending_atoms = [], 0

    def _single_frame(self):
        # The frame's particles join a pending batch; _flush filters them and evaluates the
        # kernel sums of many frames with one set of numpy calls (per-frame numpy calls would
        # cost more than the arithmetic on frames of ~100 atoms).  Results do not depend on
        # the batching.
        i = self._frame_index
        step, kind, x, y, rho = self._frame_arrays(self._ts)
        self.results.step[i] = step
        if x.size:
            self._pending.append((i, self._ts.frame, kind, x, y, rho))
            self._pending_atoms += x.size
            if self._pending_atoms >= self.flush_atoms:
                self._flush()

    def _flush(self):
        """Kernel sums at all probes for the pending frames (vectorised over frames)."""
        if not self._pending:
            return
        pending, self._pending, self._pending_atoms = self._pending, [], 0
        nz, R = self.probe_y.size, self.support
        slots = np.array([f[0] for f in pending])
        sizes = np.array([f[3].size for f in pending])
        slot = np.repeat(np.arange(len(pending)), sizes)
        x = np.concatenate([f[3] for f in pending])
        y = np.concatenate([f[4] for f in pending])
        rho = np.concatenate([f[5] for f in pending])
        if self.fluid_type is not None:
            fluid = np.concatenate([f[2] for f in pending]) == self.fluid_type
            slot, x, y, rho = slot[fluid], x[fluid], y[fluid], rho[fluid]
        self.results.n_particles[slots] = np.bincount(slot, minlength=len(pending))
        bad = ~(rho > 0)
        if bad.any():
            first = pending[slot[np.argmax(bad)]]
            raise DumpCorruptError(getattr(self._trajectory, "filename", "dump"), first[1],
                                   "non-positive or NaN density in c_rho",
                                   step=int(self.results.step[first[0]]))
        near = np.abs(x - self.x_wall) < R
        slot, x, y, rho = slot[near], x[near], y[near], rho[near]
        # Each particle reaches the probes within the chord |y_j - y_k| < c_k of the support
        # circle, c_k = sqrt(R^2 - (x_wall - x_k)^2); probe_y is sorted, so two
        # searchsorted calls give every particle's probe range, with no sort of particles.
        ddx = self.x_wall - x
        chord = np.sqrt(np.maximum(R * R - ddx * ddx, 0.0))
        lo = np.searchsorted(self.probe_y, y - chord, "right")
        hi = np.searchsorted(self.probe_y, y + chord, "left")
        counts = np.maximum(hi - lo, 0)
        total = int(counts.sum())
        if total == 0:
            return
        k = np.repeat(np.arange(x.size), counts)  # particle of each pair
        j = np.arange(total) + np.repeat(lo - (np.cumsum(counts) - counts), counts)  # probe
        ddy = self.probe_y[j] - y[k]
        ddx = ddx[k]
        r = np.sqrt(ddx * ddx + ddy * ddy)
        w = kernel_w(self.kernel, r, self.h, 2)  # 0 outside the support
        volume = self.mass / rho  # per particle, then gathered per pair
        p_volume = tait_pressure(rho, self.rho0, self.c0, self.gamma) * volume
        row = slot[k] * nz + j  # (frame slot, probe) of each pair
        n = len(pending) * nz
        self.results.kernel_sum[slots] = np.bincount(
            row, weights=volume[k] * w, minlength=n).reshape(-1, nz)
        self.results.n_neighbours[slots] = np.bincount(
            row[r < R], minlength=n).reshape(-1, nz)
        self.results.sum_pvw[slots] = np.bincount(
            row, weights=p_volume[k] * w, minlength=n).reshape(-1, nz)

    # -- conclusion ----------------------------------------------------------------------
    def _conclude(self):
        from .results import wall_units

        if getattr(self, "_pending", None):
            self._flush()
        r = self.results
        sum_pvw = r.pop("sum_pvw")
        y = self.probe_y
        r.z = y.copy()
        r.time = r.step * self.dt
        ks = r.kernel_sum
        r.valid = (ks >= self.wet_threshold) & (r.n_neighbours > 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            shep = np.where(r.valid, sum_pvw / np.where(ks > 0, ks, 1.0), np.nan)
        alpha = np.where(r.valid, self.alpha_cut * sum_pvw, np.nan)
        r.pressure_shepard = shep
        r.pressure_alpha = alpha
        for name, p in (("shepard", shep), ("alpha", alpha)):
            wet = np.where(r.valid, p, 0.0)
            if y.size > 1:
                r[f"force_{name}"] = np.trapezoid(wet, y, axis=1)
                r[f"moment_{name}"] = np.trapezoid(wet * (y - self.y_wall_toe), y, axis=1)
            else:
                r[f"force_{name}"] = np.full(self.n_frames, np.nan)
                r[f"moment_{name}"] = np.full(self.n_frames, np.nan)
            peak, when = _peaks(p, r.valid, r.time)
            suffix = "" if name == "shepard" else "_alpha"
            r[f"peak_pressure{suffix}"] = peak
            r[f"peak_time{suffix}"] = when
        if self.y_swl is None:
            r.hydrostatic = np.full(y.size, np.nan)
        else:
            r.hydrostatic = self.rho0 * self.g * np.maximum(self.y_swl - y, 0.0)
        r.units = wall_units()
        r.parameters = {
            "x_wall": self.x_wall, "rho0": self.rho0, "c0": self.c0, "gamma": self.gamma,
            "h": self.h, "support": self.support, "mass": self.mass, "dt": self.dt,
            "kernel": self.kernel, "alpha_cut": self.alpha_cut, "g": self.g,
            "wet_threshold": self.wet_threshold, "y_swl": self.y_swl,
            "y_wall_toe": self.y_wall_toe,
            "fluid_type": self.fluid_type, "dx": self.dx,
            "still_water_kernel_sum": self.still_water_kernel_sum,
        }
        r.warnings = list(getattr(self._trajectory, "warnings", []))


def _peaks(p, valid, time):
    """Per-probe maximum of p over valid frames and its time (NaN where never valid)."""
    nz = p.shape[1]
    peak = np.full(nz, np.nan)
    when = np.full(nz, np.nan)
    if p.shape[0] == 0:
        return peak, when
    masked = np.where(valid, p, -np.inf)
    idx = np.argmax(masked, axis=0)
    any_valid = valid.any(axis=0)
    peak[any_valid] = masked[idx, np.arange(nz)][any_valid]
    when[any_valid] = time[idx][any_valid]
    return peak, when


# --------------------------------------------------------------------------------------------
# Run directory: paddle, free surface, reduce_run
# --------------------------------------------------------------------------------------------

def read_paddle(path):
    """paddle.dat (fix ave/time: step, time [s], x [m], v [m/s]) -> dict of arrays."""
    rows = []
    with open(path) as fh:
        for line in fh:
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            fields = s.split()
            if len(fields) < 4:
                raise ValueError(
                    f"{path}: expected 4 whitespace-separated columns (step time x v), got "
                    f"{s[:80]!r}; a fix ave/time 'format' without a leading space (e.g. "
                    f"'%.12g' instead of ' %.12g') runs the numbers together")
            rows.append([float(v) for v in fields[:4]])
    a = np.array(rows, dtype=float).reshape(-1, 4)
    return {"step": a[:, 0].astype(np.int64), "time": a[:, 1], "x_measured": a[:, 2],
            "v_measured": a[:, 3]}


def free_surface(dump, dx: float, x_wall: float, dt: float, fluid_type: int = FLUID,
                 h: float | None = None):
    """Free-surface elevation from a full-snapshot dump.

    Bins of width dx centred on x_wall - k dx (k = 0, 1, ... back to the box's lower x bound,
    so that the initial lattice columns sit at bin centres); in each bin and snapshot:
    eta, the highest fluid particle's y plus dx/2 (the top of its volume), spray included;
    eta_body, the same for the water body only, spray and sheets above it left out (body_top).
    NaN in empty bins. h: kernel smoothing length [m] (default 1.3 dx), the reach of body_top.
    Returns dict(time [s], step, x [m] bin centres ascending, eta and eta_body [m] shape
    [time, x]).
    """
    dx = _positive("dx", dx, "m")
    h = 1.3 * dx if h is None else _positive("h", h, "m")
    reader = dump if isinstance(dump, LammpsDump) else LammpsDump(dump, dt=dt)
    reader.set_columns(("type", "x", "y"))
    if reader.n_frames == 0:
        return {"time": np.zeros(0), "step": np.zeros(0, np.int64), "x": np.zeros(0),
                "eta": np.zeros((0, 0)), "eta_body": np.zeros((0, 0)),
                "warnings": list(reader.warnings)}
    nbins = int(math.floor((x_wall - reader.box_lo[:, 0].min()) / dx + 0.5)) + 1
    centres = x_wall - dx * np.arange(nbins)[::-1]
    eta = np.full((reader.n_frames, nbins), -np.inf)
    body = np.full((reader.n_frames, nbins), np.nan)
    for fr in reader:
        fluid = fr["type"] == fluid_type
        x, y = fr["x"][fluid], fr["y"][fluid]
        b = np.floor((x - (x_wall - (nbins - 0.5) * dx)) / dx).astype(np.int64)
        ok = (b >= 0) & (b < nbins)
        np.maximum.at(eta[fr.frame], b[ok], y[ok])
        body[fr.frame] = body_top(b[ok], y[ok], nbins, reach=2.0 * h)
    eta = np.where(np.isfinite(eta), eta + 0.5 * dx, np.nan)
    out = {"time": reader.times.astype(float), "step": reader.steps.copy(), "x": centres,
           "eta": eta, "eta_body": body + 0.5 * dx, "warnings": list(reader.warnings)}
    reader.close()
    return out


def body_top(b: np.ndarray, y: np.ndarray, nbins: int, reach: float, half: int = 1) -> np.ndarray:
    """Per bin, the highest y of the water body: the bin's highest particle below the top of
    what is reached from the lowest particle of its window (the bin and its `half` neighbours
    on either side: a bin one particle wide has gaps of 2h inside the water) by vertical
    steps of at most `reach` [m] (the kernel support 2h: particles farther apart do not
    interact), so that spray and sheets thrown above the water are left out. NaN for empty
    bins, and for bins whose particles all lie above their window's body.

    b: bin index of each particle (0 <= b < nbins); y: its height [m]."""
    b, y = np.asarray(b, np.int64), np.asarray(y, float)
    if b.size == 0:
        return np.full(nbins, np.nan)
    # the window of bin k: the particles of bins k - half .. k + half
    wb = np.concatenate([b + k for k in range(-half, half + 1)])
    wy = np.tile(y, 2 * half + 1)
    keep = (wb >= 0) & (wb < nbins)
    wb, wy = wb[keep], wy[keep]
    order = np.lexsort((wy, wb))
    wb, wy = wb[order], wy[order]
    first = np.r_[True, wb[1:] != wb[:-1]]
    gap = np.r_[False, (np.diff(wy) > reach) & ~first[1:]]
    # connected to the window's lowest particle: no gap between it and the particle
    piece = np.cumsum(gap)
    connected = piece == piece[np.flatnonzero(first)][np.cumsum(first) - 1]
    limit = np.full(nbins, -np.inf)
    np.maximum.at(limit, wb[connected], wy[connected])
    # the bin's own highest particle under the top of its window's body
    mine = y <= limit[b]
    top = np.full(nbins, -np.inf)
    np.maximum.at(top, b[mine], y[mine])
    return np.where(np.isfinite(top), top, np.nan)


PADDLE_GAP_BAND_DX = 4  # height of paddle_gap's bands / dx [-]
PADDLE_GAP_REACH = 1.0  # m: fluid farther than this in front of the paddle face is not counted


def paddle_gap(dump, dx: float, y_top: float, dt: float, *, band_dx: int = PADDLE_GAP_BAND_DX,
               reach: float = PADDLE_GAP_REACH, fluid_type: int = FLUID,
               paddle_type: int = PADDLE):
    """How far the water stands off the paddle face, per height band, from a snapshot dump.

    A piston that retreats faster than the water can follow leaves a gap at its face (the
    model has gauge pressure, no air, and a wall force that only repels): at paper resolution
    the paper's paddle (3 g) opens 0.14 m at mid-depth, and the returning paddle closes it in
    jets up its face (inputs/scenes/seawall_paper.toml, [guard]).  In each snapshot: x_paddle
    the mean x of the paddle's particles (type `paddle_type`; they move as one), and in each
    band [k b, (k + 1) b) of height b = band_dx dx from y = 0 to `y_top` the x of the nearest
    fluid particle in front of the face (x_paddle < x < x_paddle + reach) minus x_paddle:
    dx at rest (the fill's first column is dx in front of the face), more where the water has
    left the paddle.  NaN where the band holds no such fluid, and in a snapshot without
    paddle particles.  Returns dict(time [s], step, y [m] band centres, x_paddle [m],
    gap [m] shape [time, y], warnings).
    """
    dx = _positive("dx", dx, "m")
    y_top = _positive("y_top", y_top, "m")
    reach = _positive("reach", reach, "m")
    if int(band_dx) != band_dx or band_dx < 1:
        raise ValueError(f"band_dx must be an integer >= 1 (bands of band_dx dx), got {band_dx!r}")
    height = int(band_dx) * dx
    nb = max(1, int(math.ceil(y_top / height - 1e-9)))
    reader = dump if isinstance(dump, LammpsDump) else LammpsDump(dump, dt=dt)
    reader.set_columns(("type", "x", "y"))
    x_pad = np.full(reader.n_frames, np.nan)
    gap = np.full((reader.n_frames, nb), np.inf)
    for fr in reader:
        pad = fr["type"] == paddle_type
        if not pad.any():
            continue
        xp = x_pad[fr.frame] = float(np.mean(fr["x"][pad]))
        x, y = fr["x"], fr["y"]
        front = (fr["type"] == fluid_type) & (x > xp) & (x < xp + reach) & (y >= 0.0)
        b = np.floor(y[front] / height).astype(np.int64)
        ok = b < nb
        np.minimum.at(gap[fr.frame], b[ok], x[front][ok] - xp)
    out = {"time": reader.times.astype(float), "step": reader.steps.copy(),
           "y": height * (np.arange(nb) + 0.5), "x_paddle": x_pad,
           "gap": np.where(np.isfinite(gap), gap, np.nan), "warnings": list(reader.warnings)}
    reader.close()
    return out


_REQUIRED_DERIVED = ("rho0", "c0", "gamma", "g", "h", "mass", "dt", "x_wall", "y_wall_toe",
                     "y_swl", "probe_heights", "dx")


def load_run_json(run_dir):
    path = Path(run_dir) / RUN_JSON
    if not path.is_file():
        raise FileNotFoundError(f"no {RUN_JSON} in {run_dir}")
    with open(path) as fh:
        meta = json.load(fh)
    derived = meta.get("derived") or {}
    missing = [k for k in _REQUIRED_DERIVED if k not in derived]
    if missing:
        raise ValueError(f"{path}: 'derived' lacks {missing}")
    return meta


def reduce_run(run_dir, output=None, *, kernel=None, alpha_cut=2.0, wet_threshold=0.2,
               n_workers: int = 1, probe_offset: float = 0.0):
    """Reduce a run directory to results.h5 (or `output`) and return its path.

    Reads run.json, runs :class:`WallPressure` on dump.wall.lammpstrj(.gz), reads paddle.dat
    (if present), computes the free surface and, for a run with a paddle, the water's
    stand-off from the paddle face (:func:`paddle_gap`) from dump.snap.lammpstrj(.gz) (if
    present) and
    writes everything with :func:`seawall.results.write_results`.  kernel None: the run's
    own (run.json derived kernel, "lucy" for runs that predate it).  probe_offset [m] sets the
    probes back from the wall face into the fluid (x_wall - probe_offset): with the offset at
    least h the Shepard sum no longer sits on the near-wall particle layer (the alpha_cut
    estimator assumes a probe on the face, so it is not meaningful then; the file records the
    offset as root attribute ``probe_offset``).  n_workers > 1 splits the
    wall-dump frames over that many processes (MDAnalysis multiprocessing backend; identical
    results).  Truncated dumps lose only
    their last frame; the file's root attribute ``warnings_json`` lists what was dropped.
    A dump damaged before its last frame (a frame without all its atom lines, a malformed
    header, an unreadable atom line, a NaN density) is reduced up to the frame before the
    damage, written with a warning naming the file and the frame, and then
    :class:`DumpCorruptError` is raised (its ``results_path`` is the file written); damage in
    the very first frame raises before anything is written.
    """
    from . import results as res

    if not (math.isfinite(probe_offset) and probe_offset >= 0.0):
        raise ValueError(f"probe_offset = {probe_offset} m must be >= 0 (a set-back from the wall)")
    run_dir = Path(run_dir)
    meta = load_run_json(run_dir)
    d = meta["derived"]
    if kernel is None:
        kernel = d.get("kernel", "lucy")
    wall_path = find_dump(run_dir, WALL_DUMP)
    if wall_path is None:
        raise FileNotFoundError(f"no {WALL_DUMP}(.gz) in {run_dir}")
    warnings = []
    band = d.get("probe_band")
    if band is not None and float(band) < 2.0 * float(d["h"]):
        warnings.append(f"probe_band {band} m is narrower than the kernel support "
                        f"{2 * float(d['h'])} m: wall sums miss particles")
    if band is not None and probe_offset + 2.0 * float(d["h"]) > float(band) + 1e-12:
        warnings.append(f"probe_offset {probe_offset} m + support 2h reaches beyond the dump "
                        f"band {band} m: sums miss particles (widen output.probe_band)")
    def wall_pressure(reader):
        if reader.n_frames == 0 and reader.corrupt is not None:
            raise reader.corrupt  # no frame before the damaged one
        wp = WallPressure(reader, d["x_wall"] - probe_offset, d["probe_heights"],
                          rho0=d["rho0"], c0=d["c0"], gamma=d["gamma"], h=d["h"],
                          mass=d["mass"], dt=d["dt"], g=d["g"], kernel=kernel,
                          alpha_cut=alpha_cut, wet_threshold=wet_threshold, y_swl=d["y_swl"],
                          y_wall_toe=d["y_wall_toe"])
        if n_workers > 1 and wp._trajectory.n_frames >= n_workers:
            wp.run(backend="multiprocessing", n_workers=int(n_workers))
        else:
            wp.run()
        return wp

    wp, corrupt = _good_frames(wall_path, d["dt"], wall_pressure)
    warnings += wp.results.warnings
    wp._trajectory.close()

    paddle = None
    pad_path = run_dir / PADDLE_DAT
    if pad_path.is_file():
        paddle = read_paddle(pad_path)
        law = d.get("paddle")
        if law:
            paddle["x_commanded"] = paddle_position(
                paddle["time"], law["x0"], law["amplitude"], law["lam"], law["omega"],
                law.get("t_start", 0.0))
        else:
            paddle["x_commanded"] = np.full(paddle["time"].shape, np.nan)
            warnings.append("paddle.dat present but run.json has no paddle law")

    surface = None
    snap_path = find_dump(run_dir, SNAP_DUMP)
    snap_corrupt = None
    if snap_path is not None:
        surface, snap_corrupt = _good_frames(
            snap_path, d["dt"], lambda reader: free_surface(reader, d["dx"], d["x_wall"], d["dt"],
                                        h=d.get("h")))
        warnings += surface.pop("warnings")

    gap = None
    if snap_path is not None and d.get("paddle"):
        gap, gap_corrupt = _good_frames(
            snap_path, d["dt"], lambda reader: paddle_gap(reader, d["dx"], d["y_swl"], d["dt"]))
        warnings += gap.pop("warnings")
        snap_corrupt = snap_corrupt or gap_corrupt

    gauges = None
    gauge_path = find_dump(run_dir, GAUGE_DUMP)
    gauge_corrupt = None
    gauge_x = meta.get("scene", {}).get("output", {}).get("gauges")
    if gauge_path is not None and gauge_x:
        from .gauges import gauge_elevation  # noqa: PLC0415 - gauges imports this module

        gauges, gauge_corrupt = _good_frames(
            gauge_path, d["dt"], lambda reader: gauge_elevation(
                reader, gauge_x, h=d["h"], mass=d["mass"], y_swl=d["y_swl"], dt=d["dt"],
                kernel=kernel, dx=d["dx"]))
        warnings += gauges.pop("warnings")

    out = Path(output) if output is not None else run_dir / RESULTS_H5
    attrs = dict(wp.results.parameters)
    attrs["wall_dump"] = wall_path.name
    attrs["probe_offset"] = float(probe_offset)
    attrs["n_frames"] = int(wp.n_frames)
    res.write_results(out, wall=wp.results, paddle=paddle, surface=surface, gauges=gauges,
                      paddle_gap=gap,
                      scene=meta.get("scene", {}), run_versions=meta.get("versions", {}),
                      attrs=attrs, warnings=warnings)
    for err, kept in ((corrupt, int(wp.n_frames)),
                      (snap_corrupt, len(surface["time"]) if surface else 0),
                      (gauge_corrupt, len(gauges["time"]) if gauges else 0)):
        if err is not None:
            saved = DumpCorruptError(err.filename, err.frame, f"{err.reason}; the {kept} frames "
                                     f"before it are reduced and saved in {out}",
                                     step=err.step, byte=err.byte)
            saved.results_path = out
            raise saved from err
    return out


def _good_frames(path, dt, reduce):
    """reduce(LammpsDump of `path`) over the frames before the first damaged one.

    Returns (what reduce returned, the DumpCorruptError of the damaged frame or None).  A frame
    found damaged only while reading (an atom line that does not parse, a NaN density) makes
    a second pass over the frames before it."""
    reader = LammpsDump(path, dt=dt, columns=(), on_corrupt="stop")
    try:
        return reduce(reader), reader.corrupt
    except DumpCorruptError as err:
        reader.close()
        if err.frame == 0:
            raise
        reader = LammpsDump(path, dt=dt, columns=(), on_corrupt="stop")
        reader.keep_frames(err.frame, f"{err}; the {err.frame} frames before it are kept")
        return reduce(reader), err
