"""Every documented function on the README's inputs against the golden outputs of the `glider`
commands (crates/glider-cli/tests/golden, kept by crates/glider-cli/tests/golden.rs): the same
numbers bit for bit, so that a change of the library crates that changes no golden file
changes no Python result either. No binary is needed: the golden files are the CLI's output.

Compared exactly: every key the function shares with the command's JSON (floats by their bits,
arrays element by element), the CSV columns of `simulate` and of `flight_fit`'s trace (the
CLI's `--out`), the designed schedules (the files of `--out-optimal`/`--out-conventional`).
The keys that only one side has are listed in each test, so a key added or dropped shows.
`identify` is compared whole, on the README's omega2, v1, v3 data and on the pitch-depth-speed
log, with each of its options the golden cases use; `design` for those sensors against the
text report (the README gives that run without --json) and its schedule.
"""
import csv
import json
import math
import re

import numpy as np
import pytest

import glider_toolkit as gt
from conftest import COMET, COMET_REFERENCE, PARAMS, PULSES, ROOT

GOLDEN = ROOT / "crates" / "glider-cli" / "tests" / "golden"
GUESS = ROOT / "examples" / "guess-glider.toml"
SENSORS = dict(outputs=("theta", "depth", "speed"), noise=(2e-3, 0.02, 0.01), initial_state="trim")


def golden_json(case: str) -> dict:
    """The JSON report a golden case printed."""
    return json.loads((GOLDEN / case / "stdout").read_text())


def golden_csv(case: str, name: str) -> dict:
    """A CSV a golden case wrote, as columns of floats read exactly (empty cells NaN)."""
    with open(GOLDEN / case / name, newline="") as f:
        rows = list(csv.reader(f))
    return {h: [float(r[i]) if r[i] != "" else math.nan for r in rows[1:]] for i, h in enumerate(rows[0])}


def same(py, cli, where: str = "") -> None:
    """`py` equals the JSON value `cli` exactly: floats by their bits (NaN equal to NaN),
    numpy arrays as lists, dicts key by key (the same keys)."""
    if isinstance(py, np.ndarray):
        py = py.tolist()
    if isinstance(py, dict):
        assert isinstance(cli, dict), where
        assert set(py) == set(cli), f"{where}: keys {sorted(set(py) ^ set(cli))} on one side only"
        for k in py:
            same(py[k], cli[k], f"{where}.{k}")
    elif isinstance(py, (list, tuple)):
        assert isinstance(cli, list) and len(py) == len(cli), f"{where}: {len(py)} vs {len(cli)} items"
        for i, (a, b) in enumerate(zip(py, cli)):
            same(a, b, f"{where}[{i}]")
    elif isinstance(py, float) or isinstance(cli, float):
        assert isinstance(py, (int, float)) and not isinstance(py, bool), f"{where}: {py!r} vs {cli!r}"
        a, b = float(py), float(cli)
        assert (math.isnan(a) and math.isnan(b)) or a.hex() == b.hex(), f"{where}: {a!r} vs {b!r}"
    else:
        assert py == cli and type(py) is type(cli), f"{where}: {py!r} vs {cli!r}"


def same_shared(py: dict, cli: dict, python_only: set, cli_only: set) -> None:
    """`py` equals `cli` on their shared keys; the keys only one has are the ones listed."""
    assert set(py) - set(cli) == python_only
    assert set(cli) - set(py) == cli_only
    same({k: py[k] for k in set(py) & set(cli)}, {k: cli[k] for k in set(py) & set(cli)})


def same_columns(py: dict, columns: dict, names=None) -> None:
    """Arrays of `py` equal the CSV columns (`names` maps a CSV column to its key in `py`)."""
    names = names or {c: c for c in columns}
    for col, key in names.items():
        a, b = np.asarray(py[key], dtype=np.float64), np.array(columns[col], dtype=np.float64)
        assert a.shape == b.shape, col
        assert np.array_equal(a, b, equal_nan=True) and a.tobytes() == b.tobytes(), col


def same_schedule(s: gt.Schedule, case: str, name: str) -> None:
    """A schedule equals a written schedule CSV to the bit."""
    c = golden_csv(case, name)
    same([s.t_start, s.fore, s.aft, s.rate],
         [c["t_start_s"], c["fore_cmd_kg"], c["aft_cmd_kg"], c["max_rate_kg_per_s"]], f"{case}/{name}")


def rust_e(x: float) -> str:
    """`x` as Rust formats `{:.6e}` (no exponent padding, no plus sign): 7.388306e-4."""
    m, e = f"{x:.6e}".split("e")
    return f"{m}e{int(e)}"


def test_steady():
    same(gt.steady(gt.Vehicle.from_toml(PARAMS), -30, speed=0.4), golden_json("steady-json"))


