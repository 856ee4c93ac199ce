"""Writers and readers: VTU particle files + PVD series (meshio), HDF5 time series (h5py)."""
