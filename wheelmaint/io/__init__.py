"""Edges of wheelmaint: YAML and CSV input, atomic output files, figures."""
