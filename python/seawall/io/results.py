"""The per-run HDF5 results file: layout, writer, reader, layout check.

One file per run (``results.h5`` in the run directory), self-describing: every dataset has
``units`` and ``description`` attributes; the root carries ``scene_json`` (the resolved scene
of run.json), ``versions_json`` (seawall, lammps, numpy, MDAnalysis, h5py, python of the
reduction, plus ``run``: the versions run.json recorded), ``created`` (UTC, ISO 8601),
``format`` / ``format_version``, ``warnings_json`` (e.g. a truncated dump) and the reduction
parameters (kernel, h, support, alpha_cut, wet_threshold, x_wall, ...).

Groups ``/paddle``, ``/surface``, ``/paddle_gap``, ``/gauges``, ``/overtopping``, ``/impacts``,
``/reflection`` and ``/design`` always exist; their attribute ``present`` is False (and their
datasets empty, scalars NaN) when the run had no paddle, no snapshot dump (``/paddle_gap``:
either), no gauges, no overtopping count (overtopping.dat), fewer than two waves at the wall
(``/impacts``) or fewer than three gauges (``/reflection``, and ``/design``, which needs the
incident waves).  A group's string attributes say how its numbers were made (e.g.
``/impacts`` ``F_1_250_method``, ``/design`` ``proverbs_class``).

Conventions: pressures are NaN where ``/wall/valid`` is False (dry probe); force and moment
integrate the wet probes only (dry probes count as p = 0) over the probe span, trapezoid rule.
"""

from __future__ import annotations

import datetime as _dt
import json
import platform
from collections.abc import Mapping
from pathlib import Path

import h5py
import numpy as np

FORMAT = "seawall-results"
FORMAT_VERSION = 6  # 2: /paddle_gap; 3: /surface/eta_body; 4: /wall/wall_kernel_sum;
# 5: /overtopping, /impacts, /reflection, /design; 6: /paddle's absorption columns

