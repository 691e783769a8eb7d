"""Whole runs, from their logs: the slow-down of a run against its first steps (what the
time-to-solution extrapolation applies), and the measured time to solution of a finished
`seawall run` of the paper scene, stopped and resumed or not."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from seawall.run.log import parse_thermo, parse_timing, total_wall_time
from seawall.run.pipeline import run_metadata
from seawall.run.rundir import RUN_JSON, RunDir
from seawall.run.runtime import repo_root
from seawall.scene import Scene, derived, load_scene
from seawall.studies.perf.segments import PAPER_SCENE

PAPER_RUN = "runs/paper_full"  # where the README's whole paper-resolution run goes


def rate_profile(text: str) -> tuple[list[float], list[float]]:
    """(step, elapsed loop seconds) at every thermo line of the last run (thermo column CPU)."""
    return _rate_profile(parse_thermo(text)[-1])


def _rate_profile(block: dict) -> tuple[list[float], list[float]]:
    if "CPU" not in block:
        raise ValueError("thermo output has no CPU column")
    return block["Step"], block["CPU"]


def slowdown(text: str, first_steps: int) -> dict:
    """A whole run's mean rate against its rate over the first `first_steps` steps."""
    steps, cpu = rate_profile(text)
    k = next((i for i, s in enumerate(steps) if s - steps[0] >= first_steps), None)
    if k is None or cpu[-1] <= 0 or cpu[k] <= 0:
        raise ValueError(f"the run has fewer than {first_steps} steps of thermo output")
    first = (steps[k] - steps[0]) / cpu[k]
    whole = (steps[-1] - steps[0]) / cpu[-1]
    return {"first_steps": steps[k] - steps[0], "first_rate": first, "mean_rate": whole,
            "factor": whole / first, "steps": steps[-1] - steps[0]}


def measured_run(run_dir: Path | str, scene: Scene) -> dict | None:
    """The time to solution of a whole run of `scene` made by `seawall run` in run_dir, from
    its logs: None if there is no such finished run there (missing, stopped, not from t = 0,
    or of another scene).

    A run resumed after a stop (`seawall run --resume`) counts every LAMMPS call: a call
    that was killed printed no total wall time, so its time is the elapsed loop time of its
    last thermo line (short by the set-up and at most one thermo interval), and the steps it
    made after its last restart file are made again by the next call (`redone_steps`)."""
    run_dir = Path(run_dir)
    logs, meta_path = RunDir(run_dir).run_logs(), run_dir / RUN_JSON
    if not (logs[-1].is_file() and meta_path.is_file()):
        return None
    d = derived(scene)
    # the run's own record of what it ran, as `seawall run` wrote it (pipeline.run_metadata)
    written = json.loads(json.dumps(run_metadata(scene)["derived"]))
    if json.loads(meta_path.read_text()).get("derived") != written:
        return None
    texts = [p.read_text() for p in logs]
    wall = total_wall_time(texts[-1])
    runs = parse_timing(texts[-1]) if wall is not None else []
    blocks = [parse_thermo(t)[-1] for t in texts] if runs else []  # each call's last run
    profiles = [_rate_profile(b) for b in blocks]
    # whole: the calls chain from step 0 to the scene's last step, the final one finished
    if not runs or not all(len(s) > 1 for s, _ in profiles) or profiles[0][0][0] != 0 \
            or profiles[-1][0][-1] != d["n_steps"] \
            or any(nxt[0][0] > prev[0][-1] for prev, nxt in zip(profiles, profiles[1:])):
        return None
    killed_s = sum(cpu[-1] for _, cpu in profiles[:-1])
    last = runs[-1]
    pairs = list(zip(profiles, profiles[1:]))
    return {"run_dir": _shown(run_dir), "wall_s": wall + killed_s,
            "loop_s": sum(r.loop_time for r in runs) + killed_s, "steps": d["n_steps"],
            "atoms": last.atoms, "cpu_use": last.cpu_use,
            "lammps_calls": len(logs), "logs": [p.name for p in logs],
            "redone_steps": int(sum(prev[0][-1] - nxt[0][0] for prev, nxt in pairs)),
            # what those steps took in the call that made them first: without it, the time of
            # one uninterrupted run
            "redone_s": float(sum(prev[1][-1] - np.interp(nxt[0][0], prev[0], prev[1])
                                  for prev, nxt in pairs)),
            **_disturbances(profiles),
            # the profile of the final call: what the flow costs late in the run
            "last_call": {"steps": last.steps, "percent": last.percent,
                          "neighbor_builds": last.neighbor_builds,
                          "dangerous_builds": last.dangerous_builds},
            **_cost_per_interval(blocks)}


def _disturbances(profiles: list) -> dict:
    """The thermo intervals of a run's calls against their median: a machine suspended
    mid-run (a paused VM) shows as one interval far longer than the others (the longest and
    the excess over 20x the median); other work on the cores slows both ranks (each waits for
    the other): the intervals over 3x the median, and what they took beyond the median."""
    gaps = np.concatenate([np.diff(np.asarray(cpu, dtype=float)) for _, cpu in profiles])
    median = float(np.median(gaps)) if gaps.size else 0.0
    excess = float(np.sum(np.maximum(gaps - 20.0 * median, 0.0))) if median > 0 else 0.0
    slow = gaps[gaps > 3.0 * median] if median > 0 else gaps[:0]
    return {"longest_thermo_interval_s": float(gaps.max()) if gaps.size else 0.0,
            "median_thermo_interval_s": median, "paused_s": excess,
            "thermo_intervals": int(gaps.size), "disturbed_intervals": int(slow.size),
            "disturbed_s": float(np.sum(slow - median))}


def _cost_per_interval(blocks: list[dict], parts: int = 8) -> dict:
    """LAMMPS loop seconds per 1/parts of the simulated time, over the calls of a stopped and
    resumed run (each stretch from the call that made it first), from the thermo columns Time
    and CPU (blocks: the last thermo block of each call's log, in order): how the cost grows
    with the waves. Empty without a Time column."""
    if not all("Time" in b and len(b["Time"]) > 1 for b in blocks):
        return {}
    times, cost, offset = [], [], 0.0
    for k, b in enumerate(blocks):
        t, cpu = np.asarray(b["Time"]), np.asarray(b["CPU"])
        stop = blocks[k + 1]["Time"][0] if k + 1 < len(blocks) else t[-1]
        keep = t < stop
        t_k = np.append(t[keep], stop)
        c_k = np.append(cpu[keep], np.interp(stop, t, cpu)) - cpu[0] + offset
        times += list(t_k[:-1] if k + 1 < len(blocks) else t_k)
        cost += list(c_k[:-1] if k + 1 < len(blocks) else c_k)
        offset = c_k[-1]
    edges = np.linspace(times[0], times[-1], parts + 1)
    at = np.interp(edges, times, cost)
    return {"interval_s": float(edges[1] - edges[0]),
            "cost_per_interval_s": [float(v) for v in np.diff(at)]}


def _shown(path: Path) -> str:
    """A path as a report names it: relative to the checkout when it is inside it."""
    try:
        return str(Path(path).resolve().relative_to(repo_root()))
    except ValueError:
        return str(path)


def paper_scene(scene_path: str | Path = PAPER_SCENE, dx: float | None = None) -> Scene:
    """The scene of the time-to-solution measure: the paper scene at its own dx (or `dx`)."""
    scene = load_scene(repo_root() / scene_path)
    return scene if dx is None else scene.replace({"resolution.dx": dx})

