"""perf.md from a perf.json report (:func:`markdown`): a section a measure."""

from __future__ import annotations

import os

from seawall.studies.perf.measured import PAPER_RUN
from seawall.studies.perf.reduction import LEAN_COLUMNS, REDUCER_BASELINE
from seawall.studies.perf.segments import PAPER_SCENE, RANKS
from seawall.studies.report import Markdown

_PROFILE = ("Pair", "Neigh", "Comm", "Modify", "Output", "Other")


def _pct(p: dict, key: str) -> str:
    return f"{p[key]:.1f}" if key in p else "-"


def _mark(value: float, target: float, higher: bool = True) -> str:
    ok = value >= target if higher else value <= target
    return "met" if ok else "**missed**"


def once_min(m: dict) -> float:
    """A measured run's time [min] with the steps a stopped and resumed run made twice
    counted once: the time of one uninterrupted run."""
    return (m["wall_s"] - m.get("redone_s", 0.0)) / 60


def markdown(r: dict) -> str:
    """perf.md of the report `r` (perf.json)."""
    doc = Markdown()
    for section in (_head, _summary, _segments, _reduction, _tuning, _time_to_solution):
        section(doc, r)
    return doc.text()


def _head(doc: Markdown, r: dict) -> None:
    doc.add("# Performance of the seawall pipeline", "",
            f"`{r['command']}` ({r['started']} to {r['finished']}); lammps "
            f"{r['versions'].get('lammps')}, git {r['versions'].get('git')}. Load average (1, 5, "
            f"15 min) {r['load_start']} at the start, {r['load_end']} at the end, on a shared "
            f"{os.cpu_count()}-core machine: absolute rates depend on that load; each ratio "
            f"below compares runs of this one bench call.", "",
            "Segments start from a restart file written by a warm-up run of `inputs/wave.in` "
            "(the paper scene at the bench dx from t = 0), so they see running waves, not the "
            "fluid at rest. *full* = wave.in resumed from it as `seawall run --resume` runs it "
            "(plugin wall force and paddle, run guard every 10 steps, near-wall dump at 200 Hz, "
            "thermo, rcb balance every 1000 steps); *pair-only* = `inputs/bench/pair_only.in`: "
            "stock `pair sph/taitwater` + `fix sph` on the same restart with the particles held "
            "still and the neighbour lists rebuilt at the full run's mean interval (same "
            "particles, same neighbours, same build count).", "")


def _summary(doc: Markdown, r: dict) -> None:
    T = r["targets"]
    doc.add("## Summary", "",
            "Wall: from wall-clock times. CPU: the same ratio from CPU seconds (LAMMPS' \"CPU "
            "use\" x loop time x ranks; for the reduction the process's CPU time), an estimate "
            "of the ratio on cores of its own, less disturbed by other work on the machine (for "
            "MPI runs pessimistic: a rank spinning while its partner waits for a core "
            "counts).", "")
    uses = [g["cpu_use"] for s in r["sizes"].values() for g in s["segments"].values()
            if g.get("cpu_use") is not None]
    if uses and min(uses) < 80.0:  # LAMMPS ran on shared cores: say so where the numbers are
        doc.add(f"**The machine was busy:** LAMMPS' CPU use was {min(uses):.0f}-"
                f"{max(uses):.0f} % per rank (100 % on free cores). 1-rank ratios compare "
                "runs slowed alike; 2-rank runs wait for their partner's core, so their "
                "efficiencies measure the load, not the code.", "")
    doc.table(["measure", "dx [m]", "wall", "CPU", "target", ""], _summary_rows(r, T))


