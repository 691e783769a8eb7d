"""What an interFoam case wrote, read back: probe files, ASCII fields, the solver's log, and
:func:`reduce_case`, the case's output in the layout of an SPH run's results.h5.

``reduce_case`` writes /wall (p where alpha >= 0.5 at the probe, NaN where dry; both
estimator columns hold the same p; kernel_sum holds alpha.water there), /surface (per cell
column the highest alpha = 0.5 crossing, linearly interpolated between cell centres) and
/paddle (commanded eq. 6; "measured" = x0 + the integral of the patch's volume flux / h,
what the solver applied), so seawall.reduce.figures draws it like an SPH run.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

from seawall.foam.case import FOAM_JSON, MAX_CO, RESULTS_H5, paddle_depth
from seawall.foam.mesh import THICKNESS, column_centres, column_edges, plan_mesh
from seawall.model.paddle import paddle_position
from seawall.scene import Scene, derived, geometry

LOG = "log.interFoam"


def probe_locations(path) -> np.ndarray:
    """The (n, 3) probe positions of an OpenFOAM probes file's '# Probe k (x y z)' header."""
    pts = re.findall(r"^#\s*Probe\s+\d+\s*\(([^)]*)\)", Path(path).read_text(), re.M)
    return np.array([[float(v) for v in p.split()] for p in pts]).reshape(-1, 3)


def read_probes(path) -> tuple[np.ndarray, np.ndarray]:
    """An OpenFOAM probes file of a scalar: (time [nt], values [nt, n_probes]).  Rows repeated
    after a restart (same time) keep the last."""
    rows = []
    for line in Path(path).read_text().splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        rows.append([float(v) for v in line.split()])
    if not rows:
        return np.zeros(0), np.zeros((0, 0))
    a = np.array(rows)
    t, keep = a[:, 0], np.ones(len(a), bool)
    keep[:-1] = np.diff(t) > 0
    return t[keep], a[keep, 1:]


def _probe_file(case: Path, name: str, fieldname: str) -> Path:
    base = case / "postProcessing" / name
    dirs = sorted((p for p in base.iterdir() if p.is_dir()), key=lambda p: float(p.name)) \
        if base.is_dir() else []
    for dd in dirs:
        if (dd / fieldname).is_file():
            return dd / fieldname
    raise FileNotFoundError(f"no {fieldname} output of function {name} under {base}")


