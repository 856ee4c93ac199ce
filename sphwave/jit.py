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

import atexit
import importlib
import logging
import os
import pickle
import subprocess
import sys
import threading

import numpy as np
from numba import njit
from numba.core import types
from numba.core.caching import NullCache
from numba.extending import overload

FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}

# a pair term: not inlined at Numba's level (inlining there happens before the None branch
# is pruned), inlined by LLVM, which sees a small leaf function
pair_term = njit(cache=True, fastmath=FASTMATH, error_model="numpy")


def typed(like, value):
    """`value` in the floating type of `like`: a float32 `like` gives a float32 constant.
    Numba types a literal such as 2.0 as float64 and promotes float32 x float64 to float64,
    so a pair term written with bare literals would compute in float64 whatever its inputs;
    written `typed(q, 2.0)` it computes in the precision of its data (forces.py)."""
    return value


@overload(typed, target="generic")
def _typed(like, value):
    if isinstance(like, types.Float) and like.bitwidth == 32:
        return lambda like, value: np.float32(value)
    return lambda like, value: value



# --- one compiled code for every process -------------------------------------------------
#
# A `prange` loop compiled afresh in a process computes, in that process, differently in the
# last bit from the same loop loaded from Numba's cache (docs/notebook.md, 2026-12-17/18), so
# a run that compiled its loops and its rerun that loaded them parted after a few hundred
# steps. A parallel loop is therefore never compiled in the process that runs it: on a cache
# miss a child process compiles it into the cache, and this process loads it from there, as
# every later process does. Without a usable cache (Numba's NullCache) it compiles in place.

CHILD = "SPHWAVE_COMPILE_CHILD"
CHILD_MAIN = "from sphwave.jit import serve_compiles; serve_compiles()"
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


class _Compiler:
    """One child process per process that needs it, kept for every later miss (a first run
    compiles dozens of loop variants, and a new Python with Numba takes seconds to start).
    Requests go to its stdin as length-prefixed pickles of (module, qualname, signature);
    it answers each with one line, "ok" or "fail <why>"."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen | None = None
        self.pid = 0  # the process that started it (a forked process starts its own)
        self.lock = threading.Lock()

    def ask(self, job: bytes) -> str:
        with self.lock:
            try:
                proc = self._running()
                proc.stdin.write(len(job).to_bytes(8, "little") + job)
                proc.stdin.flush()
                reply = proc.stdout.readline().decode(errors="replace").strip()
            except OSError as err:
                reply = f"fail {err}"
            if not reply.startswith("ok"):
                self.stop()  # the next miss starts a fresh one
            return reply or "fail the child ended"

    def _running(self) -> subprocess.Popen:
        if self.proc is None or self.proc.poll() is not None or self.pid != os.getpid():
            env = {**os.environ, CHILD: "1"}
            self.proc = subprocess.Popen([sys.executable, "-c", CHILD_MAIN], env=env,
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                         stderr=subprocess.DEVNULL)
            self.pid = os.getpid()
        return self.proc

    def stop(self) -> None:
        if self.proc is not None and self.pid == os.getpid():
            self.proc.kill()
            self.proc.wait()
        self.proc = None


_compiler = _Compiler()
atexit.register(_compiler.stop)


def compile_in_child(dispatcher, sig) -> bool:
    """Compile `dispatcher` for `sig` in the child process, which saves it to the cache."""
    func = dispatcher.py_func
    name = f"{func.__module__}.{func.__qualname__}"
    _log.info("compiling %s into Numba's cache in a child process", name)
    reply = _compiler.ask(pickle.dumps((func.__module__, func.__qualname__, sig)))
    if reply != "ok":
        _log.warning("compiling %s in a child failed (%s); compiling here", name, reply)
    return reply == "ok"


def serve_compiles() -> None:
    """The child's side: compile each requested dispatcher for its signature, until stdin
    closes (its parent ended)."""
    read, write = sys.stdin.buffer, sys.stdout.buffer
    while len(head := read.read(8)) == 8:
        module, qualname, sig = pickle.loads(read.read(int.from_bytes(head, "little")))
        try:
            target = importlib.import_module(module)
            for part in qualname.split("."):
                target = getattr(target, part)
            target.compile(sig)
            answer = "ok"
        except Exception as err:  # the parent compiles in place and raises Numba's error
            answer = "fail " + " ".join(f"{type(err).__name__}: {err}".split())
        write.write(answer.encode() + b"\n")
        write.flush()
