"""Rebuild the shipped atlases (issue 26, round 7): one command, the way they were made.

Each preset atlas is rebuilt on its own grid (the speeds, laws, families, detunings and reference
diameter its file states) at the default ``GrowthSettings`` (docs/decisions.md, "Issue 26, round 7"):
``wheelmaint/presets/crh3-atlas.sqlite`` by ``wheelmaint atlas build --method fast`` (the linear-response
solver, ``wheelmaint.wear.fastgrowth``, wherever it linearises; the wear runs inside its fallback band),
``crh3-modal-atlas.sqlite`` by ``--method time-domain`` (``METHODS``: the fast solver's band is not
valid for that reading). The build records the fingerprint. Then the CRH3 atlas is judged against the
converged time-domain reference file (``bench/growth-reference.csv``, wear runs only;
``bench/validate_fastgrowth.py --reference-file``), every atlas against the file it replaces, and the
verdicts are written into its metadata (``validation``, ``rebuilt_by``). Each file is built beside the
preset (a rerun resumes it) and moved into place only when complete.

Run from the project root: ``.venv/bin/python bench/shipped_atlases.py`` (both; ``--only crh3`` or
``--only crh3-modal``; ``--workers 2``; ``--build-only`` leaves the built file beside the preset). Its
cost is in bench/README.md ("Issue 26, round 7: the shipped atlas").
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sqlite3
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PRESETS = ROOT / "wheelmaint" / "presets"
ATLASES = {"crh3": PRESETS / "crh3-atlas.sqlite", "crh3-modal": PRESETS / "crh3-modal-atlas.sqlite"}
#: How each is built. The modal reading (325 kg) is built by wear runs: next to the integer its
#: linearisation is far from the converged wear runs well outside the fast solver's fallback band, which
#: was validated for CRH3's reading only (250 km/h, paper law, n - m = +0.005: 337 e-folds/mm against 39.5;
#: +0.01: 118 against 101; docs/decisions.md, "Issue 26, round 7"), while its wear runs at the default
#: settings are within 12 % of a quarter of the step there.
METHODS = {"crh3": "fast", "crh3-modal": "time-domain"}
#: the vehicle the reference file holds
REFERENCE_VEHICLE = "crh3"


def _grid(path: Path) -> dict:
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as connection:
        return json.loads(connection.execute("SELECT value FROM meta WHERE key = 'grid'").fetchone()[0])


def validation(path: Path) -> dict:
    """The atlas at ``path`` against the reference file: what goes into its metadata."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import convergence
    import validate_fastgrowth

    table = validate_fastgrowth.against_reference_file([path], with_fast=False)  # the atlas's column only
    name = path.stem
    near = table["detuning"].abs() < validate_fastgrowth.RESOLVED_DETUNING
    difference = (table[name] - table["reference_efolds_per_mm"]).abs()
    worst = table.loc[difference.idxmax()]
    return {
        "against": "bench/growth-reference.csv",
        "reference_sha256": hashlib.sha256(convergence.REFERENCE_FILE.read_bytes()).hexdigest(),
        "by": "bench/validate_fastgrowth.py --reference-file",
        "tolerance": "10 % or 0.3 e-folds/mm at |k n - m| >= 0.01, 20 % or 0.3 inside; "
        "risk class at 0 and 2 e-folds/mm",
        "points": len(table),
        "within": int(table[f"{name}_within"].sum()),
        "within_far": f"{int(table[~near][f'{name}_within'].sum())}/{int((~near).sum())}",
        "within_near": f"{int(table[near][f'{name}_within'].sum())}/{int(near.sum())}",
        "same_risk_class": int(table[f"{name}_class"].sum()),
        "largest_difference_efolds_per_mm": round(float(difference.max()), 3),
        "largest_at": {
            "speed_kmh": float(worst["speed_kmh"]),
            "wear_law": str(worst["wear_law"]),
            "family": int(worst["family"]),
            "coincident": bool(worst["coincident"]),
            "detuning": round(float(worst["detuning"]), 5),
            "reference_efolds_per_mm": round(float(worst["reference_efolds_per_mm"]), 3),
        },
    }


