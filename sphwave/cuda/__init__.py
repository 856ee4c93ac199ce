"""The GPU backend (numba-cuda): drivers that run the CPU loops' per-particle functions as
CUDA kernels, one thread per particle (`pip install ".[cuda]"`)."""
