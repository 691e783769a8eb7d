"""Test helpers: synthetic dumps and run directories (dumps), LAMMPS in-process (lammps)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
"""The checkout."""
SCENES = ROOT / "inputs" / "scenes"
"""The shipped scene files."""
INPUTS = ROOT / "tests" / "inputs"
"""LAMMPS inputs of the tests."""
DATA = ROOT / "tests" / "data"
"""Stored reference data and small fixtures."""