def test_simulate_is_the_trajectory_csv():
    py = gt.simulate(PARAMS, PULSES, 250)
    traj = golden_csv("simulate-json", "traj.csv")
    assert list(py) == list(traj)
    same_columns(py, traj)
    final = golden_json("simulate-json")["final"]
    assert {k: py[k][-1] for k in final} == final


def test_simulate_six_dof_is_the_spiral_csv():
    py = gt.simulate(None, None, 30, model="six-dof", rp2=0.02)
    spiral = golden_csv("simulate-six-dof", "spiral.csv")
    assert list(py) == list(spiral)
    same_columns(py, spiral)


def test_fisher():
    py = gt.fisher(gt.Vehicle.from_toml(PARAMS), gt.Schedule.from_csv(PULSES), 250)
    same(py, golden_json("fisher-json"))


@pytest.fixture(scope="module")
def design():
    return gt.design(PARAMS)


def test_design(design):
    cli = golden_json("design-json")
    py = {k: v for k, v in design.items() if k not in ("optimal", "conventional")}
    same_shared(py, cli, set(), {"optimal", "conventional", "stages", "elapsed_s", "search_s", "refine_s"})
    for which, name in (("optimal", "opt.csv"), ("conventional", "conv.csv")):
        part = dict(design[which])
        schedule = part.pop("schedule")
        same_schedule(schedule, "design", name)
        same_schedule(schedule, "design-json", name)
        same_shared(part, cli[which], set(), {"schedule"})


def test_design_for_pitch_depth_and_speed_and_the_redesign():
    for case, vehicle in (("real-design", None),
                          ("real-redesign", gt.Vehicle.from_toml(GOLDEN / "real-identify-fills-json" / "fit.toml"))):
        r = gt.design(vehicle, **SENSORS)
        if case == "real-design":
            same_schedule(r["optimal"]["schedule"], case, "opt.csv")
        text = (GOLDEN / case / "stdout").read_text().splitlines()
        opt, conv = r["optimal"]["cost"], r["conventional"]["cost"]
        assert text[0] == (f"criterion a_optimal: optimal {rust_e(opt)}, conventional {rust_e(conv)} "
                           f"(ratio {opt / conv:.4f})"), case
        assert text[1] == f"duration {r['optimal']['duration']:g} s, max |alpha| {r['max_abs_alpha_deg']:.4f} deg, " \
                          "constraints ok", case
        assert re.fullmatch(rf"{r['evaluations']} candidates evaluated in <masked> s", text[-1]), case


@pytest.mark.parametrize("method", ["output-error", "equation-error"])
def test_identify_on_the_measured_optimal_input(method):
    py = gt.identify(GUESS, GOLDEN / "design" / "opt.csv", GOLDEN / "simulate-noise" / "meas.csv", method=method)
    same(py, golden_json(f"identify-{method}-json"))


def test_identify_with_a_subset_fixed_noise_and_the_start_estimated():
    py = gt.identify(GUESS, GOLDEN / "design" / "opt.csv", GOLDEN / "simulate-noise" / "meas.csv",
                     initial_state="estimate", estimate=("k_d0", "k_d", "k_m0", "k_m"), noise=(1e-3, 5e-3, 5e-3),
                     lags=4)
    same(py, golden_json("identify-estimate-json"))


def test_identify_from_the_equation_error_start():
    py = gt.identify(GUESS, GOLDEN / "design" / "opt.csv", GOLDEN / "simulate-noise" / "meas.csv",
                     start="equation-error", solver="nalgebra")
    same(py, golden_json("identify-start-equation-error-json"))


REAL = dict(outputs=("theta", "depth", "speed"), noise=(2e-3, 0.02, 0.01))


def real_log(case="real-simulate-log", name="sim.csv"):
    """The pitch-depth-speed log of the golden cases (`t,theta,depth,speed` from the simulated
    CSV, the numbers copied as they are, as the Rust golden test writes it)."""
    sim = golden_csv(case, name)
    return {"t": sim["t"], "theta": sim["theta"], "depth": sim["z"], "speed": sim["speed"]}


def test_identify_pitch_depth_speed_from_the_known_fills_with_the_fitted_vehicle(tmp_path):
    log = real_log()
    out = tmp_path / "fit.toml"
    py = gt.identify(GUESS, GOLDEN / "real-design" / "opt.csv", log, initial_state="trim",
                     initial_fills=(0.760028, 0.310761), out_params=out, **REAL)
    same(py, golden_json("real-identify-fills-json"))
    assert out.read_text() == (GOLDEN / "real-identify-fills-json" / "fit.toml").read_text()


def test_identify_pitch_depth_speed_from_the_known_glide():
    py = gt.identify(GUESS, GOLDEN / "real-design" / "opt.csv", real_log(), glide_angle_deg=-30, speed=0.4,
                     **REAL)
    same(py, golden_json("real-identify-glide-json"))


