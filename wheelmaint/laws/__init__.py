"""Physics laws of the contact, as scalar functions (compiled with numba, callable from Python).

- :mod:`.creep`: longitudinal creep law, eqs. (2)-(3)
- :mod:`.friction`: LuGre lateral friction with the Stribeck curve, eq. (4)
- :mod:`.contact`: vertical wheel-rail force, eq. (5)
- :mod:`.wear`: wear-work model, eqs. (16)-(19)
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_attributes

if TYPE_CHECKING:
    from .contact import vertical_contact_force
    from .creep import longitudinal_friction_coefficient, longitudinal_friction_slope
    from .friction import lugre_bristle_rate, lugre_force, stribeck_friction_coefficient, stribeck_friction_slope
    from .wear import wear_depth_per_passage, wear_work_density

#: Each law's module, imported on first use (PEP 562): importing a law's name (:mod:`.names`) loads no numba.
_MODULES = {
    "vertical_contact_force": ".contact",
    "longitudinal_friction_coefficient": ".creep",
    "longitudinal_friction_slope": ".creep",
    "lugre_bristle_rate": ".friction",
    "lugre_force": ".friction",
    "stribeck_friction_coefficient": ".friction",
    "stribeck_friction_slope": ".friction",
    "wear_depth_per_passage": ".wear",
    "wear_work_density": ".wear",
}


__getattr__ = lazy_attributes(__name__, __package__, _MODULES)


__all__ = [
    "vertical_contact_force",
    "longitudinal_friction_coefficient",
    "longitudinal_friction_slope",
    "lugre_bristle_rate",
    "lugre_force",
    "stribeck_friction_coefficient",
    "stribeck_friction_slope",
    "wear_depth_per_passage",
    "wear_work_density",
]
