"""The commands of the `glider` tool as functions (docs/python.md, "API"). Each returns the
command's JSON report as a dict, its lists of numbers as numpy arrays."""
from __future__ import annotations

import json
import os
import warnings
from typing import Any, Iterable, Mapping

import numpy as np

from . import _native
from ._convert import arrays, count, is_path, names, real, write_atomic
from ._model import Schedule, Vehicle

#: The outputs observed by `fisher` (and fitted by `identify`) in this version.
DEFAULT_OUTPUTS = ("omega2", "v1", "v3")
#: The six hydrodynamic coefficients, the default parameter set of `fisher`.
SIX = ("k_l0", "k_l", "k_d0", "k_d", "k_m0", "k_m")


def _vehicle(v: Vehicle | str | os.PathLike | None) -> Vehicle:
    if v is None:
        return Vehicle.report()
    if isinstance(v, Vehicle):
        return v
    if is_path(v):
        return Vehicle.from_toml(v)
    raise TypeError(f"vehicle: expected a Vehicle or a path, got {type(v).__name__}")


def _schedule(s: Schedule | str | os.PathLike) -> Schedule:
    if isinstance(s, Schedule):
        return s
    if is_path(s):
        return Schedule.from_csv(s)
    raise TypeError(f"schedule: expected a Schedule or a path, got {type(s).__name__}")


def _outputs(outputs: Iterable[str]) -> None:
    if tuple(names(outputs)) != DEFAULT_OUTPUTS:
        raise ValueError(f"outputs {','.join(names(outputs))}: this version observes omega2, v1, v3 (the default)")


def steady(
    vehicle: Vehicle | str | os.PathLike | None,
    glide_angle_deg: float,
    speed: float | None = None,
    excess_mass: float | None = None,
) -> dict:
    """The steady glide at the glide-path angle [deg] with the speed [m/s] or the excess mass
    [kg] (``glider steady --json``)."""
    return _native.steady(_vehicle(vehicle)._arg, real("glide_angle_deg", glide_angle_deg), speed, excess_mass)


def simulate(
    vehicle: Vehicle | str | os.PathLike | None,
    schedule: Schedule | str | os.PathLike | None,
    duration: float,
    dt: float = 0.1,
    model: str = "planar",
    *,
    integrator: str = "adaptive",
    step: float | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-9,
    glide_angle_deg: float = -30.0,
    speed: float = 0.4,
    rp2: float = 0.0,
    heading_deg: float = 0.0,
) -> dict:
    """Simulates from the steady glide under the schedule (None: the trim fills are kept) for
    `duration` [s], output every `dt` [s] (``glider simulate``: `dt` is its
    ``--output-interval``, `step` its ``--dt``). Returns the CSV columns as arrays:
    t, x, z, theta, omega2, v1, v3, alpha, speed, fore_fill, aft_fill (and y, phi, psi, v2,
    omega1, omega3 with ``model="six-dof"``)."""
    sched = None if schedule is None else _schedule(schedule)._arg
    pairs = _native.simulate(
        _vehicle(vehicle)._arg, sched, real("duration", duration), real("dt", dt), model, integrator, step,
        real("rtol", rtol), real("atol", atol), real("glide_angle_deg", glide_angle_deg), real("speed", speed), real("rp2", rp2), real("heading_deg", heading_deg),
    )
    return dict(pairs)


def fisher(
    vehicle: Vehicle | str | os.PathLike | None,
    schedule: Schedule | str | os.PathLike,
    duration: float,
    outputs: Iterable[str] = DEFAULT_OUTPUTS,
    noise: Iterable[float] | None = None,
    *,
    sample_interval: float = 1.0,
    parameters: Iterable[str] = SIX,
    initial_state: str = "known",
    initial_depth: float | None = None,
    glide_angle_deg: float = -30.0,
    speed: float = 0.4,
    rtol: float = 1e-8,
    atol: float = 1e-9,
) -> dict:
    """The Fisher information of the schedule over `duration` [s] (``glider fisher --json``):
    keys parameters, nominal, fim (matrix), crb_sd, criteria {a_optimal, d_optimal, e_optimal},
    samples, sample_interval, noise, outputs {names, noise}, initial_state, duration.

    `outputs` are any of omega2 [rad/s], v1, v3 [m/s], theta [rad], depth [m, positive down],
    speed [m/s], alpha [rad], w [m/s, positive down], with one `noise` standard deviation each
    (in their units; the default outputs omega2, v1, v3 default to 1e-3, 5e-3, 5e-3).
    `initial_state` is ``known``, ``trim`` (steady glide of the initial fills, with its
    derivative) or ``estimate`` (omega2_0, v1_0, v3_0, theta_0 as extra unknowns);
    `initial_depth` [m] is the known depth at t = 0 (without it and with depth among the
    outputs, the offset depth0 is an extra unknown)."""
    v, s = _vehicle(vehicle), _schedule(schedule)
    options = {
        "sample_interval": real("sample_interval", sample_interval), "outputs": ",".join(names(outputs)),
        "noise": None if noise is None else [real("noise", x) for x in noise], "parameters": list(parameters),
        "initial_state": str(initial_state), "initial_depth": None if initial_depth is None else real("initial_depth", initial_depth),
        "glide_angle_deg": real("glide_angle_deg", glide_angle_deg), "speed": real("speed", speed), "rtol": real("rtol", rtol), "atol": real("atol", atol),
    }
    return _native.fisher(v._arg, s._arg, real("duration", duration), options)


