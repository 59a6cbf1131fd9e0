"""glider_toolkit: underwater-glider dynamics, experiment design and parameter identification.

The Python face of the glider toolkit's Rust crates: the same computations as the ``glider``
command-line tool, with its JSON keys, returning dicts of numpy arrays. Data go in as CSV
paths, pandas DataFrames or dicts of arrays; bad input raises ``ValueError`` (``OSError`` for a
file that cannot be read) with the tool's message; coefficients that the data cannot separate
raise ``NotIdentifiableError``, a ``ValueError`` whose ``coefficients`` names them; a file (or
columns) whose content is not the documented format raises ``FileFormatError``, a
``ValueError`` with ``path``, ``line`` and ``offset``. Long calls release the GIL.

See docs/python.md; ``glider_toolkit.fleet`` maps calibrations and designs over a Dask cluster.
"""
from . import _native
from ._dbd import dbd_info, flight_log, read_dbd
from ._api import DEFAULT_OUTPUTS, SIX, design, fisher, flight_fit, hull, identify, simulate, steady
from ._model import Schedule, Vehicle
from ._native import FileFormatError, NotIdentifiableError

__all__ = [
    "DEFAULT_OUTPUTS",
    "FileFormatError",
    "NotIdentifiableError",
    "SIX",
    "Schedule",
    "Vehicle",
    "dbd_info",
    "design",
    "fisher",
    "flight_log",
    "flight_fit",
    "hull",
    "identify",
    "read_dbd",
    "simulate",
    "steady",
    "fleet",
]


def __getattr__(name: str):
    # `fleet` needs pandas: imported on first use only.
    if name == "fleet":
        import importlib

        return importlib.import_module(".fleet", __name__)
    raise AttributeError(f"module 'glider_toolkit' has no attribute '{name}'")
