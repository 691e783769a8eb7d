"""The rules a scene must keep: :func:`validate` lists every problem of a constructed Scene.

Three passes, in this order (so that one mistake gives one message, not a cascade):

1. :func:`_types`: every field present (unless optional) and of its kind (sections.py's
   field metadata); a field that fails is marked bad and no later rule looks at it.
2. one function per section for the rules of its own fields (``_geometry`` ... ``_guard``).
3. the cross-field rules (``_tank`` ... ``_rates``); each names the fields it depends on and
   is skipped when one of them is bad.  Their order matters: a field a cross rule marks bad
   is not used by the rules after it.

Every problem names the field by its dotted TOML name, its value and the rule it breaks.  A new
field's rule goes into its section's function; a rule between sections into pass 3.  The
[paddle] rules live in paddle_rules.py, the state and shared lengths in checks.py.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from seawall.model import physics, waves
from seawall.scene import paddle as forms
from seawall.scene import paddle_rules
from seawall.scene.checks import Checks as _Checks
from seawall.scene.checks import depth_paddle as _depth_paddle
from seawall.scene.checks import fmt as _fmt
from seawall.scene.checks import x_wall as _x_wall
from seawall.scene.checks import y_bed_wall as _y_bed_wall
from seawall.scene.checks import y_swl as _y_swl
from seawall.scene.problems import Problem
from seawall.scene.schemes import SCHEMES
from seawall.scene.sections import MACH_MAX, OPTIONAL_SECTIONS, SECTIONS, TAIT_GAMMA, TOP_KEYS

__all__ = ["validate"]


def validate(s) -> list[Problem]:
    """Every problem of a constructed scene (a :class:`seawall.scene.Scene`), in a stable
    order; empty if it is valid."""
    c = _Checks()
    _types(c, s)
    for section_rules in (_geometry, _fluid, _resolution, paddle_rules.section, _walls,
                          _damping, _time, _output, _run, _guard, _scheme):
        section_rules(c)
    for cross_rules in (paddle_rules.series, _tank, _probes, _zone, _levels, _spacing, _rates,
                        paddle_rules.absorption):
        cross_rules(c)
    return c.problems


# ---- pass 1: presence and kind ---------------------------------------------------------------

def _type_ok(kind: str, v: Any) -> str | None:
    """None if v fits kind, else the rule text."""
    if v is None and _optional(kind):
        return None
    if kind.startswith(("choice:", "choice?:")):
        choices = kind.split(":", 1)[1].split("|")
        return None if v in choices else f"must be one of {', '.join(map(repr, choices))}"
    if kind in ("int", "int?"):
        if type(v) is int:
            return None
        return "must be an integer"
    if kind == "bool?":
        return None if isinstance(v, bool) else "must be true or false"
    if kind == "str?":
        return None if isinstance(v, str) and v.strip() else "must be a non-empty string"
    if kind == "floats?":
        if not isinstance(v, (list, tuple)) or not v:
            return "must be a non-empty list of numbers"
        bad = [_type_ok("float", x) for x in v]
        return next((f"every entry {b}" for b in bad if b), None)
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return "must be a number"
    if not math.isfinite(v):
        return "must be finite"
    return None


def _optional(kind: str) -> bool:
    return kind.endswith("?") or kind.startswith("choice?:")


def _types(c: _Checks, s) -> None:
    for key in TOP_KEYS:
        v = getattr(s, key)
        if v is None and key == "name":
            c.add("name", v, "required (missing)")
        elif not isinstance(v, str):
            c.add(key, v, "must be a string")
    if "name" not in c.bad and not s.name.strip():
        c.add("name", s.name, "must not be empty")
    for sec, cls in SECTIONS.items():
        obj = getattr(s, sec)
        if obj is None and sec in OPTIONAL_SECTIONS:
            continue
        if not isinstance(obj, cls):
            c.add(sec, obj, f"must be a {cls.__name__}")
            c.bad.update(f"{sec}.{f.name}" for f in dataclasses.fields(cls))
            continue
        c.has_paddle |= sec == "paddle"
        for f in dataclasses.fields(cls):
            name, v = f"{sec}.{f.name}", getattr(obj, f.name)
            kind = f.metadata["kind"]
            if v is None and not _optional(kind):
                c.add(name, v, f"required (missing), {f.metadata['doc']} [{f.metadata['unit']}]")
                continue
            rule = _type_ok(kind, v)
            if rule:
                c.add(name, v, f"{rule} [{f.metadata['unit']}]")
            else:
                c.val[name] = v
    if c.has_paddle:
        c.paddle = s.paddle
        c.form = forms.paddle_form(s.paddle)
    c.by_waves = c.has_paddle and c.form == "regular"


# ---- pass 2: each section's own fields -------------------------------------------------------

def _geometry(c: _Checks) -> None:
    v = c.val.get
    c.positive("geometry.L", "geometry.ds", "geometry.wall_height", "geometry.paddle_height",
               "geometry.headroom")
    c.check("geometry.slope", lambda: 0.0 <= v("geometry.slope") <= 1.0,
            "must be in [0, 1] (tan alpha, the bed rising toward the wall; 0 = flat)")


def _fluid(c: _Checks) -> None:
    v = c.val.get
    c.positive("fluid.v_max")
    c.check("fluid.rho0", lambda: 100.0 <= v("fluid.rho0") <= 20000.0,
            "must be in [100, 20000] kg/m^3 (SI: water is 1000)")
    c.check("fluid.gamma", lambda: v("fluid.gamma") == TAIT_GAMMA,
            "must be 7: LAMMPS pair sph/taitwater hard-codes the Tait exponent gamma = 7")
    c.check("fluid.mach", lambda: 0.0 < v("fluid.mach") <= MACH_MAX,
            f"must be in (0, {MACH_MAX}] (weak compressibility)")
    c.check("fluid.c0", lambda: v("fluid.c0") is None or v("fluid.c0") > 0, "must be > 0 m/s")
    c.check("fluid.alpha", lambda: 0.0 <= v("fluid.alpha") <= 1.0,
            "must be in [0, 1] (Monaghan artificial viscosity)")
    c.check("fluid.g", lambda: 0.0 < v("fluid.g") <= 100.0, "must be in (0, 100] m/s^2")


MIN_DX = 1e-6
"""m: the smallest particle spacing; below it water is no weakly compressible continuum of
this model, and the step count leaves what LAMMPS can run."""
MAX_STEPS = 2**31 - 1
"""The most steps LAMMPS runs in one `run` command (its MAXSMALLINT)."""


def _resolution(c: _Checks) -> None:
    c.check("resolution.dx", lambda: c.val["resolution.dx"] >= MIN_DX,
            f"must be >= {MIN_DX:g} m")
    c.check("resolution.h_over_dx", lambda: 1.0 <= c.val["resolution.h_over_dx"] <= 3.0,
            "must be in [1, 3] (h/dx; kernel support 2h must hold enough neighbours)")


def _walls(c: _Checks) -> None:
    v = c.val.get
    c.check("walls.D", lambda: v("walls.D") is None or v("walls.D") > 0, "must be > 0 m^2/s^2")
    c.positive("walls.p2")
    c.check("walls.spacing_over_dx", lambda: 0.0 < v("walls.spacing_over_dx") <= 1.0,
            "must be in (0, 1] (boundary particles no sparser than the fluid, or fluid leaks)")


DAMPING_RATE_MAX = 100.0
"""1/s: the largest damping rate; rate dt stays below 0.1 at the steps of our scenes
(dt <= 1e-3 s), so the explicit damping force neither overshoots nor reverses a velocity."""


def _damping(c: _Checks) -> None:
    c.positive("damping.length")
    c.check("damping.rate", lambda: 0.0 < c.val["damping.rate"] <= DAMPING_RATE_MAX,
            f"must be in (0, {DAMPING_RATE_MAX:g}] 1/s")


def _time(c: _Checks) -> None:
    c.positive("time.t_end")
    c.check("time.cfl", lambda: 0.0 < c.val["time.cfl"] <= 1.0, "must be in (0, 1]")


def _output(c: _Checks) -> None:
    v = c.val.get
    c.positive("output.probe_spacing", "output.probe_rate")
    for n in ("output.snapshot_interval", "output.restart_interval", "output.thermo_interval"):
        c.check(n, lambda n=n: v(n) >= 0.0, "must be >= 0 s (0 = off)")
    c.check("output.wall_dump",
            lambda: v("output.wall_dump") != "binary" or v("output.restart_interval") == 0.0,
            "= 'binary' needs output.restart_interval = 0: LAMMPS does not append to a binary "
            "dump, so resuming would overwrite the frames written before the restart",
            "output.restart_interval")


def _run(c: _Checks) -> None:
    c.check("run.ranks", lambda: c.val["run.ranks"] >= 1, "must be >= 1")


def _guard(c: _Checks) -> None:
    c.check("guard.speed_over_c0", lambda: 0.0 < c.val["guard.speed_over_c0"] <= 1.0,
            "must be in (0, 1] (a fluid particle at the sound speed c0 is past any WCSPH "
            "model)")
    c.check("guard.energy_rise", lambda: 0.0 < c.val["guard.energy_rise"] <= 1.0,
            "must be in (0, 1] (a fraction of the fluid's potential energy)")


def _scheme(c: _Checks) -> None:
    v = c.val.get
    c.check("scheme.delta", lambda: 0.0 < v("scheme.delta") <= 1.0, "must be in (0, 1]")
    if v("scheme.name") not in SCHEMES or SCHEMES[v("scheme.name")].pair != "stock":
        return
    why = (f"needs a scheme with pair sph/wcsph (scheme.name = {v('scheme.name')!r} runs "
           "LAMMPS' sph/taitwater or our sph/taitwater/cubic)")
    c.check("resolution.kernel", lambda: v("resolution.kernel") != "wendland", "= 'wendland' "
            + why)
    c.check("scheme.diffusion", lambda: v("scheme.diffusion") == "none", "other than 'none' "
            + why)


# ---- pass 3: rules between fields ------------------------------------------------------------
# Lengths the cross rules share, from the values of pass 1 (v = c.val.get).

def _amplitude(c: _Checks) -> float:
    """The paddle amplitude A [m], also when the scene gives the waves instead (for a table
    form its largest |displacement|); 0 without."""
    v = c.val.get
    if not c.has_paddle:
        return 0.0
    if c.form in forms.TABLE_FORMS:
        if c.stroke is None:
            raise ValueError("the paddle motion could not be computed")
        return c.stroke
    if not c.by_waves:
        return v("paddle.amplitude")
    return 0.5 * waves.piston_stroke(v("paddle.wave_height"), v("paddle.period"),
                                     _depth_paddle(v), v("fluid.g"))


def _a_name(c: _Checks) -> str:
    """What A is in a message: the amplitude field, or a table form's largest displacement."""
    return ("the largest |paddle displacement| A" if c.form in forms.TABLE_FORMS
            else "paddle.amplitude")


