"""The pair loop in float32 (`resolution.precision = "float32"`, sphwave/precision.py) against
the float64 loop and the O(N^2) NumPy reference of test_reference.py, on the patch with every
pair effect on (walls, a moving piston, a thin plate).

The tolerance: fed values that float32 holds exactly, the float32 loop differs from the
float64 one only by its arithmetic. Each term takes about 30 roundings (the kernel's
polynomial, the products, the differences) and a rate sums about 50 terms, so its error is
at most about (30 + 50) eps32 of the sum of its terms' magnitudes (eps32 = 2^-24 = 6e-8,
Higham 2002, section 4.2, for the naive sum); 100 eps32 = 6e-6 of that sum is the bound.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest
from test_reference import G, every_effect_patch

from sphwave.forces import PairData, Rates, compute_rates
from sphwave.particles import FLUID
from sphwave.precision import in_precision, pair_inputs
from sphwave.scene import SceneError, load_scene

EPS32 = 2.0**-24
BOUND = 100 * EPS32  # of the sum of a rate's terms' magnitudes (module docstring)


def _rates(args, pairs, kern, scheme, solids, dtype):
    n = len(args[2])
    out = Rates(np.zeros((n, 2)), np.zeros(n), np.zeros((n, 2)), np.zeros(n))
    compute_rates(*args, pairs, *pair_inputs(kern, scheme, dtype), solids, out,
                  PairData.empty(n, dtype))
    return out


def _in_float32(args, kern, scheme):
    """The patch with every value the loop reads in float32 rounded to float32 (the
    positions stay float64: the loop reads them so), and the kernel and effects likewise."""
    pos, vel, rho, press, mass, kind = args
    r = [a.astype(np.float32).astype(np.float64) for a in (vel, rho, press, mass)]
    # p/rho^2 and m/rho are formed in float64 and then rounded, as pack_one does
    return [pos, *r, kind], in_precision(in_precision(kern, np.float32), float), in_precision(
        in_precision(scheme, np.float32), float)._replace(gravity=scheme.gravity)


def test_float32_rates_are_the_float64_rates_to_float32_round_off():
    args, pairs, kern, scheme, solids, ref = every_effect_patch()
    args, kern, scheme = _in_float32(args, kern, scheme)
    lo = _rates(args, pairs, kern, scheme, solids, np.float32)
    hi = _rates(args, pairs, kern, scheme, solids, np.float64)
    fluid = args[5] == FLUID
    scales = {"acc": np.stack([ref["ax"][1], ref["az"][1]], axis=1),
              "drho": ref["drho"][1], "xsph": np.stack([ref["xu"][1], ref["xw"][1]], axis=1)}
    worst = 0.0
    for name, scale in scales.items():
        diff = np.abs(getattr(lo, name) - getattr(hi, name))
        assert np.all(diff <= BOUND * np.maximum(scale, 1e-30)), name
        worst = max(worst, (diff / np.maximum(scale, 1e-30)).max())
    # and it is float32 arithmetic: float64 would agree to ~1e-14 of the scale
    # (test_reference.py); this patch's largest float32 difference is ~1e-7 of it
    assert worst > 1e3 * 2.0**-52
    assert np.abs(lo.acc[fluid, 1] + G).max() > 0.0  # the rates are not all gravity


def test_float32_rates_of_the_unrounded_state_stay_near_float64():
    """From the state as it is (float64 values rounded on packing), the rates move by the
    rounding of the inputs too: the velocity and density differences lose digits (rho_a -
    rho_b of ~1000 kg/m^3 loses log10(1000/3) of float32's 7). Bounded here by 1e-4 of each
    rate's terms' magnitudes, the same loss on the 1e-7 of a float32 value."""
    args, pairs, kern, scheme, solids, ref = every_effect_patch()
    lo = _rates(args, pairs, kern, scheme, solids, np.float32)
    hi = _rates(args, pairs, kern, scheme, solids, np.float64)
    for name, key in (("acc", "ax"), ("drho", "drho")):
        scale = ref[key][1] if name == "drho" else np.stack([ref["ax"][1], ref["az"][1]], 1)
        diff = np.abs(getattr(lo, name) - getattr(hi, name))
        assert np.all(diff <= 1e-4 * np.maximum(scale, 1e-30)), name


def test_in_precision_casts_every_float_and_nothing_else():
    class Inner(NamedTuple):
        a: float
        n: int

    class Outer(NamedTuple):
        x: float
        inner: Inner | None
        none: None
        flag: bool

    got = in_precision(Outer(0.1, Inner(0.2, 3), None, True), np.float32)
    assert type(got.x) is np.float32 and got.x == np.float32(0.1)
    assert type(got.inner.a) is np.float32 and type(got.inner.n) is int
    assert got.none is None and got.flag is True


def test_the_precision_key_is_read_and_checked():
    case = "cases/solitary_flume_short.toml"
    assert load_scene(case).resolution.precision == "float64"  # the documented default
    got = load_scene(case, ["resolution.precision=float32"]).resolution.precision
    assert got == "float32"
    with pytest.raises(SceneError, match=r"resolution\.precision = 'half'.*'float32'"):
        load_scene(case, ["resolution.precision=half"])
