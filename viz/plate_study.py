"""Figures of the plate study (the seed's Figs. 9-13) from `sphwave study plate-positions`.

    python viz/plate_study.py outputs/study_plate_positions
"""

import argparse
from pathlib import Path

from sphwave.analysis.plots import plot_plate_study

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("outroot", type=Path)
args = parser.parse_args()
positions = sorted(p.name for p in args.outroot.iterdir() if (p / "timeseries.h5").exists())
for path in plot_plate_study(args.outroot, positions):
    print(path)