# path -> (units, description, ndim); "1" = dimensionless / count / flag.
LAYOUT = {
    "wall/z": ("m", "height y of each pressure probe on the wall face x = x_wall", 1),
    "wall/time": ("s", "frame time = step * dt of the near-wall dump frames", 1),
    "wall/step": ("1", "LAMMPS time step of each frame", 1),
    "wall/n_particles": ("1", "fluid particles in the near-wall dump frame", 1),
    "wall/pressure_shepard": ("Pa", "Shepard estimate sum p V W / sum V W at (x_wall, z), "
                              "over the fluid and the wall particles; NaN where not valid; "
                              "shape [time, z]", 2),
    "wall/pressure_alpha": ("Pa", "eq. (8) estimate alpha_cut sum p V W at (x_wall, z); NaN "
                            "where not valid; shape [time, z]", 2),
    "wall/valid": ("1", "probe wet: kernel_sum >= wet_threshold (1 - wall_kernel_sum) and "
                   ">= 1 fluid neighbour; [time, z]", 2),
    "wall/kernel_sum": ("1", "sum V W over the fluid at the probe; [time, z]", 2),
    "wall/wall_kernel_sum": ("1", "sum V W over the wall particles that carry the fluid's "
                             "pressure (Adami layers; 0 with LJ walls); the Shepard "
                             "denominator is kernel_sum + wall_kernel_sum; [time, z]", 2),
    "wall/n_neighbours": ("1", "fluid particles within the kernel support 2h; [time, z]", 2),
    "wall/force_shepard": ("N/m", "horizontal force per metre of wall, trapezoid integral of "
                           "pressure_shepard over z (dry probes = 0)", 1),
    "wall/force_alpha": ("N/m", "horizontal force per metre of wall from pressure_alpha", 1),
    "wall/moment_shepard": ("N m/m", "overturning moment about the wall toe per metre, "
                            "integral of pressure_shepard (z - y_wall_toe) dz", 1),
    "wall/moment_alpha": ("N m/m", "overturning moment about the wall toe from "
                          "pressure_alpha", 1),
    "wall/peak_pressure": ("Pa", "per-probe maximum of pressure_shepard over valid frames "
                           "(NaN if never valid)", 1),
    "wall/peak_time": ("s", "time of peak_pressure", 1),
    "wall/peak_pressure_alpha": ("Pa", "per-probe maximum of pressure_alpha over valid "
                                 "frames", 1),
    "wall/peak_time_alpha": ("s", "time of peak_pressure_alpha", 1),
    "wall/hydrostatic": ("Pa", "hydrostatic reference rho0 g max(y_swl - z, 0)", 1),
    "paddle/time": ("s", "time of the paddle.dat rows (fix ave/time)", 1),
    "paddle/step": ("1", "LAMMPS time step of the paddle.dat rows", 1),
    "paddle/x_commanded": ("m", "paddle x from eq. (6) with the run's law "
                           "(seawall.model.paddle.paddle_position)", 1),
    "paddle/x_measured": ("m", "paddle x measured in the run (paddle.dat)", 1),
    "paddle/v_measured": ("m/s", "paddle velocity measured in the run (paddle.dat)", 1),
    "paddle/eta_measured": ("m", "active absorption: the elevation measured at the paddle face "
                            "(fix wave/paddle absorb; NaN without absorption)", 1),
    "paddle/eta_target": ("m", "active absorption: the target elevation at the paddle (the "
                          "table's third column; NaN without absorption)", 1),
    "paddle/absorb_offset": ("m", "active absorption: the paddle's offset from its table, the "
                             "integral of the correction velocity (NaN without absorption)", 1),
    "surface/time": ("s", "time of the full snapshots", 1),
    "surface/step": ("1", "LAMMPS time step of the full snapshots", 1),
    "surface/x": ("m", "centres of the dx-wide bins x_wall - k dx", 1),
    "surface/eta": ("m", "free-surface height y: highest fluid particle in the bin + dx/2, "
                    "spray included; NaN in empty bins; shape [time, x]", 2),
    "surface/eta_body": ("m", "surface of the water body: highest fluid particle + dx/2 "
                         "reached from the lowest of the bin and its neighbours by vertical "
                         "steps of at most 2h (seawall.reduce.surface.body_top), spray and sheets "
                         "thrown above it left out; VOF: the first alpha = 0.5 crossing above the bed; NaN in "
                         "empty bins; shape [time, x]", 2),
    "paddle_gap/time": ("s", "time of the full snapshots", 1),
    "paddle_gap/step": ("1", "LAMMPS time step of the full snapshots", 1),
    "paddle_gap/y": ("m", "centres of the height bands (4 dx high, from y = 0 to the "
                     "still-water level) in front of the paddle face", 1),
    "paddle_gap/x_paddle": ("m", "paddle face x in the snapshot (mean x of its particles)", 1),
    "paddle_gap/gap": ("m", "x of the nearest fluid particle in front of the paddle face in "
                       "the band, minus x_paddle: dx at rest, more where the water has left "
                       "the paddle (seawall.reduce.surface.paddle_gap); NaN: no fluid within 1 m; "
                       "shape [time, y]", 2),
    "gauges/time": ("s", "time of the wave-gauge dump frames", 1),
    "gauges/step": ("1", "LAMMPS time step of the wave-gauge dump frames", 1),
    "gauges/x": ("m", "x of each wave gauge (scene output.gauges)", 1),
    "gauges/eta": ("m", "free-surface elevation above the still-water level y_swl: highest y "
                   "with kernel sum 1/2 on the gauge line (seawall.reduce.gauges); NaN dry; "
                   "shape [time, gauge]", 2),
    "overtopping/time": ("s", "time of the overtopping.dat rows", 1),
    "overtopping/count": ("1", "fluid particles behind the seawall face below its crest", 1),
    "overtopping/volume": ("m^3/m", "overtopped volume per metre of wall, count dx^2", 1),
    "overtopping/q_mean": ("m^3/s/m", "mean discharge (V(t_to) - V(t_from)) / (t_to - t_from)", 0),
    "overtopping/q_mean_l": ("l/s/m", "q_mean in litres per second per metre", 0),
    "overtopping/t_from": ("s", "start of the mean discharge's window", 0),
    "overtopping/t_to": ("s", "end of the mean discharge's window", 0),
    "overtopping/event_start": ("s", "start of each overtopping event (increments of V less "
                                "than a wave period apart)", 1),
    "overtopping/event_end": ("s", "end of each overtopping event", 1),
    "overtopping/event_volume": ("m^3/m", "volume of each overtopping event", 1),
    "overtopping/event_max": ("m^3/m", "largest event volume (0: no overtopping)", 0),
    "overtopping/n_events": ("1", "number of overtopping events", 0),
    "overtopping/capacity": ("m^3/m", "what the strip behind the wall holds below the crest", 0),
    "impacts/wave_start": ("s", "start of each wave of the wall force record "
                           "(seawall.reduce.impacts)", 1),
    "impacts/wave_end": ("s", "end of each wave", 1),
    "impacts/peak_force": ("N/m", "largest force_shepard of each wave", 1),
    "impacts/peak_time": ("s", "time of peak_force", 1),
    "impacts/rise_time": ("s", "rise from still water to the peak: 10-100 % time / 0.9", 1),
    "impacts/impulse": ("N s/m", "integral of the force above still water over the wave", 1),
    "impacts/peak_profile": ("Pa", "pressure_shepard at each wave's peak; [wave, z]", 2),
    "impacts/z": ("m", "probe heights of peak_profile (= /wall/z)", 1),
    "impacts/F_1_250": ("N/m", "force exceeded by 1 wave in 250 (estimator: attribute "
                        "F_1_250_method)", 0),
    "impacts/n_waves": ("1", "waves in the record", 0),
    "impacts/p_max": ("Pa", "largest valid pressure_shepard of the record", 0),
    "impacts/p_max_time": ("s", "time of p_max", 0),
    "impacts/p_max_z": ("m", "height of p_max", 0),
    "impacts/f_static": ("N/m", "still-water force: mean force_shepard before the first wave "
                         "can reach the wall", 0),
    "reflection/f": ("Hz", "frequencies of the split (Mansard & Funke 1980)", 1),
    "reflection/S_incident": ("m^2/Hz", "incident variance density (NaN: singular spacing)", 1),
    "reflection/S_reflected": ("m^2/Hz", "reflected variance density (NaN: singular spacing)", 1),
    "reflection/Hm0_incident": ("m", "4 sqrt(m0) of the incident spectrum", 0),
    "reflection/Hm0_reflected": ("m", "4 sqrt(m0) of the reflected spectrum", 0),
    "reflection/Kr": ("1", "reflection coefficient Hm0_reflected / Hm0_incident", 0),
    "reflection/Tp": ("s", "peak period of the incident spectrum", 0),
    "reflection/Tm10_incident": ("s", "m_-1 / m0 of the incident spectrum", 0),
    "reflection/x": ("m", "x of the gauges used", 1),
    "reflection/depth": ("m", "still-water depth taken for the gauges", 0),
    "reflection/excluded_energy": ("1", "share of the band's energy at singular frequencies", 0),
    "design/q_eurotop": ("m^3/s/m", "EurOtop (2018) mean-value q for the incident Hm0_incident, "
                         "Tm10_incident (equation: attribute eurotop_equation)", 0),
    "design/q_eurotop_lower90": ("m^3/s/m", "lower edge of EurOtop's 90 % band", 0),
    "design/q_eurotop_upper90": ("m^3/s/m", "upper edge of EurOtop's 90 % band", 0),
    "design/impulsiveness": ("1", "h^2 / (Hm0 L_m-1,0) at the wall toe", 0),
    "design/Rc": ("m", "crest freeboard above still water", 0),
    "design/h_s": ("m", "still-water depth at the wall", 0),
    "design/Hs_star": ("1", "Hm0_incident / h_s of the PROVERBS map (class: attribute "
                       "proverbs_class)", 0),
}