def design(
    vehicle: Vehicle | str | os.PathLike | None,
    config: str | os.PathLike | None = None,
    *,
    outputs: Iterable[str] = DEFAULT_OUTPUTS,
    noise: Iterable[float] | None = None,
    initial_state: str = "known",
    initial_depth: float | None = None,
    estimate: Iterable[str] = SIX,
    **overrides: Mapping[str, Any],
) -> dict:
    """The optimal input and the conventional baseline (``glider design --json``). `config` is
    a design.toml; each override is a section with keys in place of the file's, e.g.
    ``design(v, grid={"stages": 2}, search={"beam_width": 8})``. ``optimal`` and
    ``conventional`` each hold a `Schedule`, its ``cost`` and ``duration`` [s].

    `outputs`, `noise`, `initial_state` and `initial_depth` say what the experiment observes,
    as in `fisher` (without `noise`, the default outputs take the configuration's noise);
    `estimate` names the estimated parameters (``--estimate``)."""
    cfg = None if config is None else _native.design_config_from_path(os.fspath(config))
    for section, keys in overrides.items():
        if not isinstance(keys, Mapping):
            raise ValueError(f"{section}: an override section takes a dict of keys, e.g. search={{'beam_width': 8}}")
    r = _native.design(
        _vehicle(vehicle)._arg, cfg, json.dumps(overrides), ",".join(names(outputs)),
        None if noise is None else [real("noise", x) for x in noise], str(initial_state),
        None if initial_depth is None else real("initial_depth", initial_depth), list(estimate),
    )
    for which in ("optimal", "conventional"):
        part = r[which]
        part["schedule"] = Schedule._from_text(part.pop("schedule_csv"), f"{which} schedule")
    return r


