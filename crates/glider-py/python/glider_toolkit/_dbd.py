"""Slocum binary files: ``dbd_info`` (``glider dbd info --json``), ``read_dbd`` (``glider dbd
export``) and ``flight_log`` (``glider flight-log``). What the commands print on stderr (files
left out, partial files read to their last whole data cycle) is issued as ``UserWarning``s."""
from __future__ import annotations

import os
import warnings
from typing import Iterable

import numpy as np

from . import _native
from ._convert import is_path


def _files(files) -> list[str]:
    if is_path(files):
        files = [files]
    out = [os.fspath(f) for f in files]
    if not out:
        raise ValueError("files: give at least one Slocum binary file")
    return out


def _cache(cache_dir) -> str | None:
    return None if cache_dir is None else os.fspath(cache_dir)


def _warn(done: dict) -> None:
    for w in done.pop("warnings"):
        warnings.warn(w, UserWarning, stacklevel=3)


def dbd_info(files, cache_dir=None, *, skip_bad_files: bool = False, keep_initial_line: bool = False,
             nmea: bool = False) -> dict:
    """What the files hold (``glider dbd info --json``): ``files`` (per file its computer,
    segment, header facts, data_cycles, start_s, end_s and ``partial``: what is read of a
    partial file, else None), ``segments``, ``sensors`` (name, units, bytes, computer),
    ``skipped``."""
    done = _native.dbd_info(_files(files), _cache(cache_dir), bool(skip_bad_files), bool(keep_initial_line),
                            bool(nmea))
    _warn(done)
    return done["report"]


def read_dbd(files, sensors: Iterable[str] | str | None = None, cache_dir=None, sync: str | None = None,
             skip_bad_files: bool = False, *, keep_initial_line: bool = False, nmea: bool = False) -> dict:
    """The sensors of the files (``glider dbd export``): a dict with ``time_s`` and one float
    array per sensor, in the command's column order, NaN where a data cycle did not update the
    sensor (the command's empty cells). ``sensors=None`` reads every sensor the files write.
    With ``sync`` (``--sync``), the rows are that sensor's values and the others are
    interpolated linearly onto their times (NaN outside a sensor's span)."""
    if isinstance(sensors, str):
        sensors = sensors.split(",")
    done = _native.read_dbd(_files(files), None if sensors is None else [str(s) for s in sensors],
                            _cache(cache_dir), None if sync is None else str(sync), bool(skip_bad_files),
                            bool(keep_initial_line), bool(nmea))
    _warn(done)
    columns = done["columns"]
    return {k: np.asarray(columns[k], dtype=float) for k in done["order"]}


def flight_log(files, cache_dir=None, lon: float | None = None, lat: float | None = None, pitch_scale: float = 1.0,
               pitch_offset: float = 0.0, columns: Iterable[str] | None = None, *, engine: str | None = None,
               skip_bad_files: bool = False, keep_initial_line: bool = False) -> dict:
    """The flight-fit input log made from the files (``glider flight-log``): a dict of float
    arrays time_s, pressure_bar, pitch_rad, buoyancy_change_cc, density_kg_m3 and, when the
    flight files log ``m_battpos``, battery_position_m (the columns of its CSV); `columns`
    selects some of them. `lon` and `lat` (deg) place the deployment for Absolute Salinity."""
    if lon is None or lat is None:
        raise ValueError("lon and lat: the deployment's position (deg), for Absolute Salinity")
    done = _native.flight_log(_files(files), _cache(cache_dir), float(lon), float(lat), float(pitch_scale),
                              float(pitch_offset), engine, bool(skip_bad_files), bool(keep_initial_line))
    _warn(done)
    log = {k: np.asarray(done["columns"][k], dtype=float) for k in done["order"]}
    if columns is None:
        return log
    if isinstance(columns, str):
        columns = columns.split(",")
    missing = [c for c in columns if c not in log]
    if missing:
        raise ValueError(f"columns: {', '.join(missing)} not in the log (it has {', '.join(log)})")
    return {c: log[c] for c in columns}
