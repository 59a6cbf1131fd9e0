"""Data into the native module (pandas DataFrames, dicts of arrays, numpy structured arrays)
and files written whole or not at all."""
from __future__ import annotations

import os
from typing import Any, Mapping

import numpy as np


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
