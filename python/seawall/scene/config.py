"""The Scene: the sections of one run together, frozen and validated, and its constructors.

:func:`load_scene` (a TOML file), :func:`scene_from_dict` (a nested mapping), ``Scene(...)``
and :meth:`Scene.replace` either return a valid scene or raise one
:class:`~seawall.scene.problems.SceneError` that lists *every* problem found, each by its
dotted TOML name (``resolution.dx``), its value and the rule it breaks (validate.py).
Unknown keys are errors (typo protection).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from seawall.scene.problems import Problem, SceneError
from seawall.scene.schemes import SCHEMED, SCHEMES
from seawall.scene.sections import (SECTIONS, Damping, Fluid, Geometry, Guard, Output,
                                    PaddleLaw, Resolution, Run, SchemeChoice, Time, Walls)
from seawall.scene.tables import apply_changes, read_tables, read_toml
from seawall.scene.validate import validate

__all__ = ["Scene", "scene_from_dict", "load_scene", "with_overrides"]


@dataclass(frozen=True, slots=True, kw_only=True)
class Scene:
    """One validated scene.  Build it with :func:`load_scene` / :func:`scene_from_dict`, or
    directly (it validates in ``__post_init__`` and raises :class:`SceneError`).

    ``paddle`` is None for a scene without a wavemaker (then the paddle column at x0 is a
    fixed wall).  The numerical fields the scene leaves out (schemes.SCHEMED) hold its
    scheme's values once it is built; ``defaulted`` names them, and :meth:`to_dict` leaves
    them out, so that another scheme (``replace({"scheme.name": ...})``) supplies its own.
    Two scenes are equal when they run the same: a value the scheme gives equals the same
    value given by the scene (``defaulted`` does not compare).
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
    damping: Damping | None = None
    guard: Guard = field(default_factory=Guard)
    scheme: SchemeChoice = field(default_factory=SchemeChoice)
    run: Run = field(default_factory=Run)
    defaulted: frozenset = field(init=False, repr=False, compare=False, default=frozenset())

    def __post_init__(self):
        problems = _take_scheme(self) or validate(self)
        if problems:
            raise SceneError(problems, scene=self.name if isinstance(self.name, str) else None)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-able nested dict (plain floats/ints/str) that round-trips through
        :func:`scene_from_dict`.  None fields (c0, D overrides) and a missing paddle are left
        out, so the dict is TOML-writable too."""
        out: dict[str, Any] = {"name": self.name, "description": self.description}
        for sec in SECTIONS:
            obj = getattr(self, sec)
            if obj is None:
                continue
            out[sec] = {f.name: list(v) if isinstance(v, tuple) else v
                        for f in dataclasses.fields(obj)
                        if (v := getattr(obj, f.name)) is not None
                        and f"{sec}.{f.name}" not in self.defaulted}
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
        problems = apply_changes(d, {**(changes or {}), **kw})
        if problems:
            raise SceneError(problems, scene=self.name)
        return scene_from_dict(d)


def _take_scheme(scene: Scene) -> list[Problem]:
    """Fill the numerical fields `scene` leaves out (None) from its scheme, in place (the
    frozen sections are replaced by copies); the problem of an unknown scheme name."""
    choice = scene.scheme
    if not isinstance(choice, SchemeChoice) or choice.name not in SCHEMES:
        name = getattr(choice, "name", choice)
        return [Problem("scheme.name", name, f"must be one of {', '.join(map(repr, SCHEMES))}")]
    values = SCHEMES[choice.name]
    defaulted = []
    for dotted, attr in SCHEMED.items():
        sec, key = dotted.split(".")
        obj = getattr(scene, sec)
        if isinstance(obj, SECTIONS[sec]) and getattr(obj, key) is None:
            object.__setattr__(scene, sec, dataclasses.replace(obj, **{key: getattr(values, attr)}))
            defaulted.append(dotted)
    object.__setattr__(scene, "defaulted", frozenset(defaulted))
    return []


def with_overrides(scene: Scene, changes: Mapping[str, Any] | None = None, /,
                   **kw: Any) -> Scene:
    """Same as ``scene.replace(changes, **kw)``, e.g. ``with_overrides(s, dx=0.05, ranks=4)``."""
    return scene.replace(changes, **kw)


def scene_from_dict(d: Mapping[str, Any], *, source: str | None = None) -> Scene:
    """Build and validate a scene from a nested mapping shaped like the TOML file.

    Missing optional tables take their defaults ([walls], [guard], [run]) or mean "none"
    ([paddle]); keys set to None are treated as absent.  Raises one :class:`SceneError` with
    every problem: unknown keys, non-table sections, missing or mistyped values, bad ranges and
    cross-field rules.  ``source`` (e.g. the file path) is only used in the message.
    """
    if not isinstance(d, Mapping):
        raise SceneError([Problem("<scene>", d, "must be a table/mapping")], source=source)
    kwargs, problems = read_tables(d)
    try:
        scene = Scene(**kwargs)
    except SceneError as err:
        raise SceneError(problems + err.problems, scene=err.scene, source=source) from None
    if problems:
        raise SceneError(problems, scene=scene.name, source=source)
    return scene


def load_scene(path: str | Path) -> Scene:
    """Read and validate a scene TOML file.  ``name`` defaults to the file's stem; a relative
    paddle.series_file is taken relative to the file's folder."""
    path = Path(path)
    d = read_toml(path)
    d.setdefault("name", path.stem)
    record = d.get("paddle", {}).get("series_file") if isinstance(d.get("paddle"), dict) else None
    if isinstance(record, str) and record and not Path(record).is_absolute():
        d["paddle"]["series_file"] = str(path.parent / record)  # relative to the scene file
    return scene_from_dict(d, source=str(path))
