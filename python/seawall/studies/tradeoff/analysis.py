"""The trade study's analysis of its rows: errors against the finest runs, the Pareto front,
convergence orders, and the presets chosen from the surge front's Pareto front."""

from __future__ import annotations

import math

import numpy as np

from seawall.studies.tradeoff.points import BASE, KERNELS, Row, front_curve

# presets are chosen among points inside these limits: at higher CFL or Mach the paper scene's
# spray fills with noise the guard does not catch (results/envelope.csv); the wall-pressure
# reducer's wet threshold needs h >= 1.08 dx (Lucy), 1.15 dx (cubic)
PRESET_LIMITS = {"cfl": 0.1, "mach": 0.1, "h_over_dx_min": 1.15}
# the presets on the surge-front Pareto front of PRESET_METRIC: at each resolution level (each
# doubles H/dx; H/dx = 160 is the reference) the cheapest front point within PRESET_TOLERANCE
# (relative) of the level's smallest error: a few % of error are not worth twice the cost.
# The metric is the discretisation error (the front against the finest run of its kernel):
# against Martin & Moyce the finer runs lead the experiment (results/tradeoff.md), so the coarse
# runs' smaller experimental error is numerical damping, not accuracy
PRESET_METRIC = "err_front_self"
PRESET_LEVELS = {"draft": 20, "standard": 40, "fine": 80}
PRESET_TOLERANCE = 0.10


def seawall_self_errors(rows: list[Row]) -> None:
    """err_seawall_* of every seawall row against the finest stable Lucy seawall row at the
    base scheme (the reference; its own error stays NaN)."""
    ref = reference_row(rows)
    if ref is None:
        return
    for r in rows:
        if r.case == "seawall" and r.ok and r is not ref:
            r.err_seawall_peak = abs(r.seawall_force_peak / ref.seawall_force_peak - 1.0)
            r.err_seawall_mean = abs(r.seawall_force_mean / ref.seawall_force_mean - 1.0)


def front_self_errors(rows: list[Row]) -> None:
    """err_front_self of every front row: mean |Z - Z_ref| / Z_ref at the reference times,
    Z_ref the finest stable front row of the same kernel at the base scheme. Against the
    experiment the error need not vanish as dx -> 0 (the experiment is not the inviscid 2D
    model); against the finest run it measures the discretisation alone."""
    for kernel in KERNELS:
        ref = _finest(rows, "front", kernel, need=lambda r: r.front_Z != "")
        if ref is None:
            continue
        z_ref = front_curve(ref)
        for r in rows:
            z = front_curve(r) if r.case == "front" and r.kernel == kernel and r.ok else None
            if r is not ref and z is not None and z.shape == z_ref.shape:
                r.err_front_self = float(np.mean(np.abs(z - z_ref) / z_ref))


def _finest(rows: list[Row], case: str, kernel: str, need=lambda r: True) -> Row | None:
    cands = [r for r in rows if r.case == case and r.ok and _is_base(r, kernel) and need(r)]
    return max(cands, key=lambda r: r.H_over_dx) if cands else None


def reference_row(rows: list[Row]) -> Row | None:
    return _finest(rows, "seawall", "lucy")


def _is_base(r, kernel: str) -> bool:
    return (r.kernel == kernel and r.h_over_dx == BASE["h_over_dx"] and r.cfl == BASE["cfl"]
            and r.mach == BASE["mach"])


def pareto_front(cost, error) -> np.ndarray:
    """Mask of the points no other point dominates (cost <= and error <=, one of them <).
    Points with a NaN or infinite cost or error are never on the front."""
    c, e = np.asarray(cost, dtype=float), np.asarray(error, dtype=float)
    if c.shape != e.shape:
        raise ValueError(f"cost and error must have the same shape, got {c.shape}, {e.shape}")
    good = np.isfinite(c) & np.isfinite(e)
    front = np.zeros(c.shape, dtype=bool)
    for i in np.flatnonzero(good):
        dominated = good & (c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i]))
        front[i] = not dominated.any()
    return front


def convergence_order(dx, error) -> tuple[float, float]:
    """Least-squares slope p and prefactor C of log(error) = log C + p log(dx): the observed
    order of convergence, error ~ C dx^p. Needs >= 2 finite, positive errors at distinct dx."""
    dx, e = np.asarray(dx, dtype=float), np.asarray(error, dtype=float)
    keep = np.isfinite(dx) & np.isfinite(e) & (dx > 0) & (e > 0)
    if len(np.unique(dx[keep])) < 2:
        raise ValueError("convergence_order needs finite positive errors at >= 2 distinct dx, "
                         f"got dx = {dx.tolist()}, error = {e.tolist()}")
    p, logc = np.polyfit(np.log(dx[keep]), np.log(e[keep]), 1)
    return float(p), float(math.exp(logc))


