"""Benchmark: load time of plan.html in headless Chromium, the example fleet and a 10,000-wheelset fleet.

* **Fleets.** The shipped example (``configs/fleet-example.yaml``, 192 wheelsets, 6 trainsets), planned
  with ``plan_fleet(fleet)``; and the same fleet with its wheelsets replaced,
  ``dataclasses.replace(fleet, wheelsets=...)``, by 10,000 generated ones: ids ``CR3-NNN-CC-A``
  (313 trainsets of 8 cars x 4 axles, the last one partly filled), trainset / car / bogie columns
  as the fleet loader derives them from the example's ``structure.id_pattern`` (bogie = axles 1-2,
  3-4); per trainset one speed level, one km since turning and one base diameter over 830-920 mm
  with a spread of +-1.5 mm within it; seeded. Planned with ``plan_fleet(fleet, value=False)``.
* Both reports are written with ``write_plan`` (timed: the HTML and the workbook are part of it).
* **Load time.** One Chromium (``/usr/bin/chromium``, headless, the flags of tests/report/test_plan_html.py)
  opens each ``plan.html`` from disk in a fresh page, ``REPEATS`` times, alternating the two
  files; timed from ``page.goto`` until the page's script has run (``html[data-ready]``, set at the
  end of plan.js: the table rendered, the filters filled). The median is reported, and the in-page
  ``performance.now()`` at that point (from navigation start) beside it.
* **Targets**: the example under 1 s; the generated fleet (10,000 wheelsets, or ``--wheelsets N``: issue 23
  asks for 100,000) under 3 s and plan.html under 10 MB. PASS/MISS.

Run: ``.venv/bin/python bench/html.py`` (the first plan on a fresh machine measures the growth curves,
tens of seconds; later runs read them from the cache); ``--wheelsets 100000`` plans 100,000 wheelsets
(a few minutes of planning before the pages are opened); ``--unstructured`` makes the generated fleet
one without trainset structure, ``bench/plan.py``'s part-0 fleet read by ``load_fleet`` (every wheelset its
own trainset: the page's trainset and car filters then hold one id per wheelset; issue 23, round 6).
"""

from __future__ import annotations

import sys
from pathlib import Path

# This file is bench/html.py: its folder, first on sys.path when run as a script, would shadow the
# standard library's html module (which matplotlib and wheelmaint.report.page import).
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import dataclasses  # noqa: E402
import os  # noqa: E402
import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "configs" / "fleet-example.yaml"
CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
N_BIG = 10_000
SEED = 20261201
REPEATS = 5
TARGET_EXAMPLE_S = 1.0
TARGET_BIG_S = 3.0
TARGET_BIG_BYTES = 10 * 1024 * 1024  # 10 MB (MiB)
CARS, AXLES = 8, 4


def big_fleet(base, n: int = N_BIG):
    """``base`` with ``n`` generated wheelsets CR3-NNN-CC-A (module docstring)."""
    rng = np.random.default_rng([SEED, n])
    per_trainset = CARS * AXLES
    trainsets = -(-n // per_trainset)
    levels = np.array(base.speed_levels_kmh, dtype=float)
    base_mm = rng.uniform(831.5, 918.5, trainsets)
    base_km = rng.uniform(0, 190_000, trainsets)
    level = rng.choice(levels, trainsets)
    i = np.arange(n)
    t, car, axle = i // per_trainset, (i % per_trainset) // AXLES + 1, i % AXLES + 1
    names = np.array([f"CR3-{k + 1:03d}" for k in range(trainsets)])[t]
    cars = [f"{a}/{c:02d}" for a, c in zip(names, car, strict=True)]
    wheelsets = pd.DataFrame(
        {
            "id": [f"{a}-{c:02d}-{x}" for a, c, x in zip(names, car, axle, strict=True)],
            "diameter_mm": np.round(np.clip(base_mm[t] + rng.uniform(-1.5, 1.5, n), 830.1, 920.0), 1),
            "speed_kmh": level[t],
            "km_since_reprofile": np.round(base_km[t] + rng.uniform(0, 5_000, n)),
            "trainset": names,
            "car": cars,
            "bogie": [f"{c}/{(x - 1) // 2 + 1}" for c, x in zip(cars, axle, strict=True)],
        }
    )
    assert wheelsets["id"].is_unique
    return dataclasses.replace(base, wheelsets=wheelsets)


def _unstructured_fleet(n: int, folder: Path):
    """``bench/plan.py``'s part-0 fleet of ``n`` wheelsets without structure columns, read by ``load_fleet``."""
    import importlib.util

    from wheelmaint.fleet.loader import load_fleet

    spec = importlib.util.spec_from_file_location("plan_bench", Path(__file__).resolve().parent / "plan.py")
    assert spec is not None and spec.loader is not None
    plan_bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plan_bench)
    return load_fleet(plan_bench.write_fleet_file(n, "unstructured", folder))


