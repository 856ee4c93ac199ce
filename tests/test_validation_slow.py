"""Long validation runs (marked slow; `python -m pytest -m slow`).

The acceptance of the solver core: at 20 particles per depth the crest heights at gauges I-III
are within 5 % of H and the crest travel time from gauge I to gauge III gives the celerity
sqrt(g (h + H)) within 2 %. About an hour on 2 cores.
"""

from pathlib import Path

import pytest

from sphwave.analysis.validate import gauge_metrics
from sphwave.run import make_simulation
from sphwave.scene import load_scene

CASES = Path(__file__).parents[1] / "cases"


@pytest.mark.slow
def test_solitary_wave_at_20_particles_per_depth(tmp_path):
    scene = load_scene(CASES / "solitary_flume_short.toml",
                       ["resolution.dp=0.01", "output.interval=1.0"])
    make_simulation(scene, tmp_path, progress=False).run()
    m = gauge_metrics(tmp_path)
    for g in m["gauges"]:
        assert g["crest_height_over_H"] == pytest.approx(1.0, abs=0.05), g
    assert m["celerity_first_to_last_error"] == pytest.approx(0.0, abs=0.02)
