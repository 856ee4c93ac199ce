"""The pair loop's precision: `"float64"` (the default) or `"float32"` pair data.

With float32 the per-particle values the pair loop reads (forces.PairData), the kernel's
constants and the pair effects' parameters are single precision, so the loop's kernel maths,
differences and sums run in float32 (twice the lanes of a vector register). The master state
stays float64: positions, velocities, densities, time and the integrator, as in DualSPHysics
(Dominguez et al. 2022, Comp. Part. Mech. 9, 867-895). The rates come out as float64 arrays.
Every constant inside a pair term is written `jit.typed(x, c)`, so that it takes the data's
precision instead of promoting the pair's arithmetic to float64.
"""

from __future__ import annotations

from typing import Any

import numpy as np

PRECISIONS = {"float64": np.float64, "float32": np.float32}


def in_precision(value: Any, dtype: type) -> Any:
    """`value` with every float in it (a float, or a NamedTuple's float fields, at any depth)
    cast to `dtype`; ints, bools and None as they are."""
    if value is None or isinstance(value, (bool, int, np.integer)):
        return value
    if isinstance(value, (float, np.floating)):
        return dtype(value)
    if isinstance(value, tuple) and hasattr(value, "_fields"):
        return type(value)(*(in_precision(v, dtype) for v in value))
    return value


def pair_inputs(kernel: Any, scheme: Any, dtype: type) -> tuple[Any, Any]:
    """The kernel and the scheme as the pair loop takes them in `dtype`. Gravity stays as it
    is: it is added to the float64 rates after the loop."""
    return in_precision(kernel, dtype), in_precision(scheme, dtype)._replace(
        gravity=scheme.gravity)
