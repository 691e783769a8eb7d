"""The sections of a scene: one frozen dataclass per TOML table, every field with its unit.

A scene file (``inputs/scenes/*.toml``) is a few top keys and these tables::

    name = "..."            description = "..."
    [geometry]  tank, paddle rest position, bed slope, seawall       (Geometry)
    [fluid]     Tait water, sound speed, artificial viscosity, g     (Fluid)
    [resolution] particle spacing, smoothing length, kernel          (Resolution)
    [paddle]    the wavemaker: eq. (6), regular, JONSWAP or a record -- optional (PaddleLaw)
    [walls]     eq. (5) repulsive boundary force -- optional, all defaults (Walls)
    [damping]   a passive damping zone before the far wall -- optional (Damping)
    [time]      end time, CFL number                                 (Time)
    [output]    wall probes, snapshots, restarts, thermo, gauges     (Output)
    [guard]     the run guard's speed bound -- optional              (Guard)
    [scheme]    the numerical scheme by name, and overrides -- optional (SchemeChoice)
    [run]       MPI ranks -- optional                                (Run)

Everything is SI (m, s, kg, Pa).  Coordinates (the contract shared with inputs/wave.in and
geometry.py): LAMMPS 2D, x horizontal with the paddle at small x and the seawall at large x,
y vertical, y = 0 the flat bed at the paddle.  The bed is y_b(x) = slope * max(0, x - x_toe)
up to the seawall at x_wall = x0 + L, and the still-water level is y_swl = y_b(x_wall) + ds.

This module only says what a scene holds.  What values are allowed is validate.py, how the
sections become one Scene is config.py, the numbers computed from them derive.py.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

from seawall.model import physics
from seawall.scene.schemes import DEFAULT_SCHEME, SCHEMES

TAIT_GAMMA = 7.0
"""The only Tait exponent LAMMPS' pair sph/taitwater supports (it hard-codes 7)."""

MACH_MAX = 0.3
"""Largest Mach number v_max/c0 accepted: beyond it density errors (~Mach^2) exceed ~10%."""


# --------------------------------------------------------------------------------------------
# field helpers: every field carries its unit, a one-line meaning and a kind for validation
# --------------------------------------------------------------------------------------------

def num(unit: str, doc: str, default: Any = dataclasses.MISSING, kind: str = "float"):
    """A dataclass field with metadata; kind is "float", "float?" (None allowed), "int",
    "int?", "str?", "bool?", "floats?" (a list of numbers, or None), "choice:a|b" or
    "choice?:a|b"."""
    return field(default=default, metadata={"unit": unit, "doc": doc, "kind": kind})


def coerce(obj) -> None:
    """In __post_init__: turn TOML/JSON integers given for float fields into floats."""
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        kind = f.metadata.get("kind", "")
        if kind == "floats?" and isinstance(v, (list, tuple)):
            object.__setattr__(obj, f.name, tuple(float(x) if type(x) is int else x for x in v))
        elif kind.startswith("float") and type(v) is int:
            object.__setattr__(obj, f.name, float(v))


_SECTION = dict(frozen=True, slots=True, kw_only=True)


class _Section:
    """Base of the section dataclasses: integers given for float fields become floats."""

    __slots__ = ()

    def __post_init__(self):
        coerce(self)


@dataclass(**_SECTION)
class Geometry(_Section):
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

    x0: float = num("m", "paddle rest position")
    L: float = num("m", "paddle-to-seawall distance; x_wall = x0 + L")
    slope: float = num("-", "bed slope tan(alpha), rising toward the wall; 0 = flat")
    ds: float = num("m", "still-water depth at the seawall")
    wall_height: float = num("m", "seawall crest above the bed at the wall")
    paddle_height: float = num("m", "paddle top above the flat bed y = 0")
    headroom: float = num("m", "domain top above the still-water level (reflecting lid)")
    x_left: float = num("m", "tank left end wall", 0.0)
    x_toe: float | None = num("m", "x where the bed slope starts (default x0)", None, "float?")
    fill_length: float | None = num("m", "fluid fills x0 .. x0 + fill_length (default L)",
                                    None, "float?")

    def __post_init__(self):
        coerce(self)
        if self.x_toe is None and isinstance(self.x0, float):
            object.__setattr__(self, "x_toe", self.x0)