def _summary_rows(r: dict, T: dict) -> list[list[str]]:
    rows = []
    for key, s in r["sizes"].items():
        rows.append(["full pipeline / pair-only (particle-steps/s, 1 rank)", key,
                     f"{s['pipeline_vs_pair']:.3f}", f"{s['pipeline_vs_pair_cpu']:.3f}",
                     f">= {T['pipeline_vs_pair']}",
                     _mark(s["pipeline_vs_pair"], T["pipeline_vs_pair"])])
    for key, s in r["sizes"].items():
        for dec in ("rcb", "brick"):
            rows.append([f"{RANKS}-rank parallel efficiency, {dec}", key,
                         f"{s['efficiency_' + dec]:.1%}", f"{s['cpu_efficiency_' + dec]:.1%}",
                         *([f">= {T['parallel_efficiency']:.0%}",
                            _mark(s["efficiency_rcb"], T["parallel_efficiency"])]
                           if dec == "rcb" else ["(reference)", ""])])
    target = f">= {T['reduction_rate']:.0e}"
    for key, s in r["sizes"].items():
        red = s["reduction"]
        rows.append(["reduction, text dump -> pressures (particle-frames/s, serial; before the "
                     "speed-up)", key,
                     f"{red['pressures_now_rate']:.3g} ({red['pressures_before_rate']:.3g})",
                     f"{red['pressures_now_cpu_rate']:.3g} "
                     f"({red['pressures_before_cpu_rate']:.3g})", target,
                     _mark(red["pressures_now_rate"], T["reduction_rate"])])
        if "pressures_binary_rate" in red:
            rows.append(["reduction, binary dump (output.wall_dump = \"binary\") -> pressures "
                         "(particle-frames/s, serial)", key,
                         f"{red['pressures_binary_rate']:.3g}",
                         f"{red['pressures_binary_cpu_rate']:.3g}", target,
                         _mark(red["pressures_binary_rate"], T["reduction_rate"])])
    p, t_min = r["paper"], T["time_to_solution_min"]
    what = (f"time to solution, paper scene (dx {p['segment']['dx']:g} m, {p['t_end']:g} s, "
            f"{RANKS} ranks)")
    if p.get("measured"):
        m = p["measured"]
        once = once_min(m)
        as_run = (f" ({m['wall_s'] / 60:.0f} min as run, {m['redone_steps']:,} steps made twice)"
                  if m.get("redone_s", 0.0) > 0 else "")
        rows.append([f"{what}, **measured** (`{m['run_dir']}`)", f"{p['segment']['dx']:g}",
                     f"{once:.0f} min{as_run}", "", f"<= {t_min:.0f} min",
                     _mark(once, t_min, higher=False)])
    rows.append([f"{what}, **extrapolated**", f"{p['segment']['dx']:g}",
                 f"{p['time_to_solution_min']:.0f} min",
                 f"{p['time_to_solution_cpu_min']:.0f} min", f"<= {t_min:.0f} min",
                 _mark(p["time_to_solution_min"], t_min, higher=False)])
    return rows


def _segments(doc: Markdown, r: dict) -> None:
    rows = []
    for key, s in r["sizes"].items():
        one = s["segments"]["full_1"]["steps_per_s"]
        for seg in [s["warm_up"]] + list(s["segments"].values()):
            rows.append([key, str(s["particles"]), seg["name"], str(seg["ranks"]),
                         str(seg["steps"]), f"{seg['steps_per_s']:.0f}",
                         f"{seg['particle_steps_per_s']:.3g}",
                         f"{seg['steps_per_s'] / one / seg['ranks']:.3f}",
                         str(seg["neighbor_builds"]), str(seg["cpu_use"]),
                         *(_pct(seg["percent"], k) for k in _PROFILE)])
    repeats = "; ".join(f"dx {key} {seg['name']}: "
                        + ", ".join(f"{v:.0f}" for v in seg["extra"].get("all_steps_per_s", []))
                        for key, s in r["sizes"].items() for seg in s["segments"].values())
    doc.add("", "## Full pipeline against the stock pair-only loop, and parallel efficiency", "")
    doc.table(["dx [m]", "particles", "run", "ranks", "steps", "steps/s", "particle-steps/s",
               "ratio", "neighbour builds", "CPU use %", *(f"{k} %" for k in _PROFILE)], rows)
    doc.add("", f"Each segment ran {r['repeats']} times, interleaved; the table holds the "
            f"fastest (steps/s of every repeat: {repeats}).",
            "", "ratio: steps/s against the full 1-rank run (for the 2-rank runs divided by 2: "
            "the parallel efficiency). The warm-up row runs from t = 0 to the segments' start. "
            "Percentages: LAMMPS' \"MPI task timing breakdown\" (average over ranks, % of the "
            "loop time).", "")
    doc.add(*(f"- dx = {key} m: full / pair-only = {s['pipeline_vs_pair']:.3f}; the Pair "
              f"time of the two runs differs by a factor {s['pair_time_ratio']:.3f} (1 = the "
              f"same pair work); pair-only rebuilt its lists every "
              f"{s['segments']['pair_1']['extra']['neigh_every']} steps."
              for key, s in r["sizes"].items()))


