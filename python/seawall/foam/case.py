"""Eulerian cross-check: the same scene in OpenFOAM's interFoam (VOF), `seawall foam`.

The paper checks its SPH wall pressures and free surface against Flow-3D; we use the open
reference VOF solver, OpenFOAM v1912 (Debian ``apt-get install -y openfoam``; an optional
dependency: without it :func:`foam_env` raises :class:`FoamMissing` with that hint).

The case is built from the Scene object (``build_case``):

- a 2D block mesh of the flume from the paddle x0 to the seawall x_wall whose bottom is the
  bed y_b(x) (geometry.bed_height; the blocks break at x_toe and at the end of a water
  column) and whose top is the scene's domain top y_swl + headroom.  Horizontal grid lines
  lie on the still-water level and the seawall crest, so that setFields' cell-centre test
  fills exactly the still water and the wall cells have the height of the probe spacing;
  above the crest the cells grow to at most 4x (mostly air).
- patches: ``paddle`` (x = x0), ``seawall`` (x = x_wall), ``bed`` (slip: the SPH walls are a
  repulsive force without friction), ``atmosphere`` (the top: total pressure 0, in/outflow).
- the paddle as the paper modelled it in Flow-3D: an inflow boundary at x0 whose velocity is
  the exact derivative of eq. (6), ``seawall.model.paddle.paddle_velocity``, as the piston's
  volume flux u(t) h (h the still-water depth at x0) through the wet part of the boundary
  (variableHeightFlowRateInletVelocity + variableHeightFlowRate for alpha, a table with
  linear interpolation, 200 points per period).  A uniform u over the whole boundary with a
  zero-gradient alpha pumped water in (more of the face is wet on the push than on the pull:
  +71 % water in 40 s of the paper scene).  Without a paddle it is a slip wall.
- laminar, water rho0 and air (inputs/foam/constant/transportProperties), MULES, adjustable
  time step (maxCo = maxAlphaCo = 1, maxDeltaT: max_time_step).
- output: p and alpha.water on the seawall patch's faces (patchProbes, every time step;
  interpolated linearly to geometry.probe_heights, the SPH probes), the volume flux through the paddle patch (the applied inflow), the
  fields at every output.snapshot_interval, and for a water column (geometry.fill_length)
  alpha in the bottom cell row (the surge front).

``reduce_case`` turns the case into results.h5 in the layout of an SPH run
(seawall.io.results): /wall (p where alpha >= 0.5 at the probe, NaN where dry; both
estimator columns hold the same p; kernel_sum holds alpha.water there), /surface (per cell
column the highest alpha = 0.5 crossing, linearly interpolated between cell centres) and
/paddle (commanded eq. 6; "measured" = x0 + the integral of the patch's volume flux / h,
what the solver applied), so seawall.reduce.figures draws it like an SPH run.

Pressures: interFoam's p with hRef = y_swl is the gauge pressure against the air at the
still-water level (p_rgh = 0 at the top; the air column between, rho_air g (y_top - y_swl),
78 Pa in the paper scene, is taken off), the SPH convention p = 0 at the free surface.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from seawall.errors import RunFailed, ToolMissing
from seawall.model.paddle import paddle_position, paddle_velocity
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, geometry

FOAM_BASHRC_DEFAULT = "/usr/share/openfoam/etc/bashrc"
INSTALL_HINT = ("OpenFOAM v1912 (interFoam) is an optional dependency of `seawall foam`: on "
                "Debian/Ubuntu, as root, `apt-get install -y openfoam`, then "
                "`. /usr/share/openfoam/etc/bashrc` (set SEAWALL_FOAM_BASHRC for another "
                "install)")
TOOLS = ("blockMesh", "setFields", "interFoam", "postProcess")
MAX_CO = 1.0          # Courant limit of the adjustable time step (flow and interface), the
                      # damBreak tutorial's; 0.5 doubled the paper scene's cost (jets of 15 m/s)
TOP_EXPANSION = 4.0   # cell-height growth from the crest to the domain top (air)
TABLE_POINTS_PER_PERIOD = 200
THICKNESS = 1.0       # m, the one cell of the 2D mesh in z (results are per metre anyway)
FOAM_JSON = "foam.json"
RESULTS_H5 = "results.h5"


class FoamMissing(ToolMissing):
    """OpenFOAM is not installed (or not found); the message says how to install it."""


class FoamError(RunFailed):
    """An OpenFOAM utility or the solver failed; the message carries the log's tail."""


