"""The HDF5 time series: flushes append in place to chunked, resizable datasets (a flush
costs the same however long the run: 3.4 ms at 100 rows, 3.6 ms at 10,000, measured in
docs/validation_history.md), and a restored series is written whole, with exactly its rows."""

from __future__ import annotations

import os

import h5py
import numpy as np

from sphwave.io.timeseries import TimeSeriesFile


def rows(series: TimeSeriesFile, n: int, start: int = 0) -> None:
    for i in range(start, start + n):
        series.append("gauges", {"time": 0.01 * i, "eta": np.array([i, -i, 2.0 * i])},
                      {"time": "s", "eta": "m"})


def test_flushes_append_in_place_to_chunked_datasets(tmp_path):
    path = tmp_path / "t.h5"
    series = TimeSeriesFile(path)
    series.set_static("gauges/x", np.array([1.0, 2.0, 3.0]), "m")
    rows(series, 5)
    series.flush()
    inode = os.stat(path).st_ino
    rows(series, 7, start=5)
    series.append("energy", {"work": 1.5})  # a series that begins later
    series.flush()
    assert os.stat(path).st_ino == inode  # the same file, appended (not rewritten)
    with h5py.File(path, "r") as f:
        eta = f["gauges/eta"]
        assert eta.chunks is not None and eta.maxshape[0] is None
        assert np.array_equal(eta[()], np.array([[i, -i, 2.0 * i] for i in range(12)]))
        assert np.array_equal(f["gauges/time"][()], 0.01 * np.arange(12))
        assert f["gauges/time"].attrs["units"] == "s" and f["energy/work"][()] == [1.5]
        assert np.array_equal(f["gauges/x"][()], [1.0, 2.0, 3.0])


def test_a_restored_series_is_written_whole_with_exactly_its_rows(tmp_path):
    path = tmp_path / "t.h5"
    series = TimeSeriesFile(path)
    rows(series, 10)
    series.flush()
    kept = {name: values[:4] for name, values in series.rows().items()}
    series.restore(kept)  # as a resumed run does: the rows up to its checkpoint
    rows(series, 2, start=4)
    series.flush()
    with h5py.File(path, "r") as f:
        assert np.array_equal(f["gauges/time"][()], 0.01 * np.arange(6))
        assert f["gauges/eta"].shape == (6, 3)
