# One-command set-up: `make test` and `make demo` create .venv, install the pinned stack
# from pyproject.toml, build the LAMMPS plugin, and run. Both are idempotent.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
PLUGIN := lammps_plugins/seawallplugin.so
# the reducer's C parts: the parser of text dumps (seawall.io.fastparse; numpy.loadtxt
# without it) and the wall-pressure kernel sums (seawall.reduce.fastsums; numpy without it)
DUMPPARSE := python/seawall/io/_dumpparse.so
WALLSUMS := python/seawall/reduce/_wallsums.so
NP ?= 2

# the environment every target (and every LAMMPS run it starts) sees
export LAMMPS_PLUGIN_PATH := $(CURDIR)/lammps_plugins
export LD_LIBRARY_PATH := $(CURDIR)/$(VENV)/lib$(if $(LD_LIBRARY_PATH),:$(LD_LIBRARY_PATH))
export PATH := $(CURDIR)/$(VENV)/bin:$(PATH)
export OMP_NUM_THREADS ?= 1
export MPLBACKEND := Agg

.PHONY: setup plugin test demo plugin-demo bench clean foam-setup

setup: $(STAMP) $(PLUGIN) $(DUMPPARSE) $(WALLSUMS)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	# --no-compile: bytecode is compiled on first import, for the modules used, not all
	$(PY) -m pip install --quiet --no-compile -e '.[test]'
	# `source .venv/bin/activate` then gives plain `lmp` / `mpirun` our plugin
	grep -q LAMMPS_PLUGIN_PATH $(VENV)/bin/activate || printf '\n# seawall: auto-load the LAMMPS plugin\nexport LAMMPS_PLUGIN_PATH=%s\nexport OMP_NUM_THREADS=$${OMP_NUM_THREADS:-1}\n' "$(CURDIR)/lammps_plugins" >> $(VENV)/bin/activate
	touch $@

# the plugin's sources compiled in parallel, one job per core (about half of a fresh clone's set-up)
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
$(PLUGIN): $(STAMP) $(wildcard lammps_plugins/*.cpp lammps_plugins/*.h) lammps_plugins/Makefile
	$(MAKE) -C lammps_plugins -j$(JOBS) VENV=$(CURDIR)/$(VENV)

plugin: $(PLUGIN)

# the system gcc; no fused multiply-add and no fast-math: its doubles must be loadtxt's
$(DUMPPARSE): python/seawall/io/_dumpparse.c
	gcc -O2 -fPIC -shared -ffp-contract=off -fno-fast-math -Wall -Wextra -o $@ $<

$(WALLSUMS): python/seawall/reduce/_wallsums.c
	gcc -O2 -fPIC -shared -ffp-contract=off -fno-fast-math -Wall -Wextra -o $@ $< -lm

# the single-rank tests on TEST_WORKERS processes (one per core of the CI machine), then the
# tests that check MPI alone: two ranks that busy-poll beside other work crawl
TEST_WORKERS ?= 2
test: setup foam-setup
	$(PY) -m pytest -n $(TEST_WORKERS) --dist loadfile --no-loadscope-reorder -m "not slow and not mpi"
	$(PY) -m pytest -m "mpi and not slow"

# OpenFOAM v1912 (optional: `seawall foam` and its tests, which skip without it): installed
# from Debian when missing and we are root, else skipped with a message
foam-setup:
	@if command -v interFoam >/dev/null 2>&1 && [ -f /usr/share/openfoam/etc/bashrc ]; then \
	  echo "foam-setup: OpenFOAM present"; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y openfoam || \
	    { apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y openfoam; } || \
	  echo "foam-setup: installing openfoam failed: the seawall foam tests will skip"; \
	else \
	  echo "foam-setup: OpenFOAM missing and not root: skipped (the seawall foam tests will skip)"; \
	fi

# small 2D tank: SPH fluid, LJ walls, paddle (the plugin on its own)
plugin-demo: setup
	mkdir -p runs/plugin_demo && cd runs/plugin_demo && \
	  mpirun -np $(NP) lmp -in $(CURDIR)/inputs/plugin_demo.in

# the default seawall scene: the paper's case at coarse dx over the full 40 s on $(NP) ranks,
# then wall pressures (results.h5) and the figures
DEMO_DIR ?= runs/demo
DEMO_DX ?= 0.1
demo: setup
	$(VENV)/bin/seawall run inputs/scenes/seawall_paper.toml --dx $(DEMO_DX) --np $(NP) --out $(DEMO_DIR)
	$(VENV)/bin/seawall reduce $(DEMO_DIR)
	$(VENV)/bin/seawall plot $(DEMO_DIR)

bench: setup
	$(PY) -m pytest -m slow

clean:
	$(MAKE) -C lammps_plugins clean
	rm -f $(DUMPPARSE) $(WALLSUMS)
	rm -rf runs
