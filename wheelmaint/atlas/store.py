"""The growth atlas: the model's polygon growth precomputed over speed, for one parameter set.

Every answer the planner gives rests on growth curves g(delta) measured by the wear model
(:mod:`wheelmaint.wear.curves`). An atlas holds them over a grid of speeds x wear laws x order
families (and classes) x detunings, so that a vehicle engineer computes them once, on whatever
compute there is, and ships the file to the planners.

File format: one SQLite 3 database file (a documented, stable, single-file format that Python
reads with its standard library and pandas with ``pd.read_sql``):

- table ``growth``: one row per measured point (columns :data:`GROWTH_COLUMNS`), keyed by
  (speed_kmh, wear_law, family, coincident, nominal_detuning);
- table ``meta``: key/value provenance (JSON values): the parameter set's name, hash and values,
  the model version (:func:`model_version`, a hash of the physics code's syntax tree), the model's
  behavioural fingerprint (:mod:`wheelmaint.wear.fingerprint`: a probe set with its tolerances,
  which later code must reproduce for the atlas to stay valid), the measurement settings, the
  grid, the wheelmaint version, the build date and wall time, the convergence figures, whether the
  build is complete, and a SHA-256 of the growth table.

A build writes each point as it finishes, in its own transaction, so an interrupted build (Ctrl-C,
a killed worker, a crash, a lost cluster) keeps what was finished and a rerun measures only the
rest. Between grid speeds the curves are interpolated linearly in speed at each detuning
(validated by a test against a direct measurement at a mid-grid speed).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes
from ..wear.fingerprint import model_version  # loaded with the reader in any case
from .database import ATLAS_FORMAT, ATLAS_RANGES, GROWTH_COLUMNS
from .reader import CurveSet, GrowthAtlas, atlas_summary, curves_for, load_atlas, shipped_atlas

if TYPE_CHECKING:
    from .build import build_atlas, check_wear_laws, convergence_variants, write_atlas
    from .distributed import SCHEDULER_TIMEOUT_S, TlsFiles, check_scheduler_address, cluster_tls
    from .points import AtlasPoint, atlas_points, grid_speeds_kmh
    from .validity import check_fingerprint, record_fingerprint

#: The names of the build side, imported on first use (PEP 562): a plan reads an atlas and never loads
#: the build's process pools, Dask or the numba kernels.
_LAZY = {
    **dict.fromkeys(("build_atlas", "check_wear_laws", "convergence_variants", "write_atlas"), ".build"),
    **dict.fromkeys(("SCHEDULER_TIMEOUT_S", "TlsFiles", "check_scheduler_address", "cluster_tls"), ".distributed"),
    **dict.fromkeys(("AtlasPoint", "atlas_points", "grid_speeds_kmh"), ".points"),
    **dict.fromkeys(("check_fingerprint", "record_fingerprint"), ".validity"),
}


__getattr__ = lazy_attributes(__name__, __package__, _LAZY)


__all__ = [
    "ATLAS_FORMAT",
    "GROWTH_COLUMNS",
    "AtlasPoint",
    "GrowthAtlas",
    "CurveSet",
    "model_version",
    "load_atlas",
    "shipped_atlas",
    "atlas_points",
    "build_atlas",
    "curves_for",
    "write_atlas",
    "atlas_summary",
    "record_fingerprint",
    "check_fingerprint",
    "ATLAS_RANGES",
    "convergence_variants",
    "SCHEDULER_TIMEOUT_S",
    "TlsFiles",
    "check_scheduler_address",
    "check_wear_laws",
    "cluster_tls",
    "grid_speeds_kmh",
]
