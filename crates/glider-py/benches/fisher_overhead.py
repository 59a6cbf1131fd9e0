"""One `glider_toolkit.fisher` call on the experiment of `cargo bench -p sensitivity --bench
fisher` (the report's glider from the steady glide at -30 deg, 0.4 m/s, the four-stage
schedule of glider_model::example::four_stage, 250 s, six K's, 1-s samples), timed with
timeit; also the native call alone, without the conversion of its JSON into numpy arrays.

    python crates/glider-py/benches/fisher_overhead.py [repeats]
"""
import statistics
import sys
import timeit

import glider_toolkit as gt
from glider_toolkit import _native

v = gt.Vehicle.report()
trim = gt.steady(v, -30, speed=0.4)
f0, a0 = trim["fore_fill"], trim["aft_fill"]
pulses = [(0.0, -0.3, 0.3, 0.004), (60.0, 0.2, -0.2, 0.006), (110.0, -0.1, 0.1, 0.003), (170.0, 0.1, 0.1, 0.005)]
s = gt.Schedule([p[0] for p in pulses], [f0 + p[1] for p in pulses], [a0 + p[2] for p in pulses], [p[3] for p in pulses])
options = dict(sample_interval=1.0, noise=[1e-3, 5e-3, 5e-3], parameters=list(gt.SIX), glide_angle_deg=-30.0,
               speed=0.4, rtol=1e-8, atol=1e-9)
repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 15
number = 50


def per_call(stmt) -> tuple[float, float]:
    times = [t / number for t in timeit.repeat(stmt, number=number, repeat=repeats)]
    return min(times), statistics.median(times)


full = per_call(lambda: gt.fisher(v, s, 250.0))
native = per_call(
    lambda: _native.fisher(v._arg, s._arg, 250.0, options)
)
print(f"glider_toolkit.fisher: min {full[0] * 1e3:.4f} ms, median {full[1] * 1e3:.4f} ms per call")
print(f"_native.fisher       : min {native[0] * 1e3:.4f} ms, median {native[1] * 1e3:.4f} ms per call")