@dataclass(**_SECTION)
class Fluid(_Section):
    """Weakly compressible water: Tait EOS (eq. 4), sound speed, viscosity, gravity.

    rho0   reference density [kg/m^3].
    gamma  Tait exponent [-]; must be 7 (LAMMPS pair sph/taitwater hard-codes it).
    mach   Mach number v_max / c0 [-] that sets c0 = v_max / mach (ignored if c0 is given).
    v_max  expected peak flow speed [m/s]; sets c0 and enters the CFL step.
    c0     optional sound-speed override [m/s]; when given it wins and mach = v_max / c0.
    alpha  Monaghan artificial viscosity coefficient [-] (LAMMPS ``visc``).
    g      gravitational acceleration [m/s^2], pointing to -y.

    mach and alpha are numerics: left out, they are the scheme's ([scheme], schemes.py).
    """

    v_max: float = num("m/s", "expected peak flow speed; c0 = v_max / mach")
    alpha: float = num("-", "Monaghan artificial viscosity alpha (default: the scheme's)", None)
    rho0: float = num("kg/m^3", "reference density", 1000.0)
    gamma: float = num("-", "Tait exponent (must be 7)", TAIT_GAMMA)
    mach: float = num("-", "Mach number v_max / c0 (default: the scheme's)", None)
    c0: float | None = num("m/s", "sound-speed override (wins over mach)", None, "float?")
    g: float = num("m/s^2", "gravitational acceleration", physics.STANDARD_GRAVITY)


@dataclass(**_SECTION)
class Resolution(_Section):
    """Particle resolution.

    dx         initial particle spacing [m] (fluid lattice).
    h_over_dx  smoothing length h / dx [-]; paper convention: the kernel support is 2h.
    kernel     "lucy" (LAMMPS' stock kernel), "cubic" (the paper's eq. 2 spline) or
               "wendland" (Wendland C2; pair sph/wcsph schemes only); all have support 2h.
               The reducer's probe kernel follows it.

    h_over_dx and kernel are numerics: left out, they are the scheme's ([scheme]).
    """

    dx: float = num("m", "initial particle spacing")
    h_over_dx: float = num("-", "smoothing length h / dx, kernel support 2h (default: the "
                           "scheme's)", None)
    kernel: str = num("-", "SPH kernel: lucy, cubic (eq. 2) or wendland (default: the "
                      "scheme's)", None, "choice:lucy|cubic|wendland")


