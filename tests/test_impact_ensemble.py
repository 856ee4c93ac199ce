"""The report's impact ensemble (studies/impact_ensemble.py): its runs and its table, against
medians, counts and orders worked out here by hand."""

import math
from pathlib import Path

import pytest

from sphwave.studies import impact_ensemble as ens


def test_each_rung_s_members_differ_only_in_c0():
    specs = ens.specs(Path("/tmp/out"))
    assert len({s.outdir for s in specs}) == len(specs) == len(ens.RUNGS) * len(ens.COEFSOUND)
    for n in ens.RUNGS:
        rung = [s for s in specs if s.values["H_over_dp"] == n]
        assert [s.scene.resolution.dp for s in rung] == pytest.approx([0.3 / n] * len(rung))
        assert sorted(s.scene.fluid.coefsound for s in rung) == sorted(ens.COEFSOUND)
        # the first five span the range alone (a sitting may stop inside a rung)
        first = [s.scene.fluid.coefsound for s in rung[:5]]
        assert min(first) == min(ens.COEFSOUND) and max(first) == max(ens.COEFSOUND)
        for s in rung:
            p = s.scene.physics
            assert (p.boundary, p.wall_surface, p.density_filter, p.alpha) == \
                ("mdbc", "mirror", "mls", 0.02)
            assert p.wall_repulsion == "lennard_jones"


def _rows(peaks_by_rung: dict[int, list[float]]) -> list[dict]:
    rows = []
    for n, peaks in peaks_by_rung.items():
        for c, p in zip(ens.COEFSOUND, peaks, strict=False):
            row = {"H_over_dp": n, "coefsound": c, "wall_s": 10.0 * n, "peak_z0.003": p,
                   "peak_T_z0.003": 2.5, "arrival_T_z0.003": 2.4 + 3.0 / n}
            for z in (0.015, 0.03, 0.08):
                row[f"peak_z{z:g}"] = 1.0
            rows.append(row)
    return rows


def test_the_table_gives_each_rung_s_median_range_and_count_inside_the_band():
    peaks = {30: [40.0, 2.0, 3.0, 50.0, 4.0], 60: [3.0, 3.5, 100.0], 90: [9.0, 1.0, 2.6, 2.7]}
    text = "\n".join(ens.table(_rows(peaks)))
    # medians by hand: sorted middle values (the mean of the two middle ones for four)
    assert "| 30 | 5 | 300 s | 2.50 | 4.00 (2.00-50.00) |" in text
    assert "| 60 | 3 | 600 s | 2.45 | 3.50 (3.00-100.00) |" in text
    assert "| 90 | 4 | 900 s | 2.43 | 2.65 (1.00-9.00) |" in text
    # the experiment's band at 3 mm is 2.56-4.46 rho g H (sphwave/data): 3, 4 / 3, 3.5 / 2.6, 2.7
    assert "+28 % | 2 of 5 |" in text and "+12 % | 2 of 3 |" in text
    assert "-15 % | 2 of 4 |" in text


def test_the_observed_order_of_medians_that_converge_at_a_known_rate():
    # medians 3.12 + 40 / n: first order on the unequal ratios 60 / 30 and 90 / 60
    peaks = {n: [3.12 + 40.0 / n] * 3 for n in ens.RUNGS}
    lines = ens.table(_rows(peaks))
    order = next(line for line in lines if line.startswith("| observed order"))
    cells = [c.strip() for c in order.split("|")[1:-1]]
    assert float(cells[3]) == pytest.approx(1.0, abs=0.005)  # the arrival: 2.4 + 3 / n
    assert float(cells[4]) == pytest.approx(1.0, abs=0.005)  # the 3-mm sensor
    assert cells[5] == "nan"  # the other sensors read the same at every rung: no order


def test_a_rung_without_readings_reads_nan_not_an_error():
    rows = [{"H_over_dp": math.nan, "coefsound": math.nan}]
    assert any("nan" in line for line in ens.table(rows))
