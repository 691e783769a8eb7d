"""The LAMMPS dump file formats: frame headers (text and binary), box lines, opening a plain,
gzip or binary dump, and :class:`DumpCorruptError` for a damaged frame.  The reader that
indexes and reads frames is :mod:`seawall.io.dump`."""

from __future__ import annotations

import gzip
import re
import struct
from pathlib import Path

from seawall.errors import DamagedFile

_KEY = b"ITEM: TIMESTEP"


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


class DumpCorruptError(DamagedFile):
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
