"""File formats only: YAML and CSV input, workbook input and output, CSV tables, atomic publication,
the manifest.

Owns reading (:mod:`.yamlio`, :mod:`.csvread`, :mod:`.xlsxread`), writing (:mod:`.tables`,
:mod:`.xlsxwrite`, :mod:`.text`), :mod:`.atomic` (outputs published whole or not at all) and
:mod:`.manifest`. Figures are in :mod:`wheelmaint.plots`; what a plan's outputs contain is
:mod:`wheelmaint.report`.

May import: ``errors`` and the package version only (no parameters, model, fleet or plan code).
"""
