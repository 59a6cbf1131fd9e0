"""glider_toolkit.fisher against `glider fisher --json`: the same computation, bit for bit."""
import json

import numpy as np
import pytest

import glider_toolkit as gt
from conftest import GLIDER, PARAMS, PULSES, ROOT, glider_json


def _same(py: dict, cli: dict) -> None:
    assert set(py) == set(cli)
    assert py["parameters"] == cli["parameters"]
    for key in ("fim", "crb_sd", "nominal", "noise"):
        a, b = py[key], np.array(cli[key], dtype=np.float64)
        assert a.dtype == np.float64 and a.shape == b.shape
        assert np.array_equal(a, b), key  # bit for bit
        assert a.tobytes() == b.tobytes(), key
    assert py["criteria"] == cli["criteria"]
    for key in ("samples", "sample_interval", "duration", "initial_state"):
        assert py[key] == cli[key]
    assert list(py["outputs"]["names"]) == cli["outputs"]["names"]
    assert np.array_equal(np.asarray(py["outputs"]["noise"], dtype=np.float64), np.array(cli["outputs"]["noise"]))


def test_fisher_equals_the_committed_cli_output():
    # tests/fixtures/fisher-pulses.json is `glider fisher --json` on these inputs; the Rust test
    # fisher_json_is_the_committed_fixture (crates/glider-cli/tests/cli.rs) keeps it so.
    cli = json.loads((ROOT / "tests" / "fixtures" / "fisher-pulses.json").read_text())
    py = gt.fisher(gt.Vehicle.from_toml(PARAMS), gt.Schedule.from_csv(PULSES), 250)
    assert py["parameters"] == ["k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m"]
    _same(py, cli)


@pytest.mark.skipif(GLIDER is None, reason="no glider binary")
def test_fisher_equals_the_cli_on_other_options():
    args = dict(sample_interval=2.5, noise=(2e-3, 4e-3, 6e-3), glide_angle_deg=-25.0, speed=0.35)
    py = gt.fisher(str(PARAMS), str(PULSES), 200, parameters=("k_d0", "k_d", "pitch_inertia"), **args)
    cli = glider_json(
        "fisher", "--params", str(PARAMS), "--schedule", str(PULSES), "--duration", "200",
        "--sample-interval", "2.5", "--noise", "2e-3,4e-3,6e-3", "--glide-angle-deg", "-25", "--speed", "0.35",
        "--parameters", "k_d0,k_d,pitch_inertia",
    )
    _same(py, cli)


@pytest.mark.skipif(GLIDER is None, reason="no glider binary")
def test_fisher_equals_the_cli_on_other_outputs_and_an_unknown_start():
    # Pitch, depth and speed with the depth offset depth0 and the start as trim, then as
    # estimated unknowns (omega2_0, v1_0, v3_0, theta_0).
    for initial in ("trim", "estimate"):
        py = gt.fisher(str(PARAMS), str(PULSES), 250, outputs=("theta", "depth", "speed"), noise=(2e-3, 0.02, 0.01),
                       initial_state=initial)
        cli = glider_json(
            "fisher", "--params", str(PARAMS), "--schedule", str(PULSES), "--duration", "250",
            "--outputs", "theta,depth,speed", "--noise", "2e-3,0.02,0.01", "--initial-state", initial,
        )
        assert "depth0" in py["parameters"]
        _same(py, cli)
    py = gt.fisher(str(PARAMS), str(PULSES), 250, outputs=("depth",), noise=(0.02,), initial_depth=3.0)
    cli = glider_json(
        "fisher", "--params", str(PARAMS), "--schedule", str(PULSES), "--duration", "250",
        "--outputs", "depth", "--noise", "0.02", "--initial-depth", "3",
    )
    assert "depth0" not in py["parameters"]
    _same(py, cli)


def test_fisher_of_a_schedule_built_in_python_is_that_of_its_file():
    s = gt.Schedule.from_csv(PULSES)
    built = gt.Schedule(s.t_start, s.fore, s.aft, s.rate)
    a = gt.fisher(None, built, 250)
    b = gt.fisher(None, s, 250)
    assert np.array_equal(a["fim"], b["fim"])
