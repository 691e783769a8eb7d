"""`python -m seawall.studies.tradeoff POINT_JSON OUT_DIR`: one sweep point in a process of its
own (seawall.studies.tradeoff.sweep.main), its row as JSON in its run directory."""

import sys

from seawall.studies.tradeoff.sweep import main

raise SystemExit(main(sys.argv[1:]))
