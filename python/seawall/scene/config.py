"""A scene: one typed, frozen, validated configuration of a 2D SPH wave-tank run.

A scene is read from a TOML file (``inputs/scenes/*.toml``) whose tables mirror the frozen
dataclasses below::

    name = "..."            description = "..."
    [geometry]  tank, paddle rest position, bed slope, seawall       (Geometry)
    [fluid]     Tait water, sound speed, artificial viscosity, g     (Fluid)
    [resolution] particle spacing, smoothing length                  (Resolution)
    [paddle]    eq. (6) wavemaker law -- optional: no table, no paddle (PaddleLaw)
    [walls]     eq. (5) repulsive boundary force -- optional, all defaults (Walls)
    [time]      end time, CFL number                                 (Time)
    [output]    wall probes, snapshots, restarts, thermo             (Output)
    [run]       MPI ranks -- optional                                (Run)

Everything is SI (m, s, kg, Pa).  Coordinates (the fixed contract shared with inputs/wave.in
and geometry.py): LAMMPS 2D, x horizontal with the paddle at small x and the seawall at large
x, y vertical, y = 0 the flat bed at the paddle.  The bed is
y_b(x) = slope * max(0, x - x_toe) up to the seawall at x_wall = x0 + L, and the still-water
level is y_swl = y_b(x_wall) + ds.

Construction validates: ``Scene(...)``, :func:`scene_from_dict`, :func:`load_scene` and
:meth:`Scene.replace` either return a valid scene or raise one :class:`SceneError` that lists
*every* problem found, each by its dotted TOML name (``resolution.dx``), its value and the
rule it breaks.  Unknown keys are errors (typo protection).

Pure functions turn a scene into numbers: :func:`derived` (h, c0, dt, step counts, ...) and
:func:`lammps_vars` (the ``-var NAME VALUE`` pairs of inputs/wave.in).  Nothing here needs
LAMMPS and the module holds no mutable state.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from seawall.errors import InputError
from seawall.model import physics, waves
from seawall.scene import geometry as _geo

__all__ = [
    "Geometry", "Fluid", "Resolution", "PaddleLaw", "Walls", "Time", "Output", "Guard", "Run",
    "Scene", "Problem", "SceneError", "load_scene", "scene_from_dict", "with_overrides", "derived",
    "paddle_motion", "MACH_MAX", "TAIT_GAMMA",
]

TAIT_GAMMA = 7.0
"""The only Tait exponent LAMMPS' pair sph/taitwater supports (it hard-codes 7)."""

MACH_MAX = 0.3
"""Largest Mach number v_max/c0 accepted: beyond it density errors (~Mach^2) exceed ~10%."""


# --------------------------------------------------------------------------------------------
# field helpers: every field carries its unit, a one-line meaning and a kind for validation
# --------------------------------------------------------------------------------------------

def _num(unit: str, doc: str, default: Any = dataclasses.MISSING, kind: str = "float"):
    """A dataclass field with metadata; kind is "float", "float?" (None allowed), "int" or
    "floats?" (a list of numbers, or None)."""
    return field(default=default, metadata={"unit": unit, "doc": doc, "kind": kind})


def _coerce(obj) -> None:
    """In __post_init__: turn TOML/JSON integers given for float fields into floats."""
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        kind = f.metadata.get("kind", "")
        if kind == "floats?" and isinstance(v, (list, tuple)):
            object.__setattr__(obj, f.name, tuple(float(x) if type(x) is int else x for x in v))
        elif kind.startswith("float") and type(v) is int:
            object.__setattr__(obj, f.name, float(v))


_SECTION = dict(frozen=True, slots=True, kw_only=True)


@dataclass(**_SECTION)
class Geometry:
    """The tank, bed, paddle and seawall (2D, per unit depth).  All lengths in m.

    x_left   tank's left end wall [m].  The strip between it and the paddle is dry.
    x0       paddle rest position [m] (eq. 6); the paddle sweeps x0 - A .. x0 + A.
    L        paddle-to-seawall distance [m]; the seawall face is at x_wall = x0 + L.
    x_toe    x where the bed slope starts [m]; default x0 (slope from paddle to wall).
    slope    bed slope tan(alpha) [-], rising toward the wall; 0 = flat bed.
    ds       still-water depth at the seawall [m].
    wall_height    seawall crest height above the bed at the wall [m].
    paddle_height  paddle top above the flat bed y = 0 [m].
    headroom domain top above the still-water level [m] (splash room; a reflecting lid).
    fill_length  the fluid fills x0 .. x0 + fill_length [m] (default L, up to the wall); a
             shorter fill is a water column, e.g. a dam break (the rest of the tank is dry).
    """

    x0: float = _num("m", "paddle rest position")
    L: float = _num("m", "paddle-to-seawall distance; x_wall = x0 + L")
    slope: float = _num("-", "bed slope tan(alpha), rising toward the wall; 0 = flat")
    ds: float = _num("m", "still-water depth at the seawall")
    wall_height: float = _num("m", "seawall crest above the bed at the wall")
    paddle_height: float = _num("m", "paddle top above the flat bed y = 0")
    headroom: float = _num("m", "domain top above the still-water level (reflecting lid)")
    x_left: float = _num("m", "tank left end wall", 0.0)
    x_toe: float | None = _num("m", "x where the bed slope starts (default x0)", None, "float?")
    fill_length: float | None = _num("m", "fluid fills x0 .. x0 + fill_length (default L)",
                                     None, "float?")

    def __post_init__(self):
        _coerce(self)
        if self.x_toe is None and isinstance(self.x0, float):
            object.__setattr__(self, "x_toe", self.x0)