# --------------------------------------------------------------------------------------------
# environment
# --------------------------------------------------------------------------------------------

def foam_bashrc() -> Path:
    return Path(os.environ.get("SEAWALL_FOAM_BASHRC", FOAM_BASHRC_DEFAULT))


def foam_env(base: dict | None = None) -> dict:
    """The environment OpenFOAM's tools need: `base` (default os.environ) after sourcing the
    v1912 bashrc.  Raises FoamMissing (with the install hint) when the bashrc or one of TOOLS
    is missing from the resulting PATH."""
    base = dict(os.environ if base is None else base)
    rc = foam_bashrc()
    if not rc.is_file():
        raise FoamMissing(f"no OpenFOAM bashrc at {rc}. {INSTALL_HINT}")
    # the Debian bashrc prints warnings about helper scripts it does not ship: harmless
    out = subprocess.run(["/bin/bash", "-c", f'. "{rc}" >/dev/null 2>&1; env -0'], env=base,
                         capture_output=True, check=False)
    env = dict(kv.split("=", 1) for kv in out.stdout.decode().split("\0") if "=" in kv)
    if "WM_PROJECT_DIR" not in env:
        raise FoamMissing(f"sourcing {rc} did not set up OpenFOAM. {INSTALL_HINT}")
    missing = [t for t in TOOLS if shutil.which(t, path=env.get("PATH", "")) is None]
    if missing:
        raise FoamMissing(f"OpenFOAM tools not on PATH: {', '.join(missing)}. {INSTALL_HINT}")
    return env


def _mpirun(env: dict) -> list[str]:
    """OpenFOAM's MPI launcher (Debian: Open MPI's mpirun.openmpi; the venv's mpirun is the
    LAMMPS wheel's MPICH and cannot start an Open MPI program)."""
    for name in ("mpirun.openmpi", "orterun"):
        exe = shutil.which(name, path=env.get("PATH", "")) or shutil.which(name)
        if exe:
            # containers and CI run as root, which Open MPI refuses without this flag
            root = ["--allow-run-as-root"] if os.geteuid() == 0 else []
            return [exe, "--oversubscribe", *root]
    raise FoamMissing("no Open MPI launcher (mpirun.openmpi) for a parallel interFoam run; "
                      "install openmpi-bin or run with --np 1")


def _run_tool(args: list[str], case: Path, env: dict, log_name: str) -> float:
    """Run one OpenFOAM command in the case with its output in log.<name>; wall time [s]."""
    log = case / f"log.{log_name}"
    start = time.perf_counter()
    with open(log, "w") as fh:
        proc = subprocess.run(args, cwd=case, env=env, stdout=fh, stderr=subprocess.STDOUT,
                              check=False)
    wall = time.perf_counter() - start
    text = log.read_text(errors="replace")
    if proc.returncode != 0 or "FOAM FATAL" in text:
        tail = "\n".join(text.splitlines()[-25:])
        raise FoamError(f"{' '.join(args)} failed (exit {proc.returncode}) in {case}; tail of "
                        f"{log}:\n{tail}")
    return wall


# --------------------------------------------------------------------------------------------
# the mesh
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Mesh:
    """The block structure: x breakpoints with cells per interval, y levels (bed, still
    water, crest, top) as functions of x, cells and grading per layer."""

    xs: tuple[float, ...]          # x breakpoints [m]
    nx: tuple[int, ...]            # cells per x interval
    levels: tuple[str, ...]        # names of the y levels, bottom up
    ny: tuple[int, ...]            # cells per layer
    grading: tuple[float, ...]     # last/first cell height per layer
    y_top: float
    cell: float

    @property
    def n_cells(self) -> int:
        return sum(self.nx) * sum(self.ny)


