"""Analysis: solitary-wave theory and the metrics that compare runs with it and with data."""