def test_identify_two_experiments_jointly():
    log, log2 = real_log(), real_log("real-simulate-log-2", "sim2.csv")
    opt = GOLDEN / "real-design" / "opt.csv"
    py = gt.identify(GUESS, [opt, opt], [log, log2], initial_state="trim", initial_fills=(0.760028, 0.310761), **REAL)
    same(py, golden_json("real-identify-two-json"))
    # The same log twice would fit its samples twice: refused.
    with pytest.raises(ValueError, match="experiments 1 and 2 have the same data"):
        gt.identify(GUESS, [opt, opt], [log, log], initial_state="trim", initial_fills=(0.760028, 0.310761), **REAL)


def test_identify_warns_of_a_start_held_at_the_guess():
    with pytest.warns(UserWarning) as caught:
        py = gt.identify(GUESS, GOLDEN / "real-design" / "opt.csv", real_log(), initial_state="known",
                         initial_fills=(0.760028, 0.310761), initial_depth=0, **REAL)
    stderr = (GOLDEN / "real-identify-known-glide" / "stderr").read_text().splitlines()
    # The CLI's message names the file and the flags; here the columns are `data` and the flags
    # are keywords.
    def as_python(line: str) -> str:
        line = line.removeprefix("warning: ").replace("log.csv", "data")
        return re.sub(r"--([a-z][a-z0-9-]*)", lambda m: m.group(1).replace("-", "_"), line)

    assert [str(w.message) for w in caught] == [as_python(line) for line in stderr]
    assert "glide_angle_deg -30 speed 0.4" in str(caught[0].message)
    text = (GOLDEN / "real-identify-known-glide" / "stdout").read_text().splitlines()
    for name, est, se, corrected in zip(py["parameters"], py["estimate"], py["std_error"], py["std_error_corrected"]):
        assert f"  {name:<10} {est:>14.6f} " in "\n".join(text)


def test_flight_fit_and_its_trace():
    py = gt.flight_fit(str(COMET), **COMET_REFERENCE)
    same_shared({k: v for k, v in py.items() if k != "trace"}, golden_json("flight-fit-json"), set(), {"log"})
    flight = golden_csv("flight-fit-json", "flight.csv")
    names = {"time_s": "time_s", "pitch_rad": "pitch", "alpha_rad": "alpha", "speed_m_s": "speed",
             "horizontal_speed_m_s": "horizontal_speed", "w_model_m_s": "w_model", "w_observed_m_s": "w_observed"}
    same_columns(py["trace"], flight, names)
    assert py["trace"]["in_window"].tolist() == [x == 1.0 for x in flight["in_window"]]
    assert set(py["trace"]) == set(names.values()) | {"in_window"}


def test_hull():
    py = gt.hull(nose_length=0.042, body_length=0.688, tail_length=0.1, diameter=0.085, nose_index=3,
                 tail_angle_deg=25, speed=0.5, density=1005, viscosity=1.33e-3, y_plus=2.4)
    same(py, golden_json("hull-json"))


def test_identify_has_a_keyword_for_every_flag_of_the_command():
    """Every flag of `glider identify --help` is a keyword of `identify` (named as the flag,
    dashes as underscores; --params is `vehicle`, --json is what the function returns, and
    --figure is drawn by the command: the function returns the arrays it draws, `trace`)."""
    import inspect

    from conftest import run_glider

    help_text = run_glider("identify", "--help").stdout
    flags = set(re.findall(r"^\s+--([a-z0-9-]+)", help_text, re.MULTILINE)) - {"help", "json", "figure"}
    keywords = set(inspect.signature(gt.identify).parameters)
    named = {{"params": "vehicle"}.get(f, f.replace("-", "_")) for f in flags}
    assert len(flags) >= 20, flags
    assert named <= keywords, f"flags without a keyword: {sorted(named - keywords)}"


def test_identify_slocum_writes_the_readme_commands_trace(tmp_path):
    """The README's full Slocum model from the raw files: the same trace, byte for byte (its
    SHA-256 in the golden copy), and the printed estimates."""
    import hashlib

    dbd = ROOT / "tests" / "data" / "comet-2016-174" / "dbd"
    files = sorted(str(p) for p in dbd.iterdir() if p.suffix in (".dbd", ".ebd"))
    trace = tmp_path / "trace.csv"
    py = gt.identify(None, None, None, model="slocum", dbd=files, cache_dir=dbd / "cache", lon=15, lat=54,
                     pitch_scale=0.86, pitch_offset=-0.004, adcp=COMET, out=trace)
    case = GOLDEN / "identify-slocum"
    digest = (case / "trace.csv.sha256").read_text().split()[-1]
    assert hashlib.sha256(trace.read_bytes()).hexdigest() == digest
    printed = (case / "stdout").read_text()
    for e in py["estimates"]:
        assert f"{e['estimate']:.6f}" in printed, e["name"]