def identify(
    vehicle: Vehicle | str | os.PathLike | None,
    schedule: Schedule | str | os.PathLike | Iterable[Schedule | str | os.PathLike] | None,
    data: Any,
    method: str = "output-error",
    *,
    model: str = "report",
    outputs: Iterable[str] | None = None,
    noise: Iterable[float] | None = None,
    estimate: Iterable[str] | None = None,
    initial_state: str | None = None,
    initial_theta_deg: float | None = None,
    initial_fills: Iterable[float] | None = None,
    initial_depth: float | None = None,
    duration: float | None = None,
    glide_angle_deg: float = -30.0,
    speed: float = 0.4,
    start: str = "params",
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_iterations: int = 50,
    sg_half_width: int = 5,
    sg_degree: int = 3,
    theta: str = "auto",
    lags: int | None = None,
    solver: str = "faer",
    out_params: str | os.PathLike | None = None,
    min_depth: float = 10.0,
    max_depth: float = 35.0,
    surface_depth: float = 0.5,
    adcp: str | os.PathLike | None = None,
    rho0: float = 1004.0,
    columns: str | Mapping[str, str] | None = None,
    dbd: Iterable[str | os.PathLike] | None = None,
    cache_dir: str | os.PathLike | None = None,
    lon: float | None = None,
    lat: float | None = None,
    pitch_scale: float = 1.0,
    pitch_offset: float = 0.0,
    engine: str | None = None,
    skip_bad_files: bool = False,
    out: str | os.PathLike | None = None,
    per: str | None = None,
) -> dict:
    """Identifies the hydrodynamic coefficients from measured data by ``equation-error`` or
    ``output-error`` (``glider identify --json``, every option of which is a keyword here, named
    as the flag). `data` is a CSV path, a DataFrame or a dict of arrays with t and one column
    per output of `outputs`; for several experiments fitted jointly (output error), give lists
    of schedules and data, paired in order. The vehicle's coefficients are the starting guess.
    The initial state follows the CLI's rule: known from a full data row at t = 0 (as
    `simulate` returns), else trim of the known fills (`initial_fills` or the row's), else trim
    of the glide of `glide_angle_deg` and `speed`; `initial_state` chooses known, trim or
    estimate. Warnings the CLI prints (a start held at a guess, no convergence, a negative
    drag) are issued as `UserWarning`s. `out_params` writes the vehicle file with the estimates
    (as ``--out-params``).

    ``model="slocum"`` identifies a Slocum's rigid-body model from its own log (``glider identify
    --model slocum --json``): `vehicle` is a Slocum vehicle file (None: params/slocum-comet.toml),
    `schedule` is None, `data` a log path, DataFrame or dict of arrays with battery_position_m
    (as ``glider flight-log`` writes it); `outputs` any of pitch, depth, speed, w (default pitch,
    depth), `estimate` default cd0, mg, cm0, cm_alpha, battery_offset, gm; `min_depth`,
    `max_depth`, `surface_depth`, `rho0` and `adcp` (a CSV of time_s, u_adcp_m_s joined by time) as the
    flags. Instead of `data` the log may come from Slocum binary files: `dbd` (a list of paths),
    `cache_dir`, `lon`, `lat`, `pitch_scale`, `pitch_offset`, `engine`, `skip_bad_files` as
    ``glider flight-log`` takes them; `columns` maps a CSV's column names (``name=column,...``
    or a dict). ``per="dive"`` adds ``per_dive``: every dive (underwater stretch) fitted on
    its own and the spread of each parameter over them (``--per dive``). `out` writes the per-sample trace CSV of ``--out`` (the same bytes). The report
    has the CLI's keys plus ``trace``, the model along the log as arrays (NaN where it does not
    fly); the figure of ``--figure`` is the command's (plot ``trace`` here)."""
    log_source = {
        "columns": columns, "dbd": dbd, "cache_dir": cache_dir, "lon": lon, "lat": lat,
        "pitch_scale": pitch_scale, "pitch_offset": pitch_offset, "engine": engine,
        "skip_bad_files": skip_bad_files, "out": out, "per": per,
    }
    if model == "slocum":
        return _identify_slocum(
            vehicle, schedule, data, outputs=outputs, noise=noise, estimate=estimate, min_depth=min_depth,
            max_depth=max_depth, surface_depth=surface_depth, rho0=rho0, adcp=adcp, max_iterations=max_iterations,
            lags=lags, solver=solver, out_params=out_params, **log_source,
        )
    if model != "report":
        raise ValueError(f"model {model!r}: expected \"report\" or \"slocum\"")
    defaults = {"pitch_scale": 1.0, "pitch_offset": 0.0, "skip_bad_files": False}
    given = [k for k, v in log_source.items() if v is not None and v != defaults.get(k, None)]
    if given:
        raise ValueError(f"{', '.join(given)}: only for model=\"slocum\" (the log of a Slocum)")
    outputs = DEFAULT_OUTPUTS if outputs is None else outputs
    estimate = SIX if estimate is None else estimate
    if schedule is None:
        raise ValueError("schedule: the report's glider is driven by a ballast schedule (a Slocum log: model=\"slocum\")")
    several = isinstance(data, (list, tuple))
    datas = list(data) if several else [data]
    schedules = list(schedule) if isinstance(schedule, (list, tuple)) else [schedule]
    if len(schedules) != len(datas):
        raise ValueError(
            f"{len(schedules)} schedules and {len(datas)} data: give them in pairs, one schedule per data set"
        )
    experiments = []
    for k, (s, d) in enumerate(zip(schedules, datas)):
        what = f"data[{k + 1}]" if several else "data"
        path, cols = (os.fspath(d), None) if is_path(d) else (None, arrays(d, what))
        experiments.append((_schedule(s)._arg, path, cols))
    fills = None
    if initial_fills is not None:
        fills = tuple(real("initial_fills", x) for x in initial_fills)
        if len(fills) != 2:
            raise ValueError("initial_fills: expected two values (fore, aft) [kg]")
    options = {
        "method": method, "outputs": names(outputs),
        "noise": None if noise is None else [real("noise", x) for x in noise],
        "estimate": [str(p) for p in estimate], "initial_state": initial_state,
        "initial_theta_deg": None if initial_theta_deg is None else real("initial_theta_deg", initial_theta_deg),
        "initial_fills": fills, "initial_depth": None if initial_depth is None else real("initial_depth", initial_depth),
        "duration": duration, "glide_angle_deg": real("glide_angle_deg", glide_angle_deg), "speed": real("speed", speed), "start": start,
        "rtol": real("rtol", rtol), "atol": real("atol", atol), "max_iterations": count("max_iterations", max_iterations, 1, 10_000),
        "sg_half_width": count("sg_half_width", sg_half_width, 1, 1000), "sg_degree": count("sg_degree", sg_degree, 1, 6), "theta": theta, "lags": None if lags is None else count("lags", lags, 0, 10_000_000),
        "solver": solver,
    }
    done = _native.identify(_vehicle(vehicle)._arg, experiments, options)
    for w in done["warnings"]:
        warnings.warn(w, UserWarning, stacklevel=2)
    if out_params is not None:
        write_atomic(out_params, done["fitted"])
    return done["report"]


