"""fleet: the comet log split per dive and a design sweep, on a 2-worker Dask LocalCluster,
equal to the serial runs."""
import pandas as pd
import pytest

import glider_toolkit as gt
from glider_toolkit import fleet
from conftest import read_exact, COMET, COMET_REFERENCE

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def client():
    # Threads (processes=False): the native calls release the GIL, so two worker threads run
    # two fits at once, and no worker process has to start and import the package.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


@pytest.fixture(scope="module")
def dives():
    frame = read_exact(COMET)
    return fleet.split_dives(frame)


def test_split_dives_covers_the_log_in_order(dives):
    frame = read_exact(COMET)
    assert 15 <= len(dives) <= 20  # 18 dives to about 41.5 m (the data's README)
    joined = pd.concat(dives.values(), ignore_index=True)
    pd.testing.assert_frame_equal(joined, frame)


def test_flight_fit_many_on_the_cluster_equals_the_serial_loop(dives, client):
    kwargs = dict(COMET_REFERENCE)
    serial = pd.DataFrame([fleet._fit_row(name, d, kwargs) for name, d in dives.items()])
    local = fleet.flight_fit_many(dives, **kwargs)
    on_dask = fleet.flight_fit_many(dives, client=client, **kwargs)
    pd.testing.assert_frame_equal(local, serial, check_exact=True)
    pd.testing.assert_frame_equal(on_dask, serial, check_exact=True)
    assert list(on_dask["log"]) == list(dives)
    assert (on_dask["samples_used"] > 0).all()
    # Each dive's fit is a fit of part of the log: near the whole log's.
    whole = gt.flight_fit(str(COMET), **COMET_REFERENCE)["fitted"]["cd0"]
    assert abs(on_dask["cd0"].median() / whole - 1) < 0.2


def test_split_days_of_a_one_day_log(dives):
    frame = pd.read_csv(COMET)
    days = fleet.split_days(frame)
    assert list(days) == ["2016-06-23"] and len(days["2016-06-23"]) == len(frame)


def test_design_sweep_on_the_cluster_equals_the_serial_run(client):
    small = dict(grid={"stages": 2, "rates_g_per_s": [4.0], "amplitudes_kg": [0.2, 0.4], "durations_s": [50.0]},
                 search={"beam_width": 8, "space": "report-grid"})
    items = [{"k_d0": 2.0}, {"k_d0": 2.3}, {"k_m": -90.0}]
    serial = fleet.design_sweep(items, **small)
    on_dask = fleet.design_sweep(items, client=client, **small)
    assert list(serial["vehicle"]) == ["k_d0=2.0", "k_d0=2.3", "k_m=-90.0"]
    pd.testing.assert_frame_equal(on_dask, serial, check_exact=True)
    # Each row is the design of that vehicle.
    v = gt.Vehicle.report()
    v.k_d0 = 2.3
    one = gt.design(v, **small)
    assert serial.loc[1, "optimal_cost"] == one["optimal"]["cost"]
