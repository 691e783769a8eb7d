"""What produced a result: package versions, the plugin build and the source revision."""

from __future__ import annotations

import hashlib
import platform
import subprocess
from importlib import metadata

from seawall import __version__
from seawall.run.runtime import plugin_dir, repo_root

PACKAGES = ("lammps", "numpy", "MDAnalysis", "h5py", "matplotlib", "scipy")


def _git_revision() -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(repo_root()), "describe", "--always", "--dirty"],
                             capture_output=True, text=True, timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def _plugin_sha256() -> str | None:
    path = plugin_dir() / "seawallplugin.so"
    if not path.is_file():
        return None
    return hashlib.sha256(path.read_bytes()).hexdigest()[:16]


def versions() -> dict[str, str | None]:
    """Versions of everything a run or a reduction depends on (JSON-able)."""
    info: dict[str, str | None] = {"seawall": __version__, "python": platform.python_version()}
    for name in PACKAGES:
        try:
            info[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            info[name] = None
    info["seawallplugin_sha256"] = _plugin_sha256()
    info["git"] = _git_revision()
    return info
