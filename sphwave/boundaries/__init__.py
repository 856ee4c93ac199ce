"""The solids of a flume, each an object that owns its particles and its rules.

Every boundary has:
  - `kinds`: the particle kinds it owns (particles.py), and for them `clamped` (density
    never below rho0, so that a wall never attracts the fluid) and `ghosted` (density from a
    ghost node under ModifiedDBC, physics/boundary.py);
  - `repulsion_key`: the `physics.*` scene key that gives its particles the Lennard-Jones
    force (physics/repulsion.py);
  - `particles(lattice)`: its particles on the flume's lattice (geometry.py);
  - `takes(pos)`: the fluid lattice points that lie in it (removed when the flume is built);
  - `name`: what a message calls it ("bed", "piston", ...);
  - `penetration(pos, piston_x)`: how far each point lies behind its surface (0 in front);
  - `drawn(pos, kind)`: which of its particles an image shows.
The flume (geometry.py) assembles a bed (flat, or sloping), the piston, the end wall and an
optional plate; `Solids` (scheme.py) is what the compiled loops read of their rules.
"""

from sphwave.boundaries.beach import SlopingBed
from sphwave.boundaries.plate import Plate
from sphwave.boundaries.walls import EndWall, FlatBed, Piston

__all__ = ["EndWall", "FlatBed", "Piston", "Plate", "SlopingBed"]
