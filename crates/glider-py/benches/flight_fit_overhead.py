"""One `glider_toolkit.flight_fit` call on the comet log with the settings of `cargo bench -p
glider-flight --bench flight` (FitConfig::comet_reference: C_d0 and m_g fitted from the default
start, 10-35 m, rho0 1004, C_d1 10.5, at most 100 iterations; it takes 18), timed with timeit:
the log given as a dict of numpy float64
arrays (compare with the bench's `flight_fit_comet_fit_only`, plus what the log costs to take
in) and as a path (compare with `flight_fit_comet_read_and_fit`, which parses the same CSV).
Also the conversion of the columns alone, the part of the call that runs in Python.

    python crates/glider-py/benches/flight_fit_overhead.py [repeats]
"""
import csv
import statistics
import sys
import timeit
from pathlib import Path

import numpy as np

import glider_toolkit as gt
from glider_toolkit import _convert

COMET = Path(__file__).resolve().parents[2] / "glider-flight" / "tests" / "data" / "comet-2016-174" / "comet-2016-174.csv"
# FitConfig::comet_reference. (The tests' COMET_REFERENCE starts from V_g = 0.0697211155
# instead of 70/1004 and converges in 7 iterations: not the bench's fit.)
REFERENCE = dict(fit=("cd0", "mg"), min_depth=10, max_depth=35, rho0=1004, set={"cd1": 10.5}, max_iterations=100)

# The file's columns as float64 arrays, every number exactly as written (Python's float()
# rounds correctly; an empty cell is NaN).
with open(COMET, newline="") as f:
    rows = list(csv.reader(f))
arrays = {
    name: np.array([float(r[k]) if r[k] else np.nan for r in rows[1:]]) for k, name in enumerate(rows[0])
}
repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 10
number = 5


def per_call(stmt, n=number) -> tuple[float, float]:
    times = [t / n for t in timeit.repeat(stmt, number=n, repeat=repeats)]
    return min(times), statistics.median(times)


fit = gt.flight_fit(str(COMET), **REFERENCE)
assert gt.flight_fit(arrays, **REFERENCE)["fitted"] == fit["fitted"]
print(f"{fit['iterations']} iterations, {len(arrays['time_s'])} samples")
convert = getattr(_convert, "arrays", None) or _convert.columns
results = {
    "flight_fit(dict of numpy arrays)": per_call(lambda: gt.flight_fit(arrays, **REFERENCE)),
    "flight_fit(path)": per_call(lambda: gt.flight_fit(str(COMET), **REFERENCE)),
    f"_convert.{convert.__name__}(dict) alone": per_call(lambda: convert(arrays), n=50),
}
for name, (lo, med) in results.items():
    print(f"{name:36}: min {lo * 1e3:9.4f} ms, median {med * 1e3:9.4f} ms per call")
