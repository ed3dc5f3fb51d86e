"""What wheelmaint computes for each claim of claims.yaml, one small function per kind of claim.

Every function takes the run's :class:`~wheelmaint.reproduce.measure.Measurements`, the wear law
(None for a claim that does not depend on it) and the record's ``args``, and returns a
:class:`~wheelmaint.reproduce.claims.Finding`: the quantity the record's criterion tests, the
value in words, and the facts its note names. The words of the claims and notes live in
claims.yaml; :data:`FINDINGS` maps the names claims.yaml uses to these functions.

The functions live by part of the paper: :mod:`.findings_band` (Figures 3 and 4),
:mod:`.findings_studies` (Figures 5-8) and :mod:`.findings_division` (Section 5); the register and
the helpers they share, in :mod:`.findings_common`. Importing this module registers them all.
"""

from __future__ import annotations

from . import findings_band, findings_division, findings_studies
from .findings_common import FINDINGS, accumulation_text, spread, supercritical_fit
from .findings_division import seeded_grew, seeded_rate, seeded_text

__all__ = [
    "FINDINGS",
    "spread",
    "supercritical_fit",
    "accumulation_text",
    "seeded_grew",
    "seeded_rate",
    "seeded_text",
]

#: The modules that register their functions in FINDINGS when imported (one per part of the paper).
REGISTERING_MODULES = (findings_band, findings_studies, findings_division)
