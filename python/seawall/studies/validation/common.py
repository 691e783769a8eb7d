"""What the validation cases share: sizes, scenes, the wall treatments compared, a run, and
the wall-pressure estimators every wall-pressure metric is reported for."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from seawall.io.results import read_results
from seawall.reduce.estimators import estimator_series
from seawall.reduce.reduction import reduce_run
from seawall.reduce.reflection import Reflection
from seawall.run.log import parse_thermo
from seawall.run.pipeline import run_scene
from seawall.run.rundir import WALL_DUMP, RunDir
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, load_scene
from seawall.scene.paddle import settings

Changes = Mapping[str, Any] | None
"""A case's scene changes (Scene.replace keys), applied last: `seawall validate --set`."""

# (dx [m], t_end [s]) per case and size; "full" gives the documented numbers
SIZES = {
    "ci": {"hydrostatic": (0.02, 3.0), "front": (0.015, 0.6), "p1": (0.02, 1.8),
           "flume": (0.04, 15.0), "goda_wall": (0.2, 22.0), "absorption": (0.04, 28.0),
           "sea_state": (0.2, 300.0), "calibration": (0.2, 300.0),
           "overtopping_non-impulsive": (0.05, 90.0),
           "overtopping_impulsive": (0.05, 100.0)},
    "full": {"hydrostatic": (0.01, 40.0), "front": (0.0075, 0.6), "p1": (0.01, 1.8),
             "flume": (0.025, 15.0), "goda_wall": (0.1, 22.0), "absorption": (0.02, 28.0),
             "sea_state": (0.1, 300.0), "calibration": (0.1, 300.0),
             # Rc / dx 10: at 5 the unbroken waves' green water reached the crest as 3
             # particles, q 0.16 of EurOtop's (results/sea_states.md)
             "overtopping_non-impulsive": (0.0125, 90.0),
             "overtopping_impulsive": (0.025, 100.0)},
}
# the scene (inputs/scenes/NAME.toml) of each part of each case, by its SIZES key
CASE_SCENES = {
    "hydrostatic": {"hydrostatic": "tank_hydrostatic"},
    "front": {"front": "dambreak_martin_moyce"},
    "p1": {"p1": "dambreak_buchner"},
    "flume": {"flume": "flume_biesel"},
    "goda_wall": {"goda_wall": "seawall_regular"},
    "absorption": {"absorption": "flume_absorption"},
    "sea_state": {"sea_state": "seawall_jonswap"},
    "calibration": {"calibration": "jonswap_calibration"},
    "overtopping": {"overtopping_non-impulsive": "overtopping_nonimpulsive",
                    "overtopping_impulsive": "overtopping_impulsive"},
}
SCENE_OF = {part: name for parts in CASE_SCENES.values() for part, name in parts.items()}
# averaging window of the hydrostatic case: the last AVERAGE_LAST s
AVERAGE_LAST = {"ci": 1.0, "full": 2.0}
OFFSETS_H = (0.0, 1.0, 2.0)  # Shepard probe set-backs in units of h
# wall treatments compared in the hydrostatic and p1 cases (walls.treatment): the paper's LJ
# boundary, eq. (5) (metric names unprefixed), and LJ + the Adami, Hu & Adams (2012) wall
# layers (metric names prefixed "lj+adami: ", run directories and figures suffixed _lj_adami)
TREATMENTS = ("lj", "lj+adami")
RAMP_FRACTION = 0.95  # a gauge's window opens when the paddle has reached 95 % of its stroke


def tprefix(treatment: str) -> str:
    """The metric-name prefix of a wall treatment ("" for the paper's LJ walls)."""
    return "" if treatment == "lj" else f"{treatment}: "


def tname(name: str, treatment: str, ext: str = "") -> str:
    """A run directory's or figure's name for a wall treatment."""
    return (name if treatment == "lj" else f"{name}_{treatment.replace('+', '_')}") + ext


def scene_file(name: str) -> Path:
    return repo_root() / "inputs" / "scenes" / f"{name}.toml"


def case_scene(case: str, size: str, wide_band: bool = False,
               scheme: str | None = None, ranks: int | None = None,
               changes: Changes = None) -> Scene:
    """The scene of `case` (a SIZES key: SCENE_OF) at the size's dx and t_end, with `scheme`
    and `ranks` (None: the scene's own) and the user's `changes` (Scene.replace keys,
    `seawall validate --set`) last; wide_band: dump fluid out to 4h + dx from the wall,
    enough for probes set back from the face by up to 2h."""
    dx, t_end = SIZES[size][case]
    base = load_scene(scene_file(SCENE_OF[case]))
    if scheme is not None:
        base = base.replace({"scheme.name": scheme})
    sized = {"resolution.dx": dx, "time.t_end": t_end}
    if ranks is not None:
        sized["run.ranks"] = ranks
    if wide_band:
        sized["output.probe_band"] = 4.0 * base.resolution.h_over_dx * dx + dx
    scene = base.replace(sized)
    return scene.replace(changes) if changes else scene


