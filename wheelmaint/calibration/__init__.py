"""Calibration: roundness measurements, the f2 fit to them, and the synthetic campaign.

Owns :mod:`.measurements` and :mod:`.runout` (reading roundness campaigns), :mod:`.observation`
(how a measured amplitude relates to the model's growth), :mod:`.fitting` and :mod:`.fit_checks`
(the likelihood fit of f2 and its checks; the fit's parts: :mod:`.wear_paths`, :mod:`.likelihood_profile`,
:mod:`.nuisances`, :mod:`.fit_interval`, :mod:`.reading_check`, :mod:`.refusals`, :mod:`.fit_result`),
:mod:`.readings` (which reading of the lateral modal mass a campaign prefers) and :mod:`.campaign`
(a synthetic campaign with a known f2).

May import: ``model``, ``laws``, ``analysis``, ``wear``, ``atlas``, ``fleet``, ``io`` and the top-level
modules. Calibration feeds planning; it never imports ``planning``, ``report`` or ``cli``.
"""
