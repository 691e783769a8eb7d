"""The LAMMPS log, read: thermo blocks, the per-run timer breakdown, memory, the run guard's
summary and the total wall time.

One parser per kind of line, for every user (the runner's progress, the studies' costs)::

    blocks = parse_thermo(text)        # one {column: values} per `run`
    runs = parse_timing(text)          # one Timing per "Loop time of" line
    mem = parse_memory(text)           # LAMMPS' largest per-rank allocation [MB]
    seen = guard_summary(text)         # fix sph/guard's "no problem found" line, or None
    wall = total_wall_time(text)       # "Total wall time: h:mm:ss" [s], or None
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

__all__ = ["SECTIONS", "GuardSummary", "Timing", "guard_summary", "last_timing",
           "parse_memory", "parse_thermo", "parse_timing", "total_wall_time"]


def parse_thermo(text: str) -> list[dict[str, list[float]]]:
    """Thermo blocks of a LAMMPS log: one {column: values} dict per `run` (header `Step ...`)."""
    blocks: list[dict[str, list[float]]] = []
    columns: list[str] | None = None
    for line in text.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            columns = words
            blocks.append({c: [] for c in columns})
        elif columns is not None:
            if line.startswith("Loop time") or line.startswith("ERROR") or len(words) != len(columns):
                columns = None if not line.startswith("WARNING") else columns
                continue
            try:
                values = [float(w) for w in words]
            except ValueError:
                continue
            for c, v in zip(columns, values):
                blocks[-1][c].append(v)
    return blocks


# --------------------------------------------------------------------------------------------
# the end of a run: "Loop time of", the timer breakdown, neighbour builds
# --------------------------------------------------------------------------------------------

SECTIONS = ("Pair", "Bond", "Kspace", "Neigh", "Comm", "Output", "Modify", "Other")
"""The rows of LAMMPS' "MPI task timing breakdown"."""
_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                   re.M)
_ROW = re.compile(r"^(\w+)\s*\|(.*)$")
_BUILDS = re.compile(r"^Neighbor list builds = (\d+)", re.M)
_DANGEROUS = re.compile(r"^Dangerous builds = (\d+)", re.M)
_CPU_USE = re.compile(r"^([0-9.]+)% CPU use with", re.M)


@dataclass(frozen=True)
class Timing:
    """One `run` of a LAMMPS log.

    Attributes
    ----------
    loop_time : float
        The "Loop time of" [s].
    procs, steps, atoms : int
        MPI ranks, steps of the run, atoms at its end.
    seconds, percent : dict
        Per section of the "MPI task timing breakdown": the average time over ranks [s] and
        its share of the loop time [%] (empty when the log has no breakdown).
    neighbor_builds, dangerous_builds : int or None
        "Neighbor list builds" and "Dangerous builds" (None: not in the log, or "not checked").
    cpu_use : float or None
        LAMMPS' "% CPU use" (CPU time / wall time per rank [%]: well below 100 on a machine
        busy with other work).
    """
    loop_time: float
    procs: int
    steps: int
    atoms: int
    seconds: dict
    percent: dict
    neighbor_builds: int | None
    dangerous_builds: int | None
    cpu_use: float | None = None

    @property
    def steps_per_s(self) -> float:
        """Steps per second of loop time (NaN for a zero loop time)."""
        return self.steps / self.loop_time if self.loop_time > 0 else math.nan


def _breakdown(chunk: str) -> tuple[dict, dict]:
    """(seconds, percent) per section of the timer breakdown in `chunk` (one run's tail)."""
    seconds, percent = {}, {}
    head = chunk.find("MPI task timing breakdown:")
    if head < 0:
        return seconds, percent
    for line in chunk[head:].splitlines()[3:]:
        row = _ROW.match(line)
        if row is None or row.group(1) not in SECTIONS:
            if seconds:
                break
            continue
        cells = [c.strip() for c in row.group(2).split("|")]
        if len(cells) != 5:
            raise ValueError(f"timing breakdown row {line!r}: expected 6 '|' fields")
        seconds[row.group(1)] = float(cells[1])  # avg over ranks
        percent[row.group(1)] = float(cells[4])
    return seconds, percent


def _count(pattern: re.Pattern, chunk: str, kind=int):
    m = pattern.search(chunk)
    return kind(m.group(1)) if m else None


def parse_timing(text: str) -> list[Timing]:
    """Every run's timing in a LAMMPS log (one :class:`Timing` per "Loop time of" line).

    Raises ValueError on a timer-breakdown row without its six '|' fields."""
    out = []
    loops = list(_LOOP.finditer(text))
    for n, m in enumerate(loops):
        end = loops[n + 1].start() if n + 1 < len(loops) else len(text)
        chunk = text[m.end():end]
        seconds, percent = _breakdown(chunk)
        out.append(Timing(float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4)),
                          seconds, percent, _count(_BUILDS, chunk), _count(_DANGEROUS, chunk),
                          _count(_CPU_USE, chunk, float)))
    return out


def last_timing(log: Path | str) -> Timing:
    """The timing of the last run in the log file `log`; ValueError if it finished none."""
    runs = parse_timing(Path(log).read_text())
    if not runs:
        raise ValueError(f"{log}: no 'Loop time of' line (did the run finish?)")
    return runs[-1]


# --------------------------------------------------------------------------------------------
# memory, the total wall time, the run guard's summary
# --------------------------------------------------------------------------------------------

_MEM = re.compile(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| \S+ \| ([0-9.eE+-]+) "
                  r"Mbytes")
_WALL = re.compile(r"^Total wall time: (\d+):(\d\d):(\d\d)\s*$", re.M)


def parse_memory(text: str) -> float:
    """LAMMPS' largest "Per MPI rank memory allocation" (max over ranks) of the log [MB];
    NaN if there is none."""
    vals = [float(v) for v in _MEM.findall(text)]
    return max(vals) if vals else math.nan


def total_wall_time(text: str) -> int | None:
    """The "Total wall time: h:mm:ss" LAMMPS prints when it exits normally [s]; None without
    it (a killed or still running call)."""
    m = _WALL.search(text)
    if m is None:
        return None
    h, mins, sec = (int(g) for g in m.groups())
    return 3600 * h + 60 * mins + sec


_SEEN = re.compile(r"sph/guard: .*no problem found; max \|v\| = ([0-9.eE+-]+) at t = "
                   r"([0-9.eE+-]+), rho in \[([0-9.eE+-]+), ([0-9.eE+-]+)\]"
                   r"(?:, rms\(rho/rho0 - 1\) peak ([0-9.eE+-]+) at t = ([0-9.eE+-]+))?")


@dataclass(frozen=True)
class GuardSummary:
    """fix sph/guard's closing line of a run it did not stop.

    Attributes
    ----------
    max_speed : float
        The largest particle speed it saw [m/s], at time `t_max_speed` [s].
    rho_min, rho_max : float
        The density range it saw [kg/m^3].
    noise_peak : float
        The peak rms(rho/rho0 - 1) over the fluid [-], at `t_noise_peak` [s] (NaN when the
        guard does not check the noise).
    """
    max_speed: float
    t_max_speed: float
    rho_min: float
    rho_max: float
    noise_peak: float = math.nan
    t_noise_peak: float = math.nan


def guard_summary(text: str) -> GuardSummary | None:
    """The first "sph/guard: ... no problem found" summary of the log, None without one."""
    m = _SEEN.search(text)
    if m is None:
        return None
    return GuardSummary(*(float(g) if g else math.nan for g in m.groups()))