def _amplitude_deps(c: _Checks) -> tuple[str, ...]:
    if not c.has_paddle:
        return ()
    if c.form in forms.TABLE_FORMS:
        return ("paddle.Hs",) if c.form == "jonswap" else ("paddle.series_file",)
    if not c.by_waves:
        return ("paddle.amplitude",)
    return ("paddle.wave_height", "paddle.period", "geometry.x0", "geometry.slope",
            "geometry.x_toe", "geometry.ds", "geometry.L", "fluid.g")


def _tank(c: _Checks) -> None:
    """The paddle's excursion, the slope's start and the fill inside the tank."""
    v = c.val.get
    A, A_dep = (lambda: _amplitude(c)), _amplitude_deps(c)
    c.check("geometry.x_left", lambda: v("geometry.x_left") < v("geometry.x0") - A(),
            f"must be < geometry.x0 - {_a_name(c)} = "
            f"{_fmt(lambda: v('geometry.x0') - A())} m (the paddle and its excursion x0 +- A "
            "must lie inside the tank)", "geometry.x0", *A_dep)
    if c.has_paddle:
        c.check("geometry.L", lambda: v("geometry.L") > A(),
                f"must be > {_a_name(c)} = {_fmt(A)} m (the seawall at x0 + L must lie "
                "beyond the paddle's excursion x0 + A)", *A_dep)
    c.check("geometry.x_toe",
            lambda: v("geometry.x_left") <= v("geometry.x_toe") <= _x_wall(v),
            "must be in [geometry.x_left, x_wall = x0 + L] = "
            f"[{_fmt(lambda: v('geometry.x_left'))}, {_fmt(lambda: _x_wall(v))}] m",
            "geometry.x_left", "geometry.x0", "geometry.L")
    c.check("geometry.fill_length",
            lambda: v("geometry.fill_length") is None
            or 0.0 < v("geometry.fill_length") <= v("geometry.L"),
            f"must be in (0, geometry.L = {_fmt(lambda: v('geometry.L'))}] m", "geometry.L")