def _identify_slocum(vehicle, schedule, data, *, outputs, noise, estimate, min_depth, max_depth, surface_depth,
                     rho0, adcp, max_iterations, lags, solver, out_params, columns, dbd, cache_dir, lon, lat,
                     pitch_scale, pitch_offset, engine, skip_bad_files, out, per) -> dict:
    if schedule is not None:
        raise ValueError("schedule: the Slocum model is driven by the logged pump and battery; give schedule=None")
    if vehicle is not None and not is_path(vehicle):
        raise ValueError("vehicle: for model=\"slocum\" give the path of a Slocum vehicle file (or None for comet)")
    if isinstance(estimate, str):
        estimate = estimate.split(",")
    dbd = _dbd_paths(data, dbd)
    if dbd is not None:
        path, cols = None, None
    else:
        path, cols = (os.fspath(data), None) if is_path(data) else (None, arrays(data))
    options = {
        "vehicle": None if vehicle is None else os.fspath(vehicle),
        "estimate": None if estimate is None else [str(p) for p in estimate],
        "outputs": None if outputs is None else names(outputs),
        "noise": None if noise is None else [real("noise", x) for x in noise],
        "min_depth": real("min_depth", min_depth), "max_depth": real("max_depth", max_depth), "surface_depth": real("surface_depth", surface_depth),
        "rho0": real("rho0", rho0),
        "source": _log_source(columns, dbd, cache_dir, lon, lat, pitch_scale, pitch_offset, engine, skip_bad_files),
        "trace_csv": out is not None, "per": None if per is None else str(per),
        "adcp": None if adcp is None else os.fspath(adcp), "max_iterations": count("max_iterations", max_iterations, 1, 10_000),
        "lags": None if lags is None else count("lags", lags, 0, 10_000_000), "solver": str(solver),
    }
    done = _native.identify_slocum(path, cols, options)
    for w in done["warnings"]:
        warnings.warn(w, UserWarning, stacklevel=3)
    fitted = done.pop("fitted")
    trace_text = done.pop("trace_csv", None)
    if out_params is not None:
        write_atomic(out_params, fitted)
    if out is not None:
        write_atomic(out, trace_text)
    trace = done["trace"]
    for k, v in trace.items():
        trace[k] = np.asarray(v, dtype=float)
    return done


def _log_source(columns, dbd, cache_dir, lon, lat, pitch_scale, pitch_offset, engine, skip_bad_files) -> dict:
    """The native side's log source: the column map (text or a dict), or the dbd files."""
    if isinstance(columns, Mapping):
        columns = ",".join(f"{k}={v}" for k, v in columns.items())
    return {
        "column_map": None if columns is None else str(columns),
        "dbd": dbd, "cache_dir": None if cache_dir is None else os.fspath(cache_dir),
        "lon": _opt_float("lon", lon), "lat": _opt_float("lat", lat), "pitch_scale": real("pitch_scale", pitch_scale),
        "pitch_offset": real("pitch_offset", pitch_offset), "engine": engine, "skip_bad_files": bool(skip_bad_files),
    }


def _dbd_paths(data, dbd):
    """`dbd` as a list of paths (None when the log is `data`); both given is an error."""
    if dbd is None:
        return None
    if data is not None:
        raise ValueError("data and dbd: give the log either as data or as Slocum binary files")
    return [os.fspath(f) for f in ([dbd] if is_path(dbd) else dbd)]


def _opt_float(name: str, x: float | None) -> float | None:
    return None if x is None else real(name, x)


def _assignments(what: str, values: Mapping[str, float] | None) -> list[tuple[str, float]]:
    if values is None:
        return []
    if not isinstance(values, Mapping):
        raise ValueError(f"{what}: expected a dict of name: value, e.g. {{'ah': 3.8}}")
    return [(str(k), real(str(k), v)) for k, v in values.items()]


