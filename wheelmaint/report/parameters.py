"""The parameter set as a table for outputs: every parameter in its YAML unit with its source and effect
(``wheelmaint params``, the manifest-style tables of ``reproduce``)."""

from __future__ import annotations

from ..parameters import PARAMETER_SPECS, VehicleParameters

__all__ = ["parameter_rows"]


def parameter_rows(vehicle: VehicleParameters) -> list[dict]:
    """Every parameter of ``vehicle`` in its YAML unit, with where its value comes from and what it affects."""
    return [
        {
            "key": spec.key,
            "value": vehicle.value_in_yaml_units(spec.key),
            "source": vehicle.provenance.get(spec.key, {}).get("source", "unspecified"),
            "affects": spec.affects,
            "note": vehicle.provenance.get(spec.key, {}).get("note", ""),
        }
        for spec in PARAMETER_SPECS
    ]
