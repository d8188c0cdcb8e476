"""Experiments: each builds runs from the shared engine and writes one netCDF file."""
