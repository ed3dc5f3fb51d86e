"""Analyses of the coupled model: equilibrium and linear stability, Hopf band, time domain,
spectra and calibration."""
