"""seawall.run.pipeline.Progress: the progress line a run prints from LAMMPS' thermo output."""
import io

import pytest

from seawall.run import pipeline


def _feed(monkeypatch, progress, lines):
    """Feed (wall time [s], line) pairs to `progress` with a fake clock."""
    now = [0.0]
    monkeypatch.setattr(pipeline.time, "perf_counter", lambda: now[0])
    for wall, line in lines:
        now[0] = wall
        progress(line)


def _header():
    return "   Step          Time          Atoms"


@pytest.mark.parametrize("t0", [0.0, 15.0])
def test_eta_comes_from_the_simulated_time_made_since_the_first_line(monkeypatch, t0):
    # 1 s of simulated time per 100 s of wall time from t0 (a resumed run starts at t0 = 15 s):
    # 40 - (t0 + 2) simulated seconds are left, i.e. (38 - t0) * 100 s.
    out = io.StringIO()
    progress = pipeline.Progress(40.0, stream=out, every=0.0)
    _feed(monkeypatch, progress, [
        (0.0, _header()),
        (0.0, f"  1000 {t0:.3f} 72847"),
        (200.0, f"  3000 {t0 + 2:.3f} 72847"),
    ])
    words = out.getvalue().split()
    assert words[words.index("steps/s") - 1] == "10"
    assert float(words[words.index("ETA") + 1]) == pytest.approx((38.0 - t0) * 100 / 60, abs=0.05)


def test_lines_that_are_not_thermo_rows_are_skipped(monkeypatch):
    out = io.StringIO()
    progress = pipeline.Progress(40.0, stream=out, every=0.0)
    _feed(monkeypatch, progress, [
        (0.0, "WARNING: something"),
        (0.0, _header()),
        (0.0, "  0 0.0 100"),
        (1.0, "  ERROR: not a row"),
        (2.0, "Loop time of 2 on 2 procs"),
        (3.0, "  10 0.1 100"),
    ])
    assert out.getvalue() == ""
