"""identify(model="slocum"): the full Slocum model from the comet raw files' log, equal to
`glider identify --model slocum --json`, from a path and from arrays."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import glider_toolkit as gt
from conftest import COMET, ROOT, glider_json, run_glider

DBD = ROOT / "tests" / "data" / "comet-2016-174" / "dbd"


@pytest.fixture(scope="module")
def raw_log(tmp_path_factory) -> str:
    """The comet log with the battery, made from the raw files by `glider flight-log`."""
    out = tmp_path_factory.mktemp("slocum") / "comet-raw.csv"
    files = sorted(str(p) for p in DBD.iterdir() if p.suffix in (".dbd", ".ebd"))
    done = run_glider(
        "flight-log", *files, "--cache-dir", str(DBD / "cache"), "--lon", "15", "--lat", "54",
        "--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--out", str(out),
    )
    assert done.returncode == 0, done.stderr
    return str(out)


def plain(x):
    """Arrays as lists, recursively, for an exact comparison with the CLI's JSON."""
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, dict):
        return {k: plain(v) for k, v in x.items()}
    if isinstance(x, list):
        return [plain(v) for v in x]
    return x


def test_identify_slocum_equals_the_cli(raw_log):
    cli = glider_json("identify", "--model", "slocum", "--data", raw_log, "--adcp", str(COMET))
    py = gt.identify(None, None, raw_log, model="slocum", adcp=COMET)
    trace = py.pop("trace")
    # The same numbers: the estimates and their errors bit for bit; the source names differ.
    for key in ("estimates", "correlation", "outputs", "pitch_comparison", "adcp", "iterations", "steady_cd0"):
        assert plain(py[key]) == cli[key], key
    assert py["model"] == "slocum" and py["samples"] == cli["samples"] == 13140
    assert set(trace) == {
        "time_s", "pitch_observed_rad", "pitch_model_rad", "depth_observed_m", "depth_model_m",
        "speed_model_m_s", "alpha_rad", "w_model_m_s",
    }
    flown = np.isfinite(trace["pitch_model_rad"])
    assert flown.sum() == cli["flown_samples"]
    big = flown & (np.abs(trace["pitch_observed_rad"]) > np.radians(11))
    rms = np.degrees(np.sqrt(np.mean((trace["pitch_model_rad"][big] - trace["pitch_observed_rad"][big]) ** 2)))
    assert rms == pytest.approx(cli["pitch_comparison"]["model_rms_deg"], rel=1e-12)


def test_identify_slocum_from_arrays_equals_from_the_file(raw_log, tmp_path):
    frame = pd.read_csv(raw_log)
    from_file = gt.identify(None, None, raw_log, model="slocum", outputs=["pitch", "w"])
    out = tmp_path / "fit.toml"
    from_arrays = gt.identify(None, None, frame, model="slocum", outputs="pitch,w", out_params=out)
    assert plain(from_arrays["estimates"]) == plain(from_file["estimates"])
    # The written vehicle file starts a fit at its optimum.
    again = gt.identify(out, None, frame, model="slocum", outputs="pitch,w")
    for a, b in zip(from_arrays["estimates"], again["estimates"]):
        assert abs(a["estimate"] - b["estimate"]) < 1e-3 * a["std_error_corrected"], a["name"]


def test_identify_slocum_errors(raw_log):
    with pytest.raises(ValueError, match="battery_position_m"):
        gt.identify(None, None, COMET, model="slocum")
    with pytest.raises(ValueError, match="wingspan"):
        gt.identify(None, None, raw_log, model="slocum", estimate=["cd0", "wingspan"])
    with pytest.raises(ValueError, match="schedule"):
        gt.identify(None, "x.csv", raw_log, model="slocum")
    with pytest.raises(ValueError, match="model"):
        gt.identify(None, None, raw_log, model="seaglider")
    with pytest.raises(ValueError, match="speed"):
        gt.identify(None, None, raw_log, model="slocum", outputs=["pitch", "speed"])


def test_identify_slocum_from_the_raw_files_equals_the_cli(raw_log, tmp_path):
    """dbd=... builds the log as `glider identify --dbd` does; out= writes the CLI's trace."""
    files = sorted(str(p) for p in DBD.iterdir() if p.suffix in (".dbd", ".ebd"))
    cli_trace, py_trace = tmp_path / "cli.csv", tmp_path / "py.csv"
    cli = glider_json(
        "identify", "--model", "slocum", "--dbd", *files, "--cache-dir", str(DBD / "cache"), "--lon", "15",
        "--lat", "54", "--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--outputs", "pitch,w",
        "--out", str(cli_trace),
    )
    py = gt.identify(
        None, None, None, model="slocum", dbd=files, cache_dir=DBD / "cache", lon=15, lat=54, pitch_scale=0.86,
        pitch_offset=-0.004, outputs="pitch,w", out=py_trace,
    )
    assert plain(py["estimates"]) == cli["estimates"]
    assert py["source"] == cli["source"] == f"the {len(files)} --dbd files"
    assert py_trace.read_bytes() == cli_trace.read_bytes()
    # A CSV whose columns carry other names, mapped by `columns` (a dict or the CLI's text).
    frame = pd.read_csv(raw_log).rename(columns={"pitch_rad": "m_pitch", "battery_position_m": "m_battpos_m"})
    renamed = tmp_path / "renamed.csv"
    frame.to_csv(renamed, index=False)
    mapped = gt.identify(
        None, None, renamed, model="slocum", outputs="pitch,w",
        columns={"pitch_rad": "m_pitch", "battery_position_m": "m_battpos_m"},
    )
    assert plain(mapped["estimates"]) == cli["estimates"]
    with pytest.raises(ValueError, match="only for model"):
        gt.identify(None, None, raw_log, dbd=files)
    with pytest.raises(ValueError, match="lon and lat"):
        gt.identify(None, None, None, model="slocum", dbd=files, cache_dir=DBD / "cache")


def test_identify_slocum_dive_by_dive_equals_the_cli(raw_log):
    cli = glider_json("identify", "--model", "slocum", "--data", raw_log, "--per", "dive")
    py = gt.identify(None, None, raw_log, model="slocum", per="dive")
    assert plain(py["per_dive"]) == cli["per_dive"]
    assert len(py["per_dive"]["dives"]) == py["stretches"] == 14
    with pytest.raises(ValueError, match="per"):
        gt.identify(None, None, raw_log, model="slocum", per="profile")
