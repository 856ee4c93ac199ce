"""The physical effects, one module each. An effect a scene does not name is passed to the
Numba loops as None, and the branch that would compute it is pruned at compile time."""
