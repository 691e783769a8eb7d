"""The C loops of WallPressure's kernel sums (``_wallsums.c``, built by ``make setup`` into
``_wallsums.so`` next to this module), loaded with ctypes.

:func:`wall_select` picks a batch's fluid and wall particles near the wall (and counts the
fluid, finds a bad density) in one pass over the reader's table; :func:`wall_sums_lucy` adds
every particle-probe pair of the Lucy kernel into the kernel sum, neighbour count and
sum p V W of its (frame, probe) in one pass, with the operations of
:meth:`seawall.reduce.wall_pressure.WallPressure`'s numpy code in the same order (the C
source says which), so the same doubles. Without the library (not built, or
``SEAWALL_WALL_SUMS=numpy`` in the environment) :func:`available` is False and WallPressure
computes the sums with numpy, as it does for the other kernels.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from seawall.io.native import NativeLibrary

LIBRARY = Path(__file__).with_name("_wallsums.so")
ENV = "SEAWALL_WALL_SUMS"
"""``SEAWALL_WALL_SUMS=numpy``: WallPressure's numpy code only (the reference path)."""


def _declare(lib) -> None:
    """The prototypes of the library's functions."""
    d, i64 = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int64)
    fn = lib.sw_wall_sums_lucy
    fn.argtypes = [ctypes.c_int64, i64, d, d, d, d, ctypes.c_int64, d, ctypes.c_double,
                   ctypes.c_double, ctypes.c_double, ctypes.c_double, d, i64, d]
    fn.restype = None
    fn = lib.sw_wall_select
    fn.argtypes = [ctypes.c_int64, i64, d, ctypes.c_int64, ctypes.c_int64, ctypes.c_int64,
                   ctypes.c_int64, ctypes.c_int64, ctypes.c_double, ctypes.c_int,
                   ctypes.c_double, ctypes.c_double, ctypes.c_double, i64, i64, d, d, d, i64,
                   i64, d, d, d, i64]
    fn.restype = ctypes.c_int64


_LIB = NativeLibrary(LIBRARY, ENV, _declare)
_load = _LIB.load
available = _LIB.available
"""True if the C loop is built and not switched off."""
reset = _LIB.reset
"""Look for the library (and at the switch) again at the next call."""


def _f64(a) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64)


def wall_sums_lucy(slot, x, y, volume, p_volume, probe_y, *, x_wall: float, support: float,
                   norm: float, kernel_sum: np.ndarray, n_neighbours: np.ndarray | None,
                   sum_pvw: np.ndarray) -> None:
    """Add the pairs of particles (frame slot, x, y, V, p V) and probes probe_y (sorted) into
    kernel_sum, n_neighbours (None: no count) and sum_pvw (C-contiguous, frames x probes:
    float64, int64, float64) for the Lucy kernel with support radius `support` (the pair
    range R too) and normalisation `norm`.
    RuntimeError without the library."""
    lib = _load()
    if lib is None:
        raise RuntimeError(f"{LIBRARY} is not loaded")
    slot = np.ascontiguousarray(slot, dtype=np.int64)
    x, y, volume, p_volume, probe_y = map(_f64, (x, y, volume, p_volume, probe_y))
    n, nz = len(slot), len(probe_y)
    shape = kernel_sum.shape
    outs = [kernel_sum, sum_pvw] + ([] if n_neighbours is None else [n_neighbours])
    if (any(len(a) != n for a in (x, y, volume, p_volume)) or len(shape) != 2
            or shape[1] != nz or any(a.shape != shape for a in outs)
            or kernel_sum.dtype != np.float64 or sum_pvw.dtype != np.float64
            or (n_neighbours is not None and n_neighbours.dtype != np.int64)
            or not all(a.flags.c_contiguous for a in outs)
            or (n and (slot.min() < 0 or slot.max() >= shape[0]))):
        raise ValueError("wall_sums_lucy: inconsistent arrays")
    d, i64 = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int64)
    nn = None if n_neighbours is None else n_neighbours.ctypes.data_as(i64)
    lib.sw_wall_sums_lucy(n, slot.ctypes.data_as(i64), x.ctypes.data_as(d), y.ctypes.data_as(d),
                          volume.ctypes.data_as(d), p_volume.ctypes.data_as(d), nz,
                          probe_y.ctypes.data_as(d), float(x_wall), float(support), float(support),
                          float(norm), kernel_sum.ctypes.data_as(d), nn,
                          sum_pvw.ctypes.data_as(d))


def wall_select(sizes, table: np.ndarray, *, itype: int | None, ix: int, iy: int, irho: int,
                fluid_type: float, wall_type: float | None, x_wall: float, support: float):
    """The fluid (column itype == fluid_type; itype None: every atom) and the wall particles
    (== wall_type; None: none) of a batch whose atoms are the rows of `table` (C-contiguous
    float64), sizes[f] of them in frame f after frame f - 1's: (n_particles, bad, fluid,
    wall) with n_particles the fluid atoms per frame and bad the first row of any type whose
    density is not > 0: None if none, then fluid and wall are (slot, x, y, rho) of their atoms
    with |x - x_wall| < support, in order, slot their frame (wall None without wall_type);
    else the other three are None.
    RuntimeError without the library."""
    lib = _load()
    if lib is None:
        raise RuntimeError(f"{LIBRARY} is not loaded")
    sizes = np.ascontiguousarray(sizes, dtype=np.int64)
    if (table.dtype != np.float64 or table.ndim != 2 or not table.flags.c_contiguous
            or int(sizes.sum()) != table.shape[0] or (len(sizes) and sizes.min() < 0)
            or not all(c is None or 0 <= c < table.shape[1] for c in (itype, ix, iy, irho))
            or (wall_type is not None and itype is None)):
        raise ValueError("wall_select: inconsistent table, sizes or columns")
    n = table.shape[0]
    n_particles = np.zeros(len(sizes), dtype=np.int64)
    kinds = [(np.empty(n, dtype=np.int64), np.empty(n), np.empty(n), np.empty(n))
             for _ in range(2)]
    counts = np.zeros(2, dtype=np.int64)
    d, i64 = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int64)
    args = []
    for k, (slot, x, y, rho) in enumerate(kinds):
        args += [slot.ctypes.data_as(i64), x.ctypes.data_as(d), y.ctypes.data_as(d),
                 rho.ctypes.data_as(d), counts[k:].ctypes.data_as(i64)]
    bad = lib.sw_wall_select(len(sizes), sizes.ctypes.data_as(i64), table.ctypes.data_as(d),
                             table.shape[1], -1 if itype is None else itype, ix, iy, irho,
                             float(fluid_type), wall_type is not None,
                             0.0 if wall_type is None else float(wall_type), float(x_wall),
                             float(support), n_particles.ctypes.data_as(i64), *args)
    if bad < 0:
        return n_particles, int(-bad - 1), None, None
    fluid, wall = (tuple(a[:m] for a in kind) for kind, m in zip(kinds, counts.tolist()))
    return n_particles, None, fluid, (None if wall_type is None else wall)
