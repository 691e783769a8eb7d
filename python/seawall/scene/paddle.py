"""The forms of a scene's [paddle] and the displacement table fix wave/paddle reads.

:func:`paddle_form` tells the form from the fields given (sections.PaddleLaw), FORM_FIELDS
lists each form's own fields, :func:`settings` resolves a table form's defaults and
:func:`paddle_series` computes its motion (seawall.model.paddle_series) at the still-water
depth at the paddle. An eq6 or regular paddle with active absorption runs from a table of
its law (:func:`law_series`: absorption needs the target elevation, the table's third
column, as the absorber reads it: :func:`absorber_target`); :func:`uses_table` tells whether
a scene's paddle has a table. validate.py checks the forms with these, run/ writes the
table.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from seawall.model import paddle_series as ps
from seawall.model import waves
from seawall.model.absorber import band_reading
from seawall.model.paddle import paddle_position, paddle_velocity
from seawall.model.physics import STANDARD_GRAVITY
from seawall.scene import geometry

if TYPE_CHECKING:  # pragma: no cover
    from seawall.scene.config import Scene
    from seawall.scene.sections import PaddleLaw

__all__ = ["FORMS", "FORM_FIELDS", "TABLE_FORMS", "paddle_form", "settings", "read_series_file",
           "paddle_series", "scene_series", "law", "law_series", "absorbs", "uses_table",
           "absorb_band", "absorber_target"]

FORM_FIELDS: dict[str, tuple[str, ...]] = {
    "eq6": ("amplitude", "omega", "lam"),
    "regular": ("wave_height", "period", "lam"),
    "jonswap": ("Hs", "Tp", "jonswap_gamma", "duration", "seed", "n_components", "ramp"),
    "series": ("series_file", "series_kind", "ramp"),
}
"""Each form's own fields (t_start belongs to every form)."""
FORMS = tuple(FORM_FIELDS)
TABLE_FORMS = ("jonswap", "series")
"""The forms that drive fix wave/paddle with a table file."""
MARKERS = {"jonswap": ("Hs", "Tp"), "series": ("series_file", "series_kind"),
           "regular": ("wave_height", "period")}
"""A field of these given selects the form; none of them: eq6."""

DEFAULT_GAMMA = 3.3
"""JONSWAP's mean peak enhancement factor (Hasselmann et al. 1973)."""
DEFAULT_COMPONENTS = 256
DEFAULT_RAMP_PERIODS = 2.0
"""jonswap: the default taper is this many peak periods."""
START_TOLERANCE = 1e-6
"""m: a series form's displacement must start within this of 0 (the paddle at rest at x0)."""


def paddle_form(p: PaddleLaw | Any) -> str:
    """"eq6", "regular", "jonswap" or "series": the first form in MARKERS with a field given."""
    for form, fields in MARKERS.items():
        if any(getattr(p, n, None) is not None for n in fields):
            return form
    return "eq6"


def absorbs(p: PaddleLaw | None) -> bool:
    """True if the paddle absorbs the waves coming back to it (paddle.absorb)."""
    return p is not None and bool(p.absorb)


def uses_table(p: PaddleLaw | None) -> bool:
    """True if fix wave/paddle runs the paddle from a table: a jonswap or series form, or any
    form with absorption (which needs the target elevation of the table's third column)."""
    return p is not None and (paddle_form(p) in TABLE_FORMS or absorbs(p))


def absorb_band(scene: Scene) -> float:
    """Width [m] of absorb's elevation band: paddle.absorb_band, default half the still-water
    depth at the paddle, at least 4 dx (short against the waves a piston makes well, kh <~ 2,
    so that the band average is the elevation at the face; long against dx, so that a
    particle crossing its edge moves the measured elevation by dx^2 / width only)."""
    p = scene.paddle
    if p is not None and p.absorb_band is not None:
        return float(p.absorb_band)
    depth = float(geometry.still_water_depth(scene, scene.geometry.x0))
    return max(0.5 * depth, 4.0 * scene.resolution.dx)


def law(p: PaddleLaw, depth: float, g: float = STANDARD_GRAVITY) -> tuple[float, float]:
    """(A [m], omega [rad/s]) of eq. (6) for an eq6 or regular paddle: as given, or from the
    target waves: omega = 2 pi / T, A = S / 2 with the Biesel stroke S at the still-water
    depth [m] at the paddle (waves.piston_stroke)."""
    if p.wave_height is None:
        return float(p.amplitude), float(p.omega)
    stroke = waves.piston_stroke(p.wave_height, p.period, depth, g)
    return 0.5 * stroke, 2.0 * math.pi / p.period


