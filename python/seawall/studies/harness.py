"""The study harness: the parts every study is built of.

- :class:`Metric`: one named number with its unit and, where there is one, its target;
- :class:`CaseReport`: what a case (a validation case, a VOF referee run, one scene of the
  SPH-vs-VOF comparison) reports: its metrics, figures and notes, and what it ran;
- :func:`run_case` -> :class:`Outcome`: one scene run in which a stop by the run guard (or a
  LAMMPS failure) is a result with its cause, not a crash (the sweeps' cells and points);
- :func:`running_mean`: the NaN-aware running mean of a time series.

The Markdown, CSV and table writer they report through is :mod:`seawall.studies.report`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seawall.run.guards import GuardError, parse_guard
from seawall.run.lammps import LammpsError
from seawall.scene import Scene

__all__ = ["CaseReport", "Metric", "Outcome", "run_case", "running_mean", "scene_changes"]


@dataclass(frozen=True)
class Metric:
    """One measured number.

    Attributes
    ----------
    name : str
        What it is, as the report's table shows it.
    value : float
        The number, in `unit`.
    unit : str
        Its unit ("%", "m", "kPa", "-" for a ratio).
    target : str
        The target as text (e.g. "<= 5 %"); empty: reported, no target.
    passed : bool or None
        Whether the target is met; None without a target.
    """
    name: str
    value: float
    unit: str
    target: str = ""
    passed: bool | None = None

    def __post_init__(self):
        object.__setattr__(self, "value", float(self.value))
        if self.passed is not None:
            object.__setattr__(self, "passed", bool(self.passed))


@dataclass
class CaseReport:
    """A case's report, filled in as the case runs.

    Attributes
    ----------
    name : str
        The case's key (summary files, the command line).
    title : str
        Its heading in the report.
    scene : str
        The scene file it ran ("(no run)" for a check without one).
    dx : float or None
        Particle spacing (or VOF cell) [m].
    particles : int or None
        Particles (or cells).
    wall_time : float or None
        Wall time of the case [s].
    metrics, figures, notes : list
        Its :class:`Metric` rows, PNG paths and remarks, in report order.
    run_dir : Path or None
        Where it ran.
    """
    name: str
    title: str
    scene: str
    dx: float | None = None
    particles: int | None = None
    wall_time: float | None = None  # s
    metrics: list[Metric] = field(default_factory=list)
    figures: list[Path] = field(default_factory=list)
    run_dir: Path | None = None
    notes: list[str] = field(default_factory=list)

    def add(self, name: str, value: float, unit: str, target: str = "",
            passed: bool | None = None) -> Metric:
        """Append a :class:`Metric` and return it."""
        metric = Metric(name, value, unit, target, passed)
        self.metrics.append(metric)
        return metric

    def values(self) -> dict[str, float]:
        """{metric name: value}, in report order."""
        return {m.name: m.value for m in self.metrics}

    def units(self) -> dict[str, str]:
        """{metric name: unit}, in report order."""
        return {m.name: m.unit for m in self.metrics}


@dataclass(frozen=True)
class Outcome:
    """How one run of a scene ended (:func:`run_case`).

    Attributes
    ----------
    status : str
        "ok", the run guard's stop cause ("speed", "noise", ...), or "error".
    t_reached : float
        Simulated time reached [s]: the scene's t_end, when the guard stopped the run, or
        NaN for an error without a guard message.
    detail : str
        The guard's detail, or the first line of the error (at most 200 characters).
    wall_time : float
        Wall time of the run [s].
    """
    status: str
    t_reached: float
    detail: str
    wall_time: float

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def run_case(scene: Scene, run_dir: Path | str) -> Outcome:
    """Run `scene` in `run_dir` (on the scene's run.ranks) with seawall.run.pipeline.run_scene;
    a stop by the run guard or a failed LAMMPS call is returned as the :class:`Outcome`."""
    from seawall.run.pipeline import run_scene

    status, detail, t_reached = "ok", "", float(scene.time.t_end)
    start = time.perf_counter()
    try:
        run_scene(scene, run_dir, overwrite=True)  # a study reruns into its own folders
    except GuardError as err:
        status, detail, t_reached = err.stop.cause, err.stop.detail, err.stop.time
    except LammpsError as err:
        stop = parse_guard(err.log_tail)
        status = stop.cause if stop else "error"
        t_reached = stop.time if stop else math.nan
        detail = str(err).splitlines()[0][:200]
    return Outcome(status, t_reached, detail, time.perf_counter() - start)


def running_mean(t: np.ndarray, p: np.ndarray, width: float, *, full_windows: bool = False,
                 min_finite: float = 0.5) -> np.ndarray:
    """Running mean of `p` over `width` [s] along axis 0, NaN-aware.

    Parameters
    ----------
    t : array [n]
        Sample times [s], evenly spaced (the window is round(width / median step) samples).
    p : array [n, ...]
        The series; NaN marks a missing (dry) sample.
    width : float
        Window length [s].
    full_windows : bool
        False: one value per sample, the windows centred on it and cut at the ends. True: only
        the windows that lie wholly inside the series (n - window + 1 values).
    min_finite : float
        Each value is the mean of the finite samples in its window, NaN where fewer than this
        fraction of the window's length is finite (1: any NaN in the window gives NaN).

    Returns
    -------
    array
        The running mean, in the unit of `p`.
    """
    n = max(1, int(round(width / float(np.median(np.diff(t))))))
    kernel = np.ones(n)
    wet = np.isfinite(p)
    mode = "valid" if full_windows else "same"
    conv = lambda a: np.apply_along_axis(  # noqa: E731
        lambda c: np.convolve(c, kernel, mode=mode), 0, a)
    count, total = conv(wet.astype(float)), conv(np.where(wet, p, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count >= min_finite * n, total / count, np.nan)


def scene_changes(items) -> dict[str, int | float | str | bool | None]:
    """``FIELD=VALUE`` strings (a study script's or `seawall validate`'s --set) ->
    Scene.replace changes; a value that reads as an integer is an int (run.ranks=1), as
    another number a float, true / false a bool, none None (the field's default)."""
    words = {"true": True, "false": False, "none": None}
    changes: dict[str, int | float | str | bool | None] = {}
    for item in items:
        field_name, _, value = item.partition("=")
        if value.lower() in words:
            changes[field_name] = words[value.lower()]
            continue
        for kind in (int, float, str):
            try:
                changes[field_name] = kind(value)
                break
            except ValueError:
                continue
    return changes
