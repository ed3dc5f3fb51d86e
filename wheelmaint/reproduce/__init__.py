"""Reproduce the figures and the quantitative claims of Dong & Cao (2024) with wheelmaint's model.

:func:`reproduce` runs the model for Figures 3-10 of the paper (:mod:`.measure`), writes each
figure (PNG, :mod:`.figures`) with its data (CSV, :mod:`.tables`), evaluates every claim of
``claims.yaml`` (:mod:`.claims`, values from :mod:`.findings`) under each wear law it depends
on, and renders ``report_template.md`` into ``report.md`` and a self-contained ``report.html``
(:mod:`.report`). Nothing is looked up and nothing is tuned to a printed figure. Where the
paper's numbers contradict each other (the fixed frequency implied by 915.1/869.4 mm and by the
Section 5 speeds), the report shows the arithmetic, and it tests the integer-division claims at
the paper's speeds, at the model's own integer speeds and at the paper's own non-integer n.

>>> from wheelmaint.reproduce import reproduce      # doctest: +SKIP
>>> result = reproduce("paper-check", quick=True)    # doctest: +SKIP
>>> result.count("differs", "energy"), result.elapsed_s    # doctest: +SKIP
"""

from .claims import ClaimRecord, load_claims
from .plan import ReproducePlan, plan_for
from .run import ReproduceResult, reproduce

__all__ = ["reproduce", "ReproduceResult", "ClaimRecord", "load_claims", "ReproducePlan", "plan_for"]
