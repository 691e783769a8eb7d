"""SPH simulation of breaking-wave impact on a vertical seawall, on LAMMPS.

Reference: Viccione, Dentale, Bovolin, Pugliese Carratelli, "Simulation of wave impact
pressure on vertical structures with the SPH method" (the seed paper).
"""

__version__ = "0.1.0"
