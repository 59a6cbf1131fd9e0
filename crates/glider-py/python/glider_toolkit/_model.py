"""The vehicle file and the input schedule (docs/python.md, "Vehicle" and "Schedule")."""
from __future__ import annotations

import os
from typing import Any, Sequence

import numpy as np

from . import _native
from ._convert import write_atomic

_SECTIONS = ("vehicle", "hydrodynamics", "ballast", "six_dof")


class Vehicle:
    """A vehicle parameter file ([vehicle], [hydrodynamics], optional [ballast], [six_dof]).

    Every parameter is an attribute (``v.k_d0``, ``v.pitch_inertia``, ``v.capacity``, in the
    units of the file); setting one validates the whole file again, with the same message a
    bad file gets. Vehicles pickle (for Dask) as their TOML text.
    """

    __slots__ = ("_text", "_source", "_sections", "_data")

    def __init__(self, text: str, source: str = "<vehicle>") -> None:
        """A vehicle from TOML text; `source` names it in messages."""
        self._set_state(text, source)

    def _set_state(self, text: str, source: str) -> None:
        # Parsed and validated once; every call takes the parsed vehicle.
        data = _native.VehicleData(text, source)
        sections = data.sections()
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_text", text)
        object.__setattr__(self, "_source", source)
        object.__setattr__(self, "_sections", sections)

    @classmethod
    def from_toml(cls, path: str | os.PathLike) -> "Vehicle":
        """Reads and validates a vehicle file (OSError if it cannot be read, ValueError if it is
        not valid)."""
        text, source = _native.vehicle_from_path(os.fspath(path))
        return cls(text, source)

    @classmethod
    def report(cls) -> "Vehicle":
        """The report's glider (identical to params/report-glider.toml)."""
        text, source = _native.vehicle_report()
        return cls(text, source)

    def to_toml_str(self) -> str:
        """The vehicle as TOML text (every key, canonical order)."""
        return _native.vehicle_canonical(self._text, self._source)

    def to_toml(self, path: str | os.PathLike) -> None:
        """Writes the vehicle file (whole or not at all)."""
        write_atomic(path, self.to_toml_str())

    @property
    def source(self) -> str:
        """Where the vehicle came from (the name messages give it)."""
        return self._source

    @property
    def parameters(self) -> dict[str, float]:
        """Every parameter by name (the keys of all sections)."""
        out: dict[str, float] = {}
        for s in _SECTIONS:
            sec = self._sections.get(s)
            if isinstance(sec, dict):
                out.update({k: v for k, v in sec.items() if v is not None})
        return out

    def section(self, name: str) -> dict[str, float] | None:
        """One section as a dict (None when the file has no such section)."""
        sec = self._sections.get(name)
        return dict(sec) if isinstance(sec, dict) else None

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        for s in _SECTIONS:
            sec = self._sections.get(s)
            if isinstance(sec, dict) and name in sec:
                return sec[name]
        raise AttributeError(f"Vehicle has no parameter `{name}`")

    def __setattr__(self, name: str, value: float) -> None:
        if name.startswith("_") or name in ("source", "parameters"):
            raise AttributeError(f"cannot set `{name}`")
        text = _native.vehicle_set(self._text, self._source, name, float(value))
        self._set_state(text, self._source)

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self.parameters))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Vehicle) and self._sections == other._sections

    def __repr__(self) -> str:
        return f"<Vehicle from {self._source}: {self.parameters}>"

    def __reduce__(self) -> tuple:
        return (Vehicle, (self._text, self._source))

    @property
    def _arg(self) -> "_native.VehicleData":
        return self._data


