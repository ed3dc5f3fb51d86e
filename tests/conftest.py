"""Shared fixtures: the shipped CRH3 parameter set and common speeds."""

from __future__ import annotations

import os
import signal
import tempfile

import pytest

# Model results (growth measurements) are cached on disk; tests use a fresh cache of their own so
# that they measure rather than read a developer's cache. Compiled numba code keeps its own cache.
# setdefault: pytest-xdist workers inherit the directory the main process made, and share it.
os.environ.setdefault("WHEELMAINT_CACHE_DIR", tempfile.mkdtemp(prefix="wheelmaint-test-cache-"))

from wheelmaint.parameters import load_vehicle


@pytest.fixture(autouse=True)
def _sigint_left_as_found():
    """Every test leaves SIGINT's handler as it found it (a child process inherits an ignored SIGINT, and
    the interrupt tests of tests/system/test_hardening.py need a Ctrl-C to reach the command). A test that
    changes it fails here, and the handler is put back for the tests after it.

    No test was found to change it (the handler and the kernel's disposition checked around every test of
    the default run and of the integration tests of tests/atlas/, tests/reproduce/, tests/cli/ and
    tests/system/test_hardening_round3.py, with and without pytest-xdist, Dask's clusters included). A run
    whose SIGINT is ignored from its start is another matter: a shell without job control starts a
    background job (``pytest &`` in a script) with SIGINT ignored, POSIX's rule for background jobs, and
    every process it starts inherits that; the hardening test's ``preexec_fn`` restores the default in
    the command it interrupts."""
    before = signal.getsignal(signal.SIGINT)
    yield
    after = signal.getsignal(signal.SIGINT)
    if after is not before:
        signal.signal(signal.SIGINT, before)
        pytest.fail(f"the test left SIGINT's handler at {after!r} (it was {before!r})")


@pytest.fixture(scope="session")
def round6_atlas():
    """The growth settings of the shipped atlas up to issue 26, round 6 (a time-domain build: DOP853 at
    4e-4 s, 43 um of wear per run), which GrowthSettings' defaults were; tests that show its errors
    measure its figures with these."""
    from wheelmaint.wear.growth import GrowthSettings

    return GrowthSettings(time_step_s=4e-4, radial_wear_um=43.0)


@pytest.fixture(scope="session")
def crh3():
    """The shipped, calibrated CRH3 parameter set (configs/crh3.yaml)."""
    return load_vehicle("crh3")


@pytest.fixture(scope="session")
def crh3_round(crh3):
    """CRH3 with a round wheel and no eccentricity: the linearisation's reference state."""
    return crh3.replace(a0=0.0, ew=0.0)


def synthetic_growth_table(vehicle, speeds_kmh, laws=("paper", "energy")):
    """A growth table with the shape of the model's curves (a narrow growth band on one side of the integer,
    decay elsewhere) but analytic values, over the real kinematics and Hopf band of ``vehicle``.

    For pipeline tests that need growth at any speed quickly; physics tests use measured curves.
    """
    import numpy as np
    import pandas as pd

    from wheelmaint.analysis.stability import stability_at
    from wheelmaint.atlas.store import atlas_points
    from wheelmaint.units import kmh_to_ms

    rows = []
    shape = {1: (20.0, 0.05, 0.05), 2: (6.0, 0.01, 0.01), 3: (0.0, 0.0, 0.01)}
    band = {v: stability_at(vehicle.replace(diameter=0.875), kmh_to_ms(v)).growth_rate > 0 for v in speeds_kmh}
    for point in atlas_points(vehicle, speeds_kmh, laws):
        in_band = band[point.speed_kmh]
        resolved = point.order <= 100
        peak, centre, width = shape[point.family]
        g = peak * np.exp(-(((point.nominal_detuning - centre) / width) ** 2)) - 2.0
        grows = in_band and resolved
        rows.append({
            "speed_kmh": point.speed_kmh, "wear_law": point.wear_law, "family": point.family,
            "coincident": int(point.coincident), "nominal_detuning": point.nominal_detuning,
            "detuning": point.nominal_detuning, "order": point.order, "diameter_mm": point.diameter_m * 1e3,
            "order_ratio": (point.order + point.nominal_detuning) / point.family,
            "model_frequency_hz": point.model_frequency_hz, "in_band": int(in_band), "resolved": int(resolved),
            "efolds_per_mm": g if grows else float("nan"), "phase_rad_per_mm": 0.0 if grows else float("nan"),
            "seed_free_um_per_mm": 0.0, "revolutions": 300 if grows else 0, "radial_wear_um": 43.0 if grows else 0.0,
        })  # fmt: skip
    return pd.DataFrame(rows)


@pytest.fixture(scope="session")
def synthetic_atlas(crh3, tmp_path_factory):
    """A complete atlas file of analytic growth over 20-450 km/h for CRH3 (fast pipeline tests)."""
    from wheelmaint.atlas.store import write_atlas

    speeds = [float(v) for v in range(20, 451, 10)]
    path = tmp_path_factory.mktemp("synthetic-atlas") / "synthetic.sqlite"
    return write_atlas(path, crh3, synthetic_growth_table(crh3, speeds), source="synthetic (tests)")


@pytest.fixture(scope="session")
def spun_up_at_300_kmh(crh3):
    """``(wheel, settings, state)``: CRH3 on a round wheel (no initial polygon), wear settings with a short
    spin-up, and the state it reaches at 300 km/h (the start of the side-by-side and held-mode wear runs)."""
    import numpy as np

    from wheelmaint.wear.evolution import WearSettings, spin_up

    wheel = crh3.replace(a0=0.0)
    settings = WearSettings(acceleration=2e4, spinup_s=0.2)
    return wheel, settings, spin_up(wheel, 300.0 / 3.6, np.zeros(settings.profile_points), settings)