_LIST = re.compile(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", re.S)


def read_internal_field(path) -> np.ndarray:
    """The internalField of an ASCII OpenFOAM volField file (scalar: [n]; vector: [n, 3])."""
    text = Path(path).read_text()
    m = _LIST.search(text)
    if m is None:
        u = re.search(r"internalField\s+uniform\s+([^;]+);", text)
        if u is None:
            raise ValueError(f"{path}: no internalField")
        raise ValueError(f"{path}: uniform internalField {u.group(1).strip()} (need a list)")
    kind, n = m.group(1), int(m.group(2))
    body = text[m.end():text.index(")\n;", m.end()) if kind == "scalar" else None]
    if kind == "scalar":
        vals = np.array(body.split(), dtype=float)
    else:
        end = text.index("\n)\n", m.end())
        vals = np.array(text[m.end():end].replace("(", " ").replace(")", " ").split(),
                        dtype=float).reshape(n, -1)
    if len(vals) != n:
        raise ValueError(f"{path}: internalField has {len(vals)} values, header says {n}")
    return vals


def time_dirs(case: Path) -> list[tuple[float, Path]]:
    out = []
    for p in Path(case).iterdir():
        if p.is_dir():
            try:
                out.append((float(p.name), p))
            except ValueError:
                continue
    return sorted(out)


def surface_from_alpha(edges: np.ndarray, x: np.ndarray, y: np.ndarray, alpha: np.ndarray):
    """Free surface from cell-centre alpha: per cell column (edges: the column boundaries in
    x, ascending) the highest alpha = 0.5 crossing (eta), linearly interpolated between the
    centres below and above it; a column whose top cell is >= 0.5 reads its centre; NaN where
    no cell reaches 0.5. eta_body: the first crossing above the column's lowest wet cell (the
    surface of the water body, blobs and sheets thrown above it left out).
    Returns (column centres, eta, eta_body)."""
    col = np.clip(np.searchsorted(edges, x) - 1, 0, len(edges) - 2)
    eta = np.full(len(edges) - 1, np.nan)
    body = np.full(len(edges) - 1, np.nan)
    for k in range(len(edges) - 1):
        sel = np.flatnonzero(col == k)
        order = sel[np.argsort(y[sel])]
        a, yy = alpha[order], y[order]
        wet = np.flatnonzero(a >= 0.5)
        if wet.size == 0:
            continue
        # the body ends with the run of wet cells that starts at the lowest one
        breaks = np.flatnonzero(np.diff(wet) > 1)
        for out, j in ((eta, wet[-1]), (body, wet[breaks[0]] if breaks.size else wet[-1])):
            out[k] = yy[j] if j == a.size - 1 else \
                yy[j] + (a[j] - 0.5) / (a[j] - a[j + 1]) * (yy[j + 1] - yy[j])
    return 0.5 * (edges[1:] + edges[:-1]), eta, body


def front_from_alpha(x: np.ndarray, alpha: np.ndarray) -> np.ndarray:
    """Surge front per row of alpha [nt, nx] along the bed row at centres x: the x where the
    wet region connected to the column (x[0] side) drops through 0.5 (linear)."""
    out = np.full(alpha.shape[0], np.nan)
    for i, a in enumerate(alpha):
        dry = np.flatnonzero(a < 0.5)
        if dry.size == 0:
            out[i] = x[-1]
            continue
        j = dry[0]
        if j == 0:
            continue
        out[i] = x[j - 1] + (a[j - 1] - 0.5) / (a[j - 1] - a[j]) * (x[j] - x[j - 1])
    return out


def meta_cell(case: Path, scene: Scene) -> float:
    """The cell size the case was built with (foam.json), else the scene's dx."""
    path = Path(case) / FOAM_JSON
    if path.is_file():
        return float(json.loads(path.read_text())["mesh"]["cell"])
    return float(scene.resolution.dx)


def _wall(case: Path, scene: Scene) -> dict:
    """/wall: the seawall patch's probes interpolated to the SPH probe heights."""
    from seawall.reduce.wall_pressure import peaks

    d = derived(scene)
    z = geometry.probe_heights(scene)
    pfile = _probe_file(case, "wallProbes", "p")
    t, p = read_probes(pfile)
    ta, a = read_probes(_probe_file(case, "wallProbes", "alpha.water"))
    n = min(t.size, ta.size)
    t, p, a = t[:n], p[:n], a[:n]
    # wall faces -> probe heights, linear in y (the faces are the probes when cell = spacing)
    yf = probe_locations(pfile)[:, 1]
    p = np.array([np.interp(z, yf, row) for row in p]).reshape(n, z.size)
    a = np.array([np.interp(z, yf, row) for row in a]).reshape(n, z.size)
    valid = a >= 0.5
    pw = np.where(valid, p, np.nan)
    wet = np.where(valid, p, 0.0)
    if z.size > 1:
        force = np.trapezoid(wet, z, axis=1)
        moment = np.trapezoid(wet * (z - d["y_wall_toe"]), z, axis=1)
    else:
        force = moment = np.full(n, np.nan)
    peak, when = peaks(pw, valid, t)
    steps = np.arange(1, n + 1, dtype=np.int64)
    return {"z": z, "time": t, "step": steps, "n_particles": np.zeros(n, np.int64),
            "pressure_shepard": pw, "pressure_alpha": pw, "valid": valid, "kernel_sum": a,
            "wall_kernel_sum": np.zeros_like(a),
            "n_neighbours": valid.astype(np.int64), "force_shepard": force,
            "force_alpha": force, "moment_shepard": moment, "moment_alpha": moment,
            "peak_pressure": peak, "peak_time": when, "peak_pressure_alpha": peak,
            "peak_time_alpha": when, "hydrostatic": geometry.hydrostatic_pressure(scene, z)}


def _paddle(case: Path, scene: Scene) -> dict | None:
    """/paddle: eq. (6) as commanded, and the motion the inflow through the patch amounts to."""
    if scene.paddle is None:
        return None
    tq, q = read_probes(_probe_file(case, "paddleFlux", "surfaceFieldValue.dat"))
    x0 = scene.geometry.x0
    v = -q[:, 0] / (paddle_depth(scene) * THICKNESS)  # phi > 0 leaves: the inflow is -phi
    x = x0 + np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(tq))])
    law = scene.paddle
    return {"time": tq, "step": np.arange(1, tq.size + 1, dtype=np.int64),
            "x_commanded": paddle_position(tq, x0, law.amplitude, law.lam, law.omega,
                                           law.t_start),
            "x_measured": x, "v_measured": v}  # no absorption: results.h5 writes it NaN


