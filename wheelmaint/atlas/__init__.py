"""The growth atlas: the model's growth curves precomputed over speed, stored, built and shipped.

Owns :mod:`.store` (the SQLite file, its provenance and fingerprint record, reading curves for a
fleet's speeds, the local and the distributed build).

May import: ``model``, ``laws``, ``analysis``, ``wear``, ``io``, and the top-level modules
(``parameters``, ``units``, ``errors``, ``_parallel``). Nothing above it (fleet, calibration,
planning, report, cli) is imported here.
"""
