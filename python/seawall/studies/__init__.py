"""Studies built on runs and reductions, on one harness.

The harness (what every study is made of):
  harness      Metric, CaseReport (a case's metrics, figures, notes), run_case -> Outcome (a
               run whose guard stop is a result), running_mean
  report       the writer: Markdown (tables, a case's section, metric rows), CSV of rows
  metrics      the metrics against experiments, defined once: surge front (Martin & Moyce),
               wall pressure P1 (Buchner), the still tank's hydrostatic pressure

The studies:
  validation/  `seawall validate`: one module a case family (hydrostatic, dambreak, flume,
               goda), registered in validation.CASES
  tradeoff/    `seawall bench tradeoff`: points, sweep (a point a process, its metric),
               analysis (Pareto front, orders, presets), files
  envelope     `seawall bench envelope`: the stability map, a Cell a run
  perf/        `seawall bench perf`: segments, reduction, measured, markdown
  vof/         `seawall foam --report`: the SPH-vs-VOF comparison (runs, referee, compare,
               figures, files)
  regression   summary numbers of a reduced run, for the regression tests

Where a new thing goes: a validation case is a function (size, out_dir) -> CaseReport in
validation/ (registered in CASES); a metric against a reference is a function in metrics
(the reference data in seawall/data); a new study is a module or package here that reports
through harness and report. Studies import from scene, run, io, reduce and foam, and from
one another; nothing outside studies imports from it but the command line.
"""