@dataclass(**_SECTION)
class PaddleLaw(_Section):
    """The piston wavemaker at Geometry.x0, in one of four forms, told apart by the fields
    given (seawall.scene.paddle.paddle_form; docs/model.md "Sea states at the paddle"):

    eq6       the law itself, eq. (6): x_p = x0 + A [1 - exp(lambda tau)] sin(omega tau),
              tau = t - t_start: amplitude, omega and lam (the paper's form).
    regular   the regular waves it must make: wave_height and period, and lam; then
              omega = 2 pi / T and A = S / 2, the stroke S from the Biesel transfer function
              at the still-water depth at the paddle, k from the dispersion relation
              (:func:`paddle_motion`); after the ramp the paddle is a plain sinusoid.
    jonswap   an irregular sea state: Hs and Tp, optionally jonswap_gamma, duration, seed,
              n_components, ramp: a random-phase sum of JONSWAP components (Goda's form,
              seawall.model.spectra), each made by its Biesel stroke (model.paddle_series).
    series    a record in a file of two columns, time [s] and either the paddle
              displacement from x0 [m] (series_kind = "displacement") or the target
              elevation at the paddle [m] ("elevation": turned into stroke by FFT and
              Biesel); optionally ramp.

    The jonswap and series forms drive fix wave/paddle with a table the runner writes.

    amplitude    A [m], > 0 (eq6).
    lam          ramp rate lambda [1/s], < 0: the amplitude grows as 1 - exp(lambda tau)
                 (eq6, regular).
    omega        angular frequency [rad/s], > 0 (eq6).
    wave_height  target height H [m] of the regular waves, > 0 (regular).
    period       their period T [s], > 0 (regular).
    Hs           significant wave height Hm0 = 4 sqrt(m0) [m] at the paddle (jonswap).
    Tp           peak period [s] (jonswap).
    jonswap_gamma  peak enhancement factor gamma [-], in [1, 7]; default 3.3 (jonswap).
    duration     length of the sea state [s]; default time.t_end - t_start (jonswap).
    seed         seed of the random phases (numpy default_rng), >= 0 (jonswap; required).
    n_components number of components, in [1, 4096]; default 256 (jonswap).
    ramp         half-cosine taper at both ends [s]; default 2 Tp (jonswap), 0 (series).
    series_file  the record: text, two columns, '#' comments (series); a relative path is
                 relative to the scene file.
    series_kind  "displacement" (default) or "elevation" (series).
    absorb       true: active wave absorption at the paddle (fix wave/paddle absorb: the
                 first-order shallow-water form of Schaffer & Klopman 2000, as DualSPHysics'
                 AWAS), so that waves reflected off the seawall leave through the paddle
                 instead of building up in the flume; default false.  Every form but a
                 series of displacements (which has no target elevation); an eq6 or
                 regular paddle is then run from a table of its law.
    absorb_band  width [m] of each of the two bands of water in front of the paddle face
                 whose volumes give the elevation at the face (absorb; the plugin's doc
                 page fix_wave_paddle.rst); default half the still-water depth
                 at the paddle, at least 4 dx (scene.paddle.absorb_band); in [2 dx, L / 4].
    absorb_drift time constant [s] (fix wave/paddle drift), > 0: the absorption ignores
                 what is slower (the running mean of its error over it is taken out, the
                 paddle pulled back to its table); default none.  Ten peak periods leave
                 the wave band absorbed and keep a long record's offset bounded.
    t_start      time the paddle starts moving [s] (every form).

    Note: lam = 0 is rejected although fix wave/paddle accepts it: then 1 - exp(0 tau) = 0 for
    all tau and the paddle never moves (it is not "no ramp").  For an almost instant start use
    a large negative lambda; for a still paddle wall omit [paddle].
    """

    amplitude: float | None = num("m", "paddle stroke amplitude A (eq6)", None, "float?")
    lam: float | None = num("1/s", "ramp rate lambda (< 0; eq6, regular)", None, "float?")
    omega: float | None = num("rad/s", "angular frequency (eq6)", None, "float?")
    wave_height: float | None = num("m", "target regular-wave height H (with period)", None,
                                    "float?")
    period: float | None = num("s", "target regular-wave period T (with wave_height)", None,
                               "float?")
    Hs: float | None = num("m", "JONSWAP significant wave height Hm0 (with Tp)", None, "float?")
    Tp: float | None = num("s", "JONSWAP peak period (with Hs)", None, "float?")
    jonswap_gamma: float | None = num("-", "JONSWAP peak enhancement factor (default 3.3)",
                                      None, "float?")
    duration: float | None = num("s", "sea-state length (default t_end - t_start)", None,
                                 "float?")
    seed: int | None = num("-", "random-phase seed (numpy default_rng)", None, "int?")
    n_components: int | None = num("-", "number of JONSWAP components (default 256)", None,
                                   "int?")
    ramp: float | None = num("s", "taper at both ends (default 2 Tp; series 0)", None,
                             "float?")
    series_file: str | None = num("-", "file of a paddle displacement or elevation record",
                                  None, "str?")
    series_kind: str | None = num("-", "what series_file holds (default displacement)", None,
                                  "choice?:displacement|elevation")
    absorb: bool | None = num("-", "active absorption at the paddle (default false)", None,
                              "bool?")
    absorb_band: float | None = num("m", "width of absorb's elevation band (default depth / 2)",
                                    None, "float?")
    absorb_drift: float | None = num("s", "absorb's drift time constant (default: none)", None,
                                     "float?")
    t_start: float = num("s", "time the paddle starts", 0.0)