def flight_fit(
    data: Any,
    fit: Iterable[str] = ("cd0", "mg"),
    min_depth: float = 10.0,
    max_depth: float = 35.0,
    rho0: float = 1004.0,
    set: Mapping[str, float] | None = None,
    initial: Mapping[str, float] | None = None,
    *,
    adcp_weight: float | None = None,
    max_iterations: int = 200,
    model: str = "steady",
    k1: float | None = None,
    k2: float | None = None,
    dt: float | None = None,
    surface_depth: float | None = None,
    per: str | None = None,
    per_param: str = "vg",
    profile_hysteresis: float | None = None,
    profile_min_range: float | None = None,
    profile_min_duration: float | None = None,
    columns: str | Mapping[str, str] | None = None,
    dbd: Iterable[str | os.PathLike] | None = None,
    cache_dir: str | os.PathLike | None = None,
    lon: float | None = None,
    lat: float | None = None,
    pitch_scale: float = 1.0,
    pitch_offset: float = 0.0,
    engine: str | None = None,
    skip_bad_files: bool = False,
) -> dict:
    """Flight-model calibration of a glider log (``glider flight-fit --json``; Merckelbach et
    al. 2019): `data` is a CSV path, a DataFrame or a dict of arrays with time_s,
    pressure_bar, pitch_rad, buoyancy_change_cc, density_kg_m3 (u_adcp_m_s optional, NaN
    where missing; battery_position_m optional, a sample with NaN there left out and counted;
    the columns go to the native module as float64 arrays, read in place, with no text in
    between). ``model="dynamic"`` fits the forced dynamic model (``--model dynamic``)
    with its settings `k1` (0.2), `k2` (0.92), `dt` (RK4's step in s; default the adaptive
    integrator) and `surface_depth` (0.5 m). Keys fitted, std_error, correlation,
    rms_vertical_speed, samples_used, parameters, k_l0, k_l, k_d0, k_d, adcp, identifiability,
    and ``trace``: the model along the log (time_s, w_observed, w_model, speed, in_window) as
    arrays. ``per="profile"`` or ``"hours:N"`` fits `per_param` (vg or mg) per segment with the
    `fit` constants shared (``--per``, the profile rule's ``profile_*`` thresholds; the report's
    ``per_segment`` and ``profiles``); `columns` maps a CSV's column names; instead of `data`,
    `dbd` (Slocum binary files) with `cache_dir`, `lon`, `lat`, `pitch_scale`, `pitch_offset`,
    `engine`, `skip_bad_files` makes the log as ``--dbd`` does (the files' warnings are
    ``UserWarning``s)."""
    if isinstance(fit, str):
        fit = fit.split(",")
    dbd = _dbd_paths(data, dbd)
    if dbd is not None:
        path, cols = None, None
    else:
        path, cols = (os.fspath(data), None) if is_path(data) else (None, arrays(data))
    source = _log_source(columns, dbd, cache_dir, lon, lat, pitch_scale, pitch_offset, engine, skip_bad_files)
    rule = {"per": None if per is None else str(per), "per_param": str(per_param),
            "profile_hysteresis": _opt_float("profile_hysteresis", profile_hysteresis), "profile_min_range": _opt_float("profile_min_range", profile_min_range),
            "profile_min_duration": _opt_float("profile_min_duration", profile_min_duration)}
    done = _native.flight_fit(
        path, cols, [str(f) for f in fit], real("min_depth", min_depth), real("max_depth", max_depth), real("rho0", rho0),
        _assignments("set", set), _assignments("initial", initial),
        _opt_float("adcp_weight", adcp_weight), count("max_iterations", max_iterations, 1, 10_000),
        str(model), _opt_float("k1", k1), _opt_float("k2", k2), _opt_float("dt", dt), _opt_float("surface_depth", surface_depth), source, rule,
    )
    for w in done.pop("file_warnings"):
        warnings.warn(w, UserWarning, stacklevel=2)
    return done


def hull(
    nose_length: float,
    body_length: float,
    tail_length: float,
    diameter: float,
    nose_index: float,
    tail_angle_deg: float,
    speed: float | None = None,
    density: float | None = None,
    viscosity: float | None = None,
    y_plus: float = 1.0,
) -> dict:
    """The Myring hull (``glider hull --json``): lengths [m], tail half-angle [deg]; with speed
    [m/s], density [kg/m^3] and viscosity [kg/(m s)] also the ITTC meshing numbers."""
    return _native.hull(
        real("nose_length", nose_length), real("body_length", body_length), real("tail_length", tail_length), real("diameter", diameter), real("nose_index", nose_index),
        real("tail_angle_deg", tail_angle_deg), speed, density, viscosity, real("y_plus", y_plus),
    )
