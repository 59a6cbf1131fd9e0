"""glider_toolkit.flight_fit on the comet log: the CLI's result bit for bit, from a path and
from a DataFrame, and the published reference fit."""
import numpy as np
import pandas as pd
import pytest

import glider_toolkit as gt
from conftest import read_exact, COMET, COMET_FLAGS, COMET_REFERENCE, exact_comet_copy, glider_json


@pytest.fixture(scope="module")
def fit():
    return gt.flight_fit(str(COMET), **COMET_REFERENCE)


def test_flight_fit_equals_the_cli_bit_for_bit(fit):
    cli = glider_json("flight-fit", "--data", str(COMET), *COMET_FLAGS)
    for key in ("fitted", "std_error", "parameters"):
        assert fit[key] == cli[key], key
    for key in ("rms_vertical_speed", "samples_used", "samples_without_flight", "iterations", "a_w",
                "k_l0", "k_l", "k_d0", "k_d", "rho0", "adcp", "identifiability"):
        assert fit[key] == cli[key], key
    assert np.array_equal(fit["correlation"]["matrix"], np.array(cli["correlation"]["matrix"]))
    assert set(fit) - set(cli) == {"trace"}


def test_a_dataframe_gives_the_same_fit_as_the_file(fit):
    # round_trip: pandas' default parser can miss the last bit; the file's decimals are exact.
    frame = read_exact(COMET)
    frame["note"] = "extra text columns are ignored"
    again = gt.flight_fit(frame, **COMET_REFERENCE)
    assert again["fitted"] == fit["fitted"] and again["std_error"] == fit["std_error"]
    as_dict = gt.flight_fit({c: frame[c].to_numpy() for c in frame.columns if c != "note"}, **COMET_REFERENCE)
    assert as_dict["fitted"] == fit["fitted"]


def test_trace_is_per_sample_and_matches_the_fit(fit):
    tr = fit["trace"]
    n = len(pd.read_csv(COMET))
    for k in ("time_s", "w_observed", "w_model", "speed", "in_window"):
        assert tr[k].shape == (n,), k
    assert tr["in_window"].dtype == bool and tr["in_window"].sum() == fit["samples_used"]
    # The rms misfit over the window, recomputed from the trace.
    m = tr["in_window"] & np.isfinite(tr["w_observed"])
    rms = np.sqrt(np.mean((tr["w_model"][m] - tr["w_observed"][m]) ** 2))
    assert rms == pytest.approx(fit["rms_vertical_speed"], rel=1e-9)


@pytest.mark.skipif(
    not exact_comet_copy(),
    reason="the project's comet copy is the earlier 10-digit file (times rounded to whole seconds, "
    "C_d0 0.14945); the reference value holds for the exact-time file",
)
def test_reference_fit_of_the_published_example(fit):
    # gliderflight's SteadyStateCalibrate on this file (Merckelbach et al. 2019, data set III):
    # C_d0 = 0.14962, m_g = 70.103 kg, rms 0.039 m/s, ADCP rms 0.028 m/s.
    assert abs(fit["fitted"]["cd0"] - 0.14963) <= 1e-5
    assert fit["fitted"]["mg"] == pytest.approx(70.103, abs=1e-3)
    assert fit["rms_vertical_speed"] == pytest.approx(0.039, abs=5e-4)
    assert fit["adcp"]["rms"] == pytest.approx(0.028, abs=5e-4)


def test_the_dynamic_model_equals_the_cli():
    # model="dynamic" is `glider flight-fit --model dynamic`, bit for bit, with RK4 and with
    # the adaptive integrator; its trace is the dynamic flight (the CLI's --out).
    for extra, flags in (({}, []), ({"dt": 0.5, "k1": 0.25}, ["--dt", "0.5", "--k1", "0.25"])):
        fit = gt.flight_fit(str(COMET), model="dynamic", **extra, **COMET_REFERENCE)
        cli = glider_json("flight-fit", "--data", str(COMET), "--model", "dynamic", *flags, *COMET_FLAGS)
        for key in ("fitted", "std_error", "parameters", "rms_vertical_speed", "adcp", "iterations"):
            assert fit[key] == cli[key], (extra, key)
    tr = fit["trace"]
    m = tr["in_window"] & np.isfinite(tr["w_observed"])
    rms = np.sqrt(np.mean((tr["w_model"][m] - tr["w_observed"][m]) ** 2))
    assert rms == pytest.approx(fit["rms_vertical_speed"], rel=1e-9)


def test_dynamic_settings_are_checked():
    with pytest.raises(ValueError, match="k1 is a setting of the dynamic model"):
        gt.flight_fit(str(COMET), k1=0.3, **COMET_REFERENCE)
    with pytest.raises(ValueError, match=r"dt = 0: must be in \(0, 600\] s"):
        gt.flight_fit(str(COMET), model="dynamic", dt=0.0, **COMET_REFERENCE)
    with pytest.raises(ValueError, match="expected \"steady\" or \"dynamic\""):
        gt.flight_fit(str(COMET), model="fast", **COMET_REFERENCE)
