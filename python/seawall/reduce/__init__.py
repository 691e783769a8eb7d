"""Dumps -> engineering quantities: wall pressure (wall_pressure, estimators), free surface and
paddle gap (surface), wave gauges (gauges), a whole run to results.h5 (reduction), figures."""
