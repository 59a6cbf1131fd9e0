"""Every error path of the bindings once: the exception type, and the CLI's message where the
CLI has the same input (library messages are shared; where the CLI names a flag, the bindings
name the keyword)."""
import json
import os

import numpy as np
import pandas as pd
import pytest

import glider_toolkit as gt
from conftest import COMET, GLIDER, PARAMS, PULSES, glider_error

needs_cli = pytest.mark.skipif(GLIDER is None, reason="no glider binary")
REPORT = PARAMS.read_text()


def raises(exc, *needles):
    """A context that checks the exception type and that its message holds every needle."""
    class _Check:
        def __enter__(self):
            self.ctx = pytest.raises(exc)
            self.info = self.ctx.__enter__()
            return self.info

        def __exit__(self, *a):
            done = self.ctx.__exit__(*a)
            msg = str(self.info.value)
            assert "\n" not in msg, msg
            for n in needles:
                assert n in msg, f"`{n}` not in: {msg}"
            return done
    return _Check()


@needs_cli
def test_missing_vehicle_file_is_an_oserror_with_the_cli_message(tmp_path):
    missing = str(tmp_path / "nope.toml")
    with pytest.raises(OSError) as e:
        gt.Vehicle.from_toml(missing)
    assert str(e.value) == glider_error("steady", "--params", missing, "--glide-angle-deg", "-30", "--speed", "0.4")


@needs_cli
def test_invalid_vehicle_file_has_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(REPORT.replace("pitch_inertia = 12.0", "pitch_inertia = -1.0"))
    with pytest.raises(ValueError) as e:
        gt.Vehicle.from_toml(bad)
    assert str(e.value) == glider_error("steady", "--params", str(bad), "--glide-angle-deg", "-30", "--speed", "0.4")


def test_setting_a_parameter_out_of_range_keeps_the_vehicle():
    v = gt.Vehicle.report()
    with raises(ValueError, "hydrodynamics.k_d0"):
        v.k_d0 = 0.0
    assert v.k_d0 == 2.15
    with raises(ValueError, "no parameter `k_dd0`"):
        v.k_dd0 = 1.0
    with pytest.raises(AttributeError):
        v.k_dd0


@needs_cli
def test_schedule_beyond_the_capacity_has_the_cli_message(tmp_path):
    s = tmp_path / "s.csv"
    s.write_text("t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s\n0,0.5,0.5,0.004\n50,1.2,0.1,0.005\n")
    with pytest.raises(ValueError) as e:
        gt.fisher(PARAMS, s, 100)
    cli = glider_error("fisher", "--params", str(PARAMS), "--schedule", str(s), "--duration", "100")
    assert str(e.value) == cli and "line 3" in cli


def test_a_schedule_of_ten_million_rows_is_a_value_error():
    # Reliability round 2, item 1: it used to take the interpreter's memory.
    n = 10_000_000
    t = np.arange(n, dtype=np.float64)
    with raises(ValueError, "Schedule: 10000000 stages; a schedule has at most 1,000,000 stages"):
        gt.Schedule(t, np.full(n, 0.5), np.full(n, 0.5), np.full(n, 0.004))


