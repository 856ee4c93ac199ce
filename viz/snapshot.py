"""A rendered snapshot of a run (pressure field, free surface, plate), for reports.

    python viz/snapshot.py outputs/solitary_plate 8.5 [--field velocity] [--xlim 6 14] [-o x.png]
"""

import argparse
from pathlib import Path

from sphwave.render import render_snapshot

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("outdir", type=Path)
parser.add_argument("time", type=float)
parser.add_argument("--field", default="pressure")
parser.add_argument("--xlim", type=float, nargs=2)
parser.add_argument("-o", "--output", type=Path)
args = parser.parse_args()
print(render_snapshot(args.outdir, args.time, args.field, args.output,
                      xlim=tuple(args.xlim) if args.xlim else None))
