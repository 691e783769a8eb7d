"""The C parser of text-dump atom lines (``_dumpparse.c``, built by ``make setup`` into
``_dumpparse.so`` next to this module), loaded with ctypes.

:func:`parse_frames` fills a float table from the atom lines of consecutive frames in one
call, about ten times as fast as ``numpy.loadtxt`` on LAMMPS' ``%.9g`` fields, with the same
doubles: both convert each field to the correctly rounded double (the C source says how).
It only parses: any line it does not take (another field count, a field that is not a plain
decimal number, a frame with another number of lines) makes it return False, and
:class:`seawall.io.dump.LammpsDump` then parses that batch with loadtxt as before, which
decides what the line means (a damaged frame, nan, ...). Without the library (not built, or
``SEAWALL_DUMP_PARSER=numpy`` in the environment) :func:`available` is False and loadtxt
parses everything.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from seawall.io.native import NativeLibrary

LIBRARY = Path(__file__).with_name("_dumpparse.so")
ENV = "SEAWALL_DUMP_PARSER"
"""``SEAWALL_DUMP_PARSER=numpy``: parse with numpy.loadtxt only (the reference path)."""


def _declare(lib) -> None:
    """The prototypes of the library's functions."""
    fn = lib.sw_parse_frames
    i64p = ctypes.POINTER(ctypes.c_int64)
    fn.argtypes = [ctypes.c_char_p, i64p, i64p, i64p, ctypes.c_int64, ctypes.c_int,
                   ctypes.POINTER(ctypes.c_int), ctypes.c_int, ctypes.POINTER(ctypes.c_double)]
    fn.restype = ctypes.c_int64


_LIB = NativeLibrary(LIBRARY, ENV, _declare)
_load = _LIB.load
available = _LIB.available
"""True if the C parser is built and not switched off."""
reset = _LIB.reset
"""Look for the library (and at the switch) again at the next call."""


def column_map(nfields: int, usecols) -> np.ndarray | None:
    """Field index -> output column (-1: skipped) for the file columns `usecols` in output
    order; None if a field is asked for twice (left to loadtxt)."""
    colmap = np.full(nfields, -1, dtype=np.intc)
    for i, c in enumerate(usecols):
        if not 0 <= c < nfields or colmap[c] >= 0:
            return None
        colmap[c] = i
    return colmap


def parse_frames(raw: bytes, starts, ends, counts, nfields: int, colmap: np.ndarray,
                 out: np.ndarray) -> bool:
    """Parse the atom lines raw[starts[f]:ends[f]] (counts[f] lines of nfields fields each)
    of consecutive frames into the rows of `out` (C-contiguous float64, sum(counts) x
    ncols, ncols = the columns colmap maps to). True if every line parsed; False (out then
    partly written) if one did not, or without the library."""
    lib = _load()
    if lib is None:
        return False
    starts = np.ascontiguousarray(starts, dtype=np.int64)
    ends = np.ascontiguousarray(ends, dtype=np.int64)
    counts = np.ascontiguousarray(counts, dtype=np.int64)
    if (out.dtype != np.float64 or not out.flags.c_contiguous or out.ndim != 2
            or out.shape[0] != int(counts.sum()) or len(starts) != len(counts)
            or len(ends) != len(counts) or colmap.dtype != np.intc or len(colmap) != nfields
            or int(colmap.max(initial=-1)) >= out.shape[1]
            or (len(starts) and (starts.min() < 0 or ends.max() > len(raw)
                                 or np.any(ends < starts)))):
        raise ValueError("parse_frames: inconsistent offsets, counts or output table")
    i64p = ctypes.POINTER(ctypes.c_int64)
    failed = lib.sw_parse_frames(
        raw, starts.ctypes.data_as(i64p), ends.ctypes.data_as(i64p),
        counts.ctypes.data_as(i64p), len(counts), int(nfields),
        colmap.ctypes.data_as(ctypes.POINTER(ctypes.c_int)), out.shape[1],
        out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    return failed == 0
