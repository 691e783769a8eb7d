"""`seawall validate`: a report built case by case (the ci cases themselves:
test_validate_*.py, one file per case so that the suite's workers share them)."""

from __future__ import annotations

import json

import pytest


def test_a_later_call_keeps_the_cases_it_does_not_rerun(tmp_path, monkeypatch):
    """validate(cases=...) into a directory keeps the other cases of the same size from
    summary.json (a full report built case by case); another size starts afresh."""
    from seawall.studies import validation as val
    from seawall.studies.harness import CaseReport, Metric

    def fake(name, value):
        def case(size, out_dir, scheme=None, ranks=None, changes=None):
            fig = out_dir / f"{name}.png"
            fig.write_bytes(b"png")
            return CaseReport(name, f"{name} title", f"{name}.toml", 0.1, 10, 1.0,
                              [Metric("err", value, "%", "< 3 %", value < 3)], [fig])
        return case

    monkeypatch.setattr(val, "CASES", {"a": fake("a", 1.0), "b": fake("b", 5.0)})
    val.validate("ci", tmp_path, ("a",))
    monkeypatch.setitem(val.CASES, "b", fake("b", 7.0))
    report, reports = val.validate("ci", tmp_path, ("b",))
    assert [r.name for r in reports] == ["a", "b", "goda"]
    assert reports[0].metrics[0].value == 1.0 and val.EARLIER_NOTE in reports[0].notes
    text = report.read_text()
    assert "a title" in text and "| err | 7 % | < 3 % | **no** |" in text
    val.validate("ci", tmp_path, ("b",))  # a third call: the note is not repeated
    assert json.loads((tmp_path / "summary.json").read_text())["a"]["notes"].count(
        val.EARLIER_NOTE) == 1
    _, reports = val.validate("full", tmp_path, ("b",))
    assert [r.name for r in reports] == ["b", "goda"]


def test_set_reaches_every_case_and_keeps_reports_apart(tmp_path, monkeypatch):
    """validate(changes=...) hands every case its changes; the report says how to get it
    again, and a call with other changes does not keep the cases of this one."""
    from seawall.studies import validation as val
    from seawall.studies.harness import CaseReport

    seen = []

    def case(size, out_dir, scheme=None, ranks=None, changes=None):
        seen.append(changes)
        return CaseReport("a", "a title", "a.toml", 0.1, 10, 1.0)

    monkeypatch.setattr(val, "CASES", {"a": case, "b": case})
    changes = {"paddle.absorb": False, "paddle.absorb_drift": None}
    report, _ = val.validate("ci", tmp_path, ("a",), changes=changes)
    assert seen == [changes]
    assert ("`seawall validate --size ci --set paddle.absorb=false --set "
            "paddle.absorb_drift=none`") in report.read_text()
    _, reports = val.validate("ci", tmp_path, ("b",))
    assert [r.name for r in reports] == ["a", "goda"]  # b's run only: no a from the other set
    assert val.EARLIER_NOTE not in reports[0].notes


def test_case_scene_applies_the_changes_after_the_size():
    from seawall.studies.validation.common import SIZES, case_scene

    scene = case_scene("calibration", "ci",
                       changes={"paddle.absorb": False, "paddle.absorb_drift": None,
                                "damping.rate": 3.0})
    assert scene.resolution.dx == SIZES["ci"]["calibration"][0]
    assert scene.paddle.absorb is False and scene.paddle.absorb_drift is None
    assert scene.damping.rate == 3.0


def test_every_case_names_its_scenes():
    from seawall.studies import validation as val
    from seawall.studies.validation.common import CASE_SCENES, SIZES, scene_file

    assert set(CASE_SCENES) == set(val.CASES)
    parts = [p for ps in CASE_SCENES.values() for p in ps]
    for size in SIZES.values():
        assert sorted(parts) == sorted(size)
    assert all(scene_file(n).is_file() for ps in CASE_SCENES.values() for n in ps.values())


def test_a_bad_change_for_a_later_case_stops_before_the_first_runs(tmp_path, monkeypatch):
    """--set damping.rate=500 is out of range for calibration's zone: the error comes before
    hydrostatic (asked first) has run, and names the field and the range."""
    from seawall.scene import SceneError
    from seawall.studies import validation as val

    ran = []
    monkeypatch.setitem(val.CASES, "hydrostatic", lambda *a, **k: ran.append(a))
    with pytest.raises(SceneError, match=r"damping.rate = 500.*\(0, 100\]"):
        val.validate("ci", tmp_path, ("hydrostatic", "calibration"),
                     changes={"damping.rate": 500.0})
    assert ran == [] and not (tmp_path / "summary.json").exists()
