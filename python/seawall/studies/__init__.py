"""Studies built on runs and reductions: validation against experiments, the speed-accuracy
trade-off, the stability envelope, performance, the regression summary and the VOF comparison."""