NAN_IF_ABSENT = ("paddle/eta_measured", "paddle/eta_target", "paddle/absorb_offset")
"""Datasets a group's data may leave out: written as NaN on the group's time."""
GROUPS = ("wall", "paddle", "surface", "paddle_gap", "gauges", "overtopping", "impacts",
          "reflection", "design")
ROOT_ATTRS = ("format", "format_version", "scene_json", "versions_json", "created",
              "warnings_json")


def wall_units() -> dict:
    """Units of the /wall datasets keyed by their name (what WallPressure.results.units holds)."""
    return {k.split("/", 1)[1]: v[0] for k, v in LAYOUT.items() if k.startswith("wall/")}


def library_versions() -> dict:
    """Versions of the reduction stack (lammps: the installed wheel, or None)."""
    from importlib import metadata

    import MDAnalysis

    from seawall import __version__

    def dist(name):
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None

    return {"seawall": __version__, "lammps": dist("lammps"), "numpy": np.__version__,
            "MDAnalysis": MDAnalysis.__version__, "h5py": h5py.__version__,
            "scipy": dist("scipy"), "matplotlib": dist("matplotlib"),
            "python": platform.python_version()}


def _group_data(group: str, data):
    names = [k.split("/", 1)[1] for k in LAYOUT if k.startswith(group + "/")]
    if data is None:
        return False, {n: np.zeros((0,) * LAYOUT[f"{group}/{n}"][2]) if LAYOUT[f"{group}/{n}"][2]
                       else np.array(np.nan) for n in names}
    data = dict(data)
    for n in names:  # a run without absorption (or a reducer from before it) gives them NaN
        if n not in data and f"{group}/{n}" in NAN_IF_ABSENT:
            data[n] = np.full(np.shape(data["time"]), np.nan)
    missing = [n for n in names if n not in data]
    if missing:
        raise ValueError(f"write_results: {group} data lacks {missing}")
    return True, {n: np.asarray(data[n]) for n in names}


