"""`wheelmaint calibrate` reproduces the shipped CRH3 set exactly."""

from __future__ import annotations

from pathlib import Path

import pytest

from wheelmaint.analysis.calibration import CalibrationTargets, calibrate
from wheelmaint.analysis.stability import hopf_band, stability_at
from wheelmaint.parameters import load_vehicle, vehicle_to_yaml_text

SHIPPED = Path(__file__).resolve().parents[2] / "configs" / "crh3.yaml"


@pytest.mark.slow
def test_rerunning_the_calibration_reproduces_the_shipped_file(crh3):
    result = calibrate(crh3)
    assert vehicle_to_yaml_text(result.vehicle) == SHIPPED.read_text()


def test_calibration_to_other_targets(crh3, tmp_path):
    targets = CalibrationTargets(fixed_frequency_hz=560.0, lower_beta=0.8, upper_beta=1.9)
    result = calibrate(crh3, targets)
    band = hopf_band(result.vehicle)
    assert band.lower_beta == pytest.approx(0.8, abs=1e-4)
    assert band.upper_beta == pytest.approx(1.9, abs=1e-4)
    assert stability_at(result.vehicle, band.peak_speed_ms).frequency_hz == pytest.approx(560.0, abs=0.01)
    path = tmp_path / "fleet-vehicle.yaml"
    path.write_text(vehicle_to_yaml_text(result.vehicle))
    assert load_vehicle(path).ky == result.vehicle.ky