@dataclass(**_SECTION)
class Walls(_Section):
    """The repulsive boundary force, eq. (5) in Monaghan's (1994) form (fix wall/sph/lj):
    F = m D [(r0/r)^p1 - (r0/r)^p2] r / r^2 for r < r0.

    D                strength [m^2/s^2]; None -> 5 g H_max, H_max the depth at the paddle.
    p1, p2           exponents [-], p1 > p2 > 0.
    r0_over_dx       range r0 / dx [-].
    spacing_over_dx  boundary-particle spacing / dx [-].
    treatment        "lj" (the paper: LJ line only, no SPH sums with the wall) or "lj+adami":
                     the LJ line plus wall layers on the fluid's lattice that take part in the
                     SPH sums with the Adami, Hu & Adams (2012) wall pressure
                     (fix sph/wall/pressure); left out, the scheme's ([scheme]).
    paddle_suction   lowest pressure of the paddle's wall layers [Pa] (lj+adami), <= 0: 0 = no
                     suction (the water leaves a paddle that outruns it); -101325 = one
                     atmosphere of it (fix sph/wall/pressure keyword pmin).
    """

    D: float | None = num("m^2/s^2", "strength; default 5 g H_max", None, "float?")
    p1: float = num("-", "repulsive exponent", 12.0)
    p2: float = num("-", "attractive-side exponent", 4.0)
    r0_over_dx: float = num("-", "force range r0 / dx", 1.0)
    spacing_over_dx: float = num("-", "boundary particle spacing / dx", 0.5)
    treatment: str = num("-", "wall treatment: lj (paper) or lj+adami (Adami et al. 2012 "
                         "wall layers; default: the scheme's)", None, "choice:lj|lj+adami")
    paddle_suction: float = num("Pa", "lowest pressure of the paddle's wall layers (lj+adami); "
                                "0: no suction", 0.0)


DAMPING_RATE = 10.0
"""1/s: the damping zone's default rate at the far wall (DualSPHysics' default redumax)."""


@dataclass(**_SECTION)
class Damping(_Section):
    """A passive damping zone in front of the far wall ([damping], optional): the fluid's
    velocity is relaxed to rest there, so that waves run out instead of reflecting (a scene
    whose far end stands for open water: a calibration flume without the seawall, a check
    of the incident waves).

    length  the zone's length [m]: it covers x_wall - length <= x <= x_wall, the whole depth.
            Required in the table; a scene without [damping] has no zone.  One wavelength
            of the longest wave that matters or more (docs/model.md "The damping zone").
    rate    the damping rate at the far wall [1/s]: the fluid in the zone feels the force
            -m rate s^2 v, s = (x - x_wall + length) / length rising from 0 at the zone's
            start to 1 at the wall (DualSPHysics' damping zone, redumax, written as a force
            so that every integrator takes it).  Default DAMPING_RATE.
    """

    length: float = num("m", "damping zone length in front of the far wall")
    rate: float = num("1/s", "damping rate at the far wall", DAMPING_RATE)


@dataclass(**_SECTION)
class Time(_Section):
    """Run length and step.

    t_end  simulated time [s].
    cfl    CFL number [-]; dt = cfl h / (c0 + v_max) (physics.cfl_time_step); left out, the
           scheme's ([scheme]).
    """

    t_end: float = num("s", "simulated time")
    cfl: float = num("-", "CFL number (default: the scheme's)", None)


@dataclass(**_SECTION)
class Output(_Section):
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

    probe_spacing: float = num("m", "pressure probe spacing along the wall face")
    probe_rate: float = num("Hz", "near-wall dump frequency", 200.0)
    snapshot_interval: float = num("s", "full-field snapshot interval; 0 = none", 0.0)
    restart_interval: float = num("s", "restart interval; 0 = none", 0.0)
    thermo_interval: float = num("s", "thermo interval; 0 = off", 0.1)
    probe_heights: tuple[float, ...] | None = num(
        "m", "explicit probe heights above the wall toe (default every probe_spacing)", None,
        "floats?")
    probe_band: float | None = num("m", "near-wall dump band width (default 2h + dx)", None,
                                   "float?")
    gauges: tuple[float, ...] | None = num("m", "x of free-surface wave gauges (default none)",
                                           None, "floats?")
    gauge_rate: float = num("Hz", "wave-gauge dump frequency", 50.0)
    wall_dump: str = num("-", "near-wall dump format: text or binary (faster to reduce, no "
                         "resume)", "text", "choice:text|binary")