def _increasing(xs) -> bool:
    return all(a < b for a, b in zip(xs, xs[1:]))


def _probes(c: _Checks) -> None:
    """Probe heights on the wall face, the near-wall band and the gauges in the flume."""
    v = c.val.get
    A, A_dep = (lambda: _amplitude(c)), _amplitude_deps(c)
    c.check("output.probe_heights",
            lambda: v("output.probe_heights") is None or (
                all(0.0 < z < v("geometry.wall_height") for z in v("output.probe_heights"))
                and _increasing(v("output.probe_heights"))),
            f"must increase and lie in (0, geometry.wall_height = "
            f"{_fmt(lambda: v('geometry.wall_height'))}) m above the wall toe",
            "geometry.wall_height")
    c.check("output.probe_band",
            lambda: v("output.probe_band") is None
            or v("output.probe_band") >= 2.0 * v("resolution.h_over_dx") * v("resolution.dx"),
            "must be >= the kernel support 2h = 2 h_over_dx dx (a probe on the wall sums over it)",
            "resolution.h_over_dx", "resolution.dx")
    c.check("output.gauges",
            lambda: v("output.gauges") is None or (
                all(v("geometry.x0") + A() < x < _x_wall(v) for x in v("output.gauges"))
                and _increasing(v("output.gauges"))),
            f"must increase and lie between the paddle's excursion x0 + A = "
            f"{_fmt(lambda: v('geometry.x0') + A())} m and the wall x0 + L = "
            f"{_fmt(lambda: _x_wall(v))} m", "geometry.x0", "geometry.L", *A_dep)


