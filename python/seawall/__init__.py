"""SPH simulation of breaking-wave impact on a vertical seawall, on LAMMPS.

Reference: Viccione, Dentale, Bovolin, Pugliese Carratelli, "Simulation of wave impact
pressure on vertical structures with the SPH method" (the seed paper).

The public API (imported on first use, so that ``import seawall`` stays light)::

    scene = load_scene("inputs/scenes/seawall_paper.toml")      # a validated, frozen Scene
    run_scene(scene, "runs/paper", ranks=2)                         # LAMMPS -> a run directory
    resume_run("runs/paper")                                     # continue a killed run
    reduce_run("runs/paper")                                     # dumps -> results.h5
    res = read_results("runs/paper/results.h5")

Data flows one way through the subpackages: scene -> run -> reduce -> studies, each importing
only from those before it and from the layers every stage shares (errors, model: physics and
kernels, io: file formats); foam (the VOF runner) sits beside run, the CLI on top.
"""

__version__ = "0.1.0"

_API = {
    "Scene": "seawall.scene", "SceneError": "seawall.scene", "load_scene": "seawall.scene",
    "run_scene": "seawall.run.pipeline", "resume_run": "seawall.run.pipeline",
    "RunDir": "seawall.run.rundir",
    "reduce_run": "seawall.reduce.reduction",
    "read_results": "seawall.io.results", "RunResults": "seawall.io.results",
    "SeawallError": "seawall.errors",
}

__all__ = ["__version__", *_API]


def __getattr__(name):
    if name in _API:
        import importlib

        value = getattr(importlib.import_module(_API[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'seawall' has no attribute {name!r}")