def _first_cell(height: float, n: int, ratio: float) -> float:
    if n == 1 or ratio == 1.0:
        return height / n
    q = ratio ** (1.0 / (n - 1))
    return height * (q - 1.0) / (q**n - 1.0)


def plan_mesh(scene: Scene, cell: float | None = None) -> Mesh:
    """The block mesh for `scene` with cells about `cell` [m] (default resolution.dx)."""
    cell = float(scene.resolution.dx if cell is None else cell)
    if not (math.isfinite(cell) and cell > 0):
        raise ValueError(f"cell = {cell} m must be > 0")
    g, d = scene.geometry, derived(scene)
    xw = d["x_wall"]
    xs = {g.x0, xw}
    if g.x0 < g.x_toe < xw:
        xs.add(g.x_toe)
    if g.fill_length is not None and g.fill_length < g.L:
        xs.add(g.x0 + g.fill_length)
    xs = tuple(sorted(xs))
    nx = tuple(max(1, round((b - a) / cell)) for a, b in zip(xs, xs[1:]))
    y_top = d["y_top"]
    crest = min(d["y_crest"], y_top)
    levels, ny, grading = ["bed", "swl"], [max(1, round(g.ds / cell))], [1.0]
    if crest - d["y_swl"] > 0.5 * cell:
        levels.append("crest")
        ny.append(max(1, round((crest - d["y_swl"]) / cell)))
        grading.append(1.0)
    upper = y_top - (crest if levels[-1] == "crest" else d["y_swl"])
    if upper > 0.5 * cell:
        ratio = TOP_EXPANSION if upper > 2 * TOP_EXPANSION * cell else 1.0
        n = 1
        while _first_cell(upper, n, ratio) > 1.05 * cell:
            n += 1
        levels.append("top")
        ny.append(n)
        grading.append(ratio)
    else:  # the last level is the top
        levels[-1] = "top"
    return Mesh(xs, nx, tuple(levels), tuple(ny), tuple(grading), y_top, cell)


def _level_y(scene: Scene, mesh: Mesh, name: str, x: float) -> float:
    d = derived(scene)
    if name == "bed":
        return float(geometry.bed_height(scene, x))
    if name == "top":
        return mesh.y_top
    return {"swl": d["y_swl"], "crest": d["y_crest"]}[name]


def block_mesh_dict(scene: Scene, mesh: Mesh) -> str:
    nb, nl = len(mesh.xs), len(mesh.levels)

    def vid(ix, lv, z):
        return z * nb * nl + lv * nb + ix

    verts = [f"    ({x:.9g} {_level_y(scene, mesh, lv, x):.9g} {z * THICKNESS:g})"
             for z in (0, 1) for lv in mesh.levels for x in mesh.xs]
    blocks, faces = [], {"paddle": [], "seawall": [], "bed": [], "atmosphere": []}
    for layer in range(nl - 1):
        for ix in range(nb - 1):
            v = [vid(ix, layer, 0), vid(ix + 1, layer, 0), vid(ix + 1, layer + 1, 0),
                 vid(ix, layer + 1, 0)]
            v += [i + nb * nl for i in v]
            blocks.append(f"    hex ({' '.join(map(str, v))}) ({mesh.nx[ix]} {mesh.ny[layer]} 1)"
                          f" simpleGrading (1 {mesh.grading[layer]:g} 1)")
            if ix == 0:
                faces["paddle"].append((v[0], v[4], v[7], v[3]))
            if ix == nb - 2:
                faces["seawall"].append((v[2], v[6], v[5], v[1]))
            if layer == 0:
                faces["bed"].append((v[1], v[5], v[4], v[0]))
            if layer == nl - 2:
                faces["atmosphere"].append((v[3], v[7], v[6], v[2]))
    kinds = {"paddle": "patch" if scene.paddle is not None else "wall", "seawall": "wall",
             "bed": "wall", "atmosphere": "patch"}

    def patch(name):
        fs = "\n".join(f"            ({' '.join(map(str, f))})" for f in faces[name])
        return f"    {name}\n    {{\n        type {kinds[name]};\n        faces\n        (\n{fs}\n        );\n    }}"

    return (_header("blockMeshDict") + "convertToMeters 1;\n\nvertices\n(\n" + "\n".join(verts)
            + "\n);\n\nblocks\n(\n" + "\n".join(blocks) + "\n);\n\nedges ();\n\nboundary\n(\n"
            + "\n".join(patch(n) for n in faces) + "\n    frontAndBack\n    {\n        type empty;"
            "\n        faces\n        (\n" + "\n".join(
                f"            ({' '.join(str(i) for i in f)})"
                for f in _front_back(mesh)) + "\n        );\n    }\n);\n")


