"""What a plan's decisions cost, in money: the prices a depot states, with defaults that can be argued.

Every price has a unit in its name. The defaults are orders of magnitude for a high-speed fleet in
euro, to be replaced by the depot's own figures (docs/decisions.md, "Costs of a plan", gives the
reasoning behind each):

- ``lathe_visit_eur``: one trainset at the underfloor lathe off its schedule (shunting, a shift of
  lathe crew, the train out of service for part of a day);
- ``wheelset_turning_eur``: each wheelset turned (lathe time and labour);
- ``diameter_eur_per_mm``: each mm of wheel diameter used up, by turning, natural wear or scrapped at
  replacement: the price of a wheel pair over its usable diameter (new to worn-out limit);
- ``replacement_eur``: fitting a new wheelset (pressing, handling, the visit), the wheels' material
  being priced per mm;
- ``polygon_eur_per_km``: each wheelset-km run with a polygon above ``polygon_exposure_um``
  (vibration, rail and fastener damage, bogie fatigue, ride);
- ``polygon_hard_limit_um``: a polygon this large forces an unscheduled turning (a lathe visit and a
  turning, with the routine cut);
- ``level_change_eur``: running a trainset at another level than the one it is planned at (a roster
  change), per trainset.

The wheel's own life is priced per km (:func:`~wheelmaint.planning.optimal.solve_life_policy`): the
wheel pair's price ``diameter_eur_per_mm * (new - limit)`` is spent over every life whatever the
policy, so what a policy changes is how many km that life lasts and what it costs on the way.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from typing import Any

__all__ = ["Costs", "COST_UNITS"]


def _price(default: float, unit: str) -> Any:
    """A field of :class:`Costs`: its default and its unit (the field's ``metadata["unit"]``, :data:`COST_UNITS`)."""
    return field(default=default, metadata={"unit": unit})


@dataclass(frozen=True)
class Costs:
    """The prices of a plan's decisions (see the module docstring for what each covers).

    Defaults: a wheel pair of about EUR 8,000 over 90 mm of usable diameter (EUR 90/mm); an hour of
    underfloor lathe with crew per wheelset (EUR 250); a shift of lathe, shunting and the train out of
    service for an off-schedule visit (EUR 3,000); EUR 2,000 to press on and fit a new wheelset;
    a polygon above 10 um (20 dB re 1 um, the amplitude a depot acts on) priced at EUR 0.02 per
    wheelset-km, four times the wheel's own cost per km (about EUR 0.005); 30 um forces a turning.
    The polygon price is a valuation, not a market figure: ``bench/policies.py`` and the plan's Pareto
    figure show what each value of it buys.
    """

    lathe_visit_eur: float = _price(3000.0, "EUR per off-schedule visit of a trainset")
    wheelset_turning_eur: float = _price(250.0, "EUR per wheelset turned")
    diameter_eur_per_mm: float = _price(90.0, "EUR per mm of wheel diameter used up")
    replacement_eur: float = _price(2000.0, "EUR per wheelset replaced (fitting; wheels priced per mm)")
    polygon_eur_per_km: float = _price(0.02, "EUR per wheelset-km above polygon_exposure_um")
    polygon_exposure_um: float = _price(10.0, "um, polygon amplitude above which running costs polygon_eur_per_km")
    polygon_hard_limit_um: float = _price(30.0, "um, polygon amplitude that forces an unscheduled turning")
    level_change_eur: float = _price(0.0, "EUR per trainset run at another level than planned")

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not value >= 0.0:  # NaN fails too
                raise ValueError(f"{f.name} must be >= 0, got {value}")
        if self.polygon_hard_limit_um <= self.polygon_exposure_um:
            raise ValueError(
                f"polygon_hard_limit_um ({self.polygon_hard_limit_um}) must exceed polygon_exposure_um "
                f"({self.polygon_exposure_um})"
            )

    def forced_turning_eur(self, cut_mm: float) -> float:
        """What a polygon at ``polygon_hard_limit_um`` costs when it forces a turning [EUR]: a visit, a
        turning, and the routine cut ``cut_mm`` of diameter."""
        return self.lathe_visit_eur + self.wheelset_turning_eur + cut_mm * self.diameter_eur_per_mm

    def with_polygon_price(self, eur_per_km: float) -> Costs:
        """The same prices with another price of polygon exposure (for the Pareto sweep)."""
        return Costs(**{**asdict(self), "polygon_eur_per_km": float(eur_per_km)})


#: The unit of each price, for tables and the fleet file's documentation (from the fields of :class:`Costs`).
COST_UNITS: dict[str, str] = {f.name: f.metadata["unit"] for f in fields(Costs)}
