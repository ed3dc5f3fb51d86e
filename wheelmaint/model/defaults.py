"""Numerical defaults of the model's runs, in a module without numba.

The settings of a wear run (:class:`~wheelmaint.wear.evolution.WearSettings`) take them as defaults, and
building settings (as a plan from an atlas does) must not load the compiled kernels. Each is re-exported
where it was defined before: ``model.profile`` and ``analysis.timedomain``.
"""

from __future__ import annotations

__all__ = ["DEFAULT_PROFILE_POINTS", "DEFAULT_KICK_FRACTION"]

#: Default grid: 720 points, 18 points per wavelength at order 40 (resolves order 40 cleanly).
DEFAULT_PROFILE_POINTS = 720
#: Default lateral velocity kick that starts the self-excited vibration, as a fraction of the
#: steady lateral creepage velocity.
DEFAULT_KICK_FRACTION = 0.3
