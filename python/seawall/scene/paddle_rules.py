"""The rules of a scene's [paddle] (validate.py runs them): :func:`section` in pass 2 (one
form, its fields and their ranges), :func:`series` and :func:`absorption` in pass 3 (a table
form's motion; absorb's band against dx and the flume)."""

from __future__ import annotations

import numpy as np

from seawall.scene import paddle as forms
from seawall.scene.checks import Checks, depth_paddle

__all__ = ["section", "series", "absorption"]


def section(c: Checks) -> None:
    """One form of the paddle (scene.paddle.FORM_FIELDS), its fields and their ranges."""
    if not c.has_paddle:
        return
    v = c.val.get
    own = forms.FORM_FIELDS[c.form]
    given = lambda n: v(f"paddle.{n}") is not None  # noqa: E731
    marker = next((n for n in forms.MARKERS.get(c.form, ("amplitude",)) if given(n)),
                  forms.MARKERS.get(c.form, ("amplitude",))[0])
    how = ("(the paddle forms: amplitude, omega, lam (eq. 6); wave_height, period, lam "
           "(regular); Hs, Tp (JONSWAP); series_file (a record))")
    for n in sorted({f for fs in forms.FORM_FIELDS.values() for f in fs} - set(own)):
        if given(n):
            c.add(f"paddle.{n}", v(f"paddle.{n}"), f"must not be given with paddle.{marker} "
                  f"(the {c.form} form) {how}")
    required = {"eq6": ("amplitude", "omega", "lam"), "regular": ("wave_height", "period", "lam"),
                "jonswap": ("Hs", "Tp", "seed"), "series": ("series_file",)}[c.form]
    for n in required:
        if f"paddle.{n}" in c.val and not given(n):
            c.add(f"paddle.{n}", None, f"required with paddle.{marker} (the {c.form} form) {how}")
    unit = {"amplitude": "m (no paddle: omit [paddle])", "omega": "rad/s",
            "wave_height": "m", "period": "s", "Hs": "m", "Tp": "s", "duration": "s"}
    for n in ("amplitude", "omega", "wave_height", "period", "Hs", "Tp", "duration"):
        if n in own:
            c.check(f"paddle.{n}", lambda n=n: v(f"paddle.{n}") is None or v(f"paddle.{n}") > 0,
                    f"must be > 0 {unit[n]}")
    if "lam" in own:
        c.check("paddle.lam", lambda: v("paddle.lam") is None or v("paddle.lam") < 0.0,
                "must be < 0 1/s: eq. (6)'s ramp 1 - exp(lambda t) must settle (> 0 grows "
                "without bound; = 0 is 0 forever, the paddle would never move)")
    c.check("paddle.jonswap_gamma",
            lambda: v("paddle.jonswap_gamma") is None or 1.0 <= v("paddle.jonswap_gamma") <= 7.0,
            "must be in [1, 7] (JONSWAP's peak enhancement; 1 is Pierson-Moskowitz, Goda's "
            "normalisation is fitted over [1, 7])")
    c.check("paddle.seed", lambda: v("paddle.seed") is None or v("paddle.seed") >= 0,
            "must be >= 0 (numpy default_rng)")
    c.check("paddle.n_components",
            lambda: v("paddle.n_components") is None or 1 <= v("paddle.n_components") <= 4096,
            "must be in [1, 4096]")
    c.check("paddle.ramp", lambda: v("paddle.ramp") is None or v("paddle.ramp") >= 0.0,
            "must be >= 0 s")
    c.check("paddle.t_start", lambda: v("paddle.t_start") >= 0.0, "must be >= 0 s")
    for n, what, unit in (("absorb_band", "is the band of paddle.absorb", "m"),
                          ("absorb_drift", "corrects paddle.absorb's drift", "s")):
        f = f"paddle.{n}"
        c.check(f, lambda f=f: v(f) is None or v("paddle.absorb") is True,
                f"{what}: give it only with paddle.absorb = true")
        c.check(f, lambda f=f: v(f) is None or v(f) > 0.0, f"must be > 0 {unit}")
    c.check("paddle.absorb", lambda: not (v("paddle.absorb") and c.form == "series"
                                          and v("paddle.series_kind") != "elevation"),
            "needs the target elevation at the paddle, which a series of displacements does "
            "not give: use series_kind = \"elevation\", or absorb = false", "paddle.series_kind")


def series(c: Checks) -> None:
    """A table form's motion: computable (a readable record), starting at rest, its ramp
    inside it; its largest |displacement| becomes the amplitude of the tank rules."""
    if not c.has_paddle or c.form not in forms.TABLE_FORMS:
        return
    v = c.val.get
    deps = ("geometry.x0", "geometry.slope", "geometry.x_toe", "geometry.ds", "geometry.L",
            "fluid.g", "time.t_end", "paddle.t_start", *(f"paddle.{n}" for n in
                                                         forms.FORM_FIELDS[c.form]))
    if any(n in c.bad or n not in c.val for n in deps):
        return
    field = "paddle.Hs" if c.form == "jonswap" else "paddle.series_file"
    try:
        series = forms.paddle_series(c.paddle, depth_paddle(v), v("fluid.g"), v("time.t_end"))
    except (ValueError, ArithmeticError) as err:
        bad = "paddle.ramp" if "ramp" in str(err) else field
        c.add(bad, v(bad), f"gives no paddle motion: {err}")
        c.bad.add(field)  # the tank rules need the motion
        return
    if abs(series.x[0]) > forms.START_TOLERANCE:
        c.add(field, v(field), f"the displacement starts at {series.x[0]:.6g} m: it must start "
              f"at 0 (the paddle at rest at geometry.x0); taper it with paddle.ramp > 0")
        return
    c.stroke = float(np.abs(series.x).max())


def absorption(c: Checks) -> None:
    """absorb's band: wide against dx (the measured elevation is a sum over the particles in
    it), its two bands (2 absorb_band) well inside the flume."""
    if not c.has_paddle:
        return
    v = c.val.get
    c.check("paddle.absorb_band", lambda: v("paddle.absorb_band") is None
            or 2.0 * v("resolution.dx") <= v("paddle.absorb_band") <= 0.25 * v("geometry.L"),
            f"must be in [2 resolution.dx, geometry.L / 4] = [{2.0 * (v('resolution.dx') or 0):g}"
            f", {0.25 * (v('geometry.L') or 0):g}] m (the two bands reach 2 absorb_band)",
            "resolution.dx", "geometry.L")
