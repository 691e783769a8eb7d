"""The report writer of every study: Markdown built line by line, its tables, the metric table
of :class:`~seawall.studies.harness.CaseReport`, and CSV files of dataclass rows.

    doc = Markdown("# Title", "")
    doc.table(["metric", "value"], [[m.name, f"{m.value:.4g}"] for m in metrics])
    doc.write(path)
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterable, Sequence
from dataclasses import asdict, fields
from pathlib import Path

from seawall.studies.harness import CaseReport, Metric

__all__ = ["METRIC_HEADER", "Markdown", "case_section", "met", "metric_cells", "pct",
           "read_csv", "table", "write_csv"]


def table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    """A Markdown table's lines: the header, the rule, one line a row (cells as given)."""
    line = lambda cells: "| " + " | ".join(str(c) for c in cells) + " |"  # noqa: E731
    return [line(header), line(["---"] * len(header))] + [line(r) for r in rows]


class Markdown:
    """A Markdown document, built line by line (:meth:`add`, :meth:`table`), ending in one
    newline."""

    def __init__(self, *lines: str):
        self.lines = list(lines)

    def add(self, *lines: str) -> Markdown:
        self.lines += lines
        return self

    def table(self, header: Sequence[str], rows: Iterable[Sequence[str]]) -> Markdown:
        self.lines += table(header, rows)
        return self

    def bullets(self, items: Iterable[str]) -> Markdown:
        self.lines += [f"- {item}" for item in items]
        return self

    def images(self, paths: Iterable[Path | str]) -> Markdown:
        """An image link a figure, by file name (the report sits beside its PNGs)."""
        self.lines += [f"![{Path(p).stem}]({Path(p).name})" for p in paths]
        return self

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"

    def write(self, path: Path | str) -> Path:
        path = Path(path)
        path.write_text(self.text())
        return path


# --------------------------------------------------------------------------------------------
# metrics
# --------------------------------------------------------------------------------------------

METRIC_HEADER = ("metric", "value", "target", "met")


def met(passed: bool | None) -> str:
    """A metric's "met" cell: empty without a target, yes, or a bold no."""
    return "" if passed is None else ("yes" if passed else "**no**")


def metric_cells(m: Metric) -> list[str]:
    """A metric's cells under METRIC_HEADER."""
    return [m.name, f"{m.value:.4g} {m.unit}", m.target, met(m.passed)]


def case_section(doc: Markdown, rep: CaseReport) -> Markdown:
    """A case's section: heading, facts (scene, dx, particles, wall time), metric table,
    notes and figures."""
    facts = [f"scene `{rep.scene}`"]
    if rep.dx is not None:
        facts.append(f"dx = {rep.dx:g} m")
    if rep.particles is not None:
        facts.append(f"{rep.particles} particles")
    if rep.wall_time is not None:
        facts.append(f"wall time {rep.wall_time:.0f} s (run + reductions)")
    doc.add(f"## {rep.title}", "", ", ".join(facts), "")
    doc.table(METRIC_HEADER, (metric_cells(m) for m in rep.metrics)).add("")
    return doc.bullets(rep.notes).images(rep.figures).add("")


def pct(v: float) -> str:
    """A fraction as a percentage with 3 significant digits; "-" for NaN."""
    return "-" if not math.isfinite(v) else f"{100 * v:.3g} %"


# --------------------------------------------------------------------------------------------
# CSV files of dataclass rows
# --------------------------------------------------------------------------------------------

def write_csv(path: Path | str, rows: Sequence, *, cls: type | None = None,
              float_format: str | None = None) -> Path:
    """One CSV row a dataclass instance (columns: the fields of `cls`, default the first
    row's class); floats as `float_format` (e.g. ".6g"), or as Python prints them."""
    path = Path(path)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=[f.name for f in fields(cls or rows[0])])
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (format(v, float_format) if float_format and isinstance(v, float)
                                 else v) for k, v in asdict(r).items()})
    return path


def read_csv(path: Path | str, cls: type) -> list:
    """The rows of a CSV written by :func:`write_csv` as `cls` instances (each field's type:
    int, str, else float); ValueError naming the columns a file lacks."""
    types = {f.name: f.type for f in fields(cls)}
    out = []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in types if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: missing columns {missing}")
        for rec in reader:
            kw = {}
            for k, v in rec.items():
                t = types[k]
                kw[k] = int(v) if t in ("int", int) else v if t in ("str", str) else float(v)
            out.append(cls(**kw))
    return out