@dataclass(**_SECTION)
class Fluid:
    """Weakly compressible water: Tait EOS (eq. 4), sound speed, viscosity, gravity.

    rho0   reference density [kg/m^3].
    gamma  Tait exponent [-]; must be 7 (LAMMPS pair sph/taitwater hard-codes it).
    mach   Mach number v_max / c0 [-] that sets c0 = v_max / mach (ignored if c0 is given).
    v_max  expected peak flow speed [m/s]; sets c0 and enters the CFL step.
    c0     optional sound-speed override [m/s]; when given it wins and mach = v_max / c0.
    alpha  Monaghan artificial viscosity coefficient [-] (LAMMPS ``visc``).
    g      gravitational acceleration [m/s^2], pointing to -y.
    """

    v_max: float = _num("m/s", "expected peak flow speed; c0 = v_max / mach")
    alpha: float = _num("-", "Monaghan artificial viscosity alpha")
    rho0: float = _num("kg/m^3", "reference density", 1000.0)
    gamma: float = _num("-", "Tait exponent (must be 7)", TAIT_GAMMA)
    mach: float = _num("-", "Mach number v_max / c0", 0.1)
    c0: float | None = _num("m/s", "sound-speed override (wins over mach)", None, "float?")
    g: float = _num("m/s^2", "gravitational acceleration", physics.STANDARD_GRAVITY)

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Resolution:
    """Particle resolution.

    dx         initial particle spacing [m] (fluid lattice).
    h_over_dx  smoothing length h / dx [-]; paper convention: the kernel support is 2h.
    kernel     "lucy" (LAMMPS' stock pair sph/taitwater) or "cubic" (the paper's eq. 2
               spline, pair sph/taitwater/cubic of our plugin); both have support 2h.  The
               reducer's probe kernel follows it.
    """

    dx: float = _num("m", "initial particle spacing")
    h_over_dx: float = _num("-", "smoothing length h / dx (kernel support 2h)", 1.3)
    kernel: str = _num("-", "SPH kernel: lucy (stock) or cubic (eq. 2)", "lucy",
                       "choice:lucy|cubic")

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class PaddleLaw:
    """The piston wavemaker, eq. (6): x_p = x0 + A [1 - exp(lambda tau)] sin(omega tau).

    The rest position x0 is Geometry.x0; tau = t - t_start.  Give either the law itself
    (amplitude and omega, the paper's form) or the regular waves it must make (wave_height and
    period): then omega = 2 pi / T and A = S / 2, the stroke S from the Biesel transfer
    function at the still-water depth at the paddle, k from the dispersion relation
    (:func:`paddle_motion`); after the ramp the paddle is a plain sinusoid.

    amplitude    A [m], > 0.
    lam          ramp rate lambda [1/s], < 0: the amplitude grows as 1 - exp(lambda tau).
    omega        angular frequency [rad/s], > 0.
    wave_height  target height H [m] of the regular waves, > 0 (instead of amplitude).
    period       their period T [s], > 0 (instead of omega).
    t_start      time the paddle starts moving [s].

    Note: lam = 0 is rejected although fix wave/paddle accepts it: then 1 - exp(0 tau) = 0 for
    all tau and the paddle never moves (it is not "no ramp").  For an almost instant start use
    a large negative lambda; for a still paddle wall omit [paddle].
    """

    amplitude: float | None = _num("m", "paddle stroke amplitude A", None, "float?")
    lam: float = _num("1/s", "ramp rate lambda (< 0)")
    omega: float | None = _num("rad/s", "angular frequency", None, "float?")
    wave_height: float | None = _num("m", "target regular-wave height H (with period)", None,
                                     "float?")
    period: float | None = _num("s", "target regular-wave period T (with wave_height)", None,
                                "float?")
    t_start: float = _num("s", "time the paddle starts", 0.0)

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Walls:
    """The repulsive boundary force, eq. (5) in Monaghan's (1994) form (fix wall/sph/lj):
    F = m D [(r0/r)^p1 - (r0/r)^p2] r / r^2 for r < r0.

    D                strength [m^2/s^2]; None -> 5 g H_max, H_max the depth at the paddle.
    p1, p2           exponents [-], p1 > p2 > 0.
    r0_over_dx       range r0 / dx [-].
    spacing_over_dx  boundary-particle spacing / dx [-].
    treatment        "lj" (the paper: LJ line only, no SPH sums with the wall) or "lj+adami":
                     the LJ line plus wall layers on the fluid's lattice that take part in the
                     SPH sums with the Adami, Hu & Adams (2012) wall pressure
                     (fix sph/wall/pressure).
    """

    D: float | None = _num("m^2/s^2", "strength; default 5 g H_max", None, "float?")
    p1: float = _num("-", "repulsive exponent", 12.0)
    p2: float = _num("-", "attractive-side exponent", 4.0)
    r0_over_dx: float = _num("-", "force range r0 / dx", 1.0)
    spacing_over_dx: float = _num("-", "boundary particle spacing / dx", 0.5)
    treatment: str = _num("-", "wall treatment: lj (paper) or lj+adami (Adami et al. 2012 "
                          "wall layers)", "lj", "choice:lj|lj+adami")

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Time:
    """Run length and step.

    t_end  simulated time [s].
    cfl    CFL number [-]; dt = cfl h / (c0 + v_max) (physics.cfl_time_step).
    """

    t_end: float = _num("s", "simulated time")
    cfl: float = _num("-", "CFL number", 0.1)

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Output:
    """What the run writes.

    probe_spacing      spacing of pressure probes along the wall face [m].
    probe_rate         near-wall dump frequency [Hz].
    snapshot_interval  full-field snapshot interval [s]; 0 = none.
    restart_interval   restart-file interval [s]; 0 = none.
    thermo_interval    thermo output interval [s]; 0 = off.
    probe_heights      explicit probe heights above the wall toe [m], increasing; default:
                       one probe in the middle of every probe_spacing of the wall face.
    probe_band         width [m] of the band of fluid in front of the wall written to the
                       near-wall dump; default 2h + dx (the kernel support of a probe on the
                       wall face); wider to evaluate probes set back from the wall.
    gauges             x of free-surface wave gauges [m], increasing, between the paddle's
                       excursion and the wall; default none.  The run dumps the fluid within
                       2h + dx of each gauge at gauge_rate (dump.gauge.lammpstrj) and the
                       reducer gives the elevation eta(t) there (seawall.reduce.gauges).
    gauge_rate         gauge dump frequency [Hz].
    wall_dump          near-wall dump format: "text" (dump.wall.lammpstrj, default) or
                       "binary" (dump.wall.bin: LAMMPS' binary dump, ~2x faster to reduce,
                       not readable by MDAnalysis or a text editor).  LAMMPS does not append
                       to binary dumps, so a binary run cannot be resumed: it needs
                       restart_interval = 0.
    """

    probe_spacing: float = _num("m", "pressure probe spacing along the wall face")
    probe_rate: float = _num("Hz", "near-wall dump frequency", 200.0)
    snapshot_interval: float = _num("s", "full-field snapshot interval; 0 = none", 0.0)
    restart_interval: float = _num("s", "restart interval; 0 = none", 0.0)
    thermo_interval: float = _num("s", "thermo interval; 0 = off", 0.1)
    probe_heights: tuple[float, ...] | None = _num(
        "m", "explicit probe heights above the wall toe (default every probe_spacing)", None,
        "floats?")
    probe_band: float | None = _num("m", "near-wall dump band width (default 2h + dx)", None,
                                    "float?")
    gauges: tuple[float, ...] | None = _num("m", "x of free-surface wave gauges (default none)",
                                            None, "floats?")
    gauge_rate: float = _num("Hz", "wave-gauge dump frequency", 50.0)
    wall_dump: str = _num("-", "near-wall dump format: text or binary (faster to reduce, no "
                          "resume)", "text", "choice:text|binary")

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Guard:
    """The run guard (fix sph/guard, seawall.run.guards): its speed bound.

    speed_over_c0  the guard stops the run when a fluid particle is faster than this times c0
                   [-].  Default 0.5 (why: seawall.run.guards); a scene that throws
                   transient jets faster than that, which the run should get through, raises
                   it (the density, noise and penetration checks stay as they are).
    """

    speed_over_c0: float = _num("-", "run guard's speed bound / c0", 0.5)

    def __post_init__(self):
        _coerce(self)