def _zone(c: _Checks) -> None:
    """The damping zone: resolved by the particles, beyond the paddle and the gauges."""
    v = c.val.get
    A, A_dep = (lambda: _amplitude(c)), _amplitude_deps(c)
    start = lambda: _x_wall(v) - v("damping.length")  # noqa: E731
    c.check("damping.length", lambda: v("damping.length") >= 4.0 * v("resolution.dx"),
            f"must be >= 4 resolution.dx = {_fmt(lambda: 4.0 * v('resolution.dx'))} m (a "
            "zone a few particles long reflects like a wall)", "resolution.dx")
    c.check("damping.length", lambda: start() > v("geometry.x0") + A(),
            f"must be < geometry.L - {_a_name(c)} = "
            f"{_fmt(lambda: _x_wall(v) - v('geometry.x0') - A())} m (the zone must start "
            "beyond the paddle's excursion)", "geometry.x0", "geometry.L", *A_dep)
    c.check("output.gauges",
            lambda: not v("output.gauges") or max(v("output.gauges")) < start(),
            f"must lie before the damping zone, which starts at x0 + L - damping.length = "
            f"{_fmt(start)} m (its waves are damped there)", "damping.length", "geometry.x0",
            "geometry.L")


def _levels(c: _Checks) -> None:
    """Still water below the crest and the paddle top; paddle top and crest below the lid."""
    v = c.val.get
    c.check("geometry.ds", lambda: v("geometry.ds") < v("geometry.wall_height"),
            f"must be < geometry.wall_height = {_fmt(lambda: v('geometry.wall_height'))} m "
            "(still water below the seawall crest)", "geometry.wall_height")
    geo_deps = ("geometry.x0", "geometry.L", "geometry.x_toe", "geometry.slope", "geometry.ds")
    y_swl = lambda: _y_swl(v)  # noqa: E731
    y_top = lambda: _y_swl(v) + v("geometry.headroom")  # noqa: E731
    c.check("geometry.paddle_height", lambda: v("geometry.paddle_height") > y_swl(),
            f"must be > the still-water level y_swl = {_fmt(y_swl)} m (paddle top above the "
            "water)", *geo_deps)
    c.check("geometry.paddle_height", lambda: v("geometry.paddle_height") < y_top(),
            f"must be < the domain top y_swl + headroom = {_fmt(y_top)} m",
            *geo_deps, "geometry.headroom")
    c.check("geometry.wall_height",
            lambda: _y_bed_wall(v) + v("geometry.wall_height") < y_top(),
            f"the crest y_wall_toe + wall_height must be < the domain top y_swl + headroom = "
            f"{_fmt(y_top)} m (crest at "
            f"{_fmt(lambda: _y_bed_wall(v) + v('geometry.wall_height'))})",
            *geo_deps, "geometry.headroom")


