"""Write the bad-input corpus (run from the repository root: python tests/corpus/make_corpus.py).

Each file is one way a depot's input can be wrong. tests/system/test_hardening.py feeds every one to
the command line and expects one line on stderr, exit code 2, no traceback and no report.
"""

from __future__ import annotations

from pathlib import Path

HERE = Path(__file__).resolve().parent
VEHICLE = (HERE.parents[1] / "configs" / "crh3.yaml").read_text()
FLEET = """\
vehicle: crh3
speed_levels_kmh: [300, 250]
wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}
wear: {radius_loss_mm_per_10k_km: 0.05}
wheelsets:
  - {id: A-1, diameter_mm: 915.6, speed_kmh: 300, km_since_reprofile: 85000}
  - {id: A-2, diameter_mm: 870.0, speed_kmh: 250}
"""
CSV_FLEET = FLEET.split("wheelsets:")[0] + "wheelsets_csv: CSV\n"
CSV_HEADER = "id,diameter_mm,speed_kmh,km_since_reprofile\n"
BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, "
    f"*{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}, *{chr(97 + i)}]\n"
    for i in range(8)
)


def fleet_cases() -> dict[str, bytes | str]:
    f = FLEET
    return {
        "empty.yaml": "",
        "only-comment.yaml": "# nothing here\n",
        "binary.yaml": bytes(range(256)) * 4,
        "invalid-utf8.yaml": f.encode().replace(b"A-1", b"A-\xff\xfe1"),
        "control-character.yaml": f.replace("A-1", "A-\x071"),
        "syntax-error.yaml": f.replace(
            "wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}", "wheel: {new_diameter_mm: 920"
        ),
        "tab-indent.yaml": f.replace("  - {id: A-2", "\t- {id: A-2"),
        "alias-bomb.yaml": BOMB + f,
        "python-object.yaml": "!!python/object/apply:os.system ['echo pwned']\n",
        "python-tag-in-value.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: !!python/object/apply:os.getcwd []"),
        "list-at-top.yaml": "- 1\n- 2\n",
        "scalar-at-top.yaml": "just text\n",
        "missing-speed-levels.yaml": f.replace("speed_levels_kmh: [300, 250]\n", ""),
        "missing-wear-rate.yaml": f.replace("radius_loss_mm_per_10k_km: 0.05", "km_per_day: 2500"),
        "missing-wheelsets.yaml": f.split("wheelsets:")[0],
        "empty-wheelsets.yaml": f.split("wheelsets:")[0] + "wheelsets: []\n",
        "unknown-top-key.yaml": f.replace("vehicle: crh3", "vehicle: crh3\nspeed_level_kmh: [300]"),
        "unknown-wheelset-field.yaml": f.replace("km_since_reprofile: 85000", "km_since_reprofil: 85000"),
        "wrong-type-levels.yaml": f.replace("[300, 250]", "fast"),
        "wrong-type-wheel.yaml": f.replace("wheel: {new_diameter_mm: 920, limit_diameter_mm: 830}", "wheel: 920"),
        "bool-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: true"),
        "text-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: nine hundred"),
        "list-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: [915]"),
        "nan-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: .nan"),
        "inf-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: .inf"),
        "negative-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: -915.6"),
        "zero-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: 0"),
        "huge-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: " + "9" * 400),
        "zero-speed.yaml": f.replace("speed_kmh: 300, km", "speed_kmh: 0, km"),
        "negative-speed-level.yaml": f.replace("[300, 250]", "[300, -250]"),
        "nan-speed-level.yaml": f.replace("[300, 250]", "[300, .nan]"),
        "speed-not-a-level.yaml": f.replace("speed_kmh: 300, km", "speed_kmh: 280, km"),
        "negative-km.yaml": f.replace("km_since_reprofile: 85000", "km_since_reprofile: -5"),
        "duplicate-id.yaml": f.replace("id: A-2", "id: A-1"),
        "empty-id.yaml": f.replace("id: A-2", "id: ''"),
        "missing-id.yaml": f.replace("id: A-2, ", ""),
        "limit-above-new.yaml": f.replace("limit_diameter_mm: 830", "limit_diameter_mm: 930"),
        "zero-wear-rate.yaml": f.replace("radius_loss_mm_per_10k_km: 0.05", "radius_loss_mm_per_10k_km: 0"),
        "bad-date.yaml": f.replace("0.05}", "0.05, start_date: 2026-02-30}"),
        "moved-key.yaml": f.replace("0.05}", "0.05, reprofile_cut_mm: 1.0}"),
        "implausible-fixed-frequency.yaml": "fixed_frequency_hz: 5000\n" + f,
        "implausible-sd.yaml": "fixed_frequency_hz: {value: 586, sd_hz: 900}\n" + f,
        "implausible-speed-level.yaml": f.replace("[300, 250]", "[300, 900]"),
        "implausible-diameter.yaml": f.replace("diameter_mm: 915.6", "diameter_mm: 5000"),
        "implausible-wear-rate.yaml": f.replace("radius_loss_mm_per_10k_km: 0.05", "radius_loss_mm_per_10k_km: 5"),
        "implausible-turning-cut.yaml": f + "turning: {cut_mm: 90}\n",
        "implausible-horizon.yaml": f + "planning: {horizon_km: 10}\n",
        "duplicate-key.yaml": f.replace("vehicle: crh3", "vehicle: crh3\nvehicle: crh3"),
        "dev-zero.yaml": CSV_FLEET.replace("CSV", "/dev/zero"),
        "bad-id-pattern.yaml": f + "structure: {id_pattern: '(?P<trainset>[A-Z'}\n",
        "id-not-matching-pattern.yaml": f + "structure: {id_pattern: '(?P<trainset>X[0-9])-(?P<car>[0-9])'}\n",
        "turning-unknown-trainset.yaml": f + "turning: {next_km: {T9: 1000}}\n",
        "speed-profile-not-a-level.yaml": f + "speed_profile: {280: {sd_kmh: 1}}\n",
        "speed-profile-two-kinds.yaml": f + "speed_profile: {300: {sd_kmh: 1, uniform_kmh: 2}}\n",
        "bad-wear-law.yaml": f.replace("0.05}", "0.05, law: printed}"),
        "csv-semicolons.yaml": CSV_FLEET.replace("CSV", "wheelsets-semicolons.csv"),
        "bad-fixed-frequency.yaml": "fixed_frequency_hz: -586\n" + f,
        "unknown-preset.yaml": f.replace("vehicle: crh3", "vehicle: crh33"),
        "missing-vehicle-file.yaml": f.replace("vehicle: crh3", "vehicle: nowhere.yaml"),
        "bad-vehicle-file.yaml": f.replace("vehicle: crh3", "vehicle: vehicle-negative-mass.yaml"),
        "missing-csv.yaml": CSV_FLEET.replace("CSV", "no-such.csv"),
        "csv-bad-number.yaml": CSV_FLEET.replace("CSV", "wheelsets-bad-number.csv"),
        "csv-unknown-column.yaml": CSV_FLEET.replace("CSV", "wheelsets-unknown-column.csv"),
        "csv-missing-column.yaml": CSV_FLEET.replace("CSV", "wheelsets-missing-column.csv"),
        "csv-duplicate-id.yaml": CSV_FLEET.replace("CSV", "wheelsets-duplicate-id.csv"),
        "csv-empty.yaml": CSV_FLEET.replace("CSV", "wheelsets-empty.csv"),
        "csv-binary.yaml": CSV_FLEET.replace("CSV", "wheelsets-binary.csv"),
        "csv-is-directory.yaml": CSV_FLEET.replace("CSV", "."),
    }