@dataclass(**_SECTION)
class Guard(_Section):
    """The run guard (fix sph/guard, seawall.run.guards): its speed and energy bounds.

    speed_over_c0  the guard stops the run when a fluid particle is faster than this times c0
                   [-].  Default 0.5 (why: seawall.run.guards); a scene that throws
                   transient jets faster than that, which the run should get through, raises
                   it (the density, noise and penetration checks stay as they are).
    energy_rise    in a scene without a paddle, the guard stops the run when the fluid's
                   mechanical energy (kinetic, potential, elastic) rises above its lowest
                   value by more than this fraction of the fluid's potential energy [-]:
                   nothing feeds such a fluid energy, so a rise is an instability.
                   Default 0.01 (why: seawall.run.guards).
    """

    speed_over_c0: float = num("-", "run guard's speed bound / c0", 0.5)
    energy_rise: float = num("-", "run guard's energy-rise bound / potential energy (no "
                             "paddle)", 0.01)


@dataclass(**_SECTION)
class SchemeChoice(_Section):
    """The numerical scheme ([scheme]): its name and overrides of its own values.

    name        one of seawall.scene.schemes.SCHEMES (default DEFAULT_SCHEME); it supplies
                every numerical field the scene leaves out (schemes.SCHEMED).
    integrator  "sph" (LAMMPS' fix sph) or "pc", "symplectic", "verlet" (fix sph/integrate).
    diffusion   density diffusion: "none", "molteni" or "fourtakas" (pair sph/wcsph).
    delta       the diffusion coefficient [-], in (0, 1].
    """

    name: str = num("-", "numerical scheme (seawall.scene.schemes)", DEFAULT_SCHEME,
                    "choice:" + "|".join(SCHEMES))
    integrator: str = num("-", "time integrator (default: the scheme's)", None,
                          "choice:sph|pc|symplectic|verlet")
    diffusion: str = num("-", "density diffusion (default: the scheme's)", None,
                         "choice:none|molteni|fourtakas")
    delta: float = num("-", "density diffusion coefficient (default: the scheme's)", None)


@dataclass(**_SECTION)
class Run(_Section):
    """How to run: ranks = number of MPI ranks (>= 1)."""

    ranks: int = num("-", "MPI ranks", 2, "int")


# Section table name -> class, in TOML order.
SECTIONS: dict[str, type] = {
    "geometry": Geometry, "fluid": Fluid, "resolution": Resolution, "paddle": PaddleLaw,
    "walls": Walls, "damping": Damping, "time": Time, "output": Output, "guard": Guard,
    "scheme": SchemeChoice, "run": Run,
}
OPTIONAL_SECTIONS = ("paddle", "damping")  # absent from a file: None (no paddle, no zone)
DEFAULTED_SECTIONS = {"walls": Walls, "guard": Guard, "scheme": SchemeChoice,
                      "run": Run}  # may be absent from a file


TOP_KEYS = ("name", "description")
"""The keys of a scene file outside its tables."""

FIELD_OWNER: dict[str, str] = {}
"""Bare field name -> its section (every field name is unique across the sections)."""
for _sec, _cls in SECTIONS.items():
    for _f in dataclasses.fields(_cls):
        assert _f.name not in FIELD_OWNER, f"field name {_f.name} is not unique"
        FIELD_OWNER[_f.name] = _sec
del _sec, _cls, _f


def dotted_names() -> list[str]:
    """Every field's dotted TOML name, "geometry.x0" ... "run.ranks"."""
    return [f"{s}.{f.name}" for s, c in SECTIONS.items() for f in dataclasses.fields(c)]