def _json(obj) -> str:
    def default(o):
        if isinstance(o, np.generic):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, Path):
            return str(o)
        raise TypeError(f"not JSON serialisable: {type(o).__name__}")
    return json.dumps(obj, default=default, sort_keys=True)


def write_results(path, *, wall, paddle=None, surface=None, gauges=None, paddle_gap=None,
                  overtopping=None, impacts=None, reflection=None, design=None,
                  scene=None, run_versions=None, attrs=None, warnings=()) -> Path:
    """Write one run's results to `path` (overwritten) and return it.

    wall : mapping with every ``wall/*`` name of LAYOUT (e.g. ``WallPressure.results``).
    paddle : mapping with time, step, x_commanded, x_measured, v_measured, eta_measured,
        eta_target, absorb_offset (NaN without absorption), or None.
    surface : mapping with time, step, x, eta, eta_body, or None.
    gauges : mapping with time, step, x, eta (wave gauges), or None.
    paddle_gap : mapping with time, step, y, x_paddle, gap (seawall.reduce.surface.paddle_gap), or None.
    overtopping, impacts, reflection, design : mappings with their LAYOUT names
    (seawall.reduce.design), or None; a key "attrs" (a dict of strings) becomes the group's
    attributes.
    scene : the resolved scene dict (run.json "scene"); run_versions: run.json "versions".
    attrs : extra scalar root attributes (reduction parameters); warnings: list of strings.
    """
    path = Path(path)
    groups = {g: _group_data(g, d) for g, d in (("wall", wall), ("paddle", paddle),
                                                ("surface", surface),
                                                ("paddle_gap", paddle_gap), ("gauges", gauges),
                                                ("overtopping", overtopping),
                                                ("impacts", impacts),
                                                ("reflection", reflection),
                                                ("design", design))}
    group_attrs = {g: dict((d or {}).get("attrs", {}))
                   for g, d in (("overtopping", overtopping), ("impacts", impacts),
                                ("reflection", reflection), ("design", design))}
    if not groups["wall"][0]:
        raise ValueError("write_results: wall data is required")
    versions = library_versions()
    versions["run"] = dict(run_versions or {})
    tmp = path.with_name(path.name + ".tmp")
    try:
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["scene_json"] = _json(scene or {})
            f.attrs["versions_json"] = _json(versions)
            f.attrs["created"] = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
            f.attrs["warnings_json"] = _json(list(warnings))
            for key, value in (attrs or {}).items():
                if key in ROOT_ATTRS:
                    raise ValueError(f"write_results: attrs may not override {key!r}")
                f.attrs[key] = "null" if value is None else value
            for group, (present, arrays) in groups.items():
                g = f.create_group(group)
                g.attrs["present"] = present
                for key, value in group_attrs.get(group, {}).items():
                    g.attrs[key] = value
                for name, arr in arrays.items():
                    units, desc, ndim = LAYOUT[f"{group}/{name}"]
                    if arr.ndim != ndim:
                        raise ValueError(f"write_results: {group}/{name} must be {ndim}-D, "
                                         f"got shape {arr.shape}")
                    # byte shuffle + deflate level 1 (standard HDF5 filters): smaller than
                    # level 4 alone on these doubles, and less of reduce_run's time
                    big = arr.size > 4096
                    ds = g.create_dataset(name, data=arr, compression="gzip" if big else None,
                                          compression_opts=1 if big else None, shuffle=big)
                    ds.attrs["units"] = units
                    ds.attrs["description"] = desc
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    tmp.replace(path)
    return path


