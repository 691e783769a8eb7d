"""The trade study's tests: `row`, a factory of synthetic Rows (a 1000-particle point with the
given errors set)."""

from __future__ import annotations

import pytest

from seawall.studies import tradeoff as T


def _row(case="front", H=40.0, kernel="lucy", h=1.3, cfl=0.1, mach=0.1, cpu=10.0, status="ok",
         **err) -> T.Row:
    dx = 0.6 / H
    r = T.Row(case, H, dx, h, kernel, cfl, mach, 0.4, 1000, status, 0.4, "", cpu, cpu, 100,
              1e6, 50.0, cpu, 100.0, 6.0, 0.1)
    for k, v in err.items():
        setattr(r, k, v)
    return r


@pytest.fixture
def row():
    """row(case="front", H=40.0, kernel="lucy", h=1.3, cfl=0.1, mach=0.1, cpu=10.0,
    status="ok", **errors) -> T.Row."""
    return _row