@dataclass(**_SECTION)
class Run:
    """How to run: ranks = number of MPI ranks (>= 1)."""

    ranks: int = _num("-", "MPI ranks", 2, "int")


# Section table name -> class, in TOML order.  "paddle" is the only optional-to-None section.
_SECTIONS: dict[str, type] = {
    "geometry": Geometry, "fluid": Fluid, "resolution": Resolution, "paddle": PaddleLaw,
    "walls": Walls, "time": Time, "output": Output, "guard": Guard, "run": Run,
}
_DEFAULTED_SECTIONS = {"walls": Walls, "guard": Guard, "run": Run}  # may be absent from a file


@dataclass(frozen=True, slots=True, kw_only=True)
class Scene:
    """One validated scene.  Build it with :func:`load_scene` / :func:`scene_from_dict`, or
    directly (it validates in ``__post_init__`` and raises :class:`SceneError`).

    ``paddle`` is None for a scene without a wavemaker (then the paddle column at x0 is a
    fixed wall).
    """

    name: str
    description: str = ""
    geometry: Geometry
    fluid: Fluid
    resolution: Resolution
    time: Time
    output: Output
    paddle: PaddleLaw | None = None
    walls: Walls = field(default_factory=Walls)
    guard: Guard = field(default_factory=Guard)
    run: Run = field(default_factory=Run)

    def __post_init__(self):
        problems = _validate(self)
        if problems:
            raise SceneError(problems, scene=self.name if isinstance(self.name, str) else None)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able nested dict (plain floats/ints/str) that round-trips through
        :func:`scene_from_dict`.  None fields (c0, D overrides) and a missing paddle are left
        out, so the dict is TOML-writable too."""
        out: dict[str, Any] = {"name": self.name, "description": self.description}
        for sec in _SECTIONS:
            obj = getattr(self, sec)
            if obj is None:
                continue
            out[sec] = {f.name: list(v) if isinstance(v, tuple) else v
                        for f in dataclasses.fields(obj)
                        if (v := getattr(obj, f.name)) is not None}
        return out

    def replace(self, changes: Mapping[str, Any] | None = None, /, **kw: Any) -> "Scene":
        """A new, re-validated scene with some values changed.

        Keys are dotted TOML names (``"resolution.dx"``) or bare field names when unique
        (``dx``, ``t_end``, ``ranks``); ``name``/``description`` too.  A section name may be
        given a whole section object or dict (replacing it), and ``paddle=None`` removes the
        paddle.  Pass dotted names through the mapping or ``**{"resolution.dx": 0.02}``.
        Problems (unknown keys included) are raised together as one :class:`SceneError`.
        """
        d = self.to_dict()
        items = dict(changes or {})
        items.update(kw)
        problems: list[Problem] = []
        for key, value in items.items():
            path = _resolve_key(key)
            if path is None:
                problems.append(Problem(key, value, "unknown override key" + _suggest(
                    key, [*_TOP_KEYS, *_SECTIONS, *_FIELD_OWNER, *_dotted_names()])))
                continue
            if len(path) == 1:
                (k,) = path
                if k in _SECTIONS:
                    if value is None:
                        d.pop(k, None)
                    elif dataclasses.is_dataclass(value):
                        d[k] = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)
                                if getattr(value, f.name) is not None}
                    else:
                        d[k] = value
                else:
                    d[k] = value
            else:
                sec, k = path
                table = d.setdefault(sec, {})
                if not isinstance(table, dict):
                    table = d[sec] = {}
                if value is None:
                    table.pop(k, None)
                else:
                    table[k] = value
        if problems:
            raise SceneError(problems, scene=self.name)
        return scene_from_dict(d)


def with_overrides(scene: Scene, changes: Mapping[str, Any] | None = None, /,
                   **kw: Any) -> Scene:
    """Same as ``scene.replace(changes, **kw)``, e.g. ``with_overrides(s, dx=0.05, ranks=4)``."""
    return scene.replace(changes, **kw)


# --------------------------------------------------------------------------------------------
# errors
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class Problem:
    """One validation problem: dotted TOML name, the offending value, the rule it breaks."""

    field: str
    value: Any
    rule: str

    def __str__(self) -> str:
        return f"{self.field} = {self.value!r}: {self.rule}"


class SceneError(InputError):
    """Invalid scene.  ``problems`` lists every problem found; the message shows them all."""

    def __init__(self, problems: list[Problem], scene: str | None = None,
                 source: str | None = None):
        self.problems = list(problems)
        self.scene = scene
        self.source = source
        where = " ".join(p for p in (f"'{scene}'" if scene else "",
                                     f"from {source}" if source else "") if p)
        n = len(self.problems)
        head = f"invalid scene{(' ' + where) if where else ''}: {n} problem{'s' * (n != 1)}"
        super().__init__("\n  ".join([head, *map(str, self.problems)]))

    @property
    def fields(self) -> list[str]:
        """The dotted names of the offending fields, in report order."""
        return [p.field for p in self.problems]


# --------------------------------------------------------------------------------------------
# loading
# --------------------------------------------------------------------------------------------

_TOP_KEYS = ("name", "description")
_FIELD_OWNER: dict[str, str] = {}  # bare field name -> section (all field names are unique)
for _sec, _cls in _SECTIONS.items():
    for _f in dataclasses.fields(_cls):
        assert _f.name not in _FIELD_OWNER, f"field name {_f.name} is not unique"
        _FIELD_OWNER[_f.name] = _sec
del _sec, _cls, _f


def _dotted_names() -> list[str]:
    return [f"{s}.{f.name}" for s, c in _SECTIONS.items() for f in dataclasses.fields(c)]


def _suggest(key: str, choices) -> str:
    close = difflib.get_close_matches(key, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _resolve_key(key: str) -> tuple[str, ...] | None:
    """Map an override key to ("name",) / ("geometry",) / ("resolution", "dx"), else None."""
    if key in _TOP_KEYS or key in _SECTIONS:
        return (key,)
    if "." in key:
        sec, _, k = key.partition(".")
        if sec in _SECTIONS and k in {f.name for f in dataclasses.fields(_SECTIONS[sec])}:
            return (sec, k)
        return None
    if key in _FIELD_OWNER:
        return (_FIELD_OWNER[key], key)
    return None


def scene_from_dict(d: Mapping[str, Any], *, source: str | None = None) -> Scene:
    """Build and validate a scene from a nested mapping shaped like the TOML file.

    Missing optional tables take their defaults ([walls], [run]) or mean "none" ([paddle]);
    keys set to None are treated as absent.  Raises one :class:`SceneError` with every
    problem: unknown keys, non-table sections, missing or mistyped values, bad ranges and
    cross-field rules.  ``source`` (e.g. the file path) is only used in the message.
    """
    problems: list[Problem] = []
    if not isinstance(d, Mapping):
        raise SceneError([Problem("<scene>", d, "must be a table/mapping")], source=source)
    for key in d:
        if key not in _TOP_KEYS and key not in _SECTIONS:
            problems.append(Problem(str(key), d[key], "unknown key" + _suggest(
                str(key), [*_TOP_KEYS, *_SECTIONS])))

    kwargs: dict[str, Any] = {}
    for key in _TOP_KEYS:
        if d.get(key) is not None:
            kwargs[key] = d[key]
    if "name" not in kwargs:
        kwargs["name"] = None  # reported as missing by the validator

    for sec, cls in _SECTIONS.items():
        table = d.get(sec)
        if table is None:
            if sec == "paddle" or sec in _DEFAULTED_SECTIONS:
                continue
            table = {}  # every required field is then reported missing
        if not isinstance(table, Mapping):
            problems.append(Problem(sec, table, "must be a table ([" + sec + "])"))
            table = {}
        names = {f.name for f in dataclasses.fields(cls)}
        for key in table:
            if key not in names:
                problems.append(Problem(f"{sec}.{key}", table[key], "unknown key" + _suggest(
                    str(key), names)))
        args = {}
        for f in dataclasses.fields(cls):
            if table.get(f.name) is not None:
                args[f.name] = table[f.name]
            elif f.default is dataclasses.MISSING:
                args[f.name] = None  # reported as missing by the validator
        kwargs[sec] = cls(**args)

    try:
        scene = Scene(**kwargs)
    except SceneError as err:
        raise SceneError(problems + err.problems, scene=err.scene, source=source) from None
    if problems:
        raise SceneError(problems, scene=scene.name, source=source)
    return scene


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene TOML file.  ``name`` defaults to the file's stem."""
    path = Path(path)
    try:
        with path.open("rb") as fh:
            d = tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise SceneError([Problem("<toml>", str(path), f"not valid TOML: {err}")],
                         source=str(path)) from None
    d.setdefault("name", path.stem)
    return scene_from_dict(d, source=str(path))


