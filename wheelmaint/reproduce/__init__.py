"""Reproduce the figures and the quantitative claims of Dong & Cao (2024) with wheelmaint's model.

:func:`reproduce` runs the model for Figures 3-10 of the paper, writes each figure (PNG) with its
data (CSV), and a report (``report.md``, and ``report.html`` with the figures embedded, so it opens
offline). The report's table sets every quantitative claim of the paper against the value the
model computes in the run, with a verdict, agrees or differs, and says why where they differ.
Nothing is looked up and nothing is tuned to a printed figure. Where the paper's numbers
contradict each other (the fixed frequency implied by 915.1/869.4 mm and by the Section 5
speeds), the report shows the arithmetic, and it tests the integer-division claims at the
paper's speeds and at the model's own integer and half-integer speeds.

>>> from wheelmaint.reproduce import reproduce      # doctest: +SKIP
>>> result = reproduce("paper-check", quick=True)    # doctest: +SKIP
>>> result.differing, result.elapsed_s               # doctest: +SKIP
"""

from .claims import Claim
from .plan import ReproducePlan, plan_for
from .run import ReproduceResult, reproduce

__all__ = ["reproduce", "ReproduceResult", "Claim", "ReproducePlan", "plan_for"]
