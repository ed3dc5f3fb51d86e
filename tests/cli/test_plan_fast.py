"""`wheelmaint plan ... --atlas fast` end to end (issue 26): a short fleet planned from the
linear-response solver through the console entry point, against the same fleet planned from the
shipped atlas, and the fleet key ``atlas: fast`` giving the same plan as the option."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from wheelmaint.cli.app import main

FLEET = """\
vehicle: crh3
speed_levels_kmh: [300]
speed_variation_kmh: 0.1
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05, km_per_day: 2500, start_date: 2026-12-01}
turning: {cut_mm: 1.0}
wheelsets:
  - {id: A-1, diameter_mm: 917.6, speed_kmh: 300, km_since_reprofile: 85000}
  - {id: A-2, diameter_mm: 905.0, speed_kmh: 300, km_since_reprofile: 1000}
  - {id: A-3, diameter_mm: 871.3, speed_kmh: 300, km_since_reprofile: 40000}
  - {id: A-4, diameter_mm: 842.0, speed_kmh: 300, km_since_reprofile: 20000}
"""


def plan(capsys, fleet, out, *extra):
    with pytest.raises(SystemExit) as info:
        main(["plan", str(fleet), "--out", str(out), "--outputs", "csv", "--json", *extra])
    stdout, stderr = capsys.readouterr()
    assert info.value.code == 0, stderr
    return json.loads(stdout), pd.read_csv(out / "risk.csv")


@pytest.mark.integration
@pytest.mark.slow
def test_plan_with_the_fast_solver_matches_the_shipped_atlas_and_the_fleet_key(capsys, tmp_path):
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text(FLEET)
    _, shipped = plan(capsys, fleet, tmp_path / "shipped", "--atlas", "shipped")
    payload, fast = plan(capsys, fleet, tmp_path / "fast", "--atlas", "fast")
    assert "linear-response solver" in json.dumps(payload)  # the report says where its curves came from
    assert list(fast["wheelset_id"]) == list(shipped["wheelset_id"])
    # the risk class and the growth at the model's f2 agree with the atlas of wear runs
    assert list(fast["risk"]) == list(shipped["risk"])
    for column in ("growth_family1_efolds_per_mm", "growth_family2_efolds_per_mm", "growth_family3_efolds_per_mm"):
        assert fast[column].to_numpy() == pytest.approx(shipped[column].to_numpy(), abs=0.3)
    # the fleet key does what the option does (the near-integer wear runs now come from the cache)
    fleet.write_text("atlas: fast\n" + FLEET)
    _, keyed = plan(capsys, fleet, tmp_path / "keyed")
    pd.testing.assert_frame_equal(keyed, fast)