def vehicle_cases() -> dict[str, bytes | str]:
    v = VEHICLE
    return {
        "vehicle-negative-mass.yaml": v.replace("{value: 1627.0,", "{value: -1627,"),
        "vehicle-zero-stiffness.yaml": v.replace(
            "lateral_stiffness_MN_per_m: {value: 22069.44,", "lateral_stiffness_MN_per_m: {value: 0,"
        ),
        "vehicle-yaw-out-of-range.yaml": v.replace("yaw_angle_deg: {value: 0.2491609,", "yaw_angle_deg: {value: 7,"),
        "vehicle-nan.yaml": v.replace("{value: 80.0,", "{value: .nan,"),
        "vehicle-text-value.yaml": v.replace("{value: 80.0,", "{value: eighty,"),
        "vehicle-unknown-key.yaml": v.replace("  wheel_load_kN:", "  wheel_lod_kN:"),
        "vehicle-missing-key.yaml": "\n".join(line for line in v.splitlines() if "wheel_load_kN" not in line) + "\n",
        "vehicle-friction-inverted.yaml": v.replace(
            "sliding_friction: {value: 0.25,", "sliding_friction: {value: 0.9,"
        ),
        "vehicle-python-tag.yaml": v.replace("{value: 80.0,", "{value: !!python/name:os.system ,"),
        "vehicle-not-a-mapping.yaml": "[1, 2, 3]\n",
    }


def csv_files() -> dict[str, bytes | str]:
    return {
        "wheelsets-bad-number.csv": CSV_HEADER + "B-1,900,300,0\nB-2,nine hundred,300,0\n",
        "wheelsets-unknown-column.csv": "id,diameter,speed_kmh\nB-1,900,300\n",
        "wheelsets-missing-column.csv": "id,diameter_mm\nB-1,900\n",
        "wheelsets-duplicate-id.csv": CSV_HEADER + "B-1,900,300,0\nB-1,901,300,0\n",
        "wheelsets-empty.csv": "",
        "wheelsets-binary.csv": bytes(range(256)),
        "wheelsets-semicolons.csv": "id;diameter_mm;speed_kmh\nB-1;900,5;300\n",
    }


def write_all() -> None:
    for folder, cases in (("fleet", fleet_cases()), ("vehicle", vehicle_cases()), ("fleet", csv_files())):
        target = HERE / folder
        target.mkdir(exist_ok=True)
        for name, content in cases.items():
            data = content if isinstance(content, bytes) else content.encode("utf-8")
            (target / name).write_bytes(data)
    # the fleet that names a bad vehicle file finds it beside itself
    (HERE / "fleet" / "vehicle-negative-mass.yaml").write_text(vehicle_cases()["vehicle-negative-mass.yaml"])


if __name__ == "__main__":
    write_all()
