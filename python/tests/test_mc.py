"""biped.mc against `biped mc`: the same rows to the bit, threads, shards and dask."""
import csv

import numpy as np
import pytest

import biped
from conftest import cli

RUNS = 6


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    """A small campaign (paper_mc with a short step) and `biped mc`'s samples.csv of it."""
    from conftest import SOURCE
    d = tmp_path_factory.mktemp("mc")
    text = (SOURCE / "scenarios/paper_mc.yaml").read_text()
    path = d / "small_mc.yaml"
    path.write_text(text)
    sc = biped.load_scenario(path).set("sim.duration_s", 0.1)
    path.write_text(sc.yaml())
    cli("mc", path, "--runs", RUNS, "--seed", 7, "--threads", 2, "--out", d / "out", "--no-plots")
    return path, (d / "out/samples.csv").read_text()


def test_mc_rows_equal_the_cli_bit_for_bit(campaign):
    path, expected = campaign
    assert biped.mc(path, runs=RUNS, seed=7, as_text=True) == expected
    assert biped.mc(path, runs=RUNS, seed=7, threads=2, as_text=True) == expected


def test_mc_returns_a_dataframe_of_the_samples(campaign):
    path, expected = campaign
    df = biped.mc(path, runs=RUNS, seed=7)
    header = next(csv.reader([expected.splitlines()[0]]))
    assert list(df.columns) == header and len(df) == RUNS
    first = next(csv.reader([expected.splitlines()[1]]))
    numeric = [j for j, h in enumerate(header) if h != "index" and df[h].dtype == float]
    assert numeric and all(df[header[j]].iloc[0] == float(first[j]) for j in numeric)


def test_mc_over_a_dask_cluster_of_two_workers_equals_the_cli(campaign):
    distributed = pytest.importorskip("distributed")
    path, expected = campaign
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        assert biped.mc(path, runs=RUNS, seed=7, client=client, as_text=True) == expected
        assert biped.mc(path, runs=RUNS, seed=7, client=client, shards=4, as_text=True) == expected


def test_mc_bad_input(campaign, source):
    path, _ = campaign
    with pytest.raises(ValueError, match="runs: must be a positive integer"):
        biped.mc(path, runs=0)
    with pytest.raises(ValueError, match="not a Monte Carlo campaign"):
        biped.mc(source / "scenarios/paper.yaml")


def test_ctrl_c_stops_a_campaign_with_keyboard_interrupt(campaign):
    import os
    import signal
    import threading
    path, _ = campaign
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            biped.mc(path, runs=10**6, threads=2)  # hours of samples: stopped at a sample boundary
    finally:
        timer.cancel()
