"""tradeoff.csv, .md and .png from synthetic rows."""

from __future__ import annotations

import math

import pytest

from seawall.studies import tradeoff as T


def test_csv_round_trip_and_missing_columns(tmp_path, row):
    rows = [row(H=20, err_front=0.1), row("p1", 40, "cubic", status="speed", err_p1_rise=0.2)]
    path = T.write_csv(rows, tmp_path / "t.csv")
    back = T.read_csv(path)
    assert [(r.case, r.kernel, r.status, r.particles) for r in back] == \
        [("front", "lucy", "ok", 1000), ("p1", "cubic", "speed", 1000)]
    assert back[0].err_front == pytest.approx(0.1) and math.isnan(back[0].err_hydro)
    text = path.read_text().splitlines()
    (tmp_path / "bad.csv").write_text("\n".join([text[0].replace(",err_front", "")] + text[1:]))
    with pytest.raises(ValueError, match="err_front"):
        T.read_csv(tmp_path / "bad.csv")


def test_render_writes_table_and_plot(tmp_path, row):
    rows = [row(H=H, kernel=k, cpu=H ** 2 / 100, err_front=0.05,
                front_Z=";".join(f"{z * (1 + 2 / H):.7g}" for z in (1.2, 2.0, 3.0)))
            for H in (20, 40, 80, 160) for k in T.KERNELS]
    rows += [row("p1", 40, err_p1_rise=0.1, err_p1_plateau=0.2),
             row("hydrostatic", 40, err_hydro=0.3), row(H=40, cfl=0.2, status="speed"),
             row("seawall", 20, seawall_force_peak=900.0, seawall_force_mean=600.0),
             row("seawall", 40, seawall_force_peak=1000.0, seawall_force_mean=620.0)]
    csv_path = T.write_csv(rows, tmp_path / "tradeoff.csv")
    md, png = T.render(csv_path, "a note")
    text = md.read_text()
    assert "a note" in text and "| draft | 20 |" in text and "| standard | 40 |" in text
    assert "| fine | 80 |" in text and "Richardson on Z(T)" in text
    assert "**speed** at" in text and "| reference |" in text
    assert png.stat().st_size > 20000
    assert T.read_csv(csv_path)[-2].err_seawall_peak == pytest.approx(0.1)
