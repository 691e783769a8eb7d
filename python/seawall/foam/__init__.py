"""Eulerian cross-check with OpenFOAM interFoam (VOF), `seawall foam`: the same scene as an
interFoam case, reduced to results.h5 in the SPH layout.

- mesh: the 2D block mesh of the flume on the bed;
- case: the case files interFoam reads (fields, controlDict, setFields), from the scene;
- run: OpenFOAM's environment and :func:`run_foam` (scene -> case -> results.h5);
- reader: what the case wrote (probes, fields, log.interFoam), and reduce_case.

The SPH-vs-VOF comparison report is the study seawall.studies.vof.
"""

from seawall.foam.case import FOAM_JSON, RESULTS_H5, build_case, paddle_table
from seawall.foam.mesh import Mesh, plan_mesh
from seawall.foam.reader import (front_from_alpha, front_series, read_internal_field,
                                 read_probes, reduce_case, surface_from_alpha)
from seawall.foam.run import INSTALL_HINT, FoamError, FoamMissing, FoamRun, foam_env, run_foam

__all__ = ["FOAM_JSON", "INSTALL_HINT", "RESULTS_H5", "FoamError", "FoamMissing", "FoamRun",
           "Mesh", "build_case", "foam_env", "front_from_alpha", "front_series", "paddle_table",
           "plan_mesh", "read_internal_field", "read_probes", "reduce_case", "run_foam",
           "surface_from_alpha"]