def _report(label: str, fleet, folder: Path, value: bool) -> dict:
    from wheelmaint.planning.planner import plan_fleet
    from wheelmaint.report.writer import write_plan

    start = time.perf_counter()
    result = plan_fleet(fleet, value=value)
    planned = time.perf_counter() - start
    start = time.perf_counter()
    write_plan(result, folder)
    written = time.perf_counter() - start
    sizes = {name: (folder / name).stat().st_size for name in ("plan.html", "plan.xlsx", "plan.csv", "life_chart.png")}
    print(
        f"{label}: {len(result.plan):,} wheelsets planned in {planned:.1f} s, report written in {written:.1f} s",
        flush=True,
    )
    return {"label": label, "n": len(result.plan), "html": folder / "plan.html", "sizes": sizes}


def _load_once(browser, path: Path) -> tuple[float, float, int]:
    """(wall [s] from goto to the script done, in-page ms since navigation start, console errors)."""
    page = browser.new_page(viewport={"width": 1280, "height": 800})
    errors = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    start = time.perf_counter()
    page.goto(path.as_uri())
    page.wait_for_selector("html[data-ready='1']", state="attached", timeout=60_000)
    wall = time.perf_counter() - start
    in_page = page.evaluate("performance.now()")
    page.close()
    return wall, in_page, len(errors)


def main() -> int:
    import argparse

    from playwright.sync_api import sync_playwright

    from wheelmaint.fleet.loader import load_fleet

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--wheelsets", type=int, default=N_BIG, help="the generated fleet's size (default 10,000)")
    parser.add_argument(
        "--unstructured", action="store_true", help="the generated fleet without structure (every wheelset a trainset)"
    )
    args = parser.parse_args()
    n_big = args.wheelsets

    if not Path(CHROMIUM).exists():
        print(f"{CHROMIUM} is missing (apt-get install chromium): nothing measured")
        return 2
    base = load_fleet(EXAMPLE)
    with tempfile.TemporaryDirectory(prefix="wheelmaint-bench-html-") as tmp:
        big = _unstructured_fleet(n_big, Path(tmp) / "fleet") if args.unstructured else big_fleet(base, n_big)
        label = f"{n_big:,} {'unstructured' if args.unstructured else 'wheelsets'}"
        reports = [
            _report("example", base, Path(tmp) / "example", value=True),
            _report(label, big, Path(tmp) / "big", value=False),
        ]
        times: dict[str, list[tuple[float, float, int]]] = {r["label"]: [] for r in reports}
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            for r in reports:  # warm-up: the browser's first page pays its own start-up
                _load_once(browser, r["html"])
            for _ in range(REPEATS):
                for r in reports:
                    times[r["label"]].append(_load_once(browser, r["html"]))
            browser.close()
    print(f"\nload averages {'/'.join(f'{x:.1f}' for x in os.getloadavg())} (2 cores shared: times vary)")
    print(f"{'fleet':>18} {'wheelsets':>9} {'plan.html':>10} {'plan.xlsx':>10} {'plan.csv':>10} {'load':>7} "
          f"{'in page':>8} {'range':>13} {'target':>7}  result")  # fmt: skip
    ok = True
    for r in reports:
        walls = [w for w, _, _ in times[r["label"]]]
        in_page = statistics.median(ms for _, ms, _ in times[r["label"]])
        errors = sum(e for _, _, e in times[r["label"]])
        big = r["n"] > len(base.wheelsets)
        target = TARGET_BIG_S if big else TARGET_EXAMPLE_S
        passed = statistics.median(walls) < target and errors == 0
        if big:
            passed = passed and r["sizes"]["plan.html"] < TARGET_BIG_BYTES
        ok = ok and passed
        s = r["sizes"]
        print(
            f"{r['label']:>18} {r['n']:>9,} {s['plan.html'] / 1e6:>8.2f}MB {s['plan.xlsx'] / 1e6:>8.2f}MB "
            f"{s['plan.csv'] / 1e6:>8.2f}MB {statistics.median(walls):>6.2f}s {in_page / 1e3:>7.2f}s "
            f"{min(walls):>5.2f}-{max(walls):.2f}s {'<' + format(target, 'g') + ' s':>7}  "
            f"{'PASS' if passed else 'MISS'}" + (f" ({errors} console errors)" if errors else "")
        )
    print(f"(MB: 10^6 bytes; the limit for plan.html at {n_big:,} wheelsets: 10 MiB = {TARGET_BIG_BYTES:,} bytes)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