def law_series(p: PaddleLaw, depth: float, g: float = STANDARD_GRAVITY,
               duration: float = 0.0) -> ps.PaddleSeries:
    """An eq6 or regular paddle's law as a table over duration [s] from t_start, and the
    elevation it makes at the paddle by linear theory, in phase with the paddle velocity:
    eta = (H/S)(kh) v_p / omega (Biesel at the depth [m] at the paddle, k from the
    dispersion relation at omega), so the ramp of eq. (6) is in it too."""
    A, omega = law(p, depth, g)
    k = waves.wavenumber(2.0 * math.pi / omega, depth, g)
    n = max(2, math.ceil(duration * omega / (2.0 * math.pi) * ps.SAMPLES_PER_PERIOD) + 1)
    t = np.linspace(0.0, duration, n)
    x = paddle_position(t, 0.0, A, p.lam, omega)
    v = paddle_velocity(t, A, p.lam, omega)
    return ps.PaddleSeries(t=t, x=x, eta=waves.piston_height_to_stroke(k, depth) * v / omega)


def settings(p: PaddleLaw, t_end: float) -> dict[str, Any]:
    """A table form's parameters with the defaults filled in (JSON-able, SI): the record of
    run.json's paddle.  t_end [s] is the run's end (for the default duration)."""
    form = paddle_form(p)
    if form == "jonswap":
        return dict(form=form, Hs=p.Hs, Tp=p.Tp,
                    gamma=DEFAULT_GAMMA if p.jonswap_gamma is None else p.jonswap_gamma,
                    duration=(t_end - p.t_start) if p.duration is None else p.duration,
                    seed=p.seed,
                    n_components=DEFAULT_COMPONENTS if p.n_components is None else p.n_components,
                    ramp=DEFAULT_RAMP_PERIODS * p.Tp if p.ramp is None else p.ramp,
                    t_start=p.t_start)
    if form == "series":
        return dict(form=form, series_file=p.series_file,
                    series_kind=p.series_kind or "displacement",
                    ramp=0.0 if p.ramp is None else p.ramp, t_start=p.t_start)
    raise ValueError(f"paddle form {form!r} has no table")


def read_series_file(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], value [m]) of a two-column text record ('#' comments); ValueError naming
    the file and the problem."""
    path = Path(path)
    try:
        data = np.loadtxt(path, comments="#", ndmin=2, dtype=float)
    except OSError as err:
        raise ValueError(f"cannot read {path}: {err.strerror or err}") from None
    except ValueError as err:
        raise ValueError(f"{path} is not a table of numbers: {err}") from None
    if data.shape[1] != 2:
        raise ValueError(f"{path} has {data.shape[1]} columns; it needs 2, time [s] and "
                         "displacement or elevation [m]")
    ps.check_series(data[:, 0], data[:, 1], str(path))
    return data[:, 0], data[:, 1]


@functools.lru_cache(maxsize=16)
def _series(p: PaddleLaw, depth: float, g: float, t_end: float, stamp: float) -> ps.PaddleSeries:
    s = settings(p, t_end)
    if s["form"] == "jonswap":
        return ps.jonswap_series(Hs=s["Hs"], Tp=s["Tp"], gamma=s["gamma"],
                                 duration=s["duration"], seed=s["seed"],
                                 n_components=s["n_components"], ramp=s["ramp"], depth=depth,
                                 g=g)
    t, y = read_series_file(s["series_file"])
    if s["series_kind"] == "elevation":
        return ps.elevation_series(t, y, ramp=s["ramp"], depth=depth, g=g)
    return ps.displacement_series(t, y, ramp=s["ramp"])


def paddle_series(p: PaddleLaw, depth: float, g: float = STANDARD_GRAVITY,
                  t_end: float = math.inf) -> ps.PaddleSeries:
    """The motion of a table form (t [s] from t_start, x [m] from x0, eta [m]) at the
    still-water depth [m] at the paddle; ValueError for a bad record.  Cached (a record by
    its path and modification time)."""
    stamp = 0.0
    if paddle_form(p) == "series":
        try:
            stamp = Path(p.series_file).stat().st_mtime
        except OSError:
            stamp = -1.0
    return _series(p, float(depth), float(g), float(t_end), stamp)


def absorber_target(scene: Scene) -> np.ndarray:
    """The table's third column of an absorbing paddle [m]: the target elevation at the face
    (scene_series' eta) as the absorber's two bands read it (seawall.model.absorber.
    band_reading), so that the absorber answers only to what differs from the target."""
    series = scene_series(scene)
    depth = float(geometry.still_water_depth(scene, scene.geometry.x0))
    return band_reading(series.t, series.eta, w=absorb_band(scene), depth=depth,
                        g=scene.fluid.g)


def scene_series(scene: Scene) -> ps.PaddleSeries:
    """The table of a scene whose paddle :func:`uses_table`: :func:`paddle_series` of a table
    form, :func:`law_series` over the run (t_end - t_start) of an eq6 or regular one."""
    p = scene.paddle
    depth = float(geometry.still_water_depth(scene, scene.geometry.x0))
    if paddle_form(p) in TABLE_FORMS:
        return paddle_series(p, depth, scene.fluid.g, scene.time.t_end)
    return law_series(p, depth, scene.fluid.g, scene.time.t_end - p.t_start)
