"""The trade study's analysis on synthetic rows: Pareto front, convergence orders, errors
against the finest runs, the preset choice."""

from __future__ import annotations

import math

import numpy as np
import pytest

from seawall.studies import tradeoff as T


def test_pareto_front_keeps_exactly_the_non_dominated_points():
    cost = [1, 2, 3, 4, 2.5, 5]
    err = [0.5, 0.2, 0.3, 0.1, 0.2, 0.1]
    # (3, .3) is dominated by (2, .2); (2.5, .2) by (2, .2); (5, .1) by (4, .1)
    assert T.pareto_front(cost, err).tolist() == [True, True, False, True, False, False]


def test_pareto_front_random_points_match_the_definition():
    rng = np.random.default_rng(3)
    c, e = rng.random(60), rng.random(60)
    mask = T.pareto_front(c, e)
    for i in range(60):
        dominated = any(c[j] <= c[i] and e[j] <= e[i] and (c[j] < c[i] or e[j] < e[i])
                        for j in range(60))
        assert mask[i] == (not dominated)
    front = np.argsort(c[mask])
    assert np.all(np.diff(e[mask][front]) < 0)  # along the front, more cost buys less error


def test_pareto_front_ignores_nan_and_duplicates_stay():
    mask = T.pareto_front([1, 1, 0.5, 2], [0.2, 0.2, math.nan, 0.1])
    assert mask.tolist() == [True, True, False, True]  # equal points do not dominate each other
    with pytest.raises(ValueError, match="same shape"):
        T.pareto_front([1, 2], [1])


@pytest.mark.parametrize("order", [1.0, 1.5, 2.0])
def test_convergence_order_recovers_a_power_law(order):
    dx = np.array([0.03, 0.015, 0.0075, 0.00375])
    rng = np.random.default_rng(0)
    err = 2.0 * dx ** order * np.exp(0.02 * rng.standard_normal(4))
    p, c = T.convergence_order(dx, err)
    assert p == pytest.approx(order, abs=0.05)
    assert c == pytest.approx(2.0, rel=0.2)


def test_convergence_order_skips_nan_and_needs_two_levels():
    p, _ = T.convergence_order([0.1, 0.05, 0.025], [0.4, math.nan, 0.025])
    assert p == pytest.approx(2.0)
    with pytest.raises(ValueError, match="2 distinct dx"):
        T.convergence_order([0.1, 0.05], [0.1, math.nan])


def test_order_table_uses_the_base_scheme_levels_only(row):
    rows = [row(H=H, err_front=0.3 / H) for H in (20, 40, 80)]
    rows.append(row(H=160, cfl=0.05, err_front=1.0))  # off the base scheme: not in the fit
    (o,) = [o for o in T.order_table(rows) if o["kernel"] == "lucy"]
    assert o["order"] == pytest.approx(1.0) and o["levels"] == [20, 40, 80]


def test_richardson_order_of_a_known_sequence():
    x = np.linspace(0, 1, 7)
    exact = np.sin(x)
    sols = [exact + 0.3 * h ** 1.7 * (1 + x) for h in (0.1, 0.05, 0.025)]
    assert T.richardson_order(*sols) == pytest.approx(1.7)
    with pytest.raises(ValueError, match="distinct"):
        T.richardson_order(exact, exact, exact)


def test_front_self_errors_and_richardson_in_the_order_table(row):
    z_exact = np.array([1.2, 1.8, 2.5, 3.1])

    def curve(H):
        return ";".join(f"{z:.7g}" for z in z_exact * (1 + 8.0 / H ** 2))

    rows = [row(H=H, err_front=0.05, front_Z=curve(H)) for H in (20, 40, 80, 160)]
    T.front_self_errors(rows)
    assert math.isnan(rows[-1].err_front_self)  # the reference
    want = np.mean((8 / 20 ** 2 - 8 / 160 ** 2) / (1 + 8 / 160 ** 2))
    assert rows[0].err_front_self == pytest.approx(want, rel=1e-5)
    table = T.order_table(rows)
    rich = [o for o in table if o["metric"] == "Richardson on Z(T)"]
    assert [o["levels"] for o in rich] == [[20, 40, 80], [40, 80, 160]]
    assert all(o["order"] == pytest.approx(2.0, abs=0.01) for o in rich)
    (against_exp,) = [o for o in table if o["metric"] == "err_front"]
    assert against_exp["order"] == pytest.approx(0.0, abs=1e-9)  # constant: no convergence


def test_choose_presets_from_the_front(row):
    e = "err_front_self"
    rows = [row(H=20, cpu=1, **{e: 0.12}), row(H=20, h=1.6, cpu=1.5, **{e: 0.08}),
            row(H=20, h=1.0, cpu=0.5, **{e: 0.05}),         # h/dx below the reducer's limit
            row(H=40, cpu=8, **{e: 0.045}), row(H=40, kernel="cubic", cpu=9, **{e: 0.04}),
            row(H=40, kernel="cubic", cfl=0.05, cpu=18, **{e: 0.038}),  # within 10 %: dearer
            row(H=40, cfl=0.2, cpu=4, **{e: 0.01}),          # outside PRESET_LIMITS
            row(H=80, cpu=60, **{e: 0.02}), row(H=80, kernel="cubic", cpu=70, **{e: 0.03}),
            row(H=80, cpu=1, status="speed", **{e: 0.001}),  # a guard stop
            row(H=160, cpu=900, err_front=0.001)]  # the reference: no self error, no preset
    p = T.choose_presets(rows)
    assert (p["draft"].H_over_dx, p["draft"].h_over_dx) == (20, 1.6)
    assert (p["standard"].H_over_dx, p["standard"].kernel) == (40, "cubic")
    assert (p["fine"].H_over_dx, p["fine"].kernel, p["fine"].cpu_time_s) == (80, "lucy", 60)


def test_choose_presets_needs_a_candidate(row):
    with pytest.raises(ValueError, match="no stable surge-front point"):
        T.choose_presets([row(case="p1", err_p1_rise=0.1), row(status="speed"),
                          row(err_front=0.02)])  # no err_front_self: not a candidate


def test_seawall_errors_against_the_finest_lucy_run(row):
    rows = [row("seawall", H, seawall_force_peak=1000 + 4000 / H, seawall_force_mean=600.0)
            for H in (10, 20, 40)]
    rows.append(row("seawall", 20, kernel="cubic", seawall_force_peak=1100.0,
                    seawall_force_mean=630.0))
    T.seawall_self_errors(rows)
    assert T.reference_row(rows) is rows[2] and math.isnan(rows[2].err_seawall_peak)
    assert rows[0].err_seawall_peak == pytest.approx(1400 / 1100 - 1)
    assert rows[3].err_seawall_mean == pytest.approx(0.05)
