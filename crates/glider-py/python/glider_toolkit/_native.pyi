"""The native half of glider_toolkit (Rust, PyO3): one function per command of the `glider`
tool, taking the vehicle and the schedule as (file text, source name) and returning the
command's JSON report as a dict (numpy arrays for the lists of numbers). Use the functions of `glider_toolkit` instead."""
from typing import Any

import numpy as np
from numpy.typing import NDArray

class NotIdentifiableError(ValueError):
    coefficients: list[str]

class VehicleData:
    """A validated vehicle file, parsed once."""
    def __init__(self, text: str, source: str) -> None: ...
    def sections(self) -> dict[str, Any]: ...

class ScheduleData:
    """A validated schedule (its stages and name), parsed once."""
    def __init__(self, text: str, source: str) -> None: ...
    def rows(self, capacity: float | None = None) -> dict[str, NDArray[np.float64]]: ...

class FileFormatError(ValueError):
    path: str
    line: int | None
    offset: int | None

def vehicle_from_path(path: str) -> tuple[str, str]:
    """Reads and validates a vehicle file: (text, source)."""
def vehicle_report() -> tuple[str, str]:
    """The report's glider: (canonical text, source)."""
def vehicle_set(text: str, source: str, name: str, value: float) -> str:
    """The vehicle with one parameter set, validated: its canonical text."""
def vehicle_canonical(text: str, source: str) -> str:
    """The canonical TOML text of a vehicle."""
def schedule_from_path(path: str) -> tuple[str, str]:
    """Reads a schedule CSV: (text, source)."""
def steady(vehicle: VehicleData, glide_angle_deg: float, speed: float | None = None, excess_mass: float | None = None) -> dict[str, Any]:
    """`glider steady --json`."""
def simulate(
    vehicle: VehicleData, schedule: ScheduleData | None, duration: float, dt: float, model: str,
    integrator: str, step: float | None, rtol: float, atol: float, glide_angle_deg: float, speed: float,
    rp2: float, heading_deg: float,
) -> list[tuple[str, Any]]:
    """The trajectory as (column, array) pairs in the order of the CSV header."""
def fisher(vehicle: VehicleData, schedule: ScheduleData, duration: float, options: dict[str, Any]) -> dict[str, Any]:
    """`glider fisher --json`."""
def design(
    vehicle: VehicleData, config_file: tuple[str, str] | None, overrides: str, outputs: str,
    noise: list[float] | None, initial_state: str, initial_depth: float | None, estimate: list[str],
) -> dict[str, Any]:
    """`glider design --json` (without timings), with each schedule also as CSV text."""
def design_config_from_path(path: str) -> tuple[str, str]:
    """Reads and validates a design.toml: (text, source)."""
def identify(
    vehicle: VehicleData,
    experiments: list[tuple[ScheduleData, str | None, list[tuple[str, NDArray[np.float64]]] | None]],
    options: dict[str, Any],
) -> dict[str, Any]:
    """`glider identify --json` (`report`), its warnings and the fitted vehicle file (`fitted`)."""
def flight_fit(
    path: str | None, columns: list[tuple[str, NDArray[np.float64]]] | None, fit: list[str], min_depth: float,
    max_depth: float, rho0: float, set: list[tuple[str, float]], initial: list[tuple[str, float]],
    adcp_weight: float | None, max_iterations: int, model: str, k1: float | None, k2: float | None,
    dt: float | None, surface_depth: float | None, source: dict[str, Any], per: dict[str, Any],
) -> dict[str, Any]:
    """`glider flight-fit --json` plus the per-sample trace and `file_warnings`."""
def identify_slocum(
    path: str | None, columns: list[tuple[str, NDArray[np.float64]]] | None, options: dict[str, Any],
) -> dict[str, Any]:
    """`glider identify --model slocum --json` plus `trace` (arrays) and `fitted` (TOML text)."""
def hull(
    nose_length: float, body_length: float, tail_length: float, diameter: float, nose_index: float,
    tail_angle_deg: float, speed: float | None, density: float | None, viscosity: float | None, y_plus: float,
) -> dict[str, Any]:
    """`glider hull --json`."""

def dbd_info(files: list[str], cache_dir: str | None, skip_bad_files: bool, keep_initial: bool, nmea: bool) -> dict: ...
def read_dbd(files: list[str], sensors: list[str] | None, cache_dir: str | None, sync: str | None,
             skip_bad_files: bool, keep_initial: bool, nmea: bool) -> dict: ...
def flight_log(files: list[str], cache_dir: str | None, lon: float, lat: float, pitch_scale: float,
               pitch_offset: float, engine: str | None, skip_bad_files: bool, keep_initial: bool) -> dict: ...
