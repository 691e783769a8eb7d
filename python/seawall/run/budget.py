"""What a run will cost, estimated before LAMMPS starts, and the limits a run is refused at.

:func:`estimate` gives the particles, steps, memory and dump sizes of a scene on a number of
ranks without building any particle (a count from the areas when the exact count would be
large); :func:`check` refuses a run beyond :class:`Limits` with an InputError that names the
scene field to change and the value that would fit; :func:`check_ranks` refuses more MPI
ranks than this machine gives the process (MPICH ranks busy-poll: two on one core crawl).

The cost constants are measured. The time: the whole paper-resolution run took 256.5 min on
2 ranks for 1.17e11 particle-steps (results/perf.md, "measured"), 2.6e-7 CPU s a
particle-step, the flow's splashing included; the memory: LAMMPS reports 36.2 MB over 2 ranks for the 72,847 particles
of the paper scene at paper resolution (results/paper_full/log.lammps.gz, "Per MPI rank
memory allocation"), 497 B a particle; an idle lmp process holds 32 MB. The estimate takes
twice the first (the neighbour lists grow in a splashing flow) and 40 MB a rank.
"""

from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from seawall.errors import InputError
from seawall.scene import Scene, derived, geometry

CPU_PER_PARTICLE_STEP = 2.6e-7  # s: the measured paper-resolution run, per rank
BYTES_PER_PARTICLE = 1000.0   # B: LAMMPS' arrays and neighbour lists, with 2x margin
BYTES_PER_RANK = 40e6         # B: an lmp process before its atoms
EXACT_COUNT_LIMIT = 2_000_000  # particles: above, count from the areas (no arrays built)
# bytes per atom line of wave.in's dumps (%.9g floats; wall: id type x y z c_rho, the
# others also vx vy vz), per restart-file atom, and the fraction of free memory / disk a run
# may plan to use
WALL_LINE_BYTES = 70.0
SNAP_LINE_BYTES = 120.0
RESTART_ATOM_BYTES = 200.0
MEMORY_SHARE = 0.8
DISK_SHARE = 0.9


@dataclass(frozen=True)
class Limits:
    """Where a run is refused before it starts.

    max_particles: particles (fluid + boundary) at most; check_memory / check_disk: refuse a
    run whose estimated memory (dumps) exceeds MEMORY_SHARE of this machine's available
    memory (DISK_SHARE of the run directory's free disk).
    """

    max_particles: int = 5_000_000
    check_memory: bool = True
    check_disk: bool = True


@dataclass(frozen=True)
class Budget:
    """The estimated cost of a run (SI; bytes).  ``exact``: the particle count is the one
    LAMMPS will create (seawall.scene.geometry.particle_counts), else from the areas."""

    particles: int
    exact: bool
    steps: int
    dt: float
    ranks: int
    memory: float
    dumps: float

    @property
    def count(self) -> str:
        """The particle count as text: exact, or ~ an estimate."""
        return f"{self.particles:,}" if self.exact else f"~{self.particles:.3g}"

    def describe(self) -> str:
        """One line for the user, printed before every run."""
        return (f"estimate: {self.count} particles, {self.steps:,} steps of {self.dt:.3g} s, "
                f"~{_duration(self.wall_seconds)} on {self.ranks} rank(s), memory "
                f"~{_size(self.memory)}, output ~{_size(self.dumps)}")

    @property
    def wall_seconds(self) -> float:
        """Wall-clock time at the measured cost per particle-step, ideal over the ranks."""
        return self.particle_steps * CPU_PER_PARTICLE_STEP / self.ranks

    @property
    def particle_steps(self) -> float:
        return float(self.particles) * float(self.steps)


