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

import importlib
import logging
import os
import pickle
import subprocess
import sys

from numba import njit
from numba.core.caching import NullCache

FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}

# a pair term: not inlined at Numba's level (inlining there happens before the None branch
# is pruned), inlined by LLVM, which sees a small leaf function
pair_term = njit(cache=True, fastmath=FASTMATH, error_model="numpy")



# --- one compiled code for every process -------------------------------------------------
#
# A `prange` loop compiled afresh in a process computes, in that process, differently in the
# last bit from the same loop loaded from Numba's cache (docs/notebook.md, 2026-12-17/18), so
# a run that compiled its loops and its rerun that loaded them parted after a few hundred
# steps. A parallel loop is therefore never compiled in the process that runs it: on a cache
# miss a child process compiles it into the cache, and this process loads it from there, as
# every later process does. Without a usable cache (Numba's NullCache) it compiles in place.

CHILD = "SPHWAVE_COMPILE_CHILD"
CHILD_MAIN = "from sphwave.jit import compile_from_stdin; compile_from_stdin()"
_log = logging.getLogger("sphwave.jit")


def parallel_loop(**flags):
    """`njit(cache=True, parallel=True, **flags)` whose cache misses compile in a child."""

    def wrap(func):
        dispatcher = njit(cache=True, parallel=True, **flags)(func)
        cache = dispatcher._cache
        if not isinstance(cache, NullCache) and not os.environ.get(CHILD):
            cache.load_overload = _loading_through_child(dispatcher, cache.load_overload)
        return dispatcher

    return wrap


def _loading_through_child(dispatcher, load):
    def load_overload(sig, target_context):
        found = load(sig, target_context)
        if found is None and compile_in_child(dispatcher, sig):
            found = load(sig, target_context)
        return found  # still None: Numba compiles here and reports its own error

    return load_overload


def compile_in_child(dispatcher, sig) -> bool:
    """Compile `dispatcher` for `sig` in a new Python process, which saves it to the cache."""
    func = dispatcher.py_func
    name = f"{func.__module__}.{func.__qualname__}"
    _log.info("compiling %s into Numba's cache in a child process", name)
    job = pickle.dumps((func.__module__, func.__qualname__, sig))
    env = {**os.environ, CHILD: "1"}
    done = subprocess.run([sys.executable, "-c", CHILD_MAIN], input=job, env=env,
                          capture_output=True, check=False)
    if done.returncode != 0:
        _log.warning("compiling %s in a child failed; compiling here:\n%s", name,
                     done.stderr.decode(errors="replace"))
    return done.returncode == 0


def compile_from_stdin() -> None:
    """The child's side: read (module, qualname, signature) and compile that dispatcher."""
    module, qualname, sig = pickle.loads(sys.stdin.buffer.read())
    target = importlib.import_module(module)
    for part in qualname.split("."):
        target = getattr(target, part)
    target.compile(sig)

