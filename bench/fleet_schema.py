"""How to declare the fleet schema: wheelmaint's key table, pydantic v2 or msgspec, side by side.

The same rules (the sections wheel, wear, turning, planning, risk, the levels and the 192 inline
wheelsets of configs/fleet-example.yaml: types, signs, plausible ranges, closed key sets) are written
three ways. Each is measured on

(a) import + validation of the example fleet in a fresh process: the time from after the YAML is read
    (with wheelmaint's line-recording reader, which all three need for file:line messages) to the end of
    the validation, so it holds the mechanism's import, the declaration of the rules and the validation;
    best of 5 fresh processes (timed inside each, so the interpreter's start does not blur it);
(b) the error message of five typical mistakes, and whether the line of the YAML survives.

Run from the project root (pydantic ships with typer; msgspec: ``pip install msgspec``, skipped if
missing)::

    .venv/bin/python bench/fleet_schema.py
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FLEET = ROOT / "configs" / "fleet-example.yaml"

READ = """
import sys
import wheelmaint.io.csvread, wheelmaint.laws.wear  # what every mechanism's table names (dialects, wear laws)
from wheelmaint.io.yamlio import load_yaml
doc = load_yaml(__import__("pathlib").Path(sys.argv[1]), what="fleet file")
data = doc.data
import time
t0 = time.perf_counter()
"""

TABLE = (
    READ
    + """
from wheelmaint.errors import InputError
from wheelmaint.fleet.schema import FLEET_KEYS, WHEELSET_FIELDS, read_section
try:
    values = read_section(doc, data, FLEET_KEYS)
    for i, row in enumerate(data["wheelsets"]):
        read_section(doc, row, WHEELSET_FIELDS, "wheelsets", i)
except InputError as exc:
    print(exc)
print(f"TIME {time.perf_counter() - t0}")
"""
)

PYDANTIC = (
    READ
    + """
from typing import Annotated, Any, Literal
import datetime as dt
from pydantic import BaseModel, ConfigDict, Field, ValidationError

class Closed(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)

Diameter = Annotated[float, Field(ge=300, le=1500)]
class Wheel(Closed):
    new_diameter_mm: Diameter = 920.0
    limit_diameter_mm: Diameter = 830.0
class Wear(Closed):
    radius_loss_mm_per_10k_km: Annotated[float, Field(ge=0.001, le=1.0)]
    km_per_day: Annotated[float, Field(ge=1, le=10_000)] | None = None
    start_date: dt.date | None = None
    law: Literal["paper", "energy"] = "paper"
class Turning(Closed):
    interval_km: Annotated[float, Field(ge=5_000, le=2_000_000)] = 200_000.0
    cut_mm: Annotated[float, Field(ge=0.1, le=30)] = 3.0
    next_km: dict[str, Annotated[float, Field(ge=0)]] = {}
    next_date: dict[str, dt.date] = {}
    bogie_difference_mm: Annotated[float, Field(ge=0, le=50)] = 2.0
    car_difference_mm: Annotated[float, Field(ge=0, le=50)] = 4.0
    unscheduled_window_km: Annotated[float, Field(gt=0)] = 20_000.0
    lathe_wheelsets_per_visit: Annotated[int, Field(ge=1, le=10_000)] = 16
    visit_equivalent_mm: Annotated[float, Field(ge=0, le=50)] = 3.0
class Structure(Closed):
    id_pattern: str | None = None
    axles_per_bogie: Annotated[int, Field(ge=1, le=100)] = 2
class Risk(Closed):
    high_efolds_per_mm: float = 2.0
    medium_efolds_per_mm: float = 0.0
    reference_polygon_um: Annotated[float, Field(gt=0)] = 1.0
    high_probability: Annotated[float, Field(gt=0, le=1)] = 0.2
    measured_polygon_db: float = 20.0
    wear_law_weights: dict[Literal["paper", "energy"], Annotated[float, Field(ge=0)]] | None = None
class Planning(Closed):
    horizon_km: Annotated[float, Field(ge=1_000, le=5_000_000)] = 100_000.0
    reprofile_margin_mm: Annotated[float, Field(ge=0)] = 0.2
class Wheelset(BaseModel):
    model_config = ConfigDict(extra="allow", strict=True)
    id: str
    diameter_mm: Diameter
    speed_kmh: Annotated[float, Field(ge=20, le=450)]
    km_since_reprofile: Annotated[float, Field(ge=0, le=5_000_000)] | None = None
class Fleet(Closed):
    vehicle: str = "crh3"
    speed_levels_kmh: Annotated[list[Annotated[float, Field(ge=20, le=450)]], Field(min_length=1)]
    speed_variation_kmh: Annotated[float, Field(ge=0, le=30)] = 0.0
    wheel: Wheel
    wear: Wear
    turning: Turning = Turning()
    structure: Structure = Structure()
    risk: Risk = Risk()
    planning: Planning = Planning()
    wheelsets: list[Wheelset]
try:
    Fleet.model_validate(data)
except ValidationError as exc:
    e = exc.errors()[0]
    print(f"{doc.where(*e['loc'])}: {'.'.join(map(str, e['loc']))}: {e['msg']}  [raw: {str(exc).splitlines()[1:3]}]")
print(f"TIME {time.perf_counter() - t0}")
"""
)

MSGSPEC = (
    READ
    + """
from typing import Annotated, Literal
import datetime as dt
import msgspec
from msgspec import Meta, Struct

class Closed(Struct, forbid_unknown_fields=True):
    pass
Diameter = Annotated[float, Meta(ge=300, le=1500)]
class Wheel(Closed):
    new_diameter_mm: Diameter = 920.0
    limit_diameter_mm: Diameter = 830.0
