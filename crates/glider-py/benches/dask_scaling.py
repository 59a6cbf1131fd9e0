"""fleet.flight_fit_many on a Dask LocalCluster of 1 and of 2 workers: the same table, and the
wall time of each. Not a test; run by hand after `pip install crates/glider-py "dask[distributed]"`:

    python crates/glider-py/benches/dask_scaling.py [N_LOGS]

The logs are N copies of the comet log (16 by default), each fitted by the forced dynamic model
(about 0.2 s a fit, enough work per task for the scheduler's cost to be small).
"""
import sys
import time
from pathlib import Path

import pandas as pd
from dask.distributed import Client, LocalCluster

from glider_toolkit import fleet

ROOT = Path(__file__).resolve().parents[3]
log = pd.read_csv(ROOT / "crates/glider-flight/tests/data/comet-2016-174/comet-2016-174.csv")
n = int(sys.argv[1]) if len(sys.argv) > 1 else 16
logs = {f"log{k:02d}": log for k in range(n)}
kw = dict(model="dynamic", set={"ah": 3.8, "cd1": 10.5}, initial={"mg": 70, "vg": 70 / 1004, "cd0": 0.15})

t0 = time.perf_counter()
alone = fleet.flight_fit_many(logs, **kw)
print(f"no cluster: {time.perf_counter() - t0:.2f} s for {n} fits")
tables = {}
if __name__ == "__main__":
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=False) as cluster, Client(cluster) as c:
            fleet.flight_fit_many({"warm": log}, client=c, **kw)  # start-up off the clock
            t0 = time.perf_counter()
            tables[workers] = fleet.flight_fit_many(logs, client=c, **kw)
            print(f"{workers} worker(s): {time.perf_counter() - t0:.2f} s for {n} fits")
    same = all(t.equals(alone) for t in tables.values())
    print(f"tables identical to the one without a cluster: {same}")
