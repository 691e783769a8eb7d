"""The P1 case reports a run the guard stopped (the time it reached, the stop) instead of
failing the whole validation."""

from __future__ import annotations

import math

from seawall.studies.harness import Outcome
from seawall.studies.validation import dambreak
from seawall.studies.validation.common import case_scene


def test_a_stopped_treatment_is_reported_not_raised(tmp_path, monkeypatch):
    scene = case_scene("p1", "ci").replace({"walls.treatment": "lj+adami"})
    stop = Outcome("speed", 1.0, "atom 1771 at (3.24, 1.05) |v| = 25.4 > vmax = 25", 12.0)
    monkeypatch.setattr(dambreak, "run_case", lambda s, d: stop)
    rep = dambreak.p1_case(None, scene, tmp_path, "lj+adami")
    scale = math.sqrt(scene.fluid.g / scene.geometry.ds)
    (m,) = [m for m in rep.metrics if m.name == "lj+adami: simulated time reached"]
    assert m.value == 1.0 * scale and m.passed is False and m.unit == "t sqrt(g/H)"
    assert any(n.startswith("lj+adami: stopped (speed) at t sqrt(g/H) = ") and "25.4" in n
               for n in rep.notes)
    assert rep.wall_time == 12.0 and not rep.figures