# --------------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------------

def _type_ok(kind: str, v: Any) -> str | None:
    """None if v fits kind, else the rule text."""
    if kind.startswith("choice:"):
        choices = kind.split(":", 1)[1].split("|")
        return None if v in choices else f"must be one of {', '.join(map(repr, choices))}"
    if kind == "int":
        if type(v) is int:
            return None
        return "must be an integer"
    if v is None and kind in ("float?", "floats?"):
        return None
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


def _validate(s: Scene) -> list[Problem]:
    """Every problem of a constructed scene, in a stable order.

    Type and missing-value problems come first; a field that already has a problem is not
    checked again, and a rule that depends on a bad field is skipped (so one mistake gives one
    message, not a cascade).
    """
    probs: list[Problem] = []
    bad: set[str] = set()
    val: dict[str, Any] = {}

    def add(name: str, value: Any, rule: str) -> None:
        probs.append(Problem(name, value, rule))
        bad.add(name)

    for key in _TOP_KEYS:
        v = getattr(s, key)
        if v is None and key == "name":
            add("name", v, "required (missing)")
        elif not isinstance(v, str):
            add(key, v, "must be a string")
    if "name" not in bad and not s.name.strip():
        add("name", s.name, "must not be empty")

    present: dict[str, Any] = {}
    for sec, cls in _SECTIONS.items():
        obj = getattr(s, sec)
        if obj is None and sec == "paddle":
            continue
        if not isinstance(obj, cls):
            add(sec, obj, f"must be a {cls.__name__}")
            bad.update(f"{sec}.{f.name}" for f in dataclasses.fields(cls))
            continue
        present[sec] = obj
        for f in dataclasses.fields(cls):
            name, v = f"{sec}.{f.name}", getattr(obj, f.name)
            kind = f.metadata["kind"]
            if v is None and kind not in ("float?", "floats?"):
                add(name, v, f"required (missing), {f.metadata['doc']} [{f.metadata['unit']}]")
                continue
            rule = _type_ok(kind, v)
            if rule:
                add(name, v, f"{rule} [{f.metadata['unit']}]")
            else:
                val[name] = v
    has_paddle = "paddle" in present

    def check(name: str, ok, rule: str, *deps: str) -> None:
        """Report `name` with `rule` unless ok(); skip if name or a dependency is bad."""
        if name in bad or name not in val or any(dep in bad or dep not in val for dep in deps):
            return
        if not ok():
            add(name, val[name], rule)

    V = val.get

    # ---- single-field ranges --------------------------------------------------------------
    pos = lambda n: (lambda: V(n) > 0)  # noqa: E731
    for n in ("geometry.L", "geometry.ds", "geometry.wall_height", "geometry.paddle_height",
              "geometry.headroom", "fluid.v_max", "resolution.dx", "time.t_end",
              "output.probe_spacing", "output.probe_rate"):
        check(n, pos(n), "must be > 0")
    check("geometry.slope", lambda: 0.0 <= V("geometry.slope") <= 1.0,
          "must be in [0, 1] (tan alpha, the bed rising toward the wall; 0 = flat)")
    check("fluid.rho0", lambda: 100.0 <= V("fluid.rho0") <= 20000.0,
          "must be in [100, 20000] kg/m^3 (SI: water is 1000)")
    check("fluid.gamma", lambda: V("fluid.gamma") == TAIT_GAMMA,
          "must be 7: LAMMPS pair sph/taitwater hard-codes the Tait exponent gamma = 7")
    check("fluid.mach", lambda: 0.0 < V("fluid.mach") <= MACH_MAX,
          f"must be in (0, {MACH_MAX}] (weak compressibility)")
    check("fluid.c0", lambda: V("fluid.c0") is None or V("fluid.c0") > 0, "must be > 0 m/s")
    check("fluid.alpha", lambda: 0.0 <= V("fluid.alpha") <= 1.0,
          "must be in [0, 1] (Monaghan artificial viscosity)")
    check("fluid.g", lambda: 0.0 < V("fluid.g") <= 100.0, "must be in (0, 100] m/s^2")
    check("resolution.h_over_dx", lambda: 1.0 <= V("resolution.h_over_dx") <= 3.0,
          "must be in [1, 3] (h/dx; kernel support 2h must hold enough neighbours)")
    by_waves = has_paddle and (V("paddle.wave_height") is not None
                               or V("paddle.period") is not None)
    if has_paddle:
        # one form of the law: (amplitude, omega) or the waves (wave_height, period)
        law, other = (("wave_height", "period"), ("amplitude", "omega")) if by_waves else (
            ("amplitude", "omega"), ("wave_height", "period"))
        for n in law:
            if f"paddle.{n}" in val and V(f"paddle.{n}") is None:
                add(f"paddle.{n}", None, f"required with paddle.{law[1 - law.index(n)]} "
                    "(give amplitude and omega, or wave_height and period)")
        for n in other:
            if V(f"paddle.{n}") is not None:
                add(f"paddle.{n}", V(f"paddle.{n}"), f"must not be given with paddle.{law[0]} "
                    "(give amplitude and omega, or wave_height and period)")
        unit = {"amplitude": "m (no paddle: omit [paddle])", "omega": "rad/s",
                "wave_height": "m", "period": "s"}
        for n in law:
            check(f"paddle.{n}", pos(f"paddle.{n}"), f"must be > 0 {unit[n]}")
        check("paddle.lam", lambda: V("paddle.lam") < 0.0,
              "must be < 0 1/s: eq. (6)'s ramp 1 - exp(lambda t) must settle (> 0 grows without "
              "bound; = 0 is 0 forever, the paddle would never move)")
        check("paddle.t_start", lambda: V("paddle.t_start") >= 0.0, "must be >= 0 s")
    check("walls.D", lambda: V("walls.D") is None or V("walls.D") > 0, "must be > 0 m^2/s^2")
    check("walls.p2", pos("walls.p2"), "must be > 0")
    check("walls.spacing_over_dx", lambda: 0.0 < V("walls.spacing_over_dx") <= 1.0,
          "must be in (0, 1] (boundary particles no sparser than the fluid, or fluid leaks)")
    check("time.cfl", lambda: 0.0 < V("time.cfl") <= 1.0, "must be in (0, 1]")
    for n in ("output.snapshot_interval", "output.restart_interval", "output.thermo_interval"):
        check(n, lambda n=n: V(n) >= 0.0, "must be >= 0 s (0 = off)")
    check("run.ranks", lambda: V("run.ranks") >= 1, "must be >= 1")
    check("guard.speed_over_c0", lambda: 0.0 < V("guard.speed_over_c0") <= 1.0,
          "must be in (0, 1] (a fluid particle at the sound speed c0 is past any WCSPH "
          "model)")
    check("output.wall_dump",
          lambda: V("output.wall_dump") != "binary" or V("output.restart_interval") == 0.0,
          "= 'binary' needs output.restart_interval = 0: LAMMPS does not append to a binary "
          "dump, so resuming would overwrite the frames written before the restart",
          "output.restart_interval")

    # ---- cross-field rules ---------------------------------------------------------------
    xw = lambda: V("geometry.x0") + V("geometry.L")  # noqa: E731

    def A() -> float:  # the paddle amplitude, also when the scene gives the waves instead
        if not has_paddle:
            return 0.0
        if not by_waves:
            return V("paddle.amplitude")
        y_swl = V("geometry.slope") * max(0.0, xw() - V("geometry.x_toe")) + V("geometry.ds")
        depth = y_swl - V("geometry.slope") * max(0.0, V("geometry.x0") - V("geometry.x_toe"))
        return 0.5 * waves.piston_stroke(V("paddle.wave_height"), V("paddle.period"), depth,
                                         V("fluid.g"))

    A_dep = () if not has_paddle else ("paddle.amplitude",) if not by_waves else (
        "paddle.wave_height", "paddle.period", "geometry.slope", "geometry.x_toe",
        "geometry.ds", "geometry.L", "fluid.g")
    check("geometry.x_left", lambda: V("geometry.x_left") < V("geometry.x0") - A(),
          "must be < geometry.x0 - paddle.amplitude = "
          f"{_fmt(lambda: V('geometry.x0') - A())} m (the paddle and its excursion x0 +- A "
          "must lie inside the tank)", "geometry.x0", *A_dep)
    if has_paddle:
        check("geometry.L", lambda: V("geometry.L") > A(),
              f"must be > paddle.amplitude = {_fmt(A)} m (the seawall at x0 + L must lie "
              "beyond the paddle's excursion x0 + A)", *A_dep)
    check("geometry.x_toe",
          lambda: V("geometry.x_left") <= V("geometry.x_toe") <= xw(),
          f"must be in [geometry.x_left, x_wall = x0 + L] = [{_fmt(lambda: V('geometry.x_left'))}"
          f", {_fmt(xw)}] m", "geometry.x_left", "geometry.x0", "geometry.L")
    check("geometry.fill_length",
          lambda: V("geometry.fill_length") is None
          or 0.0 < V("geometry.fill_length") <= V("geometry.L"),
          f"must be in (0, geometry.L = {_fmt(lambda: V('geometry.L'))}] m", "geometry.L")
    check("output.probe_heights",
          lambda: V("output.probe_heights") is None or (
              all(0.0 < z < V("geometry.wall_height") for z in V("output.probe_heights"))
              and all(a < b for a, b in zip(V("output.probe_heights"),
                                            V("output.probe_heights")[1:]))),
          f"must increase and lie in (0, geometry.wall_height = "
          f"{_fmt(lambda: V('geometry.wall_height'))}) m above the wall toe",
          "geometry.wall_height")
    check("output.probe_band",
          lambda: V("output.probe_band") is None
          or V("output.probe_band") >= 2.0 * V("resolution.h_over_dx") * V("resolution.dx"),
          "must be >= the kernel support 2h = 2 h_over_dx dx (a probe on the wall sums over it)",
          "resolution.h_over_dx", "resolution.dx")
    check("output.gauges",
          lambda: V("output.gauges") is None or (
              all(V("geometry.x0") + A() < x < xw() for x in V("output.gauges"))
              and all(a < b for a, b in zip(V("output.gauges"), V("output.gauges")[1:]))),
          f"must increase and lie between the paddle's excursion x0 + A = "
          f"{_fmt(lambda: V('geometry.x0') + A())} m and the wall x0 + L = {_fmt(xw)} m",
          "geometry.x0", "geometry.L", *A_dep)
    check("geometry.ds", lambda: V("geometry.ds") < V("geometry.wall_height"),
          f"must be < geometry.wall_height = {_fmt(lambda: V('geometry.wall_height'))} m "
          "(still water below the seawall crest)", "geometry.wall_height")

    geo_deps = ("geometry.x0", "geometry.L", "geometry.x_toe", "geometry.slope", "geometry.ds")
    y_bed_wall = lambda: V("geometry.slope") * max(0.0, xw() - V("geometry.x_toe"))  # noqa
    y_swl = lambda: y_bed_wall() + V("geometry.ds")  # noqa: E731
    y_top = lambda: y_swl() + V("geometry.headroom")  # noqa: E731
    check("geometry.paddle_height", lambda: V("geometry.paddle_height") > y_swl(),
          f"must be > the still-water level y_swl = {_fmt(y_swl)} m (paddle top above the water)",
          *geo_deps)
    check("geometry.paddle_height", lambda: V("geometry.paddle_height") < y_top(),
          f"must be < the domain top y_swl + headroom = {_fmt(y_top)} m",
          *geo_deps, "geometry.headroom")
    check("geometry.wall_height",
          lambda: y_bed_wall() + V("geometry.wall_height") < y_top(),
          f"the crest y_wall_toe + wall_height must be < the domain top y_swl + headroom = "
          f"{_fmt(y_top)} m (crest at {_fmt(lambda: y_bed_wall() + V('geometry.wall_height'))})",
          *geo_deps, "geometry.headroom")
    check("resolution.dx", lambda: V("resolution.dx") <= V("geometry.ds") / 10.0,
          f"must be <= geometry.ds / 10 = {_fmt(lambda: V('geometry.ds') / 10.0)} m "
          "(at least 10 particles over the depth at the wall)", "geometry.ds")
    check("walls.p1", lambda: V("walls.p1") > V("walls.p2"),
          f"must be > walls.p2 = {_fmt(lambda: V('walls.p2'))} (p1 > p2 > 0: a repulsive wall)",
          "walls.p2")
    check("walls.r0_over_dx",
          lambda: 0.5 <= V("walls.r0_over_dx") <= 2.0 * V("resolution.h_over_dx"),
          "must be in [0.5, 2 h/dx] = "
          f"[0.5, {_fmt(lambda: 2.0 * V('resolution.h_over_dx'))}] (0.5 dx <= r0 <= 2h)",
          "resolution.h_over_dx")
    check("output.probe_spacing", lambda: V("output.probe_spacing") <= V("geometry.ds"),
          f"must be in (0, geometry.ds = {_fmt(lambda: V('geometry.ds'))}] m", "geometry.ds")
    if V("fluid.c0") is not None:
        check("fluid.c0", lambda: V("fluid.v_max") / V("fluid.c0") <= MACH_MAX,
              f"gives Mach v_max / c0 = {_fmt(lambda: V('fluid.v_max') / V('fluid.c0'))} > "
              f"{MACH_MAX}; c0 must be >= {_fmt(lambda: V('fluid.v_max') / MACH_MAX)} m/s",
              "fluid.v_max")
    c0_deps = ("fluid.c0", "fluid.v_max") if V("fluid.c0") is not None else (
        "fluid.c0", "fluid.v_max", "fluid.mach")
    dt_deps = (*c0_deps, "resolution.dx", "resolution.h_over_dx", "time.cfl")
    dt = lambda: physics.cfl_time_step(  # noqa: E731
        V("resolution.h_over_dx") * V("resolution.dx"),
        V("fluid.c0") if V("fluid.c0") is not None
        else physics.sound_speed(V("fluid.v_max"), V("fluid.mach")),
        V("fluid.v_max"), V("time.cfl"))
    check("output.gauge_rate",
          lambda: not V("output.gauges")  # without gauges the rate is not used
          or 1.0 / V("time.t_end") <= V("output.gauge_rate") <= 1.0 / dt(),
          f"must be in [1/t_end, 1/dt] = [{_fmt(lambda: 1.0 / V('time.t_end'))}, "
          f"{_fmt(lambda: 1.0 / dt())}] Hz (at least one sample per run, at most one per step)",
          "time.t_end", *dt_deps)
    check("output.probe_rate",
          lambda: 1.0 / V("time.t_end") <= V("output.probe_rate") <= 1.0 / dt(),
          f"must be in [1/t_end, 1/dt] = [{_fmt(lambda: 1.0 / V('time.t_end'))}, "
          f"{_fmt(lambda: 1.0 / dt())}] Hz (at least one sample per run, at most one per step)",
          "time.t_end", *dt_deps)
    # an output interval longer than the run is allowed: a short run (--t-end) just writes fewer
    if has_paddle:
        check("paddle.t_start", lambda: V("paddle.t_start") < V("time.t_end"),
              f"must be < time.t_end = {_fmt(lambda: V('time.t_end'))} s", "time.t_end")
    return probs


