# Build the seawall LAMMPS plugin against the headers of the PyPI lammps wheel.
# The wheel's CMake config and pkg-config file are broken, so plain flags:
#   make VENV=/path/to/.venv
VENV ?= ../.venv
PYTHON := $(VENV)/bin/python
SITE := $(shell $(PYTHON) -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
LMPINC := $(SITE)/lammps/include/lammps
CXX := $(VENV)/bin/mpicxx
# -fno-math-errno -fno-trapping-math: sqrt and divisions without errno or trap semantics, so the
# pair loops can be vectorised; no reassociation (results unchanged to the bit);
# -ffp-contract=off: no a*b+c contracted to an FMA, so the AVX2 and baseline builds of pair
# sph/wcsph's loop (target_clones) round alike
CXXFLAGS ?= -O3 -g -std=c++17 -fPIC -Wall -Wextra -Wno-unused-parameter -fno-math-errno -fno-trapping-math -ffp-contract=off
CPPFLAGS += -I. -I$(LMPINC) -I$(VENV)/include -DLAMMPS_SMALLBIG
LDFLAGS += -shared

SOURCES := seawallplugin.cpp fix_wave_paddle.cpp fix_wave_damping.cpp paddle_spline.cpp fix_wall_sph_lj.cpp fix_sph_guard.cpp fix_sph_guard_stop.cpp fix_sph_guard_atoms.cpp fix_sph_guard_energy.cpp fix_sph_wall_pressure.cpp fix_sph_integrate.cpp \
           pair_sph_taitwater_cubic.cpp pair_sph_wcsph.cpp pair_sph_wcsph_block.cpp pair_sph_wcsph_pair.cpp group_types.cpp
OBJECTS := $(SOURCES:.cpp=.o)
TARGET := seawallplugin.so

all: $(TARGET)

$(TARGET): $(OBJECTS)
	$(CXX) $(LDFLAGS) -o $@ $^

%.o: %.cpp $(wildcard *.h)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c -o $@ $<

clean:
	rm -f $(OBJECTS) $(TARGET)

.PHONY: all clean
