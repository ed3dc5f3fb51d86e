"""The plan's use of a roundness campaign: the f2 fit when the fleet file names one, and the note on how
much a campaign would sharpen the plan (the plan re-evaluated with f2 known to ``CAMPAIGN_SD_HZ``)."""

from __future__ import annotations

import numpy as np

from ..fleet.defaults import CAMPAIGN_SD_HZ
from ..fleet.loader import Fleet
from .evaluation import FrequencyBelief
from .level_paths import _Context, _evaluate_levels, _level_p_high
from .reasons import campaign_note


def _fit_from_campaign(fleet: Fleet, wear_law: str, workers: int | None) -> tuple[float, float, str]:
    """fixed_frequency_from: fit f2 to the roundness campaign the fleet file names."""
    from ..calibration.fitting import fit_frequency
    from ..calibration.runout import read_campaign

    path = fleet.frequency.from_csv
    assert path is not None
    campaign = read_campaign(path, dialect=fleet.csv_dialect)  # order columns or the device's runout export
    fit = fit_frequency(
        campaign,
        fleet.vehicle,
        wear_law=wear_law,
        atlas=fleet.atlas,
        profile={lv: fleet.profile_for(lv) for lv in fleet.speed_levels_kmh},
        radius_loss_mm_per_10k_km=fleet.radius_loss_mm_per_10k_km,
        compare_laws=False,
        workers=workers,
    )
    source = (
        f"fitted from {path.name}: {fit.value_hz:.2f} Hz, 90 % interval {fit.low_hz:.2f}-{fit.high_hz:.2f} Hz, "
        f"sd {fit.sd_hz:.2f} Hz"
    )
    return fit.value_hz, fit.sd_hz, source


def _campaign_note(context: _Context, per_level, curve_sets, laws) -> str:
    """How much a roundness campaign would sharpen the plan: re-planned with f2 known to CAMPAIGN_SD_HZ."""
    fleet = context.fleet
    q = fleet.risk.high_probability
    now = sum(int((np.nan_to_num(p.p_high) >= q - 1e-12).sum()) for p in per_level.values())
    sharp = FrequencyBelief(None, CAMPAIGN_SD_HZ, f"model, sd {CAMPAIGN_SD_HZ:g} Hz")
    grid = next(iter(context.evaluations.values())).grid_mm
    evaluations = _evaluate_levels(fleet, curve_sets, laws, sharp, grid)
    sharper = _Context(fleet, evaluations, sharp, context.cycle)  # the same cycle: it does not depend on f2
    then = sum(int((np.nan_to_num(_level_p_high(sharper, lv)) >= q - 1e-12).sum()) for lv in evaluations)
    return campaign_note(now, then, q, CAMPAIGN_SD_HZ)
