"""The shallow-water beach reference (theory/shallow_water.py): a lake at rest stays at rest
over the slope and its dry shore, and non-breaking solitary waves run up as Synolakis' law
says."""

import numpy as np
import pytest

from sphwave.theory.shallow_water import _rates, solitary_runup
from sphwave.theory.solitary import synolakis_runup


def test_a_lake_at_rest_on_the_slope_has_no_rates():
    """Still water over a flat bed and a 1:19.85 slope, with a dry shore beyond the
    shoreline: every rate is zero to round-off (the hydrostatic reconstruction's point)."""
    dx, depth = 0.005, 0.2
    x = np.arange(0.5 * dx, 10.0, dx)
    bed = np.where(x < 4.0, 0.0, (x - 4.0) / 19.85)
    h = np.maximum(depth - bed, 0.0)
    dh, dhu, _ = _rates(h, np.zeros_like(h), bed, dx, 9.81)
    assert np.abs(dh).max() < 1e-12
    assert np.abs(dhu).max() < 1e-10  # g h^2 / 2 / dx is about 39 here: round-off
    assert (h == 0.0).sum() > 100  # the shore is dry


@pytest.mark.parametrize("height, toe, t_end", [(0.0037, 7.5, 10.0), (0.008, 5.5, 9.0)])
def test_non_breaking_waves_run_up_as_synolakis_law(height, toe, t_end):
    """H/d = 0.0185 and 0.04 on 1:19.85 (Synolakis' own cases; the law's breaking limit is
    0.044). Linear and nonlinear long-wave theory give the same largest run-up on a plane
    beach (Carrier & Greenspan 1958; Synolakis 1987), and the law is the asymptotic form of
    that for small H/d. Measured at dx = 5 / 2.5 / 1.25 mm (2026-12-20): +2.7 / +2.9 / +2.2 %
    and -0.4 / +0.9 / -0.5 %, the reading moving by up to 0.7 % between resolutions (the
    shoreline cell by cell). Bar: 4 %, the largest gap plus that swing."""
    run = solitary_runup(height, 0.2, 19.85, toe, t_end)
    assert run.t_runup < t_end - 0.5  # the largest run-up is inside the run, not its end
    assert run.runup == pytest.approx(synolakis_runup(height, 0.2, 19.85), rel=0.04)


def test_too_short_a_flat_bed_is_refused():
    with pytest.raises(ValueError, match="toe = 2.0 m: the wave needs"):
        solitary_runup(0.0037, 0.2, 19.85, 2.0, 1.0)
