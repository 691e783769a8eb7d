"""The foam tests: `scene`, a shipped scene with changes."""

from __future__ import annotations

import pytest

from seawall.scene import load_scene
from testkit import SCENES


@pytest.fixture
def scene():
    """scene(name, **changes) -> the shipped scene `name` with dotted-key changes."""
    def build(name, **changes):
        s = load_scene(SCENES / f"{name}.toml")
        return s.replace(changes) if changes else s

    return build
