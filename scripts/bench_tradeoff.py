#!/usr/bin/env python3
"""The speed-accuracy trade study (same as `seawall bench tradeoff`).

    .venv/bin/python scripts/bench_tradeoff.py [--size quick|full] [--out runs/tradeoff]
                                               [--results results] [--workers 2] [--reuse]

Runs every sweep point of seawall.studies.tradeoff (1 rank each, `--workers` at once; the full size
takes about 30 min on 2 idle cores) and writes tradeoff.csv, tradeoff.md and tradeoff.png into
--results (default: results/ for the full size, the --out directory for the quick one).
"""

from __future__ import annotations

import argparse
import sys

from seawall.studies.tradeoff import tradeoff


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", choices=("quick", "full"), default="full")
    ap.add_argument("--out", default="runs/tradeoff", help="run directories")
    ap.add_argument("--results", help="where tradeoff.{csv,md,png} go")
    ap.add_argument("--workers", type=int, default=2, help="runs at once (1 rank each)")
    ap.add_argument("--reuse", action="store_true",
                    help="keep the finished points of an interrupted sweep in --out")
    args = ap.parse_args(argv)
    results = args.results or ("results" if args.size == "full" else args.out)
    paths, rows = tradeoff(args.size, args.out, results, workers=args.workers,
                           reuse=args.reuse)
    stopped = [r for r in rows if not r.ok]
    print(f"{len(rows)} points, {len(stopped)} stopped or failed")
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