def _front_back(mesh: Mesh):
    nb, nl = len(mesh.xs), len(mesh.levels)
    for layer in range(nl - 1):
        for ix in range(nb - 1):
            v = [layer * nb + ix, layer * nb + ix + 1, (layer + 1) * nb + ix + 1,
                 (layer + 1) * nb + ix]
            yield (v[0], v[3], v[2], v[1])
            yield tuple(i + nb * nl for i in v)


def _header(obj: str, cls: str = "dictionary", location: str | None = None) -> str:
    loc = f' location "{location}";' if location else ""
    return (f"FoamFile {{ version 2.0; format ascii; class {cls};{loc} object {obj}; }}\n"
            "// written by seawall.foam from the scene\n\n")


# --------------------------------------------------------------------------------------------
# the case
# --------------------------------------------------------------------------------------------

def paddle_table(scene: Scene, t_end: float | None = None) -> np.ndarray:
    """(t [s], u [m/s]) rows of the inflow velocity at x0: the exact derivative of eq. (6)
    (seawall.model.paddle.paddle_velocity), TABLE_POINTS_PER_PERIOD points per period, to t_end
    plus one interval."""
    p = scene.paddle
    t_end = float(scene.time.t_end if t_end is None else t_end)
    dt = 2.0 * math.pi / p.omega / TABLE_POINTS_PER_PERIOD
    t = np.arange(0.0, t_end + 2.0 * dt, dt)
    return np.column_stack([t, paddle_velocity(t, p.amplitude, p.lam, p.omega, p.t_start)])


def paddle_depth(scene: Scene) -> float:
    """Still-water depth at the paddle x0 [m]: the piston's flux is u(t) times it."""
    return float(geometry.still_water_depth(scene, scene.geometry.x0))


def _probe_heights(scene: Scene) -> np.ndarray:
    return geometry.probe_heights(scene)


def _fields(scene: Scene, mesh: Mesh) -> dict[str, str]:
    if scene.paddle is not None:
        # the piston's volume flux u(t) h_paddle through the wet part of the patch: a uniform
        # u over the whole face would pump water in (more of the face is wet on the push than
        # on the pull: +71 % water in 40 s of the paper scene)
        h = paddle_depth(scene) * THICKNESS
        rows = "\n".join(f"            ({t:.8g} {u * h:.10g})" for t, u in paddle_table(scene))
        paddle_u = ("        type            variableHeightFlowRateInletVelocity;\n"
                    "        alpha           alpha.water;\n"
                    "        // eq. (6)'s exact derivative (seawall.model.paddle.paddle_velocity) x the\n"
                    "        // still-water depth at the paddle [m^3/s per metre]\n"
                    f"        flowRate        table\n        (\n{rows}\n        );\n"
                    "        value           uniform (0 0 0);\n")
        paddle_alpha = ("        type variableHeightFlowRate;\n        lowerBound 0;\n"
                        "        upperBound 0.9;\n        value uniform 0;\n")
        paddle_p = "        type fixedFluxPressure;\n"
    else:
        paddle_u, paddle_alpha = "        type slip;\n", "        type zeroGradient;\n"
        paddle_p = "        type fixedFluxPressure;\n"

    def field(name, cls, dims, internal, bcs):
        body = "".join(f"    {p}\n    {{\n{b}    }}\n" for p, b in bcs.items())
        return (_header(name, cls, "0") + f"dimensions      {dims};\n\ninternalField   {internal};"
                f"\n\nboundaryField\n{{\n{body}    frontAndBack\n    {{\n        type empty;\n"
                "    }\n}\n")

    walls = ("bed", "seawall")
    return {
        "U": field("U", "volVectorField", "[0 1 -1 0 0 0 0]", "uniform (0 0 0)", {
            **{w: "        type slip;\n" for w in walls}, "paddle": paddle_u,
            "atmosphere": "        type pressureInletOutletVelocity;\n"
                          "        value uniform (0 0 0);\n"}),
        "alpha.water.orig": field("alpha.water", "volScalarField", "[0 0 0 0 0 0 0]",
                                  "uniform 0", {
            **{w: "        type zeroGradient;\n" for w in walls}, "paddle": paddle_alpha,
            "atmosphere": "        type inletOutlet;\n        inletValue uniform 0;\n"
                          "        value uniform 0;\n"}),
        "p_rgh": field("p_rgh", "volScalarField", "[1 -1 -2 0 0 0 0]", "uniform 0", {
            **{w: "        type fixedFluxPressure;\n        value uniform 0;\n" for w in walls},
            "paddle": paddle_p + "        value uniform 0;\n",
            "atmosphere": "        type totalPressure;\n        p0 uniform 0;\n"}),
    }


