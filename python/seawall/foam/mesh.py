"""The interFoam case's 2D block mesh (:func:`plan_mesh`, :func:`block_mesh_dict`).

A mesh of the flume from the paddle x0 to the seawall x_wall whose bottom is the bed y_b(x)
(geometry.bed_height; the blocks break at x_toe and at the end of a water column) and whose
top is the scene's domain top y_swl + headroom.  Horizontal grid lines lie on the still-water
level and the seawall crest, so that setFields' cell-centre test fills exactly the still
water and the wall cells have the height of the probe spacing; above the crest the cells grow
to at most TOP_EXPANSION x (mostly air).  Patches: ``paddle`` (x = x0), ``seawall``
(x = x_wall), ``bed``, ``atmosphere`` (the top), ``frontAndBack`` (empty: 2D).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from seawall.scene import Scene, derived, geometry

TOP_EXPANSION = 4.0   # cell-height growth from the crest to the domain top (air)
THICKNESS = 1.0       # m, the one cell of the 2D mesh in z (results are per metre anyway)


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


def level_y(scene: Scene, mesh: Mesh, name: str, x: float) -> float:
    """y of the mesh level `name` (bed, swl, crest, top) at x [m]."""
    d = derived(scene)
    if name == "bed":
        return float(geometry.bed_height(scene, x))
    if name == "top":
        return mesh.y_top
    return {"swl": d["y_swl"], "crest": d["y_crest"]}[name]


def block_mesh_dict(scene: Scene, mesh: Mesh) -> str:
    """system/blockMeshDict of the mesh: vertices on the levels, a block per layer and x
    interval, the patches."""
    nb, nl = len(mesh.xs), len(mesh.levels)

    def vid(ix, lv, z):
        return z * nb * nl + lv * nb + ix

    verts = [f"    ({x:.9g} {level_y(scene, mesh, lv, x):.9g} {z * THICKNESS:g})"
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

    return (foam_header("blockMeshDict") + "convertToMeters 1;\n\nvertices\n(\n"
            + "\n".join(verts)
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


def foam_header(obj: str, cls: str = "dictionary", location: str | None = None) -> str:
    """The FoamFile header of an OpenFOAM dictionary or field file."""
    loc = f' location "{location}";' if location else ""
    return (f"FoamFile {{ version 2.0; format ascii; class {cls};{loc} object {obj}; }}\n"
            "// written by seawall.foam from the scene\n\n")



def layer_edges(scene: Scene, mesh: Mesh, x: float) -> np.ndarray:
    """y of the horizontal grid lines at x, bottom up [m] (the blocks' grading included)."""
    out = [level_y(scene, mesh, mesh.levels[0], x)]
    for k, (n, ratio) in enumerate(zip(mesh.ny, mesh.grading)):
        y0, y1 = out[-1], level_y(scene, mesh, mesh.levels[k + 1], x)
        q = ratio ** (1.0 / (n - 1)) if n > 1 else 1.0
        sizes = q ** np.arange(n)
        out += list(y0 + (y1 - y0) * np.cumsum(sizes) / sizes.sum())
    return np.array(out)


def wall_face_centres(scene: Scene, mesh: Mesh) -> np.ndarray:
    """y of the seawall patch's face centres up to one cell above the highest probe [m]."""
    e = layer_edges(scene, mesh, mesh.xs[-1])
    c = 0.5 * (e[1:] + e[:-1])
    top = float(geometry.probe_heights(scene).max())
    return c[: int(np.searchsorted(c, top)) + 1]



def column_edges(mesh: Mesh) -> np.ndarray:
    """x of the vertical grid lines, ascending [m]."""
    return np.concatenate([np.linspace(a, b, n + 1)[:-1] for a, b, n in
                           zip(mesh.xs, mesh.xs[1:], mesh.nx)] + [[mesh.xs[-1]]])


def column_centres(mesh: Mesh) -> np.ndarray:
    """x of the cell columns' centres, ascending [m]."""
    edges = column_edges(mesh)
    return 0.5 * (edges[1:] + edges[:-1])


def first_row_height(scene: Scene, mesh: Mesh) -> float:
    """Height of the bottom cell row on the flat bed [m]."""
    return scene.geometry.ds / mesh.ny[0]
