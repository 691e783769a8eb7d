"""Scenes: one typed, frozen, validated configuration of a 2D SPH wave-tank run, and pure
functions of it.  Nothing here needs LAMMPS and nothing holds mutable state.

The modules, in the order they import one another (each only those above it)::

    sections.py   the TOML tables as frozen dataclasses (Geometry, Fluid, ..., Run), each
                  field with its unit, meaning and kind; TAIT_GAMMA, MACH_MAX
    problems.py   Problem, SceneError: what an invalid scene raises
    paddle.py     the [paddle] forms (paddle_form) and a jonswap or series paddle's motion
                  (scene_series); of the scene modules it imports geometry.py only
    validate.py   the rules: one function per section, then the rules between fields
    tables.py     a scene mapping's tables -> section objects; Scene.replace's dotted keys
    config.py     Scene (validated on construction), scene_from_dict, load_scene
    geometry.py   bed, still water, probes, particle positions exactly as inputs/wave.in
                  makes them (reads a Scene's attributes; imports no other scene module)
    derive.py     derived (h, c0, dt, step counts, levels, ...), paddle_motion (eq. 6)
    presets.py    the resolution presets of the speed-accuracy study

A new scene field goes: into its section's dataclass in sections.py (unit, meaning, default),
its rule into that section's function in validate.py (a rule that involves another field
into the cross-field pass there), a number LAMMPS needs in another form into derive.py, and
its ``-var`` into seawall/run/wave_vars.py (LAMMPS_VAR_NAMES, lammps_vars) and
inputs/wave.in (the list at its top, a check in inputs/wave/checks.in).
"""

from seawall.scene.config import Scene, load_scene, scene_from_dict, with_overrides
from seawall.scene.derive import derived, paddle_motion
from seawall.scene.problems import Problem, SceneError
from seawall.scene.sections import (MACH_MAX, TAIT_GAMMA, Damping, Fluid, Geometry, Guard,
                                    Output, PaddleLaw, Resolution, Run, Time, Walls)

__all__ = [
    "Geometry", "Fluid", "Resolution", "PaddleLaw", "Walls", "Damping", "Time", "Output",
    "Guard", "Run",
    "Scene", "Problem", "SceneError", "load_scene", "scene_from_dict", "with_overrides", "derived",
    "paddle_motion", "MACH_MAX", "TAIT_GAMMA",
]
