"""seawall.run.lammps: the runner's command line, exit reasons and screen copy."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

from seawall.run.lammps import LammpsError, exit_reason, lammps_command, run_lammps
from seawall.run.pipeline import wave_input


@pytest.mark.parametrize("code, text", [
    (1, "exited with code 1"), (2, "exited with code 2"),
    (-9, "was killed by signal 9 (SIGKILL; exit code -9)"),
    (137, "was killed by signal 9 (SIGKILL; exit code 137)"),
    (247, "was killed by signal 9 (SIGKILL; exit code 247)"),   # MPICH's mpirun
    (-15, "was killed by signal 15 (SIGTERM; exit code -15)"),
    (139, "was killed by signal 11 (SIGSEGV; exit code 139)")])
def test_exit_reason_names_the_signal(code, text):
    assert exit_reason(code) == text


def test_wave_in_run_from_elsewhere_is_told_where_its_parts_are(tmp_path):
    parts = wave_input().parent / "wave"
    assert parts.is_dir()
    cmd = lammps_command(input=wave_input(), ranks=1, cwd=tmp_path)
    assert cmd[cmd.index("wavedir") + 1] == str(parts)
    # in place (by hand from the checkout, a run directory's copy) it keeps what it is given
    assert "wavedir" not in lammps_command(input=wave_input(), ranks=1, cwd=wave_input().parents[1])
    cmd = lammps_command(input=wave_input(), ranks=1, cwd=tmp_path, variables={"wavedir": "w"})
    assert cmd[cmd.index("wavedir") + 1] == "w"
    other = tmp_path / "other.in"
    other.write_text("")
    assert "wavedir" not in lammps_command(input=other, ranks=1)


def test_a_killed_lmp_is_reported_by_its_signal(tmp_path):
    script = tmp_path / "kill_me_now.in"  # LAMMPS kills itself (pkill spares its own process)
    script.write_text("shell pkill -9 -f kill_me_now.in\nprint 'not reached'\n")
    with pytest.raises(LammpsError, match="killed by signal 9 \\(SIGKILL"):
        run_lammps(input=script, cwd=tmp_path, ranks=1, timeout=60)


def test_the_screen_copy_keeps_every_line_when_the_caller_is_killed(tmp_path):
    """lammps.out is written line by line: a `seawall run` killed with SIGKILL leaves the
    screen output up to its last line, not up to the last full buffer."""
    script = tmp_path / "slow.in"
    script.write_text("".join(f"print 'line {i}'\n" for i in range(20)) + "shell sleep 30\n")
    driver = (f"from seawall.run.lammps import run_lammps\n"
              f"run_lammps(input={str(script)!r}, cwd={str(tmp_path)!r}, ranks=1)\n")
    proc = subprocess.Popen([sys.executable, "-c", driver], start_new_session=True)
    out = tmp_path / "lammps.out"
    deadline = time.monotonic() + 60
    while "line 19" not in (out.read_text() if out.is_file() else ""):
        assert time.monotonic() < deadline, "LAMMPS did not print its lines"
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert [f"line {i}" in out.read_text() for i in range(20)] == [True] * 20