def _reduction(doc: Markdown, r: dict) -> None:
    doc.add("", "## Reduction throughput (dump -> wall pressures)", "",
            "A full 1-rank segment with the near-wall dump written every step (the frames hold "
            "what the 200 Hz dump's hold), reduced serially. *before*: the reader of "
            f"`python/seawall/reduce.py` at git {REDUCER_BASELINE} (its stored copy, "
            "seawall/studies/baselines); *now*: the current one; same process, interleaved, "
            f"best of {r.get('repeats', 3)}. *dump -> pressures*: index, parse and the "
            "WallPressure kernel sums; *reduce_run*: the same plus paddle.dat and writing "
            "results.h5. *analysis only*: WallPressure over frames parsed beforehand, the bound "
            "for a dump format that costs nothing to read.", "")
    keys = ("pressures_before_rate", "pressures_now_rate", "speedup_pressures",
            "pressures_lean_rate", "reduce_run_before_rate", "reduce_run_now_rate",
            "reduce_run_2proc_rate", "analysis_only_rate", "pressures_before_cpu_rate",
            "pressures_now_cpu_rate", "pressures_lean_cpu_rate", "analysis_only_cpu_rate")
    doc.table(["dx [m]", "frames", "atoms/frame", "dump -> pressures before", "now",
               "speed-up", "now, lean columns", "reduce_run before", "now", "now, 2 processes",
               "analysis only", "per CPU s: pressures before", "now", "lean", "analysis only"],
              ([key, str(x["frames"]), f"{x['atoms_per_frame']:.0f}",
                *(f"{x[k]:.2f}" if k == "speedup_pressures" else f"{x[k]:.3g}" for k in keys)]
               for key, s in r["sizes"].items() for x in [s["reduction"]]))
    for key, s in r["sizes"].items():
        x = s["reduction"]
        if "pressures_binary_rate" in x:
            doc.add("", f"- dx = {key} m, the same segment with `output.wall_dump = \"binary\"` "
                    f"(dump.wall.bin, the same {x['particle_frames']} particle-frames): "
                    f"dump -> pressures {x['pressures_binary_rate']:.3g} particle-frames/s "
                    f"({x['pressures_binary_rate'] / x['pressures_now_rate']:.2f}x the text "
                    f"dump), reduce_run {x['reduce_run_binary_rate']:.3g} "
                    f"({x['reduce_run_binary_rate'] / x['reduce_run_now_rate']:.2f}x).")
    doc.add("", "(particle-frames/s.) The dump is wave.in's near-wall dump (`id type x y z "
            "c_rho` since git ad706e2; before it also held vx vy vz). *lean columns*: the same "
            f"dump with only `{' '.join(LEAN_COLUMNS)}` (`seawall.studies.perf.lean_copy`; the "
            "reduction reads type, x, y and c_rho; z stays in wave.in's dump for MDAnalysis' "
            "LAMMPSDUMP reader); *2 processes*: `reduce_run(n_workers=2)`.", "")


def _tuning(doc: Markdown, r: dict) -> None:
    if not r["tuning"]:
        return
    t0 = r["tuning"][0]
    doc.add("## Tuning", "",
            f"Segments of the full pipeline on {RANKS} ranks (rcb) at dx = {t0['dx']:g} m from "
            f"the same restart, {r['tuning_repeats']} of each option interleaved (the fastest "
            "kept), each from a copy of wave.in with one line changed "
            "(`seawall.studies.perf.tuned_input`) or with -var overrides (no dumps: probe_every "
            "1e8, snap_every 0, restart_every 0).", "")
    doc.table(["option", "steps/s (best)", "all repeats", "vs default", "neighbour builds",
               "dangerous builds", "CPU use %", *(f"{k} %" for k in _PROFILE[:-1])],
              ([t["name"], f"{t['steps_per_s']:.0f}",
                ", ".join(f"{x:.0f}" for x in t["extra"].get("rates", [])),
                f"{t['extra']['vs_default']:.3f}", str(t["neighbor_builds"]),
                str(t["dangerous_builds"]), str(t["cpu_use"]),
                *(_pct(t["percent"], k) for k in _PROFILE[:-1])] for t in r["tuning"]))
    doc.add("")