def _spacing(c: _Checks) -> None:
    """Particle spacing against the depth; the wall force's exponents and range."""
    v = c.val.get
    c.check("resolution.dx", lambda: v("resolution.dx") <= v("geometry.ds") / 10.0,
            f"must be <= geometry.ds / 10 = {_fmt(lambda: v('geometry.ds') / 10.0)} m "
            "(at least 10 particles over the depth at the wall)", "geometry.ds")
    c.check("walls.p1", lambda: v("walls.p1") > v("walls.p2"),
            f"must be > walls.p2 = {_fmt(lambda: v('walls.p2'))} (p1 > p2 > 0: a repulsive "
            "wall)", "walls.p2")
    c.check("walls.r0_over_dx",
            lambda: 0.5 <= v("walls.r0_over_dx") <= 2.0 * v("resolution.h_over_dx"),
            "must be in [0.5, 2 h/dx] = "
            f"[0.5, {_fmt(lambda: 2.0 * v('resolution.h_over_dx'))}] (0.5 dx <= r0 <= 2h)",
            "resolution.h_over_dx")
    c.check("output.probe_spacing", lambda: v("output.probe_spacing") <= v("geometry.ds"),
            f"must be in (0, geometry.ds = {_fmt(lambda: v('geometry.ds'))}] m", "geometry.ds")


def _rates(c: _Checks) -> None:
    """The sound speed's Mach number; sample rates between one a run and one a step."""
    v = c.val.get
    if v("fluid.c0") is not None:
        c.check("fluid.c0", lambda: v("fluid.v_max") / v("fluid.c0") <= MACH_MAX,
                f"gives Mach v_max / c0 = {_fmt(lambda: v('fluid.v_max') / v('fluid.c0'))} > "
                f"{MACH_MAX}; c0 must be >= {_fmt(lambda: v('fluid.v_max') / MACH_MAX)} m/s",
                "fluid.v_max")
    c0_deps = ("fluid.c0", "fluid.v_max") if v("fluid.c0") is not None else (
        "fluid.c0", "fluid.v_max", "fluid.mach")
    dt_deps = (*c0_deps, "resolution.dx", "resolution.h_over_dx", "time.cfl")

    def c0() -> float:
        return v("fluid.c0") if v("fluid.c0") is not None else physics.sound_speed(
            v("fluid.v_max"), v("fluid.mach"))

    def dt() -> float:
        return physics.cfl_time_step(v("resolution.h_over_dx") * v("resolution.dx"), c0(),
                                     v("fluid.v_max"), v("time.cfl"))

    c.check("walls.paddle_suction",  # the Tait EOS's lowest pressure is -B = -c0^2 rho0 / 7
            lambda: -c0() ** 2 * v("fluid.rho0") / 7.0 < v("walls.paddle_suction") <= 0.0,
            f"must be in (-B, 0] = ({_fmt(lambda: -c0() ** 2 * v('fluid.rho0') / 7.0)}, 0] Pa "
            "(B = c0^2 rho0 / 7; 0: no suction, -101325: one atmosphere)", *c0_deps, "fluid.rho0")
    c.check("time.t_end", lambda: v("time.t_end") <= MAX_STEPS * dt(),
            f"needs {_fmt(lambda: v('time.t_end') / dt())} steps of dt = {_fmt(dt)} s, more "
            f"than the {MAX_STEPS:,} LAMMPS runs at once: t_end must be <= "
            f"{_fmt(lambda: MAX_STEPS * dt())} s", *dt_deps)
    rate_rule = (f"must be in [1/t_end, 1/dt] = [{_fmt(lambda: 1.0 / v('time.t_end'))}, "
                 f"{_fmt(lambda: 1.0 / dt())}] Hz (at least one sample per run, at most one per "
                 "step)")
    c.check("output.gauge_rate",
            lambda: not v("output.gauges")  # without gauges the rate is not used
            or 1.0 / v("time.t_end") <= v("output.gauge_rate") <= 1.0 / dt(),
            rate_rule, "time.t_end", *dt_deps)
    c.check("output.probe_rate",
            lambda: 1.0 / v("time.t_end") <= v("output.probe_rate") <= 1.0 / dt(),
            rate_rule, "time.t_end", *dt_deps)
    # an output interval longer than the run is allowed: a short run (--t-end) just writes fewer
    if c.has_paddle:
        c.check("paddle.t_start", lambda: v("paddle.t_start") < v("time.t_end"),
                f"must be < time.t_end = {_fmt(lambda: v('time.t_end'))} s", "time.t_end")