def layer_edges(scene: Scene, mesh: Mesh, x: float) -> np.ndarray:
    """y of the horizontal grid lines at x, bottom up [m] (the blocks' grading included)."""
    out = [_level_y(scene, mesh, mesh.levels[0], x)]
    for k, (n, ratio) in enumerate(zip(mesh.ny, mesh.grading)):
        y0, y1 = out[-1], _level_y(scene, mesh, mesh.levels[k + 1], x)
        q = ratio ** (1.0 / (n - 1)) if n > 1 else 1.0
        sizes = q ** np.arange(n)
        out += list(y0 + (y1 - y0) * np.cumsum(sizes) / sizes.sum())
    return np.array(out)


def wall_face_centres(scene: Scene, mesh: Mesh) -> np.ndarray:
    """y of the seawall patch's face centres up to one cell above the highest probe [m]."""
    e = layer_edges(scene, mesh, mesh.xs[-1])
    c = 0.5 * (e[1:] + e[:-1])
    top = float(_probe_heights(scene).max())
    return c[: int(np.searchsorted(c, top)) + 1]


def _functions(scene: Scene, mesh: Mesh) -> str:
    d = derived(scene)
    z_mid = 0.5 * THICKNESS
    # the wall faces' own values; reduce_case interpolates them to the SPH probe heights
    wall = "\n".join(f"            ({d['x_wall']:.9g} {y:.9g} {z_mid:g})"
                     for y in wall_face_centres(scene, mesh))
    out = ("functions\n{\n"
           "    wallProbes\n    {\n        type patchProbes;\n        libs (\"libsampling.so\");\n"
           "        patches (seawall);\n        fields (p alpha.water);\n"
           "        writeControl timeStep;\n        writeInterval 1;\n"
           f"        probeLocations\n        (\n{wall}\n        );\n    }}\n"
           "    paddleFlux\n    {\n        type surfaceFieldValue;\n"
           "        libs (\"libfieldFunctionObjects.so\");\n        regionType patch;\n"
           "        name paddle;\n        operation sum;\n        fields (phi);\n"
           "        writeFields false;\n        log false;\n"
           "        writeControl timeStep;\n        writeInterval 1;\n    }\n")
    if scene.geometry.fill_length is not None:
        # the surge front: alpha at the centres of the bottom cell row (flat bed)
        xc = _column_centres(mesh)
        y1 = float(geometry.bed_height(scene, scene.geometry.x0)) + 0.5 * _first_row_height(
            scene, mesh)
        pts = "\n".join(f"            ({x:.9g} {y1:.9g} {z_mid:g})" for x in xc)
        out += ("    frontProbes\n    {\n        type probes;\n        libs (\"libsampling.so\");\n"
                "        fields (alpha.water);\n        writeControl timeStep;\n"
                f"        writeInterval 1;\n        probeLocations\n        (\n{pts}\n        );\n"
                "    }\n")
    return out + "}\n"


