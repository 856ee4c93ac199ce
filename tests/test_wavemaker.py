"""Goring piston: stroke, rest at start, and velocity = dX/dt."""

import pytest

from sphwave.wavemaker import GoringPiston


def test_stroke_is_reached_within_0p1_percent():
    p = GoringPiston(height=0.024, depth=0.2)
    assert p.stroke == pytest.approx(0.160, rel=1e-12)  # 2H/(kh), k = 1.5 /m
    # With k lambda = 3.8 the final position is S (1 + tanh 3.8)/2 = 0.99950 S.
    assert p.position(60.0) == pytest.approx(p.stroke, rel=1e-3)
    assert p.position(0.0) == 0.0


def test_velocity_is_derivative_of_position():
    p = GoringPiston(height=0.024, depth=0.2)
    for t in (0.5, 1.5, 2.0, 2.7, 4.0):
        fd = (p.position(t + 1e-6) - p.position(t - 1e-6)) / 2e-6
        assert p.velocity(t) == pytest.approx(fd, rel=1e-6, abs=1e-10)


def test_motion_ends():
    p = GoringPiston(height=0.024, depth=0.2)
    assert p.velocity(p.duration + 1.0) < 1e-3 * p.velocity(p.lam / p.celerity)