def _surface(case: Path, scene: Scene, t: np.ndarray) -> dict | None:
    """/surface: the free surface of every written time directory (wall-probe times t)."""
    cy = read_internal_field(case / "0" / "C")
    edges = column_edges(plan_mesh(scene, meta_cell(case, scene)))
    dirs = [(tt, p_) for tt, p_ in time_dirs(case) if (p_ / "alpha.water").is_file()]
    if not dirs:
        return None
    etas, bodies, st = [], [], []
    for tt, p_ in dirs:
        cols, eta, body = surface_from_alpha(edges, cy[:, 0], cy[:, 1],
                                             read_internal_field(p_ / "alpha.water"))
        etas.append(eta)
        bodies.append(body)
        st.append(int(np.searchsorted(t, tt - 1e-9)))
    return {"time": np.array([tt for tt, _ in dirs]), "step": np.array(st, np.int64),
            "x": cols, "eta": np.vstack(etas), "eta_body": np.vstack(bodies)}


def reduce_case(case: Path, scene: Scene, output: Path | None = None) -> Path:
    """The case's output in the SPH results layout (seawall.io.results), `case`/results.h5."""
    from seawall.io import results as res

    case = Path(case)
    d = derived(scene)
    wall = _wall(case, scene)
    paddle = _paddle(case, scene)
    surface = _surface(case, scene, wall["time"])
    meta = json.loads((case / FOAM_JSON).read_text()) if (case / FOAM_JSON).is_file() else {}
    attrs = {"solver": "interFoam", "estimator": "p on the seawall patch (patchProbes); "
             "pressure_shepard = pressure_alpha = p where alpha.water >= 0.5; kernel_sum = "
             "alpha.water at the face, wall_kernel_sum = 0; n_neighbours = 1 where wet", "x_wall": d["x_wall"],
             "rho0": scene.fluid.rho0, "g": scene.fluid.g, "y_swl": d["y_swl"],
             "y_wall_toe": d["y_wall_toe"], "dx": float(meta.get("mesh", {}).get(
                 "cell", scene.resolution.dx)), "alpha_cut": 1.0, "wet_threshold": 0.5,
             "n_frames": int(wall["time"].size), "max_co": MAX_CO,
             "n_cells": int(meta.get("mesh", {}).get("n_cells", 0)),
             "wall_time_interfoam_s": float(meta.get("wall_times_s", {}).get("interFoam", 0.0))}
    if (case / "postProcessing" / "frontProbes").is_dir():
        attrs["front_probes"] = "postProcessing/frontProbes"
    out = Path(output) if output is not None else case / RESULTS_H5
    return res.write_results(out, wall=wall, paddle=paddle, surface=surface,
                             scene=scene.to_dict(), run_versions=meta.get("versions", {}),
                             attrs=attrs)


def front_series(case: Path, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], x_front - x0 [m]) of a water-column case from its bed-row alpha probes."""
    mesh = plan_mesh(scene, meta_cell(case, scene))
    t, a = read_probes(_probe_file(Path(case), "frontProbes", "alpha.water"))
    return t, front_from_alpha(column_centres(mesh), a) - scene.geometry.x0


# --------------------------------------------------------------------------------------------
# the solver's log
# --------------------------------------------------------------------------------------------

_TIMES = re.compile(r"ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s")
_STEP = re.compile(r"^Time = ", re.M)
_VOLUME = re.compile(r"^Phase-1 volume fraction = ([0-9.eE+-]+)", re.M)


def solver_times(text: str) -> dict:
    """interFoam's step count and its last execution (CPU, per rank) and clock time [s] of a
    log.interFoam text (without times when it printed none)."""
    times = _TIMES.findall(text)
    out = {"steps": len(_STEP.findall(text))}
    if times:
        out.update(execution_time_s=float(times[-1][0]), clock_time_s=float(times[-1][1]))
    return out


def volume_change(text: str) -> float:
    """Relative change of the water volume over an interFoam run (its log's 'Phase-1 volume
    fraction', first and last step) [-]; NaN with fewer than two steps."""
    frac = _VOLUME.findall(text)
    if len(frac) < 2:
        return float("nan")
    return float(frac[-1]) / float(frac[0]) - 1.0