def column_edges(mesh: Mesh) -> np.ndarray:
    """x of the vertical grid lines, ascending [m]."""
    return np.concatenate([np.linspace(a, b, n + 1)[:-1] for a, b, n in
                           zip(mesh.xs, mesh.xs[1:], mesh.nx)] + [[mesh.xs[-1]]])


def _column_centres(mesh: Mesh) -> np.ndarray:
    edges = column_edges(mesh)
    return 0.5 * (edges[1:] + edges[:-1])


def _first_row_height(scene: Scene, mesh: Mesh) -> float:
    return scene.geometry.ds / mesh.ny[0]


def max_time_step(scene: Scene) -> float:
    """maxDeltaT [s]: the probe interval 1 / output.probe_rate, or with a paddle 1/100 of its
    period when that is longer (the wall probes record every time step: a 4 s wave needs no
    200 Hz; the Courant limit still applies)."""
    dt = 1.0 / scene.output.probe_rate
    if scene.paddle is not None:
        dt = max(dt, 2.0 * math.pi / scene.paddle.omega / 100.0)
    return dt


def control_dict(scene: Scene, mesh: Mesh, t_end: float) -> str:
    o = scene.output
    write = o.snapshot_interval if o.snapshot_interval > 0 else t_end
    max_dt = max_time_step(scene)
    return (_header("controlDict") +
            "application     interFoam;\nstartFrom       startTime;\nstartTime       0;\n"
            f"stopAt          endTime;\nendTime         {t_end:.9g};\n"
            f"deltaT          {min(1e-3, max_dt, 0.05 * mesh.cell):.6g};\n"
            f"writeControl    adjustableRunTime;\nwriteInterval   {write:.9g};\n"
            "purgeWrite      0;\nwriteFormat     ascii;\nwritePrecision  8;\n"
            "writeCompression off;\ntimeFormat      general;\ntimePrecision   8;\n"
            "runTimeModifiable no;\nadjustTimeStep  yes;\n"
            f"maxCo           {MAX_CO:g};\nmaxAlphaCo      {MAX_CO:g};\n"
            f"maxDeltaT       {max_dt:.9g};\n\n" + _functions(scene, mesh))


def set_fields_dict(scene: Scene) -> str:
    g, d = scene.geometry, derived(scene)
    fill = g.L if g.fill_length is None else g.fill_length
    big = 1.0 + d["y_top"]
    # the mesh has grid lines at y_swl and x0 + fill: the cell-centre test is exact
    return (_header("setFieldsDict") + "defaultFieldValues\n(\n    volScalarFieldValue "
            "alpha.water 0\n);\n\nregions\n(\n    boxToCell\n    {\n"
            f"        box ({g.x0 - big:.9g} {-big:.9g} -1) ({g.x0 + fill:.9g} {d['y_swl']:.9g} 2);\n"
            "        fieldValues\n        (\n            volScalarFieldValue alpha.water 1\n"
            "        );\n    }\n);\n")


def decompose_dict(n: int) -> str:
    # simple (slabs in x): the Debian build ships only a stub of scotch
    return (_header("decomposeParDict") + f"numberOfSubdomains {n};\n\nmethod simple;\n"
            f"coeffs\n{{\n    n ({n} 1 1);\n}}\n")


