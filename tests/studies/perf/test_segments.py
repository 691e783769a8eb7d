"""The bench's inputs: a copy of wave.in (and its include parts) with tuning lines changed."""

from __future__ import annotations

from pathlib import Path

import pytest

from seawall.run.pipeline import wave_input
from seawall.studies import perf as P


def _lines(main: Path) -> list[str]:
    """The lines of an input and of its include parts (the folder <stem>/ beside it: inputs/wave/
    beside inputs/wave.in, wave/ beside a copy), in that order."""
    parts = main.parent / "wave"
    files = [main] + (sorted(parts.rglob("*.in")) if parts.is_dir() else [])
    return [line for f in files for line in f.read_text().splitlines()]


def test_tuned_input_changes_one_line_each(tmp_path):
    base = _lines(wave_input())
    out = P.tuned_input(tmp_path / "w.in", skin=0.3, neigh_every=5, balance_every=100)
    new = _lines(out)
    changed = [(a, b) for a, b in zip(base, new) if a != b]
    assert len(base) == len(new) and len(changed) == 3
    assert sorted(b for _, b in changed) == sorted([
        "neighbor     $(0.3*v_h) bin", "neigh_modify every 5 delay 0 check yes",
        'if "${balance} == 1" then "fix balance all balance 100 1.1 rcb"'])
    assert P.tuned_input(tmp_path / "same.in").read_text() == wave_input().read_text()
    assert _lines(tmp_path / "same.in") == base
    with pytest.raises(ValueError, match="unknown tuning option 'cutoff'"):
        P.tuned_input(tmp_path / "x.in", cutoff=2)
    with pytest.raises(ValueError, match="skin must be a number > 0"):
        P.tuned_input(tmp_path / "x.in", skin=0)


def test_every_tuning_option_applies_to_wave_in(tmp_path):
    for name, (tune, _) in P.TUNING.items():
        P.tuned_input(tmp_path / "w.in", **tune)  # raises if wave.in lacks the line


def test_tuned_input_finds_the_line_in_an_include_part(tmp_path):
    """wave.in split into include parts (wave/*.in): the line is changed in the part's copy,
    the sources stay as they are; a line no copied file holds (or two hold) is refused."""
    src = tmp_path / "src"
    (src / "wave").mkdir(parents=True)
    (src / "wave.in").write_text("include wave/neighbours.in\nrun ${run_steps}\n")
    (src / "wave" / "neighbours.in").write_text("neighbor     $(0.2*v_h) bin\n"
                                                "neigh_modify every 1 delay 0 check yes\n")
    out = P.tuned_input(tmp_path / "run" / "wave.in", source=src / "wave.in", skin=0.3)
    assert out.read_text() == (src / "wave.in").read_text()
    assert (tmp_path / "run" / "wave" / "neighbours.in").read_text() == (
        "neighbor     $(0.3*v_h) bin\nneigh_modify every 1 delay 0 check yes\n")
    assert "0.2*v_h" in (src / "wave" / "neighbours.in").read_text()
    with pytest.raises(ValueError, match="no single line 'then \"fix balance all balance 1000"):
        P.tuned_input(tmp_path / "run2" / "wave.in", source=src / "wave.in", balance_every=100)
    (src / "wave" / "again.in").write_text("neigh_modify every 1 delay 0 check yes\n")
    with pytest.raises(ValueError, match="no single line 'neigh_modify every 1"):
        P.tuned_input(tmp_path / "run3" / "wave.in", source=src / "wave.in", neigh_every=2)
