"""The growth atlas: the model's growth curves precomputed over speed, stored, built and shipped.

Owns, one module per responsibility: :mod:`.points` (the grid's points and a measured row),
:mod:`.database` (the SQLite file, its meta table, reading and checking the growth table),
:mod:`.reader` (the atlas object, the shipped atlas, curves for a fleet's speeds), :mod:`.build`
(the resumable build, convergence figures, writing rows), :mod:`.distributed` (measuring points on
local processes or a Dask cluster) and :mod:`.validity` (the fingerprint check and record).
:mod:`.store` is the public face: it describes the file format and imports every public name.

May import: ``model``, ``laws``, ``analysis``, ``wear``, ``io``, and the top-level modules
(``parameters``, ``units``, ``errors``, ``_parallel``). Nothing above it (fleet, calibration,
planning, report, cli) is imported here.
"""