def build_case(scene: Scene, case: Path, *, cell: float | None = None,
               t_end: float | None = None, np_: int = 1) -> Mesh:
    """Write the interFoam case for `scene` into `case` (created; old files overwritten)."""
    if scene.time.t_end <= 0:
        raise ValueError("time.t_end must be > 0")
    t_end = float(scene.time.t_end if t_end is None else t_end)
    mesh = plan_mesh(scene, cell)
    case = Path(case)
    for sub in ("system", "constant", "0"):
        (case / sub).mkdir(parents=True, exist_ok=True)
    tpl = repo_root() / "inputs" / "foam"
    for rel in ("system/fvSchemes", "system/fvSolution", "constant/turbulenceProperties"):
        shutil.copyfile(tpl / rel, case / rel)
    (case / "constant/transportProperties").write_text(
        (tpl / "constant/transportProperties").read_text().replace(
            "$rho0", f"{scene.fluid.rho0:.9g}"))
    (case / "constant/g").write_text(
        _header("g", "uniformDimensionedVectorField", "constant")
        + f"dimensions [0 1 -2 0 0 0 0];\nvalue (0 {-scene.fluid.g:.9g} 0);\n")
    # p = p_rgh + rho g (hRef - y), p_rgh = 0 at the top: with hRef the still-water level,
    # p = 0 on the still free surface (the SPH gauge), not at the domain top
    (case / "constant/hRef").write_text(
        _header("hRef", "uniformDimensionedScalarField", "constant")
        + f"dimensions [0 1 0 0 0 0 0];\nvalue {derived(scene)['y_swl']:.9g};\n")
    (case / "system/blockMeshDict").write_text(block_mesh_dict(scene, mesh))
    (case / "system/controlDict").write_text(control_dict(scene, mesh, t_end))
    (case / "system/setFieldsDict").write_text(set_fields_dict(scene))
    (case / "system/decomposeParDict").write_text(decompose_dict(max(1, np_)))
    for name, text in _fields(scene, mesh).items():
        (case / "0" / name).write_text(text)
    return mesh


# --------------------------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------------------------

@dataclass
class FoamRun:
    case: Path
    results: Path
    wall_time: float                 # s, interFoam alone
    total_time: float                # s, mesh + solver + reduction
    mesh: Mesh
    times: dict = field(default_factory=dict)


def run_foam(scene: Scene, out: Path | str, *, np: int = 1, cell: float | None = None,
             env: dict | None = None) -> FoamRun:
    """Build, mesh, initialise and run the interFoam case of `scene` in `out`, reduce it to
    out/results.h5 and write out/foam.json (scene, mesh, wall times, versions)."""
    env = foam_env() if env is None else env
    out = Path(out)
    if out.exists():
        for sub in out.iterdir():  # a fresh case: old time directories would be read back
            if sub.is_dir() and (re.fullmatch(r"[0-9.e+-]+", sub.name) or sub.name in (
                    "postProcessing", "constant", "system") or sub.name.startswith("processor")):
                shutil.rmtree(sub)
    out.mkdir(parents=True, exist_ok=True)
    start, load_start = time.perf_counter(), list(os.getloadavg())
    mesh = build_case(scene, out, cell=cell, np_=np)
    times = {"blockMesh": _run_tool(["blockMesh"], out, env, "blockMesh")}
    shutil.copyfile(out / "0/alpha.water.orig", out / "0/alpha.water")
    times["setFields"] = _run_tool(["setFields"], out, env, "setFields")
    times["writeCellCentres"] = _run_tool(
        ["postProcess", "-func", "writeCellCentres", "-time", "0"], out, env, "writeCellCentres")
    if np > 1:
        times["decomposePar"] = _run_tool(["decomposePar", "-force"], out, env, "decomposePar")
        times["interFoam"] = _run_tool(_mpirun(env) + ["-np", str(np), "interFoam", "-parallel"],
                                       out, env, "interFoam")
        times["reconstructPar"] = _run_tool(["reconstructPar", "-fields", "(alpha.water)"], out,
                                            env, "reconstructPar")
    else:
        times["interFoam"] = _run_tool(["interFoam"], out, env, "interFoam")
    meta = {"scene": scene.to_dict(), "derived": derived(scene),
            "mesh": {"cell": mesh.cell, "n_cells": mesh.n_cells, "xs": mesh.xs, "nx": mesh.nx,
                     "levels": mesh.levels, "ny": mesh.ny, "grading": mesh.grading,
                     "y_top": mesh.y_top},
            "np": np, "max_co": MAX_CO, "wall_times_s": times,
            "versions": {"openfoam": env.get("WM_PROJECT_VERSION", "")},
            "load_average_start": load_start, "load_average_end": list(os.getloadavg())}
    (out / FOAM_JSON).write_text(json.dumps(meta, indent=2, default=_jsonable) + "\n")
    results = reduce_case(out, scene)
    total = time.perf_counter() - start
    meta["total_time_s"] = total
    (out / FOAM_JSON).write_text(json.dumps(meta, indent=2, default=_jsonable) + "\n")
    return FoamRun(out, results, times["interFoam"], total, mesh, times)


