"""Run LAMMPS: `run_lammps(...)` starts `mpirun -np N lmp -in ...` and raises with the log tail.

foamlib style: keyword-only arguments, one error type that carries what the user needs to see
(the command, the exit code and the tail of log.lammps), and nothing written is removed on
failure.
"""

from __future__ import annotations

import signal
import subprocess
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from seawall.errors import RunFailed
from seawall.run.rundir import LOG, SCREEN, WAVE_IN, WAVE_PARTS
from seawall.run.runtime import executable, lammps_env

LOG_TAIL_LINES = 40


class LammpsError(RunFailed):
    """A LAMMPS run failed; the message holds the command, exit code and the log tail."""

    def __init__(self, message: str, *, returncode: int | None, log_tail: str, command: list[str]):
        super().__init__(message)
        self.returncode = returncode
        self.log_tail = log_tail
        self.command = command


@dataclass(frozen=True)
class LammpsRun:
    command: list[str]
    cwd: Path
    log: Path
    wall_time: float  # s


def tail(path: Path, lines: int = LOG_TAIL_LINES) -> str:
    """The last `lines` lines of a text file ('' if it does not exist)."""
    try:
        with open(path, "rb") as fh:
            fh.seek(0, 2)
            size = fh.tell()
            fh.seek(max(0, size - 200 * lines))
            text = fh.read().decode(errors="replace")
    except FileNotFoundError:
        return ""
    return "\n".join(text.splitlines()[-lines:])


def lammps_command(*, input: Path, ranks: int = 1,
                   variables: Mapping[str, object] | None = None, log: str = LOG,
                   screen: bool = True, cwd: Path | None = None) -> list[str]:
    """The argv of one LAMMPS run (mpirun only when ranks > 1).

    wave.in run from outside the working directory `cwd` (a test, a study) is told where its
    include parts are (``-var wavedir``, absolute) unless `variables` says; run in place (by
    hand from the checkout, or its copy in a run directory with ``wavedir wave``) it uses
    what it is given."""
    cmd = [executable("mpirun"), "-np", str(ranks)] if ranks > 1 else []
    cmd += [executable("lmp"), "-in", str(input), "-log", log, "-nocite"]
    if not screen:
        cmd += ["-screen", "none"]
    variables = dict(variables or {})
    source = Path(input).resolve()
    parts = source.parent / WAVE_PARTS
    here = Path.cwd() if cwd is None else Path(cwd)
    if source.name == WAVE_IN and parts.is_dir() and not source.is_relative_to(here.resolve()):
        variables.setdefault("wavedir", str(parts))
    for name, value in variables.items():
        cmd += ["-var", str(name), str(value)]
    return cmd


def exit_reason(returncode: int) -> str:
    """What a LAMMPS exit code means: 'exited with code N', or the signal that killed it
    (a negative code from Python, 128 + N from a shell, 256 - N from MPICH's mpirun)."""
    for number in (-returncode, returncode - 128, 256 - returncode):
        if 0 < number < 65 and (returncode < 0 or returncode > 128):
            try:
                name = signal.Signals(number).name
            except ValueError:
                continue
            return f"was killed by signal {number} ({name}; exit code {returncode})"
    return f"exited with code {returncode}"


def run_lammps(*, input: Path | str, cwd: Path | str, ranks: int = 1,
               variables: Mapping[str, object] | None = None, log: str = LOG,
               timeout: float | None = None, on_line: Callable[[str], None] | None = None,
               stdout_file: str | None = SCREEN) -> LammpsRun:
    """Run `lmp -in input` in `cwd` on `ranks` MPI ranks with `-var` overrides.

    Screen output goes to `cwd/stdout_file` and, line by line, to `on_line` (for progress).
    Raises LammpsError with the tail of the log if LAMMPS exits non-zero or times out.
    """
    cwd = Path(cwd)
    cwd.mkdir(parents=True, exist_ok=True)
    cmd = lammps_command(input=Path(input).resolve(), ranks=ranks, variables=variables, log=log,
                         cwd=cwd)
    start = time.perf_counter()
    # line-buffered: after a kill the screen copy ends where LAMMPS' log does
    out = open(cwd / stdout_file, "w", buffering=1) if stdout_file else None
    try:
        with subprocess.Popen(cmd, cwd=cwd, env=lammps_env(), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, bufsize=1) as proc:
            assert proc.stdout is not None
            deadline = None if timeout is None else start + timeout
            for line in proc.stdout:
                if out:
                    out.write(line)
                if on_line:
                    on_line(line)
                if deadline is not None and time.perf_counter() > deadline:
                    proc.kill()
                    break
            returncode = proc.wait()
    finally:
        if out:
            out.close()
    elapsed = time.perf_counter() - start
    if returncode != 0 or (timeout is not None and elapsed > timeout):
        log_tail = tail(cwd / log) or (tail(cwd / stdout_file) if stdout_file else "")
        reason = "timed out" if returncode != 0 and timeout is not None and elapsed > timeout else \
            exit_reason(returncode)
        raise LammpsError(f"LAMMPS {reason} in {cwd}\ncommand: {' '.join(cmd)}\n"
                          f"--- last lines of {log} ---\n{log_tail}",
                          returncode=returncode, log_tail=log_tail, command=cmd)
    return LammpsRun(command=cmd, cwd=cwd, log=cwd / log, wall_time=elapsed)