def against_previous(new: Path, previous: Path) -> dict:
    """The rebuilt atlas against the file it replaces, point by point (in-band, resolved points): how
    many agree within the tolerance of the reference file's comparison, by |k n - m|, and the largest
    difference. No model run: it says how far the rebuild moved the figures, not which is right."""
    import numpy as np
    import pandas as pd

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import validate_fastgrowth

    def read(path: Path) -> pd.DataFrame:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as connection:
            return pd.read_sql_query("SELECT * FROM growth WHERE in_band = 1 AND resolved = 1", connection)

    key = ["speed_kmh", "wear_law", "family", "coincident", "nominal_detuning"]
    both = read(new).merge(read(previous), on=key, suffixes=("", "_previous"))
    g, old = both["efolds_per_mm"].to_numpy(), both["efolds_per_mm_previous"].to_numpy()
    near = np.abs(both["detuning"].to_numpy()) < validate_fastgrowth.RESOLVED_DETUNING
    allowed = np.where(near, validate_fastgrowth.tolerance(old, validate_fastgrowth.BAND_TOLERANCE),
                       validate_fastgrowth.tolerance(old))  # fmt: skip
    within = np.abs(g - old) <= allowed
    worst = both.loc[int(np.argmax(np.abs(g - old)))]
    return {
        "previous_sha256": hashlib.sha256(previous.read_bytes()).hexdigest(),
        "points": len(both),
        "within_far": f"{int(within[~near].sum())}/{int((~near).sum())}",
        "within_near": f"{int(within[near].sum())}/{int(near.sum())}",
        "largest_difference_efolds_per_mm": round(float(np.abs(g - old).max()), 3),
        "largest_at": {k: (v.item() if hasattr(v, "item") else v) for k, v in worst[key].items()},
    }


def rebuild(name: str, workers: int, build_only: bool = False) -> None:
    """Build the preset atlas ``name`` anew beside it, judge it, record the verdict, move it into place
    (``build_only``: leave the built file beside the preset; a rerun resumes it and goes on)."""
    from wheelmaint.atlas.build import build_atlas
    from wheelmaint.atlas.database import _connect, _write_meta
    from wheelmaint.parameters import load_vehicle

    target = ATLASES[name]
    grid = _grid(target)
    scratch = target.with_name(f".{target.stem}.rebuild.sqlite")
    started = time.perf_counter()
    build_atlas(
        load_vehicle(name),
        scratch,
        grid["speeds_kmh"],
        wear_laws=grid["wear_laws"],
        families=grid["families"],
        detunings=grid["detunings"],
        reference_diameter_mm=grid["reference_diameter_mm"],
        workers=workers,
        method=METHODS[name],
        progress=lambda done, total: print(f"\r{name}: {done}/{total}", end="", file=sys.stderr, flush=True),
    )
    print(f"\n{name}: built in {time.perf_counter() - started:.0f} s wall", file=sys.stderr)
    if build_only:
        return
    verdict = (
        validation(scratch)
        if name == REFERENCE_VEHICLE
        else {"against": None, "note": "the reference file holds CRH3 only: this vehicle's atlas is not judged here"}
    )
    command = f"bench/shipped_atlases.py --only {name}"
    verdict["against_the_atlas_it_replaced"] = against_previous(scratch, target)
    with _connect(scratch) as connection:
        _write_meta(connection, {"validation": verdict, "rebuilt_by": command})
        connection.commit()
    os.chmod(scratch, 0o644)  # the fingerprint's atomic copy is made private
    os.replace(scratch, target)
    print(json.dumps(verdict, indent=1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--only", choices=sorted(ATLASES), action="append", help="one atlas (default both)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--build-only", action="store_true", help="build beside the preset; judge and move later")
    args = parser.parse_args()
    for name in args.only or sorted(ATLASES):
        rebuild(name, args.workers, args.build_only)


if __name__ == "__main__":
    main()
