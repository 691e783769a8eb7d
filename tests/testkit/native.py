"""Switching one of our optional C libraries (seawall.io.native) on and off in a test."""

from __future__ import annotations


def switch_native(monkeypatch, module, mode: str) -> None:
    """Make `module` (fastparse, fastsums) use its C library ("c") or numpy alone ("numpy"),
    and check that it does."""
    if mode == "numpy":
        monkeypatch.setenv(module.ENV, "numpy")
    else:
        monkeypatch.delenv(module.ENV, raising=False)
    module.reset()
    assert module.available() == (mode == "c")


def restore_native(monkeypatch, module) -> None:
    """Back to the default (the C library where it is built)."""
    monkeypatch.delenv(module.ENV, raising=False)
    module.reset()
