"""The rest of the API against the CLI (same computation, bit for bit) and against
independent checks: round trips, attributes, a design whose schedules reproduce its costs, and
an identification that recovers the coefficients the data were simulated with."""
import io
import pickle

import numpy as np
import pandas as pd
import pytest

import glider_toolkit as gt
from conftest import GLIDER, PARAMS, PULSES, glider_json, read_exact, run_glider


def test_vehicle_file_round_trip_and_attributes(tmp_path):
    v = gt.Vehicle.from_toml(PARAMS)
    assert v == gt.Vehicle.report()
    assert (v.k_d0, v.pitch_inertia, v.capacity, v.gravity) == (2.15, 12.0, 1.0, 9.81)
    v.k_d0 = 2.5
    assert v.k_d0 == 2.5 and v.parameters["k_d0"] == 2.5
    out = tmp_path / "v.toml"
    v.to_toml(out)
    back = gt.Vehicle.from_toml(out)
    assert back == v and back.k_d0 == 2.5
    assert pickle.loads(pickle.dumps(v)) == v
    assert not list(tmp_path.glob(".*tmp*"))


def test_schedule_round_trip(tmp_path):
    s = gt.Schedule.from_csv(PULSES)
    assert len(s) == 4 and s.t_start.tolist() == [0, 60, 110, 170]
    assert s.fore.tolist() == [0.46, 0.96, 0.66, 0.86]
    out = tmp_path / "s.csv"
    s.to_csv(out)
    assert gt.Schedule.from_csv(out) == s
    assert pickle.loads(pickle.dumps(s)) == s
    built = gt.Schedule([0, 50], [0.5, 0.9], [0.5, 0.1], [0.004, 0.005])
    assert built.rate.tolist() == [0.004, 0.005]


@pytest.mark.skipif(GLIDER is None, reason="no glider binary")
def test_steady_equals_the_cli():
    py = gt.steady(PARAMS, -30, speed=0.4)
    assert py == glider_json("steady", "--params", str(PARAMS), "--glide-angle-deg", "-30", "--speed", "0.4")
    py = gt.steady(None, 25, excess_mass=-0.3)
    assert py == glider_json("steady", "--glide-angle-deg", "25", "--excess-mass", "-0.3")


@pytest.mark.skipif(GLIDER is None, reason="no glider binary")
def test_simulate_equals_the_cli_csv():
    py = gt.simulate(PARAMS, PULSES, 250)
    out = run_glider("simulate", "--params", str(PARAMS), "--schedule", str(PULSES), "--duration", "250")
    assert out.returncode == 0, out.stderr
    cli = read_exact(io.StringIO(out.stdout))
    assert list(py) == list(cli.columns)
    for c in cli.columns:
        assert np.array_equal(py[c], cli[c].to_numpy()), c


def test_simulate_six_dof_adds_the_lateral_columns():
    r = gt.simulate(None, PULSES, 20, dt=0.5, model="six-dof", rp2=0.01)
    assert list(r)[-6:] == ["y", "phi", "psi", "v2", "omega1", "omega3"]
    assert r["t"].shape == (41,) and r["t"][-1] == 20.0
    assert np.max(np.abs(r["phi"])) > 0  # the lateral offset rolls the glider


def test_simulate_rk4_agrees_with_the_adaptive_run():
    # --help of `glider simulate`: at 0.1 s RK4 and the adaptive method agree to about 1e-6 of
    # each output's range on the report's glider.
    a = gt.simulate(None, PULSES, 250)
    b = gt.simulate(None, PULSES, 250, integrator="rk4", step=0.1)
    for k in ("theta", "omega2", "v1", "v3"):
        scale = np.ptp(a[k])
        assert np.max(np.abs(a[k] - b[k])) < 1e-5 * scale, k


@pytest.mark.skipif(GLIDER is None, reason="no glider binary")
def test_hull_equals_the_cli():
    dims = dict(nose_length=0.042, body_length=0.688, tail_length=0.1, diameter=0.085, nose_index=3, tail_angle_deg=25)
    py = gt.hull(**dims, speed=0.5, density=1005, viscosity=1.33e-3, y_plus=2.4)
    cli = glider_json(
        "hull", "--nose-length", "0.042", "--body-length", "0.688", "--tail-length", "0.1", "--diameter", "0.085",
        "--nose-index", "3", "--tail-angle-deg", "25", "--speed", "0.5", "--density", "1005",
        "--viscosity", "1.33e-3", "--y-plus", "2.4",
    )
    assert py.keys() == cli.keys()
    assert py["volume"] == cli["volume"] and py["reynolds"] == cli["reynolds"]
    assert py["added_mass"].keys() == cli["added_mass"].keys()


SMALL = dict(grid={"stages": 2, "rates_g_per_s": [4.0], "amplitudes_kg": [0.2, 0.4], "durations_s": [50.0]},
             search={"beam_width": 8, "space": "report-grid"})


def test_design_schedules_reproduce_their_costs():
    r = gt.design(None, **SMALL)
    for which in ("optimal", "conventional"):
        part = r[which]
        assert isinstance(part["schedule"], gt.Schedule)
        f = gt.fisher(None, part["schedule"], part["duration"])
        assert f["criteria"]["a_optimal"] == pytest.approx(part["cost"], rel=1e-9), which
    assert r["optimal"]["cost"] <= r["conventional"]["cost"]
    assert r["criterion"] == "a_optimal"


def test_design_for_pitch_depth_and_speed_is_reproduced_by_fisher():
    # The design's observation (outputs, noise, trim start, depth0 unknown, three parameters)
    # and fisher's on its schedules give the same criterion.
    obs = dict(outputs=("theta", "depth", "speed"), noise=(2e-3, 0.02, 0.01), initial_state="trim")
    r = gt.design(None, estimate=("k_d0", "k_d", "k_m"), **obs, **SMALL)
    assert list(r["parameters"]) == ["k_d0", "k_d", "k_m", "depth0"]
    assert list(r["outputs"]["names"]) == ["theta", "depth", "speed"] and r["initial_state"] == "trim"
    for which in ("optimal", "conventional"):
        part = r[which]
        f = gt.fisher(None, part["schedule"], part["duration"], parameters=("k_d0", "k_d", "k_m"), **obs)
        assert f["criteria"]["a_optimal"] == pytest.approx(part["cost"], rel=1e-9), which
    with pytest.raises(ValueError, match="estimate"):
        gt.design(None, estimate=("k_xx",), **SMALL)


def test_identify_recovers_the_coefficients_of_noiseless_data():
    truth = gt.Vehicle.report()
    data = gt.simulate(truth, PULSES, 250, dt=1.0, rtol=1e-12, atol=1e-13)
    guess = gt.Vehicle.report()
    for k, f in (("k_l", 1.1), ("k_d0", 0.9), ("k_d", 1.15), ("k_m", 0.9)):
        setattr(guess, k, getattr(truth, k) * f)
    r = gt.identify(guess, PULSES, data, method="output-error")
    assert r["parameters"] == ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"]
    for name, est in zip(r["parameters"], r["estimate"]):
        assert est == pytest.approx(getattr(truth, name), rel=1e-6, abs=1e-6), name
    assert r["converged"]
    frame = pd.DataFrame(data)
    again = gt.identify(guess, PULSES, frame, method="equation-error")
    assert again["method"] == "equation-error" and again["estimate"].shape == (6,)