class Wear(Closed):
    radius_loss_mm_per_10k_km: Annotated[float, Meta(ge=0.001, le=1.0)]
    km_per_day: Annotated[float, Meta(ge=1, le=10_000)] | None = None
    start_date: dt.date | None = None
    law: Literal["paper", "energy"] = "paper"
class Turning(Closed):
    interval_km: Annotated[float, Meta(ge=5_000, le=2_000_000)] = 200_000.0
    cut_mm: Annotated[float, Meta(ge=0.1, le=30)] = 3.0
    next_km: dict[str, Annotated[float, Meta(ge=0)]] = {}
    next_date: dict[str, dt.date] = {}
    bogie_difference_mm: Annotated[float, Meta(ge=0, le=50)] = 2.0
    car_difference_mm: Annotated[float, Meta(ge=0, le=50)] = 4.0
    unscheduled_window_km: Annotated[float, Meta(gt=0)] = 20_000.0
    lathe_wheelsets_per_visit: Annotated[int, Meta(ge=1, le=10_000)] = 16
    visit_equivalent_mm: Annotated[float, Meta(ge=0, le=50)] = 3.0
class Structure(Closed):
    id_pattern: str | None = None
    axles_per_bogie: Annotated[int, Meta(ge=1, le=100)] = 2
class Risk(Closed):
    high_efolds_per_mm: float = 2.0
    medium_efolds_per_mm: float = 0.0
    reference_polygon_um: Annotated[float, Meta(gt=0)] = 1.0
    high_probability: Annotated[float, Meta(gt=0, le=1)] = 0.2
    measured_polygon_db: float = 20.0
    wear_law_weights: dict[Literal["paper", "energy"], Annotated[float, Meta(ge=0)]] | None = None
class Planning(Closed):
    horizon_km: Annotated[float, Meta(ge=1_000, le=5_000_000)] = 100_000.0
    reprofile_margin_mm: Annotated[float, Meta(ge=0)] = 0.2
class Wheelset(Struct):
    id: str
    diameter_mm: Diameter
    speed_kmh: Annotated[float, Meta(ge=20, le=450)]
    km_since_reprofile: Annotated[float, Meta(ge=0, le=5_000_000)] | None = None
    trainset: str | None = None
    car: str | None = None
    bogie: str | None = None
class Fleet(Closed):
    speed_levels_kmh: Annotated[list[Annotated[float, Meta(ge=20, le=450)]], Meta(min_length=1)]
    wheel: Wheel
    wear: Wear
    wheelsets: list[Wheelset]
    vehicle: str = "crh3"
    speed_variation_kmh: Annotated[float, Meta(ge=0, le=30)] = 0.0
    turning: Turning = msgspec.field(default_factory=Turning)
    structure: Structure = msgspec.field(default_factory=Structure)
    risk: Risk = msgspec.field(default_factory=Risk)
    planning: Planning = msgspec.field(default_factory=Planning)
try:
    msgspec.convert(data, Fleet)
except msgspec.ValidationError as exc:
    print(exc)
print(f"TIME {time.perf_counter() - t0}")
"""
)

MECHANISMS = {"table (dataclass metadata)": TABLE, "pydantic v2": PYDANTIC, "msgspec": MSGSPEC}

#: Five typical mistakes: (what, line of the example fleet to find, what to write instead).
MISTAKES = [
    ("wrong type", "wheel: {new_diameter_mm: 920,", "wheel: {new_diameter_mm: 920 mm,"),
    ("out of range", "  cut_mm: 3.0", "  cut_mm: 45.0"),
    ("unknown key, close match", "  interval_km: 200000", "  intervall_km: 200000"),
    ("missing required key", "  radius_loss_mm_per_10k_km: 0.05", "  # radius_loss_mm_per_10k_km: 0.05"),
    ("bad nested value", "diameter_mm: 905.", "diameter_mm: -905."),
]


def run(code: str, path: Path) -> tuple[float, str]:
    """(seconds the mechanism took inside a fresh process, what it printed)."""
    done = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True, text=True, cwd=ROOT)
    lines = (done.stdout + done.stderr).strip().splitlines()
    timed = [float(line.split()[1]) for line in lines if line.startswith("TIME ")]
    return (timed[0] if timed else float("nan")), "\n".join(line for line in lines if not line.startswith("TIME "))


def available(name: str) -> bool:
    module = {"pydantic v2": "pydantic", "msgspec": "msgspec"}.get(name)
    return module is None or subprocess.run([sys.executable, "-c", f"import {module}"]).returncode == 0


def main() -> None:
    import tempfile

    names = [n for n in MECHANISMS if available(n)]
    print(f"(a) import + validation of {FLEET.name} (192 wheelsets) in a fresh process, best of 5")
    times = {}
    for name in names:
        best, output = min(run(MECHANISMS[name], FLEET) for _ in range(5))
        assert output == "", f"{name} refused the example fleet: {output}"
        times[name] = best
    for name in names:
        print(f"  {name:28s} {times[name] * 1000:7.1f} ms  ({times[name] / times[names[0]]:.2f}x the table)")
    text = FLEET.read_text(encoding="utf-8")
    print("\n(b) the first error message of five typical mistakes")
    with tempfile.TemporaryDirectory() as tmp:
        for what, old, new in MISTAKES:
            assert old in text, old
            path = Path(tmp) / "fleet.yaml"
            path.write_text(text.replace(old, new, 1), encoding="utf-8")
            print(f"\n  {what}: {new.strip()!r}")
            for name in names:
                message = run(MECHANISMS[name], path)[1].replace(tmp + "/", "")
                print(textwrap.indent(textwrap.fill(message, 110), f"    {name[:8]:8s} | ").rstrip())


if __name__ == "__main__":
    main()
