"""Scenes: the typed, frozen configuration of a run (config), its geometry and presets."""

from seawall.scene.config import *  # noqa: F403
from seawall.scene.config import __all__  # noqa: F401
