"""`seawall` command line: run a scene, reduce its dumps to wall pressures, plot the figures."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from seawall.errors import InputError, MissingFile, SeawallError
from seawall.run.budget import Limits
from seawall.scene import SceneError, load_scene
from seawall.scene.presets import PRESETS
from seawall.scene.schemes import SCHEMES


def _load(path: str):
    """load_scene, with a path that is no scene file refused as input (exit 2)."""
    p = Path(path)
    if p.is_dir():
        raise InputError(f"scene {p} is a folder, not a scene file (TOML)")
    if not p.is_file():
        raise MissingFile(f"scene file {p} not found")
    return load_scene(p)


def _scene_with_overrides(args) -> "object":
    scene = _load(args.scene)
    if getattr(args, "preset", None):  # first, so that an explicit --dx still wins
        from seawall.scene.presets import apply_preset

        scene = apply_preset(scene, args.preset)
    changes = {}
    if getattr(args, "scheme", None) is not None:
        changes["scheme.name"] = args.scheme
    if args.dx is not None:
        changes["resolution.dx"] = args.dx
    if args.t_end is not None:
        changes["time.t_end"] = args.t_end
    if args.np is not None:
        changes["run.ranks"] = args.np
    return scene.replace(changes) if changes else scene


def _say(message: str) -> None:
    """An error or warning line (the first `seawall: ` line of a failed command)."""
    print(f"seawall: {message}", file=sys.stderr)


def _tell(message: str) -> None:
    """A progress line of `seawall run`."""
    print(f"seawall run: {message}", file=sys.stderr)


def cmd_run(args) -> int:
    from seawall.run.pipeline import Progress, run_scene
    from seawall.run.rundir import default_run_dir

    if args.resume:
        return _resume(args)
    if not args.scene:
        raise InputError("seawall run: give a scene file, or --resume RUN_DIR")
    scene = _scene_with_overrides(args)
    run_dir = Path(args.out) if args.out else default_run_dir(scene.name)
    _tell(f"run {scene.name} -> {run_dir} on {scene.run.ranks} rank(s)")
    result = run_scene(scene, run_dir, overwrite=args.overwrite,
                       oversubscribe=args.oversubscribe,
                       limits=Limits(max_particles=args.max_particles), log=_tell,
                       progress=Progress(scene.time.t_end))
    _tell(f"LAMMPS finished in {result.lammps.wall_time:.1f} s: {run_dir}")
    return _after_run(args, run_dir)


def _after_run(args, run_dir: Path) -> int:
    """--reduce / --plot after a (resumed) run."""
    if args.reduce or args.plot:
        cmd_reduce(argparse.Namespace(run_dir=run_dir))
    if args.plot:
        cmd_plot(argparse.Namespace(run_dir=run_dir))
    return 0


def _resume(args) -> int:
    from seawall.run.pipeline import Progress, resume_run
    from seawall.run.rundir import RunDir

    clash = [flag for flag, v in (("SCENE", args.scene), ("--dx", args.dx), ("--t-end", args.t_end),
                                  ("--out", args.out), ("--preset", args.preset),
                                  ("--scheme", args.scheme)) if v is not None]
    if args.overwrite:
        clash.append("--overwrite")
    if clash:
        raise InputError(f"seawall run --resume: {', '.join(clash)} cannot be changed on a "
                         f"resume (it continues the run as run.json describes it)")
    rd = RunDir(args.resume)
    t_end = rd.read_meta().t_end if rd.run_json.is_file() else float("nan")
    _tell(f"resuming {rd.path}")
    result = resume_run(rd.path, ranks=args.np, oversubscribe=args.oversubscribe,
                        progress=Progress(t_end))
    resumed = rd.read_meta().resumes[-1]
    _tell(f"LAMMPS finished in {result.lammps.wall_time:.1f} s: {rd.path} (resumed at step "
         f"{resumed['step']}, t = {resumed['time']:.6g} s, from {resumed['restart']})")
    return _after_run(args, rd.path)


def cmd_prepare(args) -> int:
    from seawall.run.pipeline import run_metadata
    from seawall.run.rundir import RunDir, default_run_dir

    scene = _scene_with_overrides(args)
    rd = RunDir(Path(args.out) if args.out else default_run_dir(scene.name))
    with rd.lock():
        rd.claim(scene, overwrite=args.overwrite)
        print(rd.write_meta(run_metadata(scene)))
    return 0


def cmd_vars(args) -> int:
    from seawall.run.wave_vars import lammps_vars

    scene = _scene_with_overrides(args)
    print(" ".join(f"-var {k} {v}" for k, v in lammps_vars(scene).items()))
    return 0


def cmd_validate(args) -> int:
    from seawall.studies.harness import scene_changes
    from seawall.studies.validation import CASES, validate

    cases = tuple(args.case) if args.case else tuple(CASES)
    report, reports = validate(args.size, args.out, cases, scheme=args.scheme, ranks=args.np,
                               changes=scene_changes(args.set))
    for rep in reports:
        for m in rep.metrics:
            flag = "" if m.passed is None else ("  ok" if m.passed else "  MISSED")
            print(f"{rep.name:12s} {m.name}: {m.value:.4g} {m.unit} (target {m.target}){flag}")
    print(f"report: {report}")
    return 0


def cmd_bench(args) -> int:
    if args.what == "envelope":
        from seawall.studies.envelope import envelope, stable_courant

        csv_path, png, cells = envelope(args.out or "runs/envelope", workers=args.workers,
                                        scheme=args.scheme)
        for c in cells:
            print(f"{c.parameter:17s} {c.value:6g}  {c.status:9s} t = {c.time:6.2f} s  "
                  f"c0 dt/h = {c.c0_dt_over_h:.3f}  max |v| = {c.max_speed:6.3g} m/s  "
                  f"rho in [{c.rho_min:.5g}, {c.rho_max:.5g}]  {c.detail}")
        ok, bad = stable_courant(cells)
        print(f"largest stable c0 dt/h of the CFL sweep {ok:.3f}, smallest stopped {bad:.3f}")
        print(f"csv: {csv_path}\nmap: {png}")
    elif args.what == "perf":
        from seawall.studies.perf import SIZES, perf, record_measured

        if args.record_run:
            try:
                record_measured(args.results or args.out or "runs/perf", args.paper_run)
            except ValueError as e:
                print(f"seawall bench perf: {e}", file=sys.stderr)
                return 2
            return 0
        perf(args.out or "runs/perf", results=args.results, sizes=tuple(args.sizes or SIZES),
             reuse_warm=args.reuse_warm,
             **{k: v for k, v in (("steps", args.steps), ("paper_steps", args.paper_steps),
                                  ("warm", args.warm), ("paper_run", args.paper_run))
                if v is not None})
        print(f"report: {Path(args.results or args.out or 'runs/perf') / 'perf.md'}")
    elif args.what == "schemes":
        from seawall.studies.schemes import SCHEMES_COMPARED, compare

        path = compare(args.dx or 0.1, out_dir=args.out or "runs/schemes",
                       results=args.results or "results/scheme", ranks=args.np or 2,
                       t_end=args.t_end, schemes=tuple(args.schemes or SCHEMES_COMPARED))
        print(f"report: {path}")
    elif args.what == "tradeoff":
        from seawall.studies.tradeoff import tradeoff

        out = args.out or "runs/tradeoff"
        results = args.results or ("results" if args.size == "full" else out)
        paths, rows = tradeoff(args.size, out, results, workers=args.workers)
        for r in rows:
            print(f"{r.case:11s} H/dx {r.H_over_dx:4g} h/dx {r.h_over_dx:3g} {r.kernel:5s} "
                  f"CFL {r.cfl:4g} Mach {r.mach:4g}  {r.status:6s} error {r.error():8.4g}  "
                  f"CPU {r.cpu_time_s:7.1f} s  {r.particle_steps_per_s:9.3g} particle-steps/s")
        print("\n".join(map(str, paths)))
    return 0


def cmd_foam(args) -> int:
    from seawall.foam import run_foam

    if args.report:
        from seawall.studies.vof import write_report

        if args.scene:
            print("seawall foam --report: no SCENE (the report runs its own scenes)",
                  file=sys.stderr)
            return 2
        from seawall.foam import foam_env

        foam_env()  # fail early (exit 7) without OpenFOAM
        path = write_report(args.out or "results/foam", size=args.size,
                            ranks=args.np or 2,
                            log=lambda msg: print(f"seawall foam: {msg}", file=sys.stderr))
        print(f"report: {path}")
        return 0
    if not args.scene:
        print("seawall foam: give a scene file, or --report", file=sys.stderr)
        return 2
    scene = load_scene(args.scene)
    changes = {k: v for k, v in (("resolution.dx", args.dx), ("time.t_end", args.t_end))
               if v is not None}
    scene = scene.replace(changes) if changes else scene
    run_dir = Path(args.out) if args.out else Path("runs") / "foam" / f"vof_{scene.name}"
    print(f"seawall foam: {scene.name} -> {run_dir} (interFoam, cell {scene.resolution.dx:g} "
          f"m, {args.np or 1} rank(s))", file=sys.stderr)
    run = run_foam(scene, run_dir, ranks=args.np or 1)
    print(f"interFoam finished in {run.wall_time:.1f} s ({run.mesh.n_cells} cells): {run_dir}",
          file=sys.stderr)
    print(f"wall pressures: {run.results}")
    return 0


def cmd_reduce(args) -> int:
    from seawall.reduce.reduction import reduce_run

    path = reduce_run(Path(args.run_dir))  # a damaged dump: exit 6, the frames before it saved
    print(f"wall pressures: {path}")
    from seawall.reduce.summary import design_summary

    for line in design_summary(path):
        print(line)
    return 0


def cmd_plot(args) -> int:
    movie = getattr(args, "movie", None)
    if movie is not None:
        return _movie(args)
    stray = [flag for flag, dest in (("--fps", "fps"), ("--stride", "stride"),
                                     ("--xlim", "xlim"), ("--overwrite", "overwrite"))
             if getattr(args, dest, None) not in (None, False)]
    if stray:
        raise InputError(f"seawall plot: {', '.join(stray)}: only with --movie")
    from seawall.reduce.figures import plot_run

    for png in plot_run(Path(args.run_dir)):
        print(f"figure: {png}")
    return 0


def _movie(args) -> int:
    """seawall plot RUN --movie [PATH]: the movie alone (it needs the snapshots, not
    results.h5)."""
    from seawall.reduce.movie import DEFAULT_FPS, write_movie

    path = write_movie(Path(args.run_dir), args.movie or None,
                       fps=DEFAULT_FPS if args.fps is None else args.fps,
                       stride=1 if args.stride is None else args.stride, xlim=args.xlim,
                       overwrite=args.overwrite)
    print(f"movie: {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="seawall", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    for add in (_add_run, _add_scene_tools, _add_validate, _add_bench, _add_foam,
                _add_results_tools):
        add(sub)
    return parser


def _scene_options(p):
    """The scene, ranks, scheme and size options of prepare and vars."""
    p.add_argument("scene", help="scene file (TOML)")
    p.add_argument("--np", type=int, help="MPI ranks (default: the scene's run.ranks)")
    p.add_argument("--scheme", choices=tuple(SCHEMES), help="numerical scheme")
    p.add_argument("--dx", type=float, help="particle spacing [m]")
    p.add_argument("--t-end", type=float, help="simulated time [s]")


def _add_run(sub):
    run = sub.add_parser("run", help="run a scene (TOML) with inputs/wave.in under mpirun")
    run.add_argument("scene", nargs="?",
                     help="scene file, e.g. inputs/scenes/seawall_paper.toml (not with --resume)")
    run.add_argument("--resume", metavar="RUN_DIR",
                     help="continue a killed run from its newest complete restart file")
    run.add_argument("--np", type=int, help="MPI ranks (default: the scene's run.ranks)")
    run.add_argument("--scheme", choices=tuple(SCHEMES),
                     help="numerical scheme (seawall.scene.schemes; overrides scheme.name): "
                     "its values replace those the scene leaves out")
    run.add_argument("--dx", type=float, help="particle spacing [m] (overrides resolution.dx)")
    run.add_argument("--t-end", type=float, help="simulated time [s] (overrides time.t_end)")
    run.add_argument("--preset", choices=tuple(PRESETS),
                     help="resolution and scheme from the trade study (seawall.scene.presets; "
                     "results/tradeoff.md): dx = geometry.ds / (H/dx), h/dx, kernel, CFL, Mach")
    run.add_argument("--out", help="run directory (default runs/<scene name>): new, empty, or "
                     "a run of the same scene (its run files are cleared)")
    run.add_argument("--overwrite", action="store_true",
                     help="--out may hold a run of another scene: clear that run's files "
                     "(never anything else)")
    run.add_argument("--oversubscribe", action="store_true",
                     help="allow more MPI ranks than this machine's cores, and skip the "
                     "memory check (a hostfile or batch system places the ranks elsewhere)")
    run.add_argument("--max-particles", type=int, default=Limits().max_particles,
                     metavar="N", help="refuse a run of more particles (default %(default)s)")
    run.add_argument("--reduce", action="store_true", help="reduce the dumps after the run")
    run.add_argument("--plot", action="store_true", help="reduce and plot after the run")
    run.set_defaults(func=cmd_run)


def _add_scene_tools(sub):
    prep = sub.add_parser("prepare", help="write run.json for a run started by other means (srun)")
    _scene_options(prep)
    prep.add_argument("--out", help="run directory (default runs/<scene name>)")
    prep.add_argument("--overwrite", action="store_true",
                      help="--out may hold a run of another scene: clear that run's files")
    prep.set_defaults(func=cmd_prepare)

    var = sub.add_parser("vars", help="print the scene as `-var NAME VALUE` for lmp -in inputs/wave.in")
    _scene_options(var)
    var.set_defaults(func=cmd_vars)


def _add_validate(sub):
    val = sub.add_parser("validate", help="run the validation cases and write a report")
    val.add_argument("--size", choices=("ci", "full"), default="ci",
                     help="ci: coarse, minutes; full: the documented numbers")
    val.add_argument("--out", default="runs/validation", help="output directory")
    val.add_argument("--scheme", choices=tuple(SCHEMES),
                     help="run every case with this numerical scheme (default: each scene's)")
    val.add_argument("--case", action="append",
                     choices=("hydrostatic", "front", "p1", "flume", "goda_wall", "absorption",
                              "sea_state", "calibration", "overtopping"),
                     help="run only this case (repeatable)")
    val.add_argument("--np", type=int, default=None,
                     help="MPI ranks for every case (default: each scene's run.ranks)")
    val.add_argument("--set", action="append", default=[], metavar="FIELD=VALUE",
                     help="change a field of every case's scene after the size's dx and "
                     "t_end (repeatable; e.g. paddle.absorb=false; none: the default)")
    val.set_defaults(func=cmd_validate)


def _add_bench(sub):
    bench = sub.add_parser("bench", help="benchmarks: envelope (stability map), perf (speed), "
                           "schemes (the paper scene per scheme), tradeoff (speed vs "
                           "accuracy, presets)")
    bench.add_argument("what", choices=("envelope", "perf", "schemes", "tradeoff"))
    bench.add_argument("--dx", type=float, help="schemes: particle spacing of the paper scene "
                       "[m] (default 0.1)")
    bench.add_argument("--np", type=int, help="schemes: MPI ranks (default 2)")
    bench.add_argument("--scheme", choices=tuple(SCHEMES),
                       help="envelope: run every cell with this scheme (default: the paper "
                       "scene's)")
    bench.add_argument("--schemes", nargs="+", choices=tuple(SCHEMES),
                       help="schemes: the schemes compared (default paper pc-ddt)")
    bench.add_argument("--t-end", type=float, help="schemes: stop each run there [s] (a cost "
                       "probe: the report extrapolates the loop's rate to the whole run)")
    bench.add_argument("--out", help="output directory (default runs/<what>)")
    bench.add_argument("--workers", type=int, default=2, help="runs at once (1 rank each)")
    bench.add_argument("--results", help="perf: where perf.md/perf.json go (default --out)")
    bench.add_argument("--sizes", type=float, nargs="+", help="perf: bench dx values [m]")
    bench.add_argument("--steps", type=int, help="perf: steps per segment")
    bench.add_argument("--paper-steps", type=int, help="perf: steps at paper resolution")
    bench.add_argument("--paper-run", help="perf: a finished `seawall run` of the paper scene "
                       "(default runs/paper_full): its wall time is the measured time to "
                       "solution")
    bench.add_argument("--record-run", action="store_true",
                       help="perf: add the finished --paper-run to the report in --results "
                       "(perf.json, perf.md) without running the bench again")
    bench.add_argument("--warm", type=float, help="perf: segments start at this time [s]")
    bench.add_argument("--reuse-warm", action="store_true",
                       help="perf: keep finished warm-up runs found in --out")
    bench.add_argument("--size", choices=("quick", "full"), default="full",
                       help="tradeoff: quick (2 dx levels, seconds) or full (~1000 CPU s, "
                       "results to results/ unless --results)")
    bench.set_defaults(func=cmd_bench)


def _add_foam(sub):
    foam = sub.add_parser("foam", help="the scene in OpenFOAM interFoam (VOF) -> results.h5 in "
                          "the SPH layout; --report: the SPH-vs-VOF cross-check report")
    foam.add_argument("scene", nargs="?", help="scene file (TOML); not with --report")
    foam.add_argument("--report", action="store_true",
                      help="run what is missing under runs/foam/ and write results/foam/report.md")
    foam.add_argument("--np", type=int, help="interFoam MPI ranks (default 1: on a shared "
                      "machine Open MPI busy-waits); --report: LAMMPS ranks (default 2)")
    foam.add_argument("--dx", type=float, help="cell size [m] (overrides resolution.dx)")
    foam.add_argument("--t-end", type=float, help="simulated time [s]")
    foam.add_argument("--out", help="case directory (default runs/foam/vof_<scene name>); "
                      "--report: the report directory (default results/foam)")
    foam.add_argument("--size", choices=("ci", "full"), default="full",
                      help="--report: resolution of the referee dam breaks (as seawall validate)")
    foam.set_defaults(func=cmd_foam)


def _add_results_tools(sub):
    red = sub.add_parser("reduce", help="dumps of a run directory -> results.h5 (wall pressures)")
    red.add_argument("run_dir")
    red.set_defaults(func=cmd_reduce)

    plot = sub.add_parser("plot", help="results.h5 of a run directory -> PNG figures; "
                          "--movie: its snapshots -> a movie of the pressure field")
    plot.add_argument("run_dir")
    plot.add_argument("--movie", nargs="?", const="", metavar="PATH",
                      help="instead of the figures, a movie of the snapshot dump, the fluid "
                      "coloured by pressure: PATH ending in .mp4 (needs ffmpeg) or .gif "
                      "(default RUN_DIR/figures/movie.mp4, movie.gif without ffmpeg)")
    plot.add_argument("--fps", type=float, help="--movie: frames per second (default 10)")
    plot.add_argument("--stride", type=int, metavar="K",
                      help="--movie: every K-th snapshot (default 1: all)")
    plot.add_argument("--xlim", type=float, nargs=2, metavar=("A", "B"),
                      help="--movie: show x from A to B [m] only (e.g. the seawall)")
    plot.add_argument("--overwrite", action="store_true",
                      help="--movie: replace an existing movie file (else refused)")
    plot.set_defaults(func=cmd_plot)


def main(argv: list[str] | None = None) -> int:
    """The `seawall` command; returns its exit code (seawall.errors.EXIT_CODES: 0 done,
    1 a bug, 130 interrupted).  No traceback reaches the user unless SEAWALL_TRACEBACK=1."""
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SeawallError as err:
        prefix = "invalid scene:\n" if isinstance(err, SceneError) else ""
        _say(f"{prefix}{err}")
        return err.exit_code
    except OSError as err:  # a file that is not there, or cannot be read or written
        _say(str(err))
        return MissingFile.exit_code
    except KeyboardInterrupt:
        _say("interrupted: what was written stays (a run continues with `seawall run --resume "
             "RUN_DIR`)")
        return 130
    except Exception as err:  # a bug: one line, the traceback on request
        if os.environ.get("SEAWALL_TRACEBACK"):
            raise
        _say(f"internal error: {type(err).__name__}: {err} (a bug in seawall: please report "
             f"it with the command; SEAWALL_TRACEBACK=1 shows the traceback)")
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