def _duration(seconds: float) -> str:
    for unit, scale in (("d", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= 2 * scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.2g} s"


def _size(nbytes: float) -> str:
    for unit, scale in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if nbytes >= scale:
            return f"{nbytes / scale:.3g} {unit}"
    return f"{nbytes / 1e3:.3g} kB"


def particle_estimate(scene: Scene) -> tuple[int, bool]:
    """(particles, exact): exact from the geometry when about EXACT_COUNT_LIMIT or fewer,
    else fluid area / dx^2 plus the boundary lines over their spacing."""
    dx = scene.resolution.dx
    rough = geometry.fluid_area(scene) / dx ** 2 + sum(
        geometry.boundary_lengths(scene).values()) / (scene.walls.spacing_over_dx * dx)
    if rough <= EXACT_COUNT_LIMIT:
        return geometry.particle_counts(scene)["total"], True
    return int(rough), False


def estimate(scene: Scene, ranks: int) -> Budget:
    """The :class:`Budget` of `scene` on `ranks` MPI ranks."""
    d = derived(scene)
    o, t_end = scene.output, scene.time.t_end
    n, exact = particle_estimate(scene)
    dx = scene.resolution.dx
    depth = d["y_crest"] - d["y_wall_toe"]
    band_atoms = d["probe_band"] * depth / dx ** 2
    dumps = band_atoms * WALL_LINE_BYTES * (t_end * o.probe_rate + 1)
    if o.snapshot_interval > 0:
        dumps += n * SNAP_LINE_BYTES * (math.floor(t_end / o.snapshot_interval) + 1)
    if o.gauges:
        gauge_atoms = len(o.gauges) * 2.0 * d["gauge_halfwidth"] * (d["y_top"]) / dx ** 2
        dumps += gauge_atoms * SNAP_LINE_BYTES * (t_end * o.gauge_rate + 1)
    if o.restart_interval > 0:
        dumps += 2 * n * RESTART_ATOM_BYTES
    return Budget(particles=n, exact=exact, steps=int(d["n_steps"]), dt=float(d["dt"]),
                  ranks=int(ranks), memory=n * BYTES_PER_PARTICLE + ranks * BYTES_PER_RANK,
                  dumps=dumps)


def _available_memory() -> float | None:
    """MemAvailable of /proc/meminfo [B], None where there is none."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return None


def _free_disk(path: Path) -> float:
    while not path.exists() and path != path.parent:
        path = path.parent
    return float(shutil.disk_usage(path).free)


def check(scene: Scene, budget: Budget, run_dir: Path | str, limits: Limits = Limits()) -> None:
    """Refuse (InputError) a run beyond `limits`; the message names the field to change."""
    dx = scene.resolution.dx
    if budget.particles > limits.max_particles:
        fit = dx * math.sqrt(budget.particles / limits.max_particles)
        raise InputError(
            f"resolution.dx = {dx:g} m gives {budget.count} particles, more than "
            f"the limit of {limits.max_particles:,}: dx must be >= {fit:.3g} m (or raise the "
            f"limit with --max-particles N where the machine has room)")
    if limits.check_memory:
        free = _available_memory()
        if free is not None and budget.memory > MEMORY_SHARE * free:
            raise InputError(
                f"resolution.dx = {dx:g} m needs ~{_size(budget.memory)} of memory, more than "
                f"{MEMORY_SHARE:.0%} of the {_size(free)} this machine has free: use a coarser "
                f"dx, or --oversubscribe when the ranks run on other machines")
    if limits.check_disk:
        free = _free_disk(Path(run_dir))
        if budget.dumps > DISK_SHARE * free:
            raise InputError(
                f"the run would write ~{_size(budget.dumps)} of dumps and restarts into "
                f"{run_dir}, more than {DISK_SHARE:.0%} of its {_size(free)} of free disk: "
                f"thin the output (output.snapshot_interval, output.probe_rate, "
                f"output.gauge_rate) or give another --out")


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity; os.cpu_count elsewhere)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def check_ranks(ranks, *, oversubscribe: bool = False, what: str = "--np") -> int:
    """`ranks` as an int >= 1, and at most the available cores unless `oversubscribe`."""
    if isinstance(ranks, bool) or not isinstance(ranks, int) or ranks < 1:
        raise InputError(f"{what} = {ranks!r}: MPI ranks must be an integer >= 1")
    cores = available_cores()
    if ranks > cores and not oversubscribe:
        raise InputError(
            f"{what} = {ranks} MPI ranks is more than the {cores} core(s) this machine gives "
            f"the run: MPI ranks busy-wait, so ranks sharing a core crawl; use --np {cores} "
            f"or fewer, or --oversubscribe when a launcher places the ranks on other "
            f"machines (a hostfile, a batch system)")
    return ranks
