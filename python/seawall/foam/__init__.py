"""Eulerian cross-check with OpenFOAM interFoam (VOF): the case (``seawall.foam.case``) and the
SPH-vs-VOF comparison report is the study seawall.studies.vof."""

from seawall.foam.case import (INSTALL_HINT, FoamError, FoamMissing, FoamRun, Mesh, build_case,
                               foam_env, front_from_alpha, front_series, paddle_table, plan_mesh,
                               read_internal_field, read_probes, reduce_case, run_foam,
                               surface_from_alpha)

__all__ = ["INSTALL_HINT", "FoamError", "FoamMissing", "FoamRun", "Mesh", "build_case",
           "foam_env", "front_from_alpha", "front_series", "paddle_table", "plan_mesh",
           "read_internal_field", "read_probes", "reduce_case", "run_foam",
           "surface_from_alpha"]
