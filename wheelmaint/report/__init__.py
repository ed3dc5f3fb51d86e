"""Every output of a plan: the CSV tables and their writer, the page and its assets, the workbook,
the console summary.

Owns :mod:`.writer` (``write_plan``: the report directory, published atomically), :mod:`.page`
(plan.html, with ``assets/``; its data block in :mod:`.page_data`), :mod:`.workbook` (plan.xlsx),
:mod:`.summary` (the console summary, the assumptions table and the colours shared by page and
workbook) and :mod:`.parameters` (the parameter set as a table, for ``wheelmaint params`` and
``reproduce``).

May import: everything below it (``model`` ... ``planning``), ``io`` and the top-level modules
(``plots`` for the life chart). Only ``reproduce`` and ``cli`` sit above it.
"""
