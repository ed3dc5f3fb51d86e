"""The planning defaults, in one place: the fleet file, ``wheelmaint plan`` and ``wheelmaint windows``
all read them from here, so a window table means the same thing whichever command wrote it.

Each value is a modelling choice the paper does not make; ``docs/decisions.md`` gives the reasons.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "RiskThresholds",
    "TURNING_INTERVAL_KM",
    "ROUTINE_CUT_MM",
    "BOGIE_DIFFERENCE_MM",
    "CAR_DIFFERENCE_MM",
    "UNSCHEDULED_WINDOW_KM",
    "LATHE_WHEELSETS_PER_VISIT",
    "VISIT_EQUIVALENT_MM",
    "HIGH_PROBABILITY",
    "F2_MODEL_UNCERTAINTY",
    "MEASURED_POLYGON_DB",
    "CAMPAIGN_SD_HZ",
    "mid_life_diameter_mm",
    "NEW_DIAMETER_MM",
    "LIMIT_DIAMETER_MM",
    "RADIUS_LOSS_MM_PER_10K_KM",
    "SPEED_VARIATION_KMH",
    "HORIZON_KM",
    "REPROFILE_MARGIN_MM",
]

#: Wheel life of the CRH3 (Table 1 of the paper gives 920 mm new; 830 mm is the worn limit of this
#: wheel type).
NEW_DIAMETER_MM = 920.0
LIMIT_DIAMETER_MM = 830.0
#: Natural tread wear: radius lost per 10,000 km (Chinese high-speed lines: about 0.03-0.06).
RADIUS_LOSS_MM_PER_10K_KM = 0.05
#: How closely a train holds its speed level, as a uniform +- band [km/h]. The default is the paper's
#: constant speed; a fleet file states its own (the example: +-1 km/h, what constant-speed control holds).
SPEED_VARIATION_KMH = 0.0
#: How far ahead the plan looks [km] (about 40 days at 2,500 km/day).
HORIZON_KM = 100_000.0
#: Diameter kept between a window's lower edge and the turned diameter [mm].
REPROFILE_MARGIN_MM = 0.2
#: Routine turning interval [km]: EMUs of this class are turned every 150,000-250,000 km; the
#: middle of that range is the default.
TURNING_INTERVAL_KM = 200_000.0
#: Diameter a routine turning removes [mm]: restoring the tread and flange profile of a CRH-class
#: wheel takes about 2-5 mm of diameter (assumption, middle of the range; set your depot's figure).
ROUTINE_CUT_MM = 3.0
#: Largest diameter differences after a turning within a bogie and within a car [mm]: assumed turning
#: targets of the order Chinese EMU depots hold (override with turning.*_difference_mm).
BOGIE_DIFFERENCE_MM = 2.0
CAR_DIFFERENCE_MM = 4.0
#: How long before the last safe km an unscheduled turning may be done [km] (about 8 days at
#: 2,500 km/day): the range a planner needs to find lathe time.
UNSCHEDULED_WINDOW_KM = 20_000.0
#: The most wheelsets one lathe shift of an off-schedule visit turns or replaces: an underfloor wheel
#: lathe turns a wheelset in about 30 minutes, so 16 is one 8-hour night shift (assumption; set your
#: depot's figure with turning.lathe_wheelsets_per_visit). A visit with more due work keeps the
#: trainset at the depot over consecutive shifts (it runs no km between them).
LATHE_WHEELSETS_PER_VISIT = 16
#: What the level choice counts one off-routine lathe visit as, in mm of wheel diameter: one routine
#: cut (assumption: a visit takes the trainset out of service about as long as it takes to turn one
#: more wheelset; set with turning.visit_equivalent_mm).
VISIT_EQUIVALENT_MM = 3.0
#: The probability of high-risk growth from which the plan acts (risk.high_probability).
HIGH_PROBABILITY = 0.2
#: Uncertainty of the model's f2 when no measurement constrains it, as a fraction of f2 (a standard
#: deviation): the paper's own figures imply 586.2 and 579.7 Hz, 1.1 % apart.
F2_MODEL_UNCERTAINTY = 0.01
#: How well a roundness campaign of about 300 wheelsets pins f2 (a standard deviation) [Hz]: the fits
#: of the synthetic campaign data/example-measurements.csv give 90 % intervals of +-0.09 Hz.
CAMPAIGN_SD_HZ = 0.1
#: A measured polygon of this amplitude or more [dB re 1 um] is flagged whatever the model says
#: (20 dB = 10 um, a polygon a depot would act on).
MEASURED_POLYGON_DB = 20.0


@dataclass(frozen=True)
class RiskThresholds:
    """Growth thresholds [e-folds per mm of radial wear] and the reference polygon for um rates.

    high_efolds_per_mm: a polygon grows at least this fast (default 2/mm: it doubles within
        0.35 mm of radial wear, about 70,000 km at 0.05 mm/10,000 km).
    medium_efolds_per_mm: it grows at all (default 0); a window is where growth exceeds this.
        Below it the risk is low: the contact wears the polygon away, or there is no
        self-excited vibration.
    reference_polygon_um: amplitude whose growth rate is stated in um per 10,000 km [um].
    high_probability: the plan acts where the probability of high-risk growth reaches this [-].
    measured_polygon_db: a measured polygon at or above this is flagged [dB re 1 um].
    wear_law_weights: weights over the wear laws for the probabilities (None: the fleet's law only).
    lateral_reading_weights: weights over readings of the lateral modal mass, keyed by the name of
        each reading's parameter set (the fleet's own vehicle among them; None: that one only).
    """

    high_efolds_per_mm: float = 2.0
    medium_efolds_per_mm: float = 0.0
    reference_polygon_um: float = 1.0
    high_probability: float = HIGH_PROBABILITY
    measured_polygon_db: float = MEASURED_POLYGON_DB
    wear_law_weights: dict[str, float] | None = None
    lateral_reading_weights: dict[str, float] | None = None


def mid_life_diameter_mm(new_diameter_mm: float, limit_diameter_mm: float) -> float:
    """The middle of the wheel life [mm]: where a plan's growth curves are measured (their reference
    diameter) and where a window's sensitivity to f2 is quoted."""
    return 0.5 * (new_diameter_mm + limit_diameter_mm)
