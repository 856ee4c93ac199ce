"""The study commands run end to end on tiny scenes and write their tables and plots."""

import json
import math

import pytest

from sphwave.cli import main
from sphwave.scene import scene_from_dict

TINY = {"domain": {"length": 2.5}, "wavemaker": {"height": 0.03},
        "gauges": {"x": [1.0, 1.5]}, "time": {"end": 2.2}, "output": {"vtu": False}}


def test_accuracy_ladder_writes_table_orders_and_plot(tmp_path):
    from sphwave.analysis.accuracy import accuracy_ladder

    rows = accuracy_ladder(scene_from_dict(TINY), [4, 6], tmp_path, progress=False)
    assert [r["ppd"] for r in rows] == [4, 6]
    assert rows[1]["particles"] > rows[0]["particles"] and rows[1]["wall_s"] > 0
    assert "order_celerity_error" in rows[1]
    assert "order_celerity_error" in (tmp_path / "accuracy.md").read_text()
    for name in ("accuracy.csv", "accuracy.md", "accuracy.png", "accuracy.json"):
        assert (tmp_path / name).stat().st_size > 0


TINY_PLATE = ('name = "p"\n[domain]\nlength = 2.5\n[resolution]\ndp = 0.04\n'
              '[wavemaker]\nheight = 0.03\n[time]\nend = 2.2\n[gauges]\n'
              'x = [0.8, 1.4, 2.0]\n[plate]\nstart = 1.0\nlength = 0.8\n'
              'thickness = 0.04\n[output]\nvtu = false\n')


def test_richardson_order_recovers_a_known_order():
    from sphwave.analysis.accuracy import richardson_order

    ppds = [10, 20, 40]
    for p in (1.0, 2.0):  # v = v_exact + C / ppd^p
        assert richardson_order([3.0 + 5.0 / n**p for n in ppds], ppds) == pytest.approx(p)
    assert math.isnan(richardson_order([1.0, 1.1, 1.0], ppds))  # oscillating: no order
    assert math.isnan(richardson_order([1.0, 1.1, 1.15], [10, 20, 30]))  # ratio not constant


def test_plate_ladder_is_self_converged_against_its_finest_rung(tmp_path):
    from sphwave.analysis.accuracy import accuracy_ladder
    from sphwave.scene import load_scene

    case = tmp_path / "plate.toml"
    case.write_text(TINY_PLATE)
    rows = accuracy_ladder(load_scene(case), [8, 10], tmp_path / "ladder", progress=False)
    assert rows[1]["peak_force_N_per_m_error_vs_finest"] == 0.0
    assert rows[0]["peak_force_N_per_m"] > 0 and rows[0]["crest_x0.8"] > 0
    assert "order_peak_force_N_per_m_error_vs_finest" in rows[1]
    assert "celerity_error" not in rows[0]  # theory does not hold over a plate


def test_plate_study_cli(tmp_path, capsys):
    case = tmp_path / "plate.toml"
    case.write_text(TINY_PLATE)
    out = tmp_path / "study"
    assert main(["study", "plate-positions", "--case", str(case), "--positions", "B", "D",
                 "-o", str(out), "-q"]) == 0
    rows = json.loads((out / "study.json").read_text())
    assert [r["position"] for r in rows] == ["B", "D"]
    assert rows[0]["seed_max_H_over_h_gauge_I"] == pytest.approx(0.119252)
    assert rows[0]["max_wave_force_N_per_m"] > 0 and rows[0]["max_nondim_pressure"] > 0
    assert rows[1]["max_nondim_pressure"] >= 0  # D: the crest has not reached x = 1.4 m yet
    for name in ("study.csv", "study.md", "eta_gauge_II.png", "force_z.png"):
        assert (out / name).exists()
    assert "| position |" in capsys.readouterr().out
