"""studies.schemes: the wall-pressure noise measure the scheme comparison reports."""

from __future__ import annotations

import numpy as np
import pytest

from seawall.studies.schemes import noise


def test_noise_is_the_ringing_about_the_running_mean_not_the_waves():
    t = np.arange(0.0, 40.0, 0.005)
    waves = 2e4 * np.sin(2 * np.pi * t / 8.0) ** 2         # a wave's pressure, seconds long
    ringing = 3e3 * np.sin(2 * np.pi * t * 7.0)            # sound at 7 Hz, rms 2.1 kPa
    p = np.column_stack([waves, waves + ringing])
    assert noise(t, p[:, :1]) < 0.02 * 2e4  # what the running mean leaves of the wave (~1 %)
    both = noise(t, p)
    assert both == pytest.approx(3e3 / np.sqrt(2) / np.sqrt(2), rel=0.1)  # half the samples ring


def test_noise_counts_wet_samples_after_the_start_only():
    t = np.arange(0.0, 20.0, 0.01)
    p = np.where(t[:, None] < 5.0, 1e6 * np.sin(50 * t)[:, None], 0.0) * np.ones((1, 3))
    p[::3, 1] = np.nan  # a probe that keeps falling dry
    assert noise(t, p) < 1e-6  # the start-up ringing before 5 s does not count
    assert np.isnan(noise(t, np.full((t.size, 2), np.nan)))
    assert np.isnan(noise(t[t < 2.0], p[t < 2.0]))  # a run that ends before 5 s


def _probe_run(steps_per_s: dict):
    """A run_case stand-in: writes a log whose one run made 1000 steps at the scheme's rate."""
    from seawall.studies.harness import Outcome

    def run(scene, run_dir):
        run_dir.mkdir(parents=True)
        loop = 1000 / steps_per_s[scene.scheme.name]
        (run_dir / "log.lammps").write_text(
            f"Loop time of {loop} on 2 procs for 1000 steps with 500 atoms\n")
        return Outcome("ok", scene.time.t_end, "", loop + 2.0)

    return run


def test_a_cost_probe_extrapolates_the_loop_rate_to_the_whole_run(monkeypatch, tmp_path):
    """With t_end the scheme runs only that long, and the report gives the whole run (the
    scene's own t_end) at the probe's loop rate, and each scheme's speed-up on the first."""
    from seawall.scene import derived
    from seawall.studies import schemes as S

    monkeypatch.setattr(S, "run_case", _probe_run({"stock": 50.0, "pc-ddt": 40.0}))
    base = S.load_scene(S.scene_file("seawall_paper")).replace({"resolution.dx": 0.2})
    rep = S.run_scheme(base, "pc-ddt", tmp_path, t_end=0.2)
    v = rep.values()
    n_whole = derived(base.replace({"scheme.name": "pc-ddt"}))["n_steps"]
    assert v["steps"] == derived(base.replace({"scheme.name": "pc-ddt", "time.t_end": 0.2}))[
        "n_steps"]
    assert v["loop rate"] == pytest.approx(40.0)
    assert v[S.WHOLE_RUN] == pytest.approx(n_whole / 40.0 / 60.0)
    doc = S.compare(0.2, out_dir=tmp_path / "runs", results=tmp_path / "res", ranks=2,
                    schemes=("stock", "pc-ddt"), t_end=0.2)
    assert doc.name == "paper_scene_dx0.2_t0.2.md"
    text = doc.read_text()
    n_stock = derived(base.replace({"scheme.name": "stock"}))["n_steps"]
    ratio = (n_stock / 50.0) / (n_whole / 40.0)
    assert f"| `pc-ddt` | {n_whole / 40.0 / 60.0:.0f} | {ratio:.2f} |" in text
    assert "--t-end 0.2 --schemes stock pc-ddt --np 2" in text
