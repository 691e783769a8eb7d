#!/usr/bin/env python3
"""Performance report: `seawall bench perf` with the report in results/ (the README's numbers).

    .venv/bin/python scripts/bench_perf.py [--sizes 0.1 0.07] [--steps 3000] [--paper-steps 2000]

Runs are made in runs/perf/ (kept for inspection); results/perf.md and results/perf.json are
written. See python/seawall/perf.py for what each number measures. Ratios are measured within
this one call; absolute rates depend on the machine and on what else it is doing.
"""

from __future__ import annotations

import sys

from seawall.cli import main
from seawall.run.runtime import repo_root

if __name__ == "__main__":
    raise SystemExit(main(["bench", "perf", "--out", str(repo_root() / "runs" / "perf"),
                           "--results", str(repo_root() / "results"), *sys.argv[1:]]))
