"""The Pareto front of polygon exposure against diameter (issue 25): a law of the parametric optimum,
its marks, and the figure."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from wheelmaint.fleet.costs import Costs
from wheelmaint.planning.pareto import pareto_front

KM, CUT, DROP = 200_000.0, 3.0, 2.0


def _level():
    grid = np.linspace(820.0, 925.0, 421)
    growth = np.where((grid > 880.0) & (grid < 890.0), 4.0, -0.5)  # e-folds per mm of radius: one window
    cumulative = np.cumsum(growth)[None, None, :] * (grid[1] - grid[0]) / 2.0
    evaluation = SimpleNamespace(
        speed_kmh=300.0,
        high_intervals=lambda: np.array([[880.0, 890.0]]),
        grid_mm=grid,
        cumulative=cumulative,
        weights=np.ones(1),
    )
    fleet = SimpleNamespace(
        policy="optimal",
        costs=Costs(),
        turning=SimpleNamespace(interval_km=KM, cut_mm=CUT),
        new_diameter_mm=920.0,
        limit_diameter_mm=830.0,
        reprofile_margin_mm=0.2,
        diameter_drop_per_km=lambda: DROP / KM,
    )
    return fleet, evaluation


@pytest.mark.slow  # about 4 s of CPU: a plan and its Pareto sweep (issue 24: the default run under 90 s)
def test_exposure_per_km_falls_as_the_polygon_price_rises(tmp_path):
    """Each policy's cost per km is c + price * x (x its exposure per km): the minimiser's x cannot rise
    with the price. And no mark lies strictly below and left of the front's point at its own price."""
    fleet, evaluation = _level()
    front = pareto_front(fleet, evaluation, prices=(0.0, 0.02, 0.2, 2.0))
    exposure = np.array(front.exposure_km_per_10k_km)
    assert np.all(np.diff(exposure) <= 1e-9)
    assert exposure[0] > exposure[-1]  # the window is priced: the sweep moves the optimum
    at_price = front.prices_eur_per_km.index(0.02)
    d, e = front.diameter_mm_per_10k_km[at_price], exposure[at_price]
    assert front.marks["optimum"] == (d, e)
    for name in ("routine", "rule"):
        x, y = front.marks[name]
        assert not (x < d - 1e-9 and y < e - 1e-9), name

    from wheelmaint.plots import plot_pareto_front

    png = tmp_path / "pareto.png"
    plot_pareto_front([front], png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
