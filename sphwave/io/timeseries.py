"""HDF5 time series through h5py: groups of equally long 1-D/2-D datasets with units.

Rows are kept in memory (callbacks and checkpoints read them). The first `flush()` writes
the file atomically, with every dataset chunked and resizable; later flushes append only the
rows added since, in place, so a flush costs the same at hour 5 as at minute 1
(docs/validation_history.md, "Speed"). A process killed during a flush (a few milliseconds each
output interval) can leave the file unreadable; `sphwave run --resume` rewrites it from the
run's checkpoint (checkpoint.py).
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from sphwave.io.atomic import atomic_path

CHUNK_ROWS = 1024


class TimeSeriesFile:
    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.groups: dict[str, dict[str, list]] = {}
        self.units: dict[str, str] = {}
        self.static: dict[str, np.ndarray] = {}
        self.attrs: dict[str, object] = {}
        self._written: dict[str, int] | None = None  # rows on disk per dataset; None: none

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

    def rows(self) -> dict[str, np.ndarray]:
        """Every series so far as one array per dataset ('group/key')."""
        return {f"{g}/{k}": np.array(v) for g, cols in self.groups.items()
                for k, v in cols.items()}

    def restore(self, rows: dict[str, np.ndarray]) -> None:
        """Replace the series by `rows` (as `rows()` gave them); the next flush rewrites the
        file whole."""
        self.groups = {}
        for name, values in rows.items():
            group, key = name.split("/", 1)
            self.groups.setdefault(group, {})[key] = list(np.asarray(values, dtype=np.float64))
        self._written = None

    def flush(self) -> None:
        if self._written is None:
            self._rewrite()
            return
        with h5py.File(self.path, "a") as f:
            f.attrs.update(self.attrs)
            for group, cols in self.groups.items():
                for key, values in cols.items():
                    self._append(f, f"{group}/{key}", values)

    def _rewrite(self) -> None:
        written = {}
        with atomic_path(self.path) as tmp, h5py.File(tmp, "w") as f:
            f.attrs.update(self.attrs)
            for name, value in self.static.items():
                self._labelled(f.create_dataset(name, data=value), name)
            for group, cols in self.groups.items():
                for key, values in cols.items():
                    name = f"{group}/{key}"
                    self._create(f, name, np.array(values))
                    written[name] = len(values)
        self._written = written

    def _create(self, f: h5py.File, name: str, data: np.ndarray) -> None:
        shape = data.shape
        ds = f.create_dataset(name, data=data, maxshape=(None, *shape[1:]),
                              chunks=(CHUNK_ROWS, *shape[1:]))
        self._labelled(ds, name)

    def _append(self, f: h5py.File, name: str, values: list) -> None:
        done = self._written.get(name)
        if done is None:  # a series that began after the first flush
            self._create(f, name, np.array(values))
        elif len(values) > done:
            ds = f[name]
            ds.resize(len(values), axis=0)
            ds[done:] = np.array(values[done:])
        self._written[name] = len(values)

    def _labelled(self, ds, name: str) -> None:
        if self.units.get(name):
            ds.attrs["units"] = self.units[name]