class Schedule:
    """A ballast input schedule: one stage per row, starting at ``t_start`` [s] with the fore and
    aft commands [kg] and the maximum pumping rate [kg/s] (the schedule CSV,
    ``t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s``).

    Rows must be in strictly increasing time from t = 0; the commands are checked against the
    engine capacity when the schedule is used with a vehicle. Messages name CSV lines: line 2 is
    the first stage.
    """

    __slots__ = ("_text", "_source", "_rows", "_data")

    def __init__(
        self,
        t_start: Sequence[float],
        fore: Sequence[float],
        aft: Sequence[float],
        rate: Sequence[float],
    ) -> None:
        """A schedule from its columns (equal lengths)."""
        cols = [np.atleast_1d(np.asarray(c, dtype=np.float64)) for c in (t_start, fore, aft, rate)]
        if len({c.shape for c in cols}) != 1 or cols[0].ndim != 1:
            raise ValueError(
                "Schedule: t_start, fore, aft and rate must be one-dimensional and of equal length, got "
                + ", ".join(str(c.shape) for c in cols)
            )
        if len(cols[0]) > _native.MAX_SCHEDULE_STAGES:
            # Refused before the schedule's text is built (10 million rows took the memory).
            raise ValueError(
                f"Schedule: {len(cols[0])} stages; a schedule has at most "
                f"{_native.MAX_SCHEDULE_STAGES:,} stages"
            )
        lines = ["t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s"]
        lines += [",".join(repr(float(v)) for v in row) for row in zip(*cols)]
        self._set_state("\n".join(lines) + "\n", "schedule")

    def _set_state(self, text: str, source: str) -> None:
        # Parsed and validated once; every call takes the parsed stages.
        data = _native.ScheduleData(text, source)
        rows = data.rows()
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_text", text)
        object.__setattr__(self, "_source", source)
        object.__setattr__(self, "_rows", {k: np.asarray(v, dtype=np.float64) for k, v in rows.items()})

    @classmethod
    def _from_text(cls, text: str, source: str) -> "Schedule":
        s = cls.__new__(cls)
        s._set_state(text, source)
        return s

    @classmethod
    def from_csv(cls, path: str | os.PathLike) -> "Schedule":
        """Reads a schedule CSV (OSError if it cannot be read, ValueError if it is not valid)."""
        text, source = _native.schedule_from_path(os.fspath(path))
        return cls._from_text(text, source)

    def to_csv_str(self) -> str:
        """The schedule as CSV text (values exact: they read back bit for bit)."""
        cols = [self._rows[k] for k in ("t_start_s", "fore_cmd_kg", "aft_cmd_kg", "max_rate_kg_per_s")]
        lines = ["t_start_s,fore_cmd_kg,aft_cmd_kg,max_rate_kg_per_s"]
        lines += [",".join(repr(float(v)) for v in row) for row in zip(*cols)]
        return "\n".join(lines) + "\n"

    def to_csv(self, path: str | os.PathLike) -> None:
        """Writes the schedule CSV (whole or not at all)."""
        write_atomic(path, self.to_csv_str())

    @property
    def t_start(self) -> np.ndarray:
        """Stage start times [s]."""
        return self._rows["t_start_s"].copy()

    @property
    def fore(self) -> np.ndarray:
        """Fore engine commands [kg]."""
        return self._rows["fore_cmd_kg"].copy()

    @property
    def aft(self) -> np.ndarray:
        """Aft engine commands [kg]."""
        return self._rows["aft_cmd_kg"].copy()

    @property
    def rate(self) -> np.ndarray:
        """Maximum pumping rates [kg/s]."""
        return self._rows["max_rate_kg_per_s"].copy()

    @property
    def source(self) -> str:
        """Where the schedule came from (the name messages give it)."""
        return self._source

    def __len__(self) -> int:
        return len(self._rows["t_start_s"])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Schedule) and all(
            np.array_equal(self._rows[k], other._rows[k]) for k in self._rows
        )

    def __repr__(self) -> str:
        return f"Schedule(t_start={self.t_start.tolist()}, fore={self.fore.tolist()}, aft={self.aft.tolist()}, rate={self.rate.tolist()})"

    def __reduce__(self) -> tuple:
        return (Schedule._from_text, (self._text, self._source))

    @property
    def _arg(self) -> "_native.ScheduleData":
        return self._data
