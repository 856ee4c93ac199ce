"""Studies: sets of runs of one scene (the plate at A-D, an accuracy ladder) and their
tables. They drive runs (run.py) and analyse them (analysis/); analysis never drives."""
