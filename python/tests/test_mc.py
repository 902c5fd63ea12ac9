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


@pytest.fixture(scope="module")
def mixed_campaign(tmp_path_factory):
    """A campaign with a controller that fails in some samples (a joint leaves its range:
    a status other than completed, a reason with commas, quoted in the file) and
    `biped mc`'s samples.csv of it."""
    from conftest import SOURCE
    d = tmp_path_factory.mktemp("mixed")
    path = d / "mixed_mc.yaml"
    path.write_text((SOURCE / "scenarios/paper_mc.yaml").read_text())
    sc = biped.load_scenario(path).set("sim.duration_s", 0.3)
    sc.set("controllers[3]", {"name": "weak", "kind": "ctc", "ctc": {"kp": 0, "kd": 0}})
    path.write_text(sc.yaml())
    p = cli("mc", path, "--runs", 8, "--seed", 7, "--threads", 2, "--out", d / "out", "--no-plots",
            "--fail-on-failed-sample", check=False)
    assert p.returncode == 1, p.stderr  # exit 1 (asked for): some runs failed, every row written
    return path, (d / "out/samples.csv").read_text()


def assert_same_table(a, b):
    """Two DataFrames with the same columns in the same order, dtypes and values, to the bit."""
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for name in a.columns:
        x, y = a[name].to_numpy(), b[name].to_numpy()
        assert x.dtype == y.dtype, name
        if x.dtype == float:
            assert np.array_equal(x.view(np.int64), y.view(np.int64)), name  # NaN and -0.0 too
        else:
            assert x.tolist() == y.tolist(), name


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


def test_the_streamed_columns_equal_the_parse_of_the_text_and_of_the_cli_file(mixed_campaign):
    # The DataFrame is built from per-column buffers filled as the rows arrive (not from
    # the text): the same columns, order, dtypes and values as parsing the text, which
    # as_text still gives byte for byte (the CLI's samples.csv).
    pytest.importorskip("pandas")
    from biped._result import table
    path, expected = mixed_campaign
    text = biped.mc(path, runs=8, seed=7, as_text=True)
    assert text == expected
    df = biped.mc(path, runs=8, seed=7, threads=2)
    assert set(df["weak.status"]) > {"completed"} and df["weak.reason"].str.contains(",").any()
    assert df["index"].dtype == np.int64 and df["weak.status"].dtype == object
    assert_same_table(df, table(text))
    assert_same_table(df, table(expected))


def test_the_table_is_built_without_the_text(campaign):
    # Python's allocations while biped.mc makes a table of 2000 samples: the text and its
    # parse were 11.5 KB per sample; the columns, then the DataFrame, are 1.7 KB (0.9 KB
    # the DataFrame itself). The C++ buffers are not traced: they are 8 bytes a number.
    import tracemalloc
    pytest.importorskip("pandas")
    path, _ = campaign
    sc = biped.load_scenario(path).set("sim.duration_s", 0.02)
    tracemalloc.start()
    try:
        df = biped.mc(sc, runs=2000, threads=2)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert len(df) == 2000
    assert peak / 2000 < 4000, f"{peak / 2000:.0f} bytes per sample"


def test_mc_takes_numpy_integers_and_refuses_bools_and_out_of_range_values(campaign):
    path, expected = campaign
    assert biped.mc(path, runs=np.int64(RUNS), seed=np.uint64(7), threads=np.int32(2), as_text=True) == expected
    for name, bad, bound in [("runs", 2**64, "1..1000000000"), ("runs", True, "1..1000000000"),
                             ("runs", np.bool_(True), "1..1000000000"), ("runs", 2.0, "1..1000000000"),
                             ("seed", 2**64, "0..2^64-1"), ("seed", -1, "0..2^64-1"),
                             ("threads", 2**40, "1..256"), ("threads", 0, "1..256"), ("threads", False, "1..256")]:
        with pytest.raises(ValueError) as e:
            biped.mc(path, **{name: bad})
        assert str(e.value).startswith(f"{name}: must be") and bound in str(e.value), str(e.value)
        assert "incompatible function arguments" not in str(e.value)
    with pytest.raises(ValueError, match=r"shards: must be a positive integer in 1\.\.6 \(the runs\), got 18446744073709551616"):
        biped.mc(path, runs=RUNS, client=object(), shards=2**64)


def test_mc_over_a_dask_cluster_of_two_workers_equals_the_cli(campaign, mixed_campaign):
    distributed = pytest.importorskip("distributed")
    pytest.importorskip("pandas")
    from biped._result import table
    path, expected = campaign
    mixed, mixed_expected = mixed_campaign
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        assert biped.mc(path, runs=RUNS, seed=7, client=client, as_text=True) == expected
        assert biped.mc(path, runs=RUNS, seed=7, client=client, shards=4, as_text=True) == expected
        # The columns of the shards, merged in index order: the in-process table, to the bit.
        for shards in (None, 3, np.int64(8)):
            df = biped.mc(mixed, runs=8, seed=7, client=client, shards=shards)
            assert_same_table(df, table(mixed_expected))


class FakeClient:
    """Just what biped.mc uses of a dask client; gather is interrupted (Ctrl-C)."""
    def __init__(self):
        self.submitted, self.cancelled = [], None

    def scheduler_info(self):
        return {"workers": {"a": {}, "b": {}}}

    def submit(self, *args, **kwargs):
        self.submitted.append(object())
        return self.submitted[-1]

    def gather(self, futures):
        raise KeyboardInterrupt

    def cancel(self, futures):
        self.cancelled = list(futures)


def test_an_interrupted_dask_campaign_cancels_its_shards(campaign):
    path, _ = campaign
    client = FakeClient()
    with pytest.raises(KeyboardInterrupt):
        biped.mc(path, runs=RUNS, client=client)
    assert len(client.submitted) == 2 and client.cancelled == client.submitted


def test_mc_bad_input(campaign, source):
    path, _ = campaign
    with pytest.raises(ValueError, match=r"runs: must be a positive integer in 1\.\.1000000000, got 0"):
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


def _cpu_s():
    import time
    return time.process_time()


def test_ctrl_c_stops_the_shards_running_on_process_workers(campaign):
    # client.cancel alone leaves a running task computing (measured: 0.9 s of CPU per
    # second after the interrupt); the shard stops at its next sample boundary once it
    # sees the event biped.mc sets (it asks once a second).
    import os
    import signal
    import threading
    import time
    distributed = pytest.importorskip("distributed")
    path, _ = campaign
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        client.run(lambda: __import__("biped"))  # the worker's import is not the shard's time
        timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        try:
            with pytest.raises(KeyboardInterrupt):
                biped.mc(path, runs=10**6, client=client)  # an hour of samples
        finally:
            timer.cancel()
        deadline = time.monotonic() + 20
        while True:
            a = next(iter(client.run(_cpu_s).values()))
            time.sleep(0.5)
            busy = next(iter(client.run(_cpu_s).values())) - a
            if busy < 0.2 or time.monotonic() > deadline:
                break
        assert busy < 0.2, f"the worker still computes: {busy:.2f} s of CPU in 0.5 s"
