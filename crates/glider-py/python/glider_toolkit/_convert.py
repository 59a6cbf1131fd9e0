"""Data into the native module (pandas DataFrames, dicts of arrays, numpy structured arrays)
and files written whole or not at all."""
from __future__ import annotations

import os
from typing import Any, Mapping

import numpy as np


#: The columns the readers read by these names: the flight log's and the measurements'.
READ_COLUMNS = frozenset(
    "time_s pressure_bar pitch_rad buoyancy_change_cc density_kg_m3 u_adcp_m_s battery_position_m "
    "t x z depth theta omega2 v1 v3 alpha speed fore_fill aft_fill".split()
)


def _numeric_columns(data: Any, what: str) -> list[tuple[str, np.ndarray]]:
    """Named one-dimensional float64 columns of `data`: a pandas DataFrame, a mapping of name to
    array, or a numpy structured array. Columns that are not numeric (text, dates) are left out,
    as the CSV readers ignore extra columns."""
    if hasattr(data, "columns") and hasattr(data, "__getitem__"):  # pandas.DataFrame
        items = [(str(c), data[c]) for c in data.columns]
    elif isinstance(data, np.ndarray) and data.dtype.names:
        items = [(n, data[n]) for n in data.dtype.names]
    elif isinstance(data, Mapping):
        items = [(str(k), v) for k, v in data.items()]
    else:
        raise TypeError(
            f"{what}: expected a path, a pandas DataFrame, a dict of arrays or a numpy structured array, "
            f"got {type(data).__name__}"
        )
    out = []
    for name, values in items:
        try:
            arr = np.asarray(values, dtype=np.float64)
        except (TypeError, ValueError):
            # Extra text columns are left out, as the CSV readers ignore them; a column the
            # readers read is named (it used to be reported as missing).
            if name in READ_COLUMNS:
                raise ValueError(
                    f"{what}: column `{name}` is not numeric ({np.asarray(values).dtype}): the reader needs numbers"
                ) from None
            continue
        if arr.ndim != 1:
            raise ValueError(f"{what}: column `{name}` must be one-dimensional, got shape {arr.shape}")
        out.append((name, arr))
    return out


def arrays(data: Any, what: str = "data") -> list[tuple[str, np.ndarray]]:
    """The numeric columns of `data` (a DataFrame, a dict of arrays or lists, a structured
    array) as contiguous float64 arrays, which the native module reads in place (an array that
    already is one is passed as it is, without a copy)."""
    return [(name, np.ascontiguousarray(arr, dtype=float)) for name, arr in _numeric_columns(data, what)]


def is_path(data: Any) -> bool:
    """Whether `data` names a file."""
    return isinstance(data, (str, os.PathLike))


def write_atomic(path: str | os.PathLike, text: str) -> None:
    """Writes `text` to `path` through a temporary file beside it, renamed when complete: a
    failure leaves no file and no existing file changed."""
    path = os.fspath(path)
    folder = os.path.dirname(path) or "."
    if not os.path.isdir(folder):
        raise OSError(f"{path}: the folder {folder} does not exist")
    if os.path.isdir(path):
        raise OSError(f"{path}: is a folder, not a file")
    tmp = os.path.join(folder, f".{os.path.basename(path)}.tmp-{os.getpid()}")
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def real(name: str, value: Any) -> float:
    """`value` given as keyword `name` as a float. Booleans, complex numbers and text are
    refused: ``float(True)`` would take a flag as 1 and ``complex`` would lose its imaginary
    part."""
    bad = isinstance(value, (bool, np.bool_, complex, np.complexfloating, str, bytes))
    if not bad:
        try:
            return float(value)
        except (TypeError, ValueError):
            pass
    raise TypeError(f"{name}: expected a real number, got {type(value).__name__} {value!r}")


def count(name: str, value: Any, lo: int, hi: int) -> int:
    """`value` given as keyword `name` as a whole number in ``lo..=hi`` (the flag's range)."""
    if isinstance(value, (float, np.floating)) and float(value).is_integer():
        value = int(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected a whole number, got {type(value).__name__} {value!r}")
    if not lo <= int(value) <= hi:
        raise ValueError(f"{name} = {int(value)}: must be in {lo}..={hi}")
    return int(value)


def names(value: Any) -> list[str]:
    """A list of names: a comma-separated string (``"omega2"``, ``"pitch,depth"``) or an
    iterable of strings (a single string is not split into its letters)."""
    if isinstance(value, str):
        return [s.strip() for s in value.split(",") if s.strip()]
    return [str(x) for x in value]
