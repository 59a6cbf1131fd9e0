"""Fleet-scale runs: many flight-model calibrations or many input designs, mapped over a
``dask.distributed`` client when one is given, one after the other otherwise. The results do
not depend on where a task runs: each is the same deterministic computation, and the rows come
back in the order of the inputs.

Point a client at a real cluster by its scheduler address::

    from dask.distributed import Client
    client = Client("tcp://scheduler.example.org:8786")   # every worker: pip install glider-toolkit
    table = fleet.flight_fit_many(logs, client=client, fit=("cd0", "mg"))

(docs/python.md, "Fleet runs on Dask").
"""
from __future__ import annotations

import os
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from ._api import design, flight_fit
from ._model import Vehicle


def _named(items: Any, what: str) -> list[tuple[str, Any]]:
    """(name, item) pairs: a mapping's keys, a path's name, else the position."""
    if isinstance(items, Mapping):
        return [(str(k), v) for k, v in items.items()]
    if isinstance(items, (str, os.PathLike)):
        items = [items]
    out = []
    for i, item in enumerate(items):
        if isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], str):
            out.append(item)
        elif isinstance(item, (str, os.PathLike)):
            out.append((os.fspath(item), item))
        else:
            out.append((f"{what}{i}", item))
    return out


def _map(func: Callable, args: Sequence[tuple], client: Any) -> list:
    """`func(*a)` for each `a`, on the client's workers when there is one (results in order)."""
    if client is None:
        return [func(*a) for a in args]
    futures = [client.submit(func, *a, pure=False) for a in args]
    return client.gather(futures)


def _fit_row(name: str, data: Any, fit_kwargs: dict) -> dict:
    """One log's calibration as one table row."""
    r = flight_fit(data, **fit_kwargs)
    row: dict[str, Any] = {"log": name}
    for p, v in r["fitted"].items():
        row[p] = v
        row[f"{p}_se"] = r["std_error"][p]
    row["rms_vertical_speed"] = r["rms_vertical_speed"]
    row["samples_used"] = r["samples_used"]
    row["iterations"] = r["iterations"]
    adcp = r.get("adcp")
    row["adcp_rms"] = adcp["rms"] if adcp else np.nan
    row["k_d0"], row["k_l"], row["k_d"] = r["k_d0"], r["k_l"], r["k_d"]
    return row


def flight_fit_many(logs: Any, client: Any = None, **fit_kwargs: Any) -> pd.DataFrame:
    """Calibrates the flight model on every log (paths, DataFrames or dicts of arrays; a dict
    names them, e.g. the output of `split_dives`), with the same keyword arguments as
    `glider_toolkit.flight_fit`. One row per log: ``log``, each fitted constant and its
    standard error (``<name>_se``), ``rms_vertical_speed``, ``samples_used``, ``iterations``,
    ``adcp_rms`` and the K form. With a ``dask.distributed`` client the fits run on its workers."""
    named = _named(logs, "log")
    rows = _map(_fit_row, [(n, d, fit_kwargs) for n, d in named], client)
    return pd.DataFrame(rows)


def split_dives(data: Any, surface_depth: float = 2.0) -> dict[str, pd.DataFrame]:
    """A log split into dives: a new dive starts each time the glider leaves the surface layer
    (pressure in dbar taken as metres, shallower than `surface_depth` [m]) after having been
    deeper. Returns {"dive01": frame, ...} in time order (the rows at the surface before the
    first dive belong to it)."""
    frame = data if isinstance(data, pd.DataFrame) else pd.DataFrame(dict(data))
    depth = frame["pressure_bar"].to_numpy(dtype=np.float64) * 10.0
    shallow = depth < surface_depth
    # A dive starts where the glider leaves the surface layer, once it has been deeper since
    # the previous start (the rows before the first dive belong to it).
    edges = [0]
    for s in np.flatnonzero(shallow[:-1] & ~shallow[1:]) + 1:
        if not shallow[edges[-1]:s].all():
            edges.append(int(s))
    edges.append(len(frame))
    dives = [frame.iloc[a:b] for a, b in zip(edges[:-1], edges[1:]) if b > a]
    return {f"dive{k + 1:02d}": d.reset_index(drop=True) for k, d in enumerate(dives)}


def split_days(data: Any) -> dict[str, pd.DataFrame]:
    """A log split by UTC day of ``time_s`` (seconds since 1970): {"2016-06-23": frame, ...}."""
    frame = data if isinstance(data, pd.DataFrame) else pd.DataFrame(dict(data))
    day = pd.to_datetime(frame["time_s"], unit="s", utc=True).dt.strftime("%Y-%m-%d")
    return {d: g.reset_index(drop=True) for d, g in frame.groupby(day, sort=True)}


def _design_row(name: str, vehicle: Vehicle, design_kwargs: dict) -> dict:
    """One vehicle's design as one table row."""
    r = design(vehicle, **design_kwargs)
    opt, conv = r["optimal"], r["conventional"]
    return {
        "vehicle": name,
        "criterion": r["criterion"],
        "optimal_cost": opt["cost"],
        "conventional_cost": conv["cost"],
        "cost_ratio": r["cost_ratio"],
        "optimal_duration": opt["duration"],
        "constraints_ok": r["constraints_ok"],
        "max_abs_alpha_deg": r["max_abs_alpha_deg"],
        "evaluations": r["evaluations"],
        "optimal_schedule": opt["schedule"],
        "conventional_schedule": conv["schedule"],
    }


def design_sweep(
    vehicles_or_params: Any,
    client: Any = None,
    base: Vehicle | None = None,
    **design_kwargs: Any,
) -> pd.DataFrame:
    """Designs the optimal input for every vehicle: `Vehicle` objects or paths, or dicts of
    parameters set on `base` (default: the report's glider), e.g.
    ``[{"k_d0": 2.0}, {"k_d0": 2.3}]``; a dict of them names the rows. The keyword arguments
    are those of `glider_toolkit.design` (config, overrides). One row per vehicle: criterion,
    optimal and conventional cost, their ratio, duration, constraints_ok, max_abs_alpha_deg,
    evaluations and both schedules. With a ``dask.distributed`` client the designs run on its
    workers."""
    named = _named(vehicles_or_params, "vehicle")
    jobs = []
    for name, item in named:
        if isinstance(item, Vehicle):
            v = item
        elif isinstance(item, (str, os.PathLike)):
            v = Vehicle.from_toml(item)
        elif isinstance(item, Mapping):
            v = Vehicle((base or Vehicle.report()).to_toml_str(), (base or Vehicle.report()).source)
            for k, value in item.items():
                setattr(v, k, value)
            if not isinstance(vehicles_or_params, Mapping):
                name = ",".join(f"{k}={value}" for k, value in item.items())
        else:
            raise TypeError(f"vehicles_or_params: expected Vehicles, paths or dicts of parameters, got {type(item).__name__}")
        jobs.append((name, v, design_kwargs))
    return pd.DataFrame(_map(_design_row, jobs, client))
