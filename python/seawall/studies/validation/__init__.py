"""Validation against experiments and theory: `seawall validate [--size ci|full]`.

Cases (each a scene file that models only what it needs):
  hydrostatic   tank at rest, wall pressure vs rho0 g (H - z), kinetic energy decay
  front         dam break, surge front x/a vs T = t sqrt(2g/a) against Martin & Moyce (1952)
  p1            dam break (Zhou 1999 / Buchner 2002), wall pressure P1 against Buchner
  flume         piston wavemaker: wave height at 1, 2, 3 wavelengths vs the Biesel target
  goda_wall     non-breaking regular wave on the 1:20 slope: wall pressure vs Goda (2000)
  goda          our Goda (2000) implementation against published check values
  absorption    the absorbing paddle's reflection coefficient for a wave group coming back
  sea_state     JONSWAP on the paper's seawall: Hm0 and Tp of the incident waves at the toe
  calibration   the same sea state without the seawall (flat flume, damping zone at the end)
  overtopping   mean overtopping of a vertical wall vs EurOtop, non-impulsive and impulsive

Every wall-pressure metric is reported for several estimators: the paper's eq. (8) with
alpha_cut at the wall face, and the Shepard estimator on the face and set back from it by h
and 2h (the near-wall particle layer carries an alternating pressure, so a probe on the face
reads it; set back, the kernel averages several layers). The report is Markdown with PNGs, the
reduced HDF5 of every run sits in its run directory.

One module a case family (hydrostatic, dambreak, flume, goda), what they share in common;
the metrics against experiments are seawall.studies.metrics'. A new case is a function
(size, out_dir) -> CaseReport in one of them, or a new module, registered in CASES.
"""

from __future__ import annotations

import json
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from seawall.studies.harness import CaseReport, Metric
from seawall.studies.report import Markdown, case_section
from seawall.studies.validation.absorption import absorption
from seawall.studies.validation.common import SIZES, case_scene, check_scenes, scene_file
from seawall.studies.validation.dambreak import dambreak_front, dambreak_p1
from seawall.studies.validation.flume import flume
from seawall.studies.validation.goda import goda_reference, goda_wall
from seawall.studies.validation.hydrostatic import hydrostatic
from seawall.studies.validation.overtopping import overtopping
from seawall.studies.validation.sea_state import calibration, sea_state

__all__ = ["CASES", "EARLIER_NOTE", "SIZES", "CaseReport", "Metric", "case_scene", "scene_file",
           "validate", "write_report"]

CASES = {"hydrostatic": hydrostatic, "front": dambreak_front, "p1": dambreak_p1,
         "flume": flume, "goda_wall": goda_wall, "absorption": absorption,
         "sea_state": sea_state, "calibration": calibration, "overtopping": overtopping}


def write_report(reports: list[CaseReport], path: Path, size: str,
                 scheme: str | None = None, changes: Mapping[str, Any] | None = None) -> Path:
    """The validation report: a section a case (seawall.studies.report.case_section)."""
    sets = _set_options(changes)
    option = (f" --scheme {scheme}" if scheme else "") + "".join(f" --set {x}" for x in sets)
    title = (f"size `{size}`" + (f", scheme `{scheme}`" if scheme else "")
             + "".join(f", `{x}`" for x in sets))
    doc = Markdown(f"# Validation report ({title})", "",
                   f"Regenerate: `seawall validate --size {size}{option}`.", "")
    for rep in reports:
        case_section(doc, rep)
    return doc.write(path)


EARLIER_NOTE = "(from an earlier `seawall validate` call into this directory)"


def _set_options(changes: Mapping[str, Any] | None) -> list[str]:
    """The changes as `--set` options would give them, FIELD=VALUE, sorted."""
    word = {True: "true", False: "false", None: "none"}
    return sorted(f"{k}={word[v] if v is None or isinstance(v, bool) else v}"
                  for k, v in (changes or {}).items())


def _summary(rep: CaseReport) -> dict:
    return {"title": rep.title, "scene": rep.scene, "dx": rep.dx, "particles": rep.particles,
            "wall_time_s": rep.wall_time, "metrics": [m.__dict__ for m in rep.metrics],
            "notes": rep.notes, "figures": [Path(f).name for f in rep.figures]}


def _from_summary(name: str, entry: dict, out_dir: Path) -> CaseReport | None:
    """A CaseReport of an earlier call's summary.json entry (None if that entry predates
    the title/scene/figures fields or a figure is gone)."""
    if not {"title", "scene", "figures"} <= set(entry):
        return None
    figures = [out_dir / f for f in entry["figures"]]
    if not all(f.is_file() for f in figures):
        return None
    return CaseReport(name, entry["title"], entry["scene"], entry["dx"], entry["particles"],
                      entry["wall_time_s"], [Metric(**m) for m in entry["metrics"]], figures,
                      notes=list(entry["notes"]))


def validate(size: str = "ci", out_dir: Path | str = "runs/validation",
             cases: tuple[str, ...] = tuple(CASES), *,
             scheme: str | None = None, ranks: int | None = None,
             changes: Mapping[str, Any] | None = None) -> tuple[Path, list[CaseReport]]:
    """Run the cases at `size` with `scheme` on `ranks` MPI ranks (None: each scene's own)
    and `changes` to every case's scene (Scene.replace keys, `--set`; applied after the
    size's dx and t_end), write report.md + PNGs + summary.json into out_dir (the numbers do
    not depend on `ranks` beyond round-off: tests/run/test_mpi_consistency.py).

    Cases not run by this call but in out_dir's summary.json from an earlier call at the same
    size, scheme and changes stay in the report (marked as such): a full-size report can be
    built case by case."""
    if size not in SIZES:
        raise ValueError(f"size = {size!r} must be one of {sorted(SIZES)}")
    unknown = [c for c in cases if c not in CASES]
    if unknown:
        raise ValueError(f"unknown validation case(s) {unknown}; known: {sorted(CASES)}")
    check_scenes(cases, size, scheme=scheme, ranks=ranks, changes=changes)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    earlier = {}
    summary_path = out_dir / "summary.json"
    if summary_path.is_file():
        old = json.loads(summary_path.read_text())
        if (old.get("_size"), old.get("_scheme"), old.get("_set", [])) == (
                size, scheme, _set_options(changes)):
            earlier = {k: v for k, v in old.items() if k in CASES}
    reports = {}
    for name in CASES:
        if name in cases:
            start = time.perf_counter()
            rep = CASES[name](size, out_dir, scheme=scheme, ranks=ranks, changes=changes)
            rep.wall_time = time.perf_counter() - start
        elif name in earlier:
            rep = _from_summary(name, earlier[name], out_dir)
            if rep is None:
                continue
            if EARLIER_NOTE not in rep.notes:
                rep.notes.append(EARLIER_NOTE)
        else:
            continue
        reports[name] = rep
    reports = list(reports.values()) + [goda_reference()]
    summary = {"_size": size, "_scheme": scheme, "_set": _set_options(changes),
               **{r.name: _summary(r) for r in reports}}
    summary_path.write_text(json.dumps(summary, indent=2) + "\n")
    return write_report(reports, out_dir / "report.md", size, scheme, changes), reports