def check_scenes(cases, size: str, scheme: str | None = None, ranks: int | None = None,
                 changes: Changes = None) -> None:
    """Build the scene of every part of `cases` (CASE_SCENES keys) as its run will: a bad
    scheme or `--set` change raises its SceneError (naming the field and the allowed range)
    here, before any case has run. A case without scenes (a test's stand-in) has nothing to
    check."""
    for case in cases:
        for part in CASE_SCENES.get(case, ()):
            case_scene(part, size, scheme=scheme, ranks=ranks, changes=changes)


def run(scene: Scene, run_dir: Path) -> tuple[Path, float]:
    """Run the scene in run_dir: (run_dir, wall time [s])."""
    start = time.perf_counter()
    run_scene(scene, run_dir, overwrite=True)  # the case reruns into its own folder
    return run_dir, time.perf_counter() - start


def save_figure(fig, path: Path) -> Path:
    """Lay out, write (110 dpi) and close a pyplot figure; returns path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def gauge_split(scene: Scene, res, window: tuple[float, float], depth: float,
                band: tuple[float, float]):
    """Mansard & Funke's incident/reflected split (seawall.reduce.reflection) of a run's gauges
    (results.h5 /gauges, `res`) over window (t_from, t_to) [s] at depth [m], over band (lo,
    hi) in units of the jonswap or series paddle's peak frequency 1 / Tp: the results."""
    fp = 1.0 / settings(scene.paddle, scene.time.t_end)["Tp"]
    return Reflection(res["gauges/time"], res["gauges/eta"], res["gauges/x"], depth=depth,
                      t_from=window[0], t_to=window[1], f_range=(band[0] * fp, band[1] * fp),
                      g=scene.fluid.g).run().results


def largest_offset(res) -> float:
    """The absorbing paddle's largest |offset| from its table [m] (results.h5
    /paddle/absorb_offset; NaN without absorption)."""
    offset = np.asarray(res["paddle/absorb_offset"], float)
    return float(np.nanmax(np.abs(offset))) if np.isfinite(offset).any() else math.nan


def front_position(run_dir: Path, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """(t [s], x_front - x0 [m]) from the thermo column c_xfront (foremost fluid particle,
    plus dx/2: the edge of its volume)."""
    (thermo,) = parse_thermo((run_dir / "log.lammps").read_text())
    t = np.asarray(thermo["Time"])
    x = np.asarray(thermo["c_xfront"]) + 0.5 * scene.resolution.dx - scene.geometry.x0
    return t, x


# --------------------------------------------------------------------------------------------
# the wall-pressure estimators compared
# --------------------------------------------------------------------------------------------

def _reduce_variants(run_dir: Path, h: float) -> dict[str, Path]:
    """results.h5 for eq. (8) on the face and Shepard at the OFFSETS_H set-backs."""
    out = {}
    for k in OFFSETS_H:
        label = f"shepard_{k:g}h"
        out[label] = reduce_run(run_dir, run_dir / f"results_{label}.h5", probe_offset=k * h)
    out["alpha"] = out["shepard_0h"]  # same file, the alpha_cut columns
    return out


def _pressure(res, label: str) -> np.ndarray:
    key = "wall/pressure_alpha" if label == "alpha" else "wall/pressure_shepard"
    return np.asarray(res[key])


def estimates(run_dir: Path, scene: Scene) -> dict[str, tuple]:
    """label -> (t [s], z [m], p [Pa] shape [time, z]) for every estimator compared: the
    reducer's (eq. 8 on the face, Shepard at the OFFSETS_H set-backs) and the variants of
    seawall.reduce.estimators (wider probe kernel, wall-normal line fit and mean)."""
    d = derived(scene)
    out = {}
    for label, path in _reduce_variants(run_dir, d["h"]).items():
        res = read_results(path)
        out[label] = (np.asarray(res["wall/time"]), np.asarray(res["wall/z"]),
                      _pressure(res, label))
    z = out["alpha"][1]
    var = estimator_series(RunDir(run_dir).find_dump(WALL_DUMP), x_wall=d["x_wall"], z=z, h=d["h"],
                           mass=d["mass"], rho0=scene.fluid.rho0, c0=d["c0"],
                           gamma=scene.fluid.gamma, dt=d["dt"], kernel=scene.resolution.kernel)
    for label in ("wide", "fit", "mean"):
        out[label] = (var["time"], z, var[label])
    return out


def estimator_label(label: str) -> str:
    """An estimator's name in the report."""
    fixed = {"alpha": "eq. (8) alpha_cut = 2 on the face",
             "wide": "Shepard with a 2h probe kernel (support 4h) on the face",
             "fit": "wall-normal line fit over 4h, at the face",
             "mean": "wall-normal mean over 4h"}
    return fixed.get(label) or f"Shepard, {label.split('_')[1].replace('h', ' h')} from the face"