def _jsonable(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    raise TypeError(type(o).__name__)


# --------------------------------------------------------------------------------------------
# reading the output
# --------------------------------------------------------------------------------------------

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


def reduce_case(case: Path, scene: Scene, output: Path | None = None) -> Path:
    """The case's output in the SPH results layout (seawall.io.results), `case`/results.h5."""
    from seawall.io import results as res
    from seawall.reduce.wall_pressure import peaks

    case = Path(case)
    d = derived(scene)
    z = _probe_heights(scene)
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
    wall = {"z": z, "time": t, "step": steps, "n_particles": np.zeros(n, np.int64),
            "pressure_shepard": pw, "pressure_alpha": pw, "valid": valid, "kernel_sum": a,
            "n_neighbours": valid.astype(np.int64), "force_shepard": force,
            "force_alpha": force, "moment_shepard": moment, "moment_alpha": moment,
            "peak_pressure": peak, "peak_time": when, "peak_pressure_alpha": peak,
            "peak_time_alpha": when, "hydrostatic": geometry.hydrostatic_pressure(scene, z)}

    paddle = None
    if scene.paddle is not None:
        tq, q = read_probes(_probe_file(case, "paddleFlux", "surfaceFieldValue.dat"))
        x0 = scene.geometry.x0
        v = -q[:, 0] / (paddle_depth(scene) * THICKNESS)  # phi > 0 leaves: the inflow is -phi
        x = x0 + np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(tq))])
        law = scene.paddle
        paddle = {"time": tq, "step": np.arange(1, tq.size + 1, dtype=np.int64),
                  "x_commanded": paddle_position(tq, x0, law.amplitude, law.lam, law.omega,
                                                 law.t_start),
                  "x_measured": x, "v_measured": v}

    surface = None
    cy = read_internal_field(case / "0" / "C")
    edges = column_edges(plan_mesh(scene, meta_cell(case, scene)))
    dirs = [(tt, p_) for tt, p_ in time_dirs(case) if (p_ / "alpha.water").is_file()]
    if dirs:
        etas, bodies, st = [], [], []
        for tt, p_ in dirs:
            cols, eta, body = surface_from_alpha(edges, cy[:, 0], cy[:, 1],
                                                 read_internal_field(p_ / "alpha.water"))
            etas.append(eta)
            bodies.append(body)
            st.append(int(np.searchsorted(t, tt - 1e-9)))
        surface = {"time": np.array([tt for tt, _ in dirs]), "step": np.array(st, np.int64),
                   "x": cols, "eta": np.vstack(etas), "eta_body": np.vstack(bodies)}
    meta = json.loads((case / FOAM_JSON).read_text()) if (case / FOAM_JSON).is_file() else {}
    attrs = {"solver": "interFoam", "estimator": "p on the seawall patch (patchProbes); "
             "pressure_shepard = pressure_alpha = p where alpha.water >= 0.5; kernel_sum = "
             "alpha.water at the face; n_neighbours = 1 where wet", "x_wall": d["x_wall"],
             "rho0": scene.fluid.rho0, "g": scene.fluid.g, "y_swl": d["y_swl"],
             "y_wall_toe": d["y_wall_toe"], "dx": float(meta.get("mesh", {}).get(
                 "cell", scene.resolution.dx)), "alpha_cut": 1.0, "wet_threshold": 0.5,
             "n_frames": int(n), "max_co": MAX_CO,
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
    return t, front_from_alpha(_column_centres(mesh), a) - scene.geometry.x0