def _time_to_solution(doc: Markdown, r: dict) -> None:
    T = r["targets"]
    p, seg, sl = r["paper"], r["paper"]["segment"], r["paper"]["slowdown"]
    doc.add("## Time to solution at paper resolution (an extrapolation)", "",
            f"The paper scene as `{PAPER_SCENE}` has it (dx = {seg['dx']:g} m, {p['particles']} "
            f"particles, dt = {p['dt']:.4g} s, {p['nsteps']} steps for {p['t_end']:g} s) on "
            f"{RANKS} ranks with rcb balance, from t = 0 for {seg['steps']} steps: "
            f"{seg['steps_per_s']:.1f} steps/s ({seg['particle_steps_per_s']:.3g} "
            f"particle-steps/s), set-up {p['setup_s']:.0f} s. Those first steps see the fluid "
            f"almost at rest; `{sl['log']}` (a whole run, thermo CPU column) ran its first "
            f"{sl['first_steps']:.0f} steps at {sl['first_rate']:.0f} steps/s and all "
            f"{sl['steps']:.0f} at {sl['mean_rate']:.0f} steps/s: a factor {sl['factor']:.3f}, "
            "applied here (the neighbour rebuild interval in steps, the main slow-down, does not "
            "depend on dx at fixed CFL and skin/h).", "",
            f"- extrapolated time to solution: set-up + {p['nsteps']} / ({seg['steps_per_s']:.1f} "
            f"x {sl['factor']:.3f}) = **{p['time_to_solution_min']:.0f} min** (target <= "
            f"{T['time_to_solution_min']:.0f} min); at the first steps' rate alone "
            f"{p['time_to_solution_first_rate_min']:.0f} min.",
            "- timer breakdown of the segment: "
            + ", ".join(f"{k} {v:.1f} %" for k, v in seg["percent"].items()), "")
    m = p.get("measured")
    if not m:
        doc.add(f"- measured: no finished whole run of this scene in {PAPER_RUN}/ "
                f"(`seawall run {PAPER_SCENE} --out {PAPER_RUN}`; "
                f"~{p['time_to_solution_min']:.0f} min) when this report was made.", "")
        return
    doc.add(_measured(p, m))
    if m.get("cost_per_interval_s"):
        doc.add(f"- LAMMPS loop time per {m['interval_s']:g} s simulated, in order: "
                + " / ".join(f"{c:.4g}" for c in m["cost_per_interval_s"]) + " s")
    if m.get("last_call"):
        last = m["last_call"]
        doc.add(f"- timer breakdown of the final call ({last['steps']:,} steps): "
                + ", ".join(f"{k} {v:.1f} %" for k, v in last["percent"].items())
                + (f"; {last['neighbor_builds']:,} neighbour builds, "
                   f"{last['dangerous_builds']} dangerous"
                   if last["neighbor_builds"] is not None else ""))
    doc.add("")


def _measured(p: dict, m: dict) -> str:
    """The line of the measured whole run: its time, pauses, disturbances and resumes."""
    extrapolated = p["time_to_solution_min"]
    line = (f"- measured: the whole run in `{m['run_dir']}` ({m['steps']:,} steps, "
            f"{m['atoms']:,} atoms at the end"
            + (f"; added {m['recorded']} by `--record-run`" if m.get("recorded") else "")
            + (f"; the extrapolation's scene had {p['particles']}"
               if m["atoms"] != p["particles"] else "")
            + f") took {m['wall_s'] / 60:.1f} min ({m['loop_s'] / 60:.1f} min "
            f"in the loop, CPU use {m['cpu_use']} %): "
            f"{m['wall_s'] / 60 / extrapolated:.2f}x the extrapolation")
    if m.get("paused_s", 0.0) > 60.0:
        line += (f"; **its longest thermo interval is {m['longest_thermo_interval_s']:.0f} s "
                 f"against a median {m['median_thermo_interval_s']:.2f} s: the machine paused "
                 f"for about {m['paused_s'] / 60:.0f} min, without it "
                 f"{(m['wall_s'] - m['paused_s']) / 60:.1f} min**")
    if m.get("disturbed_s", 0.0) > 0.0:
        line += (f"; {m['disturbed_intervals']} of its {m['thermo_intervals']} thermo intervals "
                 f"took more than 3x the median (other work on the cores, or a pause), "
                 f"{m['disturbed_s'] / 60:.1f} min beyond the median rate: without them "
                 f"{(m['wall_s'] - m['disturbed_s']) / 60:.1f} min")
    if m.get("lammps_calls", 1) > 1:
        line += (f"; it ran in {m['lammps_calls']} LAMMPS calls ({', '.join(m['logs'])}: stopped "
                 f"and resumed, {m['redone_steps']:,} steps made twice, which took "
                 f"{m['redone_s'] / 60:.1f} min the first time: without them "
                 f"**{once_min(m):.1f} min**, {once_min(m) / extrapolated:.2f}x the "
                 "extrapolation)")
    return line + "."
