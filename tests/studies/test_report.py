"""The report writer: Markdown tables, a case's section, CSV of dataclass rows."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import pytest

from seawall.studies import report as R
from seawall.studies.harness import CaseReport, Metric


def test_table_lines():
    assert R.table(["a", "b"], [["1", ""], [2, "x"]]) == [
        "| a | b |", "| --- | --- |", "| 1 |  |", "| 2 | x |"]


def test_case_section(tmp_path):
    rep = CaseReport("p1", "Dam break P1", "dambreak_buchner.toml", 0.02, 1000, 12.3,
                     [Metric("rise error", 4.5678, "%", "within 5 %", True),
                      Metric("plateau", 20, "%", "within 15 %", False), Metric("a / dx", 40, "-")],
                     [tmp_path / "p1_buchner.png"], notes=["a note"])
    text = R.case_section(R.Markdown(), rep).text()
    assert text.splitlines() == [
        "## Dam break P1", "",
        "scene `dambreak_buchner.toml`, dx = 0.02 m, 1000 particles, wall time 12 s (run + "
        "reductions)", "",
        "| metric | value | target | met |", "| --- | --- | --- | --- |",
        "| rise error | 4.568 % | within 5 % | yes |",
        "| plateau | 20 % | within 15 % | **no** |",
        "| a / dx | 40 - |  |  |", "",
        "- a note", "![p1_buchner](p1_buchner.png)", ""]
    assert R.Markdown("# T").write(tmp_path / "r.md").read_text() == "# T\n"


def test_pct():
    assert R.pct(0.12345) == "12.3 %" and R.pct(math.nan) == "-"


@dataclass
class _Rec:
    name: str
    n: int
    x: float


def test_csv_round_trip(tmp_path):
    rows = [_Rec("a", 1, 1 / 3), _Rec("b", 2, math.nan)]
    path = R.write_csv(tmp_path / "r.csv", rows, float_format=".6g")
    assert path.read_text().splitlines() == ["name,n,x", "a,1,0.333333", "b,2,nan"]
    back = R.read_csv(path, _Rec)
    assert back[0] == _Rec("a", 1, 0.333333) and math.isnan(back[1].x)
    assert R.write_csv(tmp_path / "e.csv", [], cls=_Rec).read_text().strip() == "name,n,x"
    R.write_csv(tmp_path / "full.csv", rows)
    assert R.read_csv(tmp_path / "full.csv", _Rec)[0].x == 1 / 3  # repr: exact
    Path(tmp_path / "bad.csv").write_text("name,x\na,1\n")
    with pytest.raises(ValueError, match=r"missing columns \['n'\]"):
        R.read_csv(tmp_path / "bad.csv", _Rec)
