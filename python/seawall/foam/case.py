"""The interFoam case of a scene: the files interFoam reads, written by :func:`build_case`.

The paper checks its SPH wall pressures and free surface against Flow-3D; we use the open
reference VOF solver, OpenFOAM v1912 (seawall.foam.run runs it).

- the mesh: seawall.foam.mesh (a 2D block mesh of the flume on the bed);
- patches: ``paddle`` (x = x0), ``seawall`` (x = x_wall), ``bed`` (slip: the SPH walls are a
  repulsive force without friction), ``atmosphere`` (the top: total pressure 0, in/outflow).
- the paddle as the paper modelled it in Flow-3D: an inflow boundary at x0 whose velocity is
  the exact derivative of eq. (6), ``seawall.model.paddle.paddle_velocity``, as the piston's
  volume flux u(t) h (h the still-water depth at x0) through the wet part of the boundary
  (variableHeightFlowRateInletVelocity + variableHeightFlowRate for alpha, a table with
  linear interpolation, TABLE_POINTS_PER_PERIOD points per period).  A uniform u over the
  whole boundary with a zero-gradient alpha pumps water in (more of the face is wet on the
  push than on the pull).  Without a paddle it is a slip wall.
- laminar, water rho0 and air (inputs/foam/constant/transportProperties), MULES, adjustable
  time step (maxCo = maxAlphaCo = MAX_CO, maxDeltaT: max_time_step).
- output: p and alpha.water on the seawall patch's faces (patchProbes, every time step;
  interpolated linearly to geometry.probe_heights, the SPH probes), the volume flux through
  the paddle patch (the applied inflow), the fields at every output.snapshot_interval, and for
  a water column (geometry.fill_length) alpha in the bottom cell row (the surge front).

Pressures: interFoam's p with hRef = y_swl is the gauge pressure against the air at the
still-water level (p_rgh = 0 at the top; the air column between, rho_air g (y_top - y_swl),
78 Pa in the paper scene, is taken off), the SPH convention p = 0 at the free surface.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from seawall.foam.mesh import (THICKNESS, Mesh, block_mesh_dict, column_centres,
                               first_row_height, foam_header, plan_mesh, wall_face_centres)
from seawall.model.paddle import paddle_velocity
from seawall.run.rundir import RESULTS_H5  # noqa: F401 - a VOF case writes the SPH layout
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, geometry

MAX_CO = 1.0          # Courant limit of the adjustable time step (flow and interface): the
                      # damBreak tutorial's; a lower one costs the paddle's jets far more steps
TABLE_POINTS_PER_PERIOD = 200
FOAM_JSON = "foam.json"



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




def _fields(scene: Scene, mesh: Mesh) -> dict[str, str]:
    """The initial fields 0/U, 0/alpha.water.orig, 0/p_rgh with their boundary conditions."""
    if scene.paddle is not None:
        # the piston's volume flux u(t) h_paddle through the wet part of the patch: a uniform
        # u over the whole face would pump water in (more of the face is wet on the push than
        # on the pull)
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
        return (foam_header(name, cls, "0") + f"dimensions      {dims};\n\ninternalField   {internal};"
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



def _functions(scene: Scene, mesh: Mesh) -> str:
    """controlDict's function objects: the wall probes, the paddle flux, the front probes."""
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
        xc = column_centres(mesh)
        y1 = float(geometry.bed_height(scene, scene.geometry.x0)) + 0.5 * first_row_height(
            scene, mesh)
        pts = "\n".join(f"            ({x:.9g} {y1:.9g} {z_mid:g})" for x in xc)
        out += ("    frontProbes\n    {\n        type probes;\n        libs (\"libsampling.so\");\n"
                "        fields (alpha.water);\n        writeControl timeStep;\n"
                f"        writeInterval 1;\n        probeLocations\n        (\n{pts}\n        );\n"
                "    }\n")
    return out + "}\n"



def max_time_step(scene: Scene) -> float:
    """maxDeltaT [s]: the probe interval 1 / output.probe_rate, or with a paddle 1/100 of its
    period when that is longer (the wall probes record every time step: a 4 s wave needs no
    200 Hz; the Courant limit still applies)."""
    dt = 1.0 / scene.output.probe_rate
    if scene.paddle is not None:
        dt = max(dt, 2.0 * math.pi / scene.paddle.omega / 100.0)
    return dt


def control_dict(scene: Scene, mesh: Mesh, t_end: float) -> str:
    """system/controlDict: run to t_end, write every snapshot interval, adjustable time step."""
    o = scene.output
    write = o.snapshot_interval if o.snapshot_interval > 0 else t_end
    max_dt = max_time_step(scene)
    return (foam_header("controlDict") +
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
    """system/setFieldsDict: the still water (or the water column) filled with alpha = 1."""
    g, d = scene.geometry, derived(scene)
    fill = g.L if g.fill_length is None else g.fill_length
    big = 1.0 + d["y_top"]
    # the mesh has grid lines at y_swl and x0 + fill: the cell-centre test is exact
    return (foam_header("setFieldsDict") + "defaultFieldValues\n(\n    volScalarFieldValue "
            "alpha.water 0\n);\n\nregions\n(\n    boxToCell\n    {\n"
            f"        box ({g.x0 - big:.9g} {-big:.9g} -1) ({g.x0 + fill:.9g} {d['y_swl']:.9g} 2);\n"
            "        fieldValues\n        (\n            volScalarFieldValue alpha.water 1\n"
            "        );\n    }\n);\n")


def decompose_dict(n: int) -> str:
    """system/decomposeParDict for n ranks."""
    # simple (slabs in x): the Debian build ships only a stub of scotch
    return (foam_header("decomposeParDict") + f"numberOfSubdomains {n};\n\nmethod simple;\n"
            f"coeffs\n{{\n    n ({n} 1 1);\n}}\n")


def build_case(scene: Scene, case: Path, *, cell: float | None = None,
               t_end: float | None = None, ranks: int = 1) -> Mesh:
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
        foam_header("g", "uniformDimensionedVectorField", "constant")
        + f"dimensions [0 1 -2 0 0 0 0];\nvalue (0 {-scene.fluid.g:.9g} 0);\n")
    # p = p_rgh + rho g (hRef - y), p_rgh = 0 at the top: with hRef the still-water level,
    # p = 0 on the still free surface (the SPH gauge), not at the domain top
    (case / "constant/hRef").write_text(
        foam_header("hRef", "uniformDimensionedScalarField", "constant")
        + f"dimensions [0 1 0 0 0 0 0];\nvalue {derived(scene)['y_swl']:.9g};\n")
    (case / "system/blockMeshDict").write_text(block_mesh_dict(scene, mesh))
    (case / "system/controlDict").write_text(control_dict(scene, mesh, t_end))
    (case / "system/setFieldsDict").write_text(set_fields_dict(scene))
    (case / "system/decomposeParDict").write_text(decompose_dict(max(1, ranks)))
    for name, text in _fields(scene, mesh).items():
        (case / "0" / name).write_text(text)
    return mesh

