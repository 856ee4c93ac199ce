"""Gauges of a run against the sech^2 and Grimshaw waves (like the seed's Figs. 3 and 6).

    python viz/gauges_vs_theory.py outputs/solitary_flume_short [-o figure.png]
"""

import argparse
from pathlib import Path

from sphwave.analysis.plots import plot_gauges_vs_theory
from sphwave.analysis.validate import gauge_metrics

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("outdir", type=Path)
parser.add_argument("-o", "--output", type=Path)
args = parser.parse_args()
path = args.output or args.outdir / "gauges_vs_theory.png"
print(plot_gauges_vs_theory(args.outdir, gauge_metrics(args.outdir), path))
