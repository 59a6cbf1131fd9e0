"""read_dbd, dbd_info and flight_log: the Slocum binary files in Python, equal to `glider dbd
export`, `glider dbd info --json` and `glider flight-log` value for value, and partial files
read to their last whole data cycle with a warning."""
from __future__ import annotations

import math

import numpy as np
import pytest

import glider_toolkit as gt
from conftest import ROOT, glider_json, read_exact, run_glider

DBD = ROOT / "tests" / "data" / "comet-2016-174" / "dbd"
CACHE = DBD / "cache"
FILES = sorted(str(p) for p in DBD.iterdir() if p.suffix in (".dbd", ".ebd"))
TWO = [f for f in FILES if "-05-000." in f]


def equal(a: np.ndarray, b) -> bool:
    b = np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all((a == b) | (np.isnan(a) & np.isnan(b))))


def test_read_dbd_equals_dbd_export(tmp_path):
    out = tmp_path / "a.csv"
    done = run_glider("dbd", "export", *TWO, "--cache-dir", str(CACHE), "--sensors", "m_pitch,sci_water_pressure",
                      "--out", str(out))
    assert done.returncode == 0, done.stderr
    cli = read_exact(out)
    py = gt.read_dbd(TWO, ["m_pitch", "sci_water_pressure"], cache_dir=CACHE)
    assert list(py) == list(cli.columns) == ["time_s", "m_pitch", "sci_water_pressure"]
    for k in py:
        assert equal(py[k], cli[k]), k
    # --sync: the base sensor's times, the others interpolated onto them.
    done = run_glider("dbd", "export", *TWO, "--cache-dir", str(CACHE), "--sensors", "m_pitch,m_depth",
                      "--sync", "sci_water_pressure", "--out", str(out))
    assert done.returncode == 0, done.stderr
    cli = read_exact(out)
    py = gt.read_dbd(TWO, "m_pitch,m_depth", cache_dir=CACHE, sync="sci_water_pressure")
    assert list(py) == list(cli.columns)
    for k in py:
        assert equal(py[k], cli[k]), k
    # Every sensor the files write.
    every = gt.read_dbd(TWO, cache_dir=CACHE)
    info = gt.dbd_info(TWO, cache_dir=CACHE)
    assert len(every) == 1 + len({s["name"] for s in info["sensors"]})
    assert "m_battpos" in every


def test_dbd_info_equals_the_cli():
    assert gt.dbd_info(FILES, cache_dir=CACHE) == glider_json("dbd", "info", *FILES, "--cache-dir", str(CACHE))


def test_flight_log_equals_the_cli(tmp_path):
    out = tmp_path / "comet.csv"
    done = run_glider("flight-log", *FILES, "--cache-dir", str(CACHE), "--lon", "15", "--lat", "54",
                      "--pitch-scale", "0.86", "--pitch-offset", "-0.004", "--out", str(out))
    assert done.returncode == 0, done.stderr
    cli = read_exact(out)
    py = gt.flight_log(FILES, CACHE, lon=15, lat=54, pitch_scale=0.86, pitch_offset=-0.004)
    assert list(py) == list(cli.columns)
    assert "battery_position_m" in py and len(py["time_s"]) == 13140
    for k in py:
        assert equal(py[k], cli[k]), k
    some = gt.flight_log(FILES, CACHE, 15, 54, 0.86, -0.004, columns=["time_s", "pitch_rad"])
    assert list(some) == ["time_s", "pitch_rad"] and equal(some["pitch_rad"], cli["pitch_rad"])
    with pytest.raises(ValueError, match="lon and lat"):
        gt.flight_log(FILES, CACHE)
    with pytest.raises(ValueError, match="wingspan"):
        gt.flight_log(FILES, CACHE, 15, 54, columns=["wingspan"])


def test_a_partial_file_is_read_to_its_last_whole_cycle_with_a_warning(tmp_path):
    whole = TWO[0]
    data = open(whole, "rb").read()
    cut = tmp_path / "cut.dbd"
    cut.write_bytes(data[:-100])
    with pytest.warns(UserWarning, match="cut at byte .* whole data cycles are read"):
        part = gt.read_dbd([cut], ["m_pitch"], cache_dir=CACHE)
    full = gt.read_dbd([whole], ["m_pitch"], cache_dir=CACHE)
    n = len(part["time_s"])
    assert 10 < n < len(full["time_s"])
    assert equal(part["m_pitch"], full["m_pitch"][:n]) and equal(part["time_s"], full["time_s"][:n])
    with pytest.warns(UserWarning, match="cut at byte"):
        info = gt.dbd_info([cut], cache_dir=CACHE)
    assert "cut at byte" in info["files"][0]["partial"]
    assert info == glider_json("dbd", "info", str(cut), "--cache-dir", str(CACHE))
    # Only what cannot be decoded is an error.
    cut.write_bytes(data[:60])
    with pytest.raises(ValueError):
        gt.read_dbd([cut], ["m_pitch"], cache_dir=CACHE)
    assert not math.isnan(full["m_pitch"][0])


def test_flight_fit_per_profile_from_the_raw_files_equals_the_cli(tmp_path):
    """flight_fit with per, dbd and columns: the CLI's `--per profile --dbd` report, and the
    same fit from a CSV whose columns carry other names."""
    flags = ["--fit", "cd0", "--per", "profile", "--set", "ah=3.8,cd1=10.5"]
    cli = glider_json("flight-fit", "--dbd", *FILES, "--cache-dir", str(CACHE), "--lon", "15", "--lat", "54",
                      "--pitch-scale", "0.86", "--pitch-offset", "-0.004", *flags)
    py = gt.flight_fit(None, fit="cd0", per="profile", set={"ah": 3.8, "cd1": 10.5}, dbd=FILES, cache_dir=CACHE,
                       lon=15, lat=54, pitch_scale=0.86, pitch_offset=-0.004)
    py.pop("trace")
    cli.pop("log")
    assert py == cli
    assert len(py["per_segment"]["segments"]) > 10 and py["profiles"]["dives"] > 10
    out = tmp_path / "comet.csv"
    assert run_glider("flight-log", *FILES, "--cache-dir", str(CACHE), "--lon", "15", "--lat", "54", "--pitch-scale",
                      "0.86", "--pitch-offset", "-0.004", "--out", str(out)).returncode == 0
    frame = read_exact(out).rename(columns={"pitch_rad": "m_pitch_rad"})
    renamed = tmp_path / "renamed.csv"
    frame.to_csv(renamed, index=False)
    mapped = gt.flight_fit(renamed, fit="cd0", per="profile", set={"ah": 3.8, "cd1": 10.5},
                           columns={"pitch_rad": "m_pitch_rad"})
    assert mapped["fitted"] == py["fitted"]
    with pytest.raises(ValueError, match="per hours: 0: must be > 0 hours"):
        gt.flight_fit(renamed, per="hours:0", columns="pitch_rad=m_pitch_rad")
    with pytest.raises(ValueError, match="per_param"):
        gt.flight_fit(renamed, per="profile", per_param="cd0", columns="pitch_rad=m_pitch_rad")
