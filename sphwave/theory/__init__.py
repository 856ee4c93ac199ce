"""Water-wave theory as pure functions, the one place the paddles (sphwave/wavemakers/) and
the analysis (sphwave/analysis/) both take it from:

- `solitary`: solitary waves (Boussinesq, Grimshaw) and their run-up laws;
- `linear`: the linear dispersion relation, the piston's transfer function (Biesel), the
  second-order paddle correction (Madsen) and second-order Stokes waves;
- `piston_second_order`: the piston's full second-order stroke with the evanescent modes
  (Schaffer 1996);
- `second_order`: the bound waves of a sum of linear waves (Sharma & Dean);
- `shallow_water`: a finite-volume run-up reference;
- `spectra`: JONSWAP and Pierson-Moskowitz spectra and their linear components.

Nothing here imports from the rest of sphwave.
"""
