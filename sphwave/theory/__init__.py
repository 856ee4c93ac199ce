"""Water-wave theory as pure functions, the one place the paddles (sphwave/wavemakers/) and
the analysis (sphwave/analysis/) both take it from:

- `solitary`: solitary waves (Boussinesq, Grimshaw) and their run-up laws;
- `linear`: the linear dispersion relation, the piston's transfer function (Biesel), the
  second-order paddle correction (Madsen) and second-order Stokes waves;
- `spectra`: JONSWAP and Pierson-Moskowitz spectra and their linear components.

Nothing here imports from the rest of sphwave.
"""
