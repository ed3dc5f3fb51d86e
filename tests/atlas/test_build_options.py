"""The atlas build's options as the library checks them: the speed grid, the wear laws, the cluster's TLS."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from wheelmaint.atlas.store import TlsFiles, check_wear_laws, cluster_tls, grid_speeds_kmh
from wheelmaint.errors import InputError
from wheelmaint.laws.wear import WEAR_LAWS


def test_the_shipped_grid_is_150_to_380_in_10_kmh_steps():
    speeds = grid_speeds_kmh(150.0, 380.0, 10.0)
    assert speeds[0] == 150.0 and speeds[-1] == 380.0 and len(speeds) == 24


@given(
    st.floats(1.0, 400.0),
    st.floats(0.0, 200.0),
    st.floats(0.5, 50.0),
)
def test_grid_runs_from_the_first_speed_in_equal_steps_and_ends_within_half_a_step_of_the_last(low, span, step):
    speeds = np.array(grid_speeds_kmh(low, low + span, step))
    assert speeds[0] == pytest.approx(low, abs=1e-6)
    np.testing.assert_allclose(np.diff(speeds), step, atol=2e-6)  # rounding to 1e-6 km/h, twice
    assert speeds[-1] <= low + span + 0.5 * step + 1e-6
    assert speeds[-1] + step > low + span - 1e-6  # one more step would pass the last speed


@pytest.mark.parametrize(("low", "high", "step"), [(0.0, 300.0, 10.0), (300.0, 200.0, 10.0), (150.0, 380.0, 0.0)])
def test_a_grid_that_is_empty_or_starts_at_standstill_is_refused(low, high, step):
    with pytest.raises(InputError, match=r"need 0 < --from-kmh <= --to-kmh and --step-kmh > 0"):
        grid_speeds_kmh(low, high, step)


def test_no_wear_law_means_every_law_and_an_unknown_one_is_named_as_the_caller_calls_it():
    assert check_wear_laws(None) == list(WEAR_LAWS)
    assert check_wear_laws(["energy"]) == ["energy"]
    with pytest.raises(InputError, match=r"^--wear-law must be one of paper, energy, got 'archard'$"):
        check_wear_laws(["paper", "archard"], name="--wear-law")
    with pytest.raises(InputError, match=r"^wear law must be one of"):
        check_wear_laws(["archard"])


def test_tls_needs_all_three_files_and_a_scheduler():
    ca, cert, key = Path("ca.pem"), Path("c.pem"), Path("k.pem")
    assert cluster_tls(None) is None
    assert cluster_tls("tcp://127.0.0.1:8786", trust_scheduler=True) is None
    assert cluster_tls("tls://127.0.0.1:8786", ca_file=ca, cert=cert, key=key) == TlsFiles(ca, cert, key)
    with pytest.raises(InputError, match="TLS needs all three of --tls-ca-file, --tls-cert and --tls-key"):
        cluster_tls("tls://127.0.0.1:8786", ca_file=ca, cert=cert)
    with pytest.raises(InputError, match=r"--trust-scheduler and --tls-\* go with --scheduler"):
        cluster_tls(None, ca_file=ca, cert=cert, key=key)
    with pytest.raises(InputError, match=r"--trust-scheduler and --tls-\* go with --scheduler"):
        cluster_tls(None, trust_scheduler=True)
