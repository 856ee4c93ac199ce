"""Scheduled callbacks, one concern per module: in-run gauges and run-up (gauges.py), the
plate's pressures and force (plate.py), pressure sensors on the faces (sensors.py), the
piston's work (energy.py), the paddle's active absorption (absorption.py), diagnostics, the
progress line and the instability watchdog. Each computes what it records with the pure
functions of probes.py, on the solver's own cell list."""

from sphwave.callbacks.absorption import ActiveAbsorption
from sphwave.callbacks.diagnostics import Diagnostics
from sphwave.callbacks.energy import EnergyBudget
from sphwave.callbacks.gauges import GaugeSampler, RunupProbe
from sphwave.callbacks.plate import PlateProbes
from sphwave.callbacks.progress import Progress
from sphwave.callbacks.sensors import SensorSampler
from sphwave.callbacks.watchdog import InstabilityError, Watchdog

__all__ = ["ActiveAbsorption", "Diagnostics", "EnergyBudget", "GaugeSampler",
           "InstabilityError", "PlateProbes", "Progress", "RunupProbe", "SensorSampler",
           "Watchdog"]
