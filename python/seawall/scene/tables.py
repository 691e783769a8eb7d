"""A scene file's tables as section objects, and the dotted keys of ``Scene.replace``.

Everything here works on plain nested mappings shaped like the TOML file and on the section
classes of sections.py; it never builds a Scene (config.py does, with these), so the modules
of seawall.scene import one another in one direction only.
"""

from __future__ import annotations

import dataclasses
import difflib
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from seawall.scene.problems import Problem, SceneError
from seawall.scene.sections import (DEFAULTED_SECTIONS, FIELD_OWNER, OPTIONAL_SECTIONS, SECTIONS,
                                    TOP_KEYS, dotted_names)

__all__ = ["read_toml", "read_tables", "resolve_key", "apply_changes"]


def suggest(key: str, choices) -> str:
    """" (did you mean 'x'?)" for the closest of choices, or ""."""
    close = difflib.get_close_matches(key, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def read_toml(path: Path) -> dict[str, Any]:
    """The file's tables; a file that is not TOML raises SceneError naming it."""
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except tomllib.TOMLDecodeError as err:
        raise SceneError([Problem("<toml>", str(path), f"not valid TOML: {err}")],
                         source=str(path)) from None
    except UnicodeDecodeError as err:
        raise SceneError([Problem("<toml>", str(path), f"not a text (TOML) file: {err}")],
                         source=str(path)) from None


def read_tables(d: Mapping[str, Any]) -> tuple[dict[str, Any], list[Problem]]:
    """The keyword arguments of Scene(...) from a scene mapping, and the problems that only
    the mapping shows (unknown keys, a section that is not a table).

    Missing optional tables are left out (Scene's defaults, or no paddle, no damping zone);
    keys set to None count as absent; a missing required value is passed as None, so that
    the validator reports it with the rest.
    """
    problems: list[Problem] = []
    for key in d:
        if key not in TOP_KEYS and key not in SECTIONS:
            problems.append(Problem(str(key), d[key], "unknown key" + suggest(
                str(key), [*TOP_KEYS, *SECTIONS])))
    kwargs: dict[str, Any] = {key: d[key] for key in TOP_KEYS if d.get(key) is not None}
    kwargs.setdefault("name", None)  # reported as missing by the validator
    for sec, cls in SECTIONS.items():
        table = d.get(sec)
        if table is None:
            if sec in OPTIONAL_SECTIONS or sec in DEFAULTED_SECTIONS:
                continue
            table = {}  # every required field is then reported missing
        if not isinstance(table, Mapping):
            problems.append(Problem(sec, table, "must be a table ([" + sec + "])"))
            table = {}
        names = {f.name for f in dataclasses.fields(cls)}
        for key in table:
            if key not in names:
                problems.append(Problem(f"{sec}.{key}", table[key], "unknown key" + suggest(
                    str(key), names)))
        args = {}
        for f in dataclasses.fields(cls):
            if table.get(f.name) is not None:
                args[f.name] = table[f.name]
            elif f.default is dataclasses.MISSING:
                args[f.name] = None  # reported as missing by the validator
        kwargs[sec] = cls(**args)
    return kwargs, problems


def resolve_key(key: str) -> tuple[str, ...] | None:
    """Map an override key to ("name",) / ("geometry",) / ("resolution", "dx"), else None."""
    if key in TOP_KEYS or key in SECTIONS:
        return (key,)
    if "." in key:
        sec, _, k = key.partition(".")
        if sec in SECTIONS and k in {f.name for f in dataclasses.fields(SECTIONS[sec])}:
            return (sec, k)
        return None
    if key in FIELD_OWNER:
        return (FIELD_OWNER[key], key)
    return None


def apply_changes(d: dict[str, Any], changes: Mapping[str, Any]) -> list[Problem]:
    """Set `changes` (keys as :func:`resolve_key` takes them) in the scene dict `d`, in place.

    A section key takes a section object or a dict (replacing the table) or None (removing
    it); a field set to None is removed (its default applies).  Returns the unknown keys as
    problems.
    """
    problems: list[Problem] = []
    for key, value in changes.items():
        path = resolve_key(key)
        if path is None:
            problems.append(Problem(key, value, "unknown override key" + suggest(
                key, [*TOP_KEYS, *SECTIONS, *FIELD_OWNER, *dotted_names()])))
        elif len(path) == 2:
            sec, k = path
            table = d.setdefault(sec, {})
            if not isinstance(table, dict):
                table = d[sec] = {}
            if value is None:
                table.pop(k, None)
            else:
                table[k] = value
        elif path[0] in SECTIONS and value is None:
            d.pop(path[0], None)
        elif path[0] in SECTIONS and dataclasses.is_dataclass(value):
            d[path[0]] = {f.name: getattr(value, f.name) for f in dataclasses.fields(value)
                          if getattr(value, f.name) is not None}
        else:
            d[path[0]] = value
    return problems
