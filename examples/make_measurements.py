"""Generate a synthetic measurement campaign from the model (and data/example-measurements.csv).

Each wheelset gets a random speed level, km since its last reprofiling and diameter at that
reprofiling (within the 920 -> 830 mm life); natural tread wear takes it to the measured diameter.
Its spectrum is the model's: every order starts from lathe roughness (random per order), grows or
is worn away along the wear path by the growth curves at a chosen TRUE f2 (not the model's), with
the saturation, measurement noise and floor, and the diameter's measurement error, of the fit's
observation model
(:class:`wheelmaint.calibration.fitting.ObservationModel`), plus a few spurious peaks (outliers). It is
seeded and deterministic, so the shipped file is exactly what this script writes:

    python examples/make_measurements.py                      # data/example-measurements.csv
    python examples/make_measurements.py --wheelsets 1000 --true-f2-hz 590 --unit um --out /tmp/m.csv
    python examples/make_measurements.py --vehicle crh3-modal --out data/example-measurements-modal.csv

The last is the same campaign (same wheelsets, seed and true f2) made under the other reading of the
lateral modal mass (325 kg instead of 1,627 kg, docs/decisions.md): its growth curves come from the
shipped crh3-modal atlas.

Growth curves come from the growth atlas (``--atlas``: shipped, a file, or none to measure them;
without a shipped atlas "shipped" measures them, with the package's growth settings, which is what
the shipped atlas holds). The shipped file: 300 wheelsets, true f2 581 Hz, speed held to +-1 km/h
(fit it with ``--speed-variation-kmh 1``), amplitudes in dB.
"""

from __future__ import annotations

import argparse
import inspect
import sys
from pathlib import Path

import wheelmaint as wm

#: synthetic_campaign's own defaults (true f2, levels, orders, seed), so the script and the API agree
DEFAULTS = {name: p.default for name, p in inspect.signature(wm.synthetic_campaign).parameters.items()}

OUT = Path(__file__).resolve().parents[1] / "data" / "example-measurements.csv"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=OUT, help="CSV to write (default: %(default)s)")
    parser.add_argument("--vehicle", default="crh3", help="parameter set (preset or vehicle YAML) of the curves")
    parser.add_argument("--wheelsets", type=int, default=300)
    parser.add_argument("--true-f2-hz", type=float, default=DEFAULTS["true_f2_hz"])
    parser.add_argument("--levels-kmh", type=float, nargs="+", default=list(DEFAULTS["levels_kmh"]))
    parser.add_argument("--orders", type=int, default=DEFAULTS["n_orders"], help="orders 1..N in each spectrum")
    parser.add_argument("--seed", type=int, default=DEFAULTS["seed"])
    parser.add_argument("--wear-law", default="paper")
    parser.add_argument("--atlas", default="shipped", help="shipped, none, or an atlas file")
    parser.add_argument("--speed-variation-kmh", type=float, default=1.0, help="uniform +- band about each level")
    parser.add_argument("--noise-sd-db", type=float, default=2.0, help="measurement noise [dB]")
    parser.add_argument("--unit", choices=("db", "um"), default="db")
    parser.add_argument("--csv-dialect", choices=("standard", "eu"), default="standard")
    args = parser.parse_args(argv)
    measurements = wm.synthetic_campaign(
        wm.load_vehicle(args.vehicle),
        wheelsets=args.wheelsets,
        true_f2_hz=args.true_f2_hz,
        levels_kmh=args.levels_kmh,
        n_orders=args.orders,
        seed=args.seed,
        wear_law=args.wear_law,
        atlas=None if args.atlas == "none" else args.atlas,
        profile=wm.SpeedProfile.uniform(args.speed_variation_kmh),
        noise_sd_db=args.noise_sd_db,
    )
    wm.write_measurements(measurements, args.out, unit=args.unit, dialect=args.csv_dialect)
    print(f"wrote {args.out}: {len(measurements)} wheelsets, true f2 {args.true_f2_hz:g} Hz")
    return 0


if __name__ == "__main__":
    sys.exit(main())