def richardson_order(coarse, mid, fine, ratio: float = 2.0) -> float:
    """Observed order from three solutions at dx, dx/ratio, dx/ratio^2 (arrays on the same
    points): p = log(|f_c - f_m| / |f_m - f_f|) / log(ratio), |.| the mean absolute value."""
    c, m, f = (np.asarray(v, dtype=float) for v in (coarse, mid, fine))
    d1, d2 = float(np.mean(np.abs(c - m))), float(np.mean(np.abs(m - f)))
    if not (d1 > 0 and d2 > 0):
        raise ValueError(f"richardson_order needs distinct solutions, got differences {d1}, {d2}")
    return math.log(d1 / d2) / math.log(ratio)


def order_table(rows: list[Row]) -> list[dict]:
    """The fitted order per case, metric and kernel over the dx levels at the base scheme,
    and the Richardson order of the front curve Z(T) from its three finest levels."""
    out = []
    metrics = {"front": ["err_front", "err_front_self"], "p1": ["err_p1_rise", "err_p1_plateau"],
               "hydrostatic": ["err_hydro"], "seawall": ["err_seawall_peak", "err_seawall_mean"]}
    for case, names in metrics.items():
        for kernel in KERNELS:
            sel = sorted((r for r in rows if r.case == case and r.ok and _is_base(r, kernel)),
                         key=lambda r: r.H_over_dx)
            for m in names:
                pts = [(r.dx, r.error(m)) for r in sel if np.isfinite(r.error(m))]
                if len({dx for dx, _ in pts}) < 2:
                    continue
                p, _ = convergence_order([dx for dx, _ in pts], [e for _, e in pts])
                out.append({"case": case, "metric": m, "kernel": kernel, "order": p,
                            "levels": [round(r.H_over_dx) for r in sel
                                       if np.isfinite(r.error(m))],
                            "errors": [e for _, e in pts]})
    for kernel in KERNELS:
        sel = {r.H_over_dx: r for r in rows if r.case == "front" and r.ok and r.front_Z
               and _is_base(r, kernel)}
        levels = sorted(sel)
        for H in levels[:-2]:
            trio = [sel[H], sel.get(2 * H), sel.get(4 * H)]
            if all(trio) and len({len(front_curve(r)) for r in trio}) == 1:
                p = richardson_order(*(front_curve(r) for r in trio))
                out.append({"case": "front", "metric": "Richardson on Z(T)", "kernel": kernel,
                            "order": p, "levels": [round(r.H_over_dx) for r in trio],
                            "errors": []})
    return out


def preset_candidates(rows: list[Row]) -> list[Row]:
    return [r for r in rows if r.case == "front" and r.ok and np.isfinite(r.error(PRESET_METRIC))
            and r.cfl <= PRESET_LIMITS["cfl"] and r.mach <= PRESET_LIMITS["mach"]
            and r.h_over_dx >= PRESET_LIMITS["h_over_dx_min"]]


def choose_presets(rows: list[Row]) -> dict[str, Row]:
    """draft / standard / fine from the Pareto front (PRESET_METRIC vs CPU time, Row.cost) of
    the surge-front points within PRESET_LIMITS: at the preset's H/dx (PRESET_LEVELS) the
    cheapest front point with an error <= (1 + PRESET_TOLERANCE) x the level's smallest; a
    level without a front point uses its candidates, a level without candidates no preset."""
    cands = preset_candidates(rows)
    if not cands:
        raise ValueError("no stable surge-front point within PRESET_LIMITS to choose presets from")
    mask = pareto_front([r.cost for r in cands], [r.error(PRESET_METRIC) for r in cands])
    out = {}
    for name, level in PRESET_LEVELS.items():
        at = [r for r, m in zip(cands, mask) if m and r.H_over_dx == level] or \
            [r for r in cands if r.H_over_dx == level]
        if at:
            best = min(r.error(PRESET_METRIC) for r in at)
            out[name] = min((r for r in at
                             if r.error(PRESET_METRIC) <= (1 + PRESET_TOLERANCE) * best),
                            key=lambda r: r.cost)
    return out

