"""The Dask sweep of python/examples/dask_sweep.py on a two-worker LocalCluster equals the
same sweep run serially, exactly (issue 43)."""

import importlib.util
import pathlib

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "dask_sweep.py"


def load_example():
    spec = importlib.util.spec_from_file_location("dask_sweep", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_dask_sweep_equals_the_serial_one():
    sweep = load_example()
    serial = sweep.sweep_serial(draws=6, seed=3)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        parallel = sweep.sweep_dask(client, draws=6, seed=3)
    assert serial.shape == (3, 3, len(sweep.ANGLES))
    # Some onsets were found, and every number is the serial one (NaN where both have none).
    assert np.isfinite(serial).sum() > 20
    assert np.array_equal(serial, parallel, equal_nan=True)


def test_a_wing_dict_round_trips_and_is_checked():
    import stallfit

    w = stallfit.wing_parameters()
    assert w["span_m"] > 0
    a = stallfit.flutter_boundary([5.0], wing=w, stability=False)
    b = stallfit.flutter_boundary([5.0], stability=False)
    assert np.array_equal(a["speed_mps"], b["speed_mps"])
    w["span_m"] = -1.0
    with pytest.raises(stallfit.StallfitError, match="span_m"):
        stallfit.flutter_boundary([5.0], wing=w)
