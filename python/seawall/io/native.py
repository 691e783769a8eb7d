"""An optional C library of ours next to its module (built by ``make setup``), loaded with
ctypes on first use; an environment switch (``NAME=numpy``) or a missing build leaves the
numpy path in charge, which computes the same numbers."""

from __future__ import annotations

import ctypes
import os
from collections.abc import Callable
from pathlib import Path


class NativeLibrary:
    """`path` loaded once with its prototypes declared by `declare(lib)`; None where it is not
    built, does not load, or the environment variable `env` is ``numpy``."""

    def __init__(self, path: Path, env: str, declare: Callable[[ctypes.CDLL], None]):
        self.path, self.env, self._declare = path, env, declare
        self._lib: ctypes.CDLL | None = None
        self._loaded = False

    def load(self) -> ctypes.CDLL | None:
        if self._loaded:
            return self._lib
        self._loaded = True
        if os.environ.get(self.env, "").lower() == "numpy" or not self.path.is_file():
            return None
        try:
            lib = ctypes.CDLL(str(self.path))
        except OSError:
            return None
        self._declare(lib)
        self._lib = lib
        return lib

    def available(self) -> bool:
        """True if the library is built and not switched off."""
        return self.load() is not None

    def reset(self) -> None:
        """Look for the library (and at the environment switch) again at the next call."""
        self._lib, self._loaded = None, False