def _fmt(fn) -> str:
    """Format a number computed by fn() for a message; '?' if it cannot be computed."""
    try:
        return f"{fn():.6g}"
    except Exception:  # a dependency is bad; the rule using it is skipped anyway
        return "?"


# --------------------------------------------------------------------------------------------
# derived numbers and LAMMPS variables
# --------------------------------------------------------------------------------------------

def _steps(interval: float, dt: float) -> int:
    """Steps between outputs for an interval [s]: 0 if interval is 0, else >= 1."""
    return 0 if interval <= 0.0 else max(1, round(interval / dt))


def paddle_motion(scene: Scene) -> tuple[float, float]:
    """(A [m], omega [rad/s]) of eq. (6) for the scene's paddle: as given, or from the target
    waves: omega = 2 pi / T, A = S / 2 with the Biesel stroke S at the still-water depth at
    the paddle (waves.piston_stroke).  (0, 0) without a paddle."""
    p = scene.paddle
    if p is None:
        return 0.0, 0.0
    if p.wave_height is None:
        return float(p.amplitude), float(p.omega)
    depth = float(_geo.still_water_depth(scene, scene.geometry.x0))
    stroke = waves.piston_stroke(p.wave_height, p.period, depth, scene.fluid.g)
    return 0.5 * stroke, 2.0 * math.pi / p.period


