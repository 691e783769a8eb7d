"""Running a scene: the run directory's contract (rundir), the -var values of inputs/wave.in
(wave_vars), the LAMMPS runner and log parsing (lammps, runtime), the pipeline and resume,
the run guard's bounds (guards), provenance."""
