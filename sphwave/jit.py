"""Numba settings shared by the compiled loops and the pair terms they call.

`FASTMATH` lets LLVM reassociate and contract (FMA) but keeps NaN and Inf semantics, so that
the watchdog still sees a NaN. Every pair term is compiled with the same flags as the loop
that calls it, so moving a term into its own module does not change a bit of the result.
A `prange` loop cannot take a tuple of tuples (Numba 0.68: "scalar type ... given for non
scalar argument"; a tuple taken from one inside the loop fails too), so a parallel loop takes
the `Scheme`'s and `Solids`' members (each a flat NamedTuple or None) one by one, from a thin
Python wrapper that takes the two tuples (forces.compute_rates). A nogil loop on a Python
thread pool, which could take them whole, ran the flume 1.75x slower here (2026-12-16).

An effect that is None reaches its term as a NoneType argument; the term's `if effect is
None` branch is then pruned when Numba compiles it (dead-branch pruning on arguments), and
it returns its accumulator untouched: the effect costs nothing.

What keeps the pair loop vectorised (LLVM, 4 doubles a lane group here; measured
2026-12-16, docs/notebook.md): `error_model="numpy"` (no divide-by-zero test per division),
an index loop over the pair list (`for j in range(n)`, not an iterator), no floating-point
max-reduction (it must respect NaN; the time step's rate is kept as an integer maximum,
forces._larger_rate), and no expensive call in a branch that depends on a runtime value: the
vectoriser computes both sides of a branch, so a `pow` under a runtime flag is paid by every
pair (the Fourtakas correction is therefore its own effect, None when not named).
"""

from __future__ import annotations

from numba import njit

FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}

# a pair term: not inlined at Numba's level (inlining there happens before the None branch
# is pruned), inlined by LLVM, which sees a small leaf function
pair_term = njit(cache=True, fastmath=FASTMATH, error_model="numpy")

