"""Sample LAMMPS log text: LOG, a 2-rank run of 4000 steps with thermo (Step Time CPU), its
timer breakdown, neighbour builds and total wall time; SECOND_RUN, the tail of a second run
(no CPU use, dangerous builds not checked)."""

LOG = """LAMMPS (22 Jul 2025 - Update 4)
   Step          Time           CPU
         0   0              0
      1000   0.1            0.5
      2000   0.2            1.25
      4000   0.4            3.25
Loop time of 3.25 on 2 procs for 4000 steps with 7694 atoms

98.1% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 2.1        | 2.2        | 2.3        |   4.5 | 67.69
Neigh   | 0.3        | 0.31       | 0.32       |   1.0 |  9.54
Comm    | 0.2        | 0.3        | 0.4        |  33.3 |  9.23
Output  | 0.01       | 0.0125     | 0.015      |   5.0 |  0.38
Modify  | 0.3        | 0.35       | 0.4        |  10.0 | 10.77
Other   |            | 0.0775     |            |       |  2.38

Nlocal:           3847 ave        3933 max        3761 min
Histogram: 1 0 0 0 0 0 0 0 0 1

Total # of neighbors = 0
Neighbor list builds = 235
Dangerous builds = 0
Total wall time: 0:00:04
"""

SECOND_RUN = """Loop time of 1.5 on 1 procs for 100 steps with 50 atoms

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 1.2        | 1.2        | 1.2        |   0.0 | 80.00
Other   |            | 0.3        |            |       | 20.00

Neighbor list builds = 4
Dangerous builds not checked
"""
