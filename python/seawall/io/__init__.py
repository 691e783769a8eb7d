"""File formats: LAMMPS dumps (dump), paddle.dat (paddle), the results.h5 layout (results)."""