class RunResults(Mapping):
    """Read-only view of a results file: ``res["wall/pressure_shepard"]`` -> numpy array.

    Also ``res.units[key]``, ``res.description[key]``, ``res.attrs`` (root attributes),
    ``res.scene`` and ``res.versions`` (parsed JSON), ``res.warnings``, ``res.present[group]``.
    """

    def __init__(self, path):
        self.path = Path(path)
        self._data, self.units, self.description, self.present = {}, {}, {}, {}
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: _attr(v) for k, v in f.attrs.items()}
            for gname, g in f.items():
                self.present[gname] = bool(g.attrs.get("present", True))
                for name, ds in g.items():
                    key = f"{gname}/{name}"
                    self._data[key] = ds[()]
                    self.units[key] = _attr(ds.attrs.get("units", ""))
                    self.description[key] = _attr(ds.attrs.get("description", ""))
        self.scene = json.loads(self.attrs.get("scene_json", "{}"))
        self.versions = json.loads(self.attrs.get("versions_json", "{}"))
        self.warnings = json.loads(self.attrs.get("warnings_json", "[]"))

    def __getitem__(self, key):
        return self._data[key]

    def __iter__(self):
        return iter(self._data)

    def __len__(self):
        return len(self._data)


def _attr(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


def read_results(path) -> RunResults:
    """Open a results file written by :func:`write_results`."""
    return RunResults(path)


def check_layout(path) -> list[str]:
    """Problems with `path` against LAYOUT (empty list: the file has the layout)."""
    problems = []
    with h5py.File(path, "r") as f:
        for a in ROOT_ATTRS:
            if a not in f.attrs:
                problems.append(f"root attribute {a!r} missing")
        if f.attrs.get("format") not in (FORMAT, FORMAT.encode()):
            problems.append(f"root attribute format is not {FORMAT!r}")
        for a in ("scene_json", "versions_json", "warnings_json"):
            if a in f.attrs:
                try:
                    json.loads(_attr(f.attrs[a]))
                except (TypeError, ValueError):
                    problems.append(f"root attribute {a!r} is not JSON")
        if "versions_json" in f.attrs:
            try:
                v = json.loads(_attr(f.attrs["versions_json"]))
                for k in ("seawall", "lammps", "numpy", "MDAnalysis", "h5py", "python"):
                    if k not in v:
                        problems.append(f"versions_json lacks {k!r}")
            except (TypeError, ValueError):
                pass
        for g in GROUPS:
            if g not in f:
                problems.append(f"group /{g} missing")
            elif "present" not in f[g].attrs:
                problems.append(f"group /{g} lacks attribute 'present'")
        for key, (units, _desc, ndim) in LAYOUT.items():
            if key not in f:
                problems.append(f"dataset /{key} missing")
                continue
            ds = f[key]
            got = _attr(ds.attrs.get("units"))
            if got != units:
                problems.append(f"/{key} units {got!r}, expected {units!r}")
            if not _attr(ds.attrs.get("description", "")):
                problems.append(f"/{key} has no description")
            if ds.ndim != ndim:
                problems.append(f"/{key} is {ds.ndim}-D, expected {ndim}-D")
        if not problems:
            nt, nz = f["wall/time"].shape[0], f["wall/z"].shape[0]
            for name in ("pressure_shepard", "pressure_alpha", "valid", "kernel_sum",
                         "wall_kernel_sum", "n_neighbours"):
                if f[f"wall/{name}"].shape != (nt, nz):
                    problems.append(f"/wall/{name} shape {f[f'wall/{name}'].shape}, "
                                    f"expected {(nt, nz)}")
            for name in ("step", "n_particles", "force_shepard", "force_alpha",
                         "moment_shepard", "moment_alpha"):
                if f[f"wall/{name}"].shape != (nt,):
                    problems.append(f"/wall/{name} shape mismatch with /wall/time")
            for name in ("hydrostatic", "peak_pressure", "peak_time", "peak_pressure_alpha",
                         "peak_time_alpha"):
                if f[f"wall/{name}"].shape != (nz,):
                    problems.append(f"/wall/{name} shape mismatch with /wall/z")
            if f["wall/valid"].dtype != bool:
                problems.append("/wall/valid is not boolean")
            npd = f["paddle/time"].shape[0]
            for name in ("step", "x_commanded", "x_measured", "v_measured", "eta_measured",
                         "eta_target", "absorb_offset"):
                if f[f"paddle/{name}"].shape != (npd,):
                    problems.append(f"/paddle/{name} shape mismatch with /paddle/time")
            nt, ny = f["paddle_gap/time"].shape[0], f["paddle_gap/y"].shape[0]
            if f["paddle_gap/gap"].shape != (nt, ny):
                problems.append(f"/paddle_gap/gap shape {f['paddle_gap/gap'].shape}, "
                                f"expected {(nt, ny)}")
            for name in ("step", "x_paddle"):
                if f[f"paddle_gap/{name}"].shape != (nt,):
                    problems.append(f"/paddle_gap/{name} shape mismatch with /paddle_gap/time")
            for g in ("surface", "gauges"):  # both: time, step, x and eta [time, x]
                nt, nx = f[f"{g}/time"].shape[0], f[f"{g}/x"].shape[0]
                for name in ("eta", "eta_body") if g == "surface" else ("eta",):
                    if f[f"{g}/{name}"].shape != (nt, nx):
                        problems.append(f"/{g}/{name} shape {f[f'{g}/{name}'].shape}, "
                                        f"expected {(nt, nx)}")
                if f[f"{g}/step"].shape != (nt,):
                    problems.append(f"/{g}/step shape mismatch with /{g}/time")
    return problems


def assert_layout(path) -> None:
    """Raise ValueError listing every layout problem of `path`."""
    problems = check_layout(path)
    if problems:
        raise ValueError(f"{path}: not a {FORMAT} file:\n  " + "\n  ".join(problems))
