"""Analysis: the metrics that compare runs with theory (sphwave/theory/) and with data."""