def derived(scene: Scene) -> dict[str, float | int]:
    """Resolved numbers of a scene, plain floats/ints in SI.

    h [m] smoothing length h_over_dx dx;  cutoff [m] = 2h (LAMMPS sph/taitwater cutoff);
    c0 [m/s] (override or v_max/mach);  mach [-] effective v_max/c0;  B [Pa] Tait stiffness;
    dt [s] CFL step;  mass [kg/m] rho0 dx^2 (2D, per unit depth);  x_wall [m];
    y_wall_toe [m] bed height at the wall;  y_swl [m] still-water level;  y_top [m] domain
    top;  y_crest [m] seawall crest;  depth_paddle [m] still-water depth at x0;
    D [m^2/s^2] wall strength (override or 5 g depth_paddle);  r0 [m];  b_spacing [m]
    boundary spacing;  probe_every, snapshot_every, restart_every, thermo_every [steps]
    (0 = off);  n_steps = ceil(t_end/dt) (a 1e-9 relative tolerance keeps exact multiples
    from gaining a step);  probe_band [m] x-width of the near-wall dump band = cutoff + dx;
    gauge_every [steps] gauge dump interval (0 = no gauges);  gauge_halfwidth [m] half-width
    of the dumped band around each gauge = 2h + dx (a kernel sum on the gauge line needs it).
    """
    g, f, r, w, t, o = (scene.geometry, scene.fluid, scene.resolution, scene.walls,
                        scene.time, scene.output)
    h = r.h_over_dx * r.dx
    c0 = float(f.c0) if f.c0 is not None else physics.sound_speed(f.v_max, f.mach)
    dt = physics.cfl_time_step(h, c0, f.v_max, t.cfl)
    xw = _geo.x_wall(scene)
    y_toe = float(_geo.bed_height(scene, xw))
    y_swl = y_toe + g.ds
    depth_paddle = float(_geo.still_water_depth(scene, g.x0))
    D = float(w.D) if w.D is not None else 5.0 * f.g * depth_paddle
    return {
        "h": h,
        "cutoff": 2.0 * h,
        "c0": c0,
        "mach": f.v_max / c0,
        "B": physics.tait_b(f.rho0, c0, f.gamma),
        "dt": dt,
        "mass": f.rho0 * r.dx * r.dx,
        "x_wall": xw,
        "y_wall_toe": y_toe,
        "y_swl": y_swl,
        "y_top": y_swl + g.headroom,
        "y_crest": y_toe + g.wall_height,
        "depth_paddle": depth_paddle,
        "D": D,
        "r0": w.r0_over_dx * r.dx,
        "b_spacing": w.spacing_over_dx * r.dx,
        "probe_every": max(1, round(1.0 / (o.probe_rate * dt))),
        "snapshot_every": _steps(o.snapshot_interval, dt),
        "restart_every": _steps(o.restart_interval, dt),
        "thermo_every": _steps(o.thermo_interval, dt),
        "n_steps": math.ceil(t.t_end / dt * (1.0 - 1e-9)),
        "probe_band": o.probe_band if o.probe_band is not None else 2.0 * h + r.dx,
        "gauge_every": max(1, round(1.0 / (o.gauge_rate * dt))) if o.gauges else 0,
        "gauge_halfwidth": 2.0 * h + r.dx,
    }