def test_schedule_files_and_columns(tmp_path):
    with raises(OSError, "none.csv", "No such file"):
        gt.Schedule.from_csv(tmp_path / "none.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("t,fore,aft,rate\n0,0.5,0.5,0.004\n")
    with raises(ValueError, "header"):
        gt.Schedule.from_csv(bad)
    with raises(ValueError, "line 4", "increasing"):
        gt.Schedule([0, 50, 40], [0.5] * 3, [0.5] * 3, [0.004] * 3)
    with raises(ValueError, "equal length"):
        gt.Schedule([0, 50], [0.5], [0.5, 0.5], [0.004, 0.004])


def test_steady_needs_a_speed_or_an_excess_mass():
    with raises(ValueError, "speed or excess_mass"):
        gt.steady(None, -30)
    with raises(ValueError, "speed or excess_mass"):
        gt.steady(None, -30, speed=0.4, excess_mass=0.2)


@needs_cli
def test_infeasible_glide_has_the_cli_message():
    with pytest.raises(ValueError) as e:
        gt.steady(PARAMS, -2, speed=0.4)
    assert str(e.value) == glider_error("steady", "--params", str(PARAMS), "--glide-angle-deg", "-2", "--speed", "0.4")


def test_simulate_arguments():
    with raises(ValueError, "model `sixdof`"):
        gt.simulate(None, PULSES, 10, model="sixdof")
    with raises(ValueError, "integrator `euler`"):
        gt.simulate(None, PULSES, 10, integrator="euler")
    with raises(ValueError, "rk4 needs step"):
        gt.simulate(None, PULSES, 10, integrator="rk4")
    with raises(ValueError, "duration -1"):
        gt.simulate(None, None, -1)


def test_fisher_arguments():
    with raises(ValueError, "noise: 2 values for the 3 outputs"):
        gt.fisher(None, PULSES, 250, noise=(1e-3, 5e-3))
    with raises(ValueError, "parameters", "k_xx"):
        gt.fisher(None, PULSES, 250, parameters=("k_d0", "k_xx"))
    with raises(ValueError, "duration 0"):
        gt.fisher(None, PULSES, 0)
    with raises(ValueError, "noise: give one standard deviation per output"):
        gt.fisher(None, PULSES, 250, outputs=("depth",))
    with raises(ValueError, "outputs depht"):
        gt.fisher(None, PULSES, 250, outputs=("depht",), noise=(0.02,))
    with raises(ValueError, "initial_state sideways", "known, trim or estimate"):
        gt.fisher(None, PULSES, 250, initial_state="sideways")
    with raises(ValueError, "initial_depth NaN: must be a finite depth in m"):
        gt.fisher(None, PULSES, 250, outputs=("depth",), noise=(0.02,), initial_depth=float("nan"))
    with raises(ValueError, "sample_interval"):
        gt.fisher(None, PULSES, 0.5)
    with pytest.raises(TypeError):
        gt.fisher(42, PULSES, 250)


@needs_cli
def test_vehicle_without_engines_has_the_cli_message(tmp_path):
    plain = tmp_path / "plain.toml"
    plain.write_text(REPORT.split("[ballast]")[0])
    with pytest.raises(ValueError) as e:
        gt.fisher(plain, PULSES, 250)
    assert str(e.value) == glider_error("fisher", "--params", str(plain), "--schedule", str(PULSES), "--duration", "250")


def test_design_configuration(tmp_path):
    with raises(ValueError, "grid", "stages"):
        gt.design(None, grid={"stages": 0})
    with raises(ValueError, "beam_widht"):
        gt.design(None, search={"beam_widht": 4})
    with raises(ValueError, "override section"):
        gt.design(None, search=4)
    with raises(OSError, "design.toml"):
        gt.design(None, tmp_path / "design.toml")


def test_identify_arguments():
    data = gt.simulate(None, PULSES, 50, dt=1.0)
    with raises(ValueError, "method `least-squares`"):
        gt.identify(None, PULSES, data, method="least-squares")
    with raises(ValueError, "solver `lapack`"):
        gt.identify(None, PULSES, data, solver="lapack")
    without = {k: v for k, v in data.items() if k != "v3"}
    with raises(ValueError, "v3"):
        gt.identify(None, PULSES, without)
    with raises(ValueError, "duration 60", "runs past the data"):
        gt.identify(None, PULSES, data, duration=60)


def test_flight_fit_arguments(tmp_path):
    frame = pd.read_csv(COMET, nrows=400)
    with raises(ValueError, "fit", "cdx"):
        gt.flight_fit(frame, fit=("cd0", "cdx"))
    with raises(ValueError, "fit: cd0 is listed twice"):
        gt.flight_fit(frame, fit=("cd0", "cd0"))
    with raises(ValueError, "set cd0: cd0 is fitted"):
        gt.flight_fit(frame, set={"cd0": 0.2})
    with raises(ValueError, "missing column `pitch_rad`"):
        gt.flight_fit(frame.drop(columns=["pitch_rad"]))
    cols = {c: frame[c].to_numpy() for c in frame.columns}
    cols["pitch_rad"] = cols["pitch_rad"][:-1]
    with raises(ValueError, "column `pitch_rad` has 399 values"):
        gt.flight_fit(cols)
    nan = frame.copy()
    nan.loc[5, "density_kg_m3"] = np.nan
    # The log reader counts a NaN or empty cell and leaves its sample out (as `glider flight-fit`
    # does with a file): the DataFrame with a NaN and its CSV with an empty cell fit alike.
    path = tmp_path / "nan.csv"
    nan.to_csv(path, index=False, float_format="%.17g")
    assert path.read_text().splitlines()[6].split(",")[list(nan.columns).index("density_kg_m3")] == ""
    # The file's reader says what it left out (reliability round 2: no sample dropped in silence).
    with pytest.warns(UserWarning, match=r"nan.csv: 1 samples left out for empty or NaN cells \(density_kg_m3 1\)"):
        from_file = gt.flight_fit(str(path))
    assert gt.flight_fit(nan)["fitted"] == from_file["fitted"]
    with raises(OSError, "cannot read"):
        gt.flight_fit(str(tmp_path / "log.csv"))
    with pytest.raises(TypeError):
        gt.flight_fit(42)


@needs_cli
def test_flight_fit_window_without_samples_has_the_cli_message():
    with pytest.raises(ValueError) as e:
        gt.flight_fit(str(COMET), min_depth=100, max_depth=120)
    assert str(e.value) == glider_error("flight-fit", "--data", str(COMET), "--min-depth", "100", "--max-depth", "120")


def test_hull_arguments():
    with raises(ValueError, "nose_length"):
        gt.hull(-0.04, 0.688, 0.1, 0.085, 3, 25)
    with raises(ValueError, "speed needs density and viscosity"):
        gt.hull(0.042, 0.688, 0.1, 0.085, 3, 25, speed=0.5)
    with raises(ValueError, "density and viscosity need speed"):
        gt.hull(0.042, 0.688, 0.1, 0.085, 3, 25, density=1005)


def test_writing_into_a_missing_folder_leaves_nothing(tmp_path):
    with raises(OSError, "does not exist"):
        gt.Vehicle.report().to_toml(tmp_path / "no" / "v.toml")
    with raises(OSError, "is a folder"):
        gt.Schedule.from_csv(PULSES).to_csv(tmp_path)
    assert os.listdir(tmp_path) == []


def test_inseparable_coefficients_raise_not_identifiable_with_their_names():
    """Constant density and no compressibility: w depends on rho V_g - m_g only, so m_g and V_g
    cannot be fitted together (an exactly rank-deficient Jacobian). The error is a ValueError
    (old code that catches ValueError still works) naming both."""
    t = np.arange(600.0)
    down = t < 300
    depth = np.where(down, 5.0 + 0.1 * t, 35.0 - 0.1 * (t - 300))
    data = {
        "time_s": t,
        "pressure_bar": depth / 10.0,
        "pitch_rad": np.where(down, -0.45, 0.45),
        "buoyancy_change_cc": np.where(down, -200.0, 200.0),
        "density_kg_m3": np.full_like(t, 1025.0),
    }
    with pytest.raises(gt.NotIdentifiableError) as e:
        gt.flight_fit(data, fit=("cd0", "mg", "vg"), rho0=1025, set={"epsilon": 0, "ah": 3.8, "cd1": 10.5})
    assert isinstance(e.value, ValueError)
    assert set(e.value.coefficients) >= {"mg", "vg"}, e.value.coefficients
    assert "cannot be separately identified" in str(e.value)
    assert "mg" in str(e.value) and "vg" in str(e.value)


def test_a_file_that_is_not_its_format_raises_file_format_error_with_where(tmp_path):
    # A data file without the column an output needs: line 1 (the header) of that file.
    bad = tmp_path / "meas.csv"
    bad.write_text("t,omega2,v1\n1,0,0.4\n")
    with pytest.raises(gt.FileFormatError) as e:
        gt.identify(None, PULSES, bad)
    assert isinstance(e.value, ValueError)
    assert (e.value.path, e.value.line, e.value.offset) == (str(bad), 1, None)
    assert str(e.value).startswith(f"{bad}: line 1: missing column `v3`"), str(e.value)
    # A cell that is not a number, in the third line.
    bad.write_text("t,omega2,v1,v3\n1,0,0.4,0\n2,x,0.4,0\n")
    with pytest.raises(gt.FileFormatError) as e:
        gt.identify(None, PULSES, bad)
    assert (e.value.path, e.value.line) == (str(bad), 3), str(e.value)
    # A vehicle file that is not TOML: the parser's line.
    toml = tmp_path / "v.toml"
    toml.write_text("[vehicle]\nhull_mass = 40\n= oops\n")
    with pytest.raises(gt.FileFormatError) as e:
        gt.Vehicle.from_toml(toml)
    assert (e.value.path, e.value.line) == (str(toml), 3), str(e.value)
    # A schedule with a bad header.
    sched = tmp_path / "s.csv"
    sched.write_text("t,fore,aft\n0,0.1,0.1\n")
    with pytest.raises(gt.FileFormatError) as e:
        gt.Schedule.from_csv(sched)
    assert (e.value.path, e.value.line) == (str(sched), 1), str(e.value)
    # A value out of its range is not a format error: a plain ValueError.
    with pytest.raises(ValueError) as e:
        gt.steady(None, 5.0, speed=0.4)
    assert not isinstance(e.value, gt.FileFormatError)


def test_keywords_are_checked_and_named():
    # Reliability round 2, item 5: lags=-1 named an internal struct, max_iterations=-1 raised
    # OverflowError, max_iterations=0 "no convergence after 0 iterations", outputs="omega2" was
    # split into letters, True was taken as an angle and complex numbers lost their imaginary part.
    meas = {"t": [0.0, 1.0, 2.0], "omega2": [0.0, 0.0, 0.0], "v1": [0.3, 0.3, 0.3], "v3": [0.1, 0.1, 0.1]}
    with raises(ValueError, "lags = -1: must be in 0..=10000000"):
        gt.identify(None, PULSES, meas, lags=-1)
    with raises(ValueError, "max_iterations = -1: must be in 1..=10000"):
        gt.identify(None, PULSES, meas, max_iterations=-1)
    with raises(ValueError, "max_iterations = 0: must be in 1..=10000"):
        gt.identify(None, PULSES, meas, max_iterations=0)
    with raises(TypeError, "max_iterations: expected a whole number, got float 2.5"):
        gt.identify(None, PULSES, meas, max_iterations=2.5)
    with raises(TypeError, "glide_angle_deg: expected a real number, got bool True"):
        gt.steady(None, True)
    with raises(TypeError, "glide_angle_deg: expected a real number, got complex (-30+1j)"):
        gt.steady(None, -30 + 1j)
    with raises(TypeError, "glide_angle_deg: expected a real number, got str '-30'"):
        gt.steady(None, "-30")
    assert gt.steady(None, np.float32(-30.0), speed=0.4) == gt.steady(None, -30.0, speed=0.4)
    # A string of outputs is a list of names, not of letters.
    one = gt.fisher(None, PULSES, 250, outputs="omega2,v1,v3")
    other = gt.fisher(None, PULSES, 250, outputs=("omega2", "v1", "v3"))
    assert json.dumps(one, default=list) == json.dumps(other, default=list)
    # A hull error about the nose does not start with the tail angle.
    with pytest.raises(ValueError) as e:
        gt.hull(-0.1, 1.0, 0.5, 0.2, 2.0, 25.0)
    assert not str(e.value).startswith("tail_angle_deg"), str(e.value)


def test_a_text_column_the_reader_needs_is_named():
    # Reliability round 2, item 5: a string column was reported as missing.
    frame = pd.read_csv(COMET)
    frame["density_kg_m3"] = frame["density_kg_m3"].map(lambda v: f"{v} kg/m3")
    with raises(ValueError, "data: column `density_kg_m3` is not numeric (object): the reader needs numbers"):
        gt.flight_fit(frame)
    # An extra text column is left out, as a CSV's is.
    frame = pd.read_csv(COMET)
    frame["note"] = "calm"
    assert gt.flight_fit(frame)["fitted"] == gt.flight_fit(pd.read_csv(COMET))["fitted"]
