"""HDF5 time series through h5py: groups of equally long 1-D/2-D datasets with units.

Rows are kept in memory and the whole file is rewritten atomically on `flush()`, so the
file on disk is always complete (a run that dies keeps everything up to its last flush).
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from sphwave.io.atomic import atomic_path


class TimeSeriesFile:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.groups: dict[str, dict[str, list]] = {}
        self.units: dict[str, str] = {}
        self.static: dict[str, np.ndarray] = {}
        self.attrs: dict[str, object] = {}

    def set_static(self, name: str, value: np.ndarray, units: str = "") -> None:
        """A dataset written once (e.g. /gauges/x)."""
        self.static[name] = np.asarray(value)
        self.units[name] = units

    def append(self, group: str, row: dict[str, float | np.ndarray],
               units: dict[str, str] | None = None) -> None:
        g = self.groups.setdefault(group, {})
        for key, value in row.items():
            g.setdefault(key, []).append(np.asarray(value, dtype=np.float64))
        for key, unit in (units or {}).items():
            self.units[f"{group}/{key}"] = unit

    def column(self, group: str, key: str) -> np.ndarray:
        return np.array(self.groups.get(group, {}).get(key, []))

    def flush(self) -> None:
        with atomic_path(self.path) as tmp, h5py.File(tmp, "w") as f:
            f.attrs.update({k: v for k, v in self.attrs.items()})
            for name, value in self.static.items():
                self._put(f, name, value)
            for group, cols in self.groups.items():
                for key, values in cols.items():
                    self._put(f, f"{group}/{key}", np.array(values))

    def _put(self, f: h5py.File, name: str, value: np.ndarray) -> None:
        ds = f.create_dataset(name, data=value)
        if self.units.get(name):
            ds.attrs["units"] = self.units[name]
