"""biped.mc: Monte Carlo campaigns, in this process or spread over a dask cluster."""
import operator
import time
import uuid

import numpy as np

from . import _biped
from ._result import column, frame

_short_repr = _biped._short_repr


def _integer(name, value, lo, hi, hi_text=None):
    """value as an int in lo..hi: ints and numpy integers (operator.index), not bools.
    ValueError naming the argument and its range (before any of it reaches C++)."""
    v = None
    if not isinstance(value, (bool, np.bool_)):
        try:
            v = operator.index(value)
        except TypeError:
            pass
    if v is None or not lo <= v <= hi:
        kind = "a positive integer" if lo == 1 else "an integer"
        raise ValueError(f"{name}: must be {kind} in {lo}..{hi_text or hi}, got {_short_repr(value)}")
    return v


def _stop_poll(name, every_s=1.0):
    """On a dask worker: a function telling whether the client that submitted this
    shard gave up on it (the event _abandon sets), asking the scheduler at most once
    every `every_s` (a running task is not stopped by client.cancel). None without dask."""
    try:
        from distributed import Event
        event = Event(name)
    except Exception:
        return None
    last = [time.monotonic()]

    def poll():
        now = time.monotonic()
        if now - last[0] < every_s:
            return False
        last[0] = now
        return event.is_set()
    return poll


def _run_shard(scenario, runs, threads, seed, i, n, as_text, stop_name=None):
    poll = _stop_poll(stop_name) if stop_name else None
    return _biped._mc_shard(scenario, runs, threads, seed, i, n, header=(i == 0), columns=not as_text, poll=poll)


def _merge(texts):
    """Shards' samples.csv texts (shard 0 with the header) as one file in index
    order, as `biped mc-merge` joins them: the rows are those of `biped mc`."""
    header, _, first = texts[0].partition("\n")
    rows = [line for t in [first] + list(texts[1:]) for line in t.splitlines() if line]
    rows.sort(key=lambda line: int(line.split(",", 1)[0]))
    return header + "\n" + "".join(r + "\n" for r in rows)


def _merge_columns(parts):
    """Shards' (names, columns) as one (names, columns) in index order (mc-merge's rows)."""
    names = parts[0][0]
    if len(parts) == 1:
        return parts[0]
    index = np.concatenate([p[1][0] for p in parts])
    order = np.argsort(index, kind="stable")
    cols = []
    for j in range(len(names)):
        if isinstance(parts[0][1][j], list):
            texts = [t for p in parts for t in p[1][j]]
            cols.append([texts[k] for k in order])
        else:
            cols.append(np.concatenate([p[1][j] for p in parts])[order])
    return names, cols


def _table(names, cols):
    """samples.csv's columns as the table biped._result.table makes of its text."""
    return frame({name: column(name, c) if isinstance(c, list) else c for name, c in zip(names, cols)})


def mc(scenario, runs=None, threads=1, seed=None, client=None, shards=None, as_text=False):
    """Runs a Monte Carlo campaign; returns one row per sample (samples.csv's columns).

    ``scenario``: a campaign (a scenario file with distributions and a
    ``campaign: {runs, seed}`` section; a path, dict or Scenario). ``runs`` and
    ``seed`` override the campaign's, as ``biped mc --runs --seed``; ``threads``
    worker threads in this process. With a ``dask.distributed`` ``client`` the
    samples are split into ``shards`` (default: one per worker) that run on its
    workers (``biped mc --shard i/N``) and are merged in index order
    (``biped mc-merge``). The rows are those ``biped mc`` writes for the same
    seed, to the bit, whatever the threads, shards or workers.

    Returns a pandas.DataFrame when pandas is installed, else a dict of numpy
    arrays; ``as_text=True`` returns the samples.csv text itself. Integer
    arguments may be numpy integers. Ctrl-C stops the campaign at a sample
    boundary and raises KeyboardInterrupt; with a client, the shards are
    cancelled first (and those running stop at their next sample boundary).
    """
    from . import load_scenario, Scenario
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if runs is not None:
        runs = _integer("runs", runs, 1, _biped._MAX_RUNS)
    if seed is not None:
        seed = _integer("seed", seed, 0, 2**64 - 1, "2^64-1")
    threads = _integer("threads", threads, 1, _biped._MAX_THREADS)
    n_runs = runs or 0
    if client is None:
        out = _biped._mc_shard(scenario, n_runs, threads, seed, 0, 1, columns=not as_text)
        return out if as_text else _table(*out)
    total = runs or _biped._campaign_runs(scenario)  # a shard beyond the runs would hold no sample
    if shards is None:
        shards = min(total, max(1, len(client.scheduler_info()["workers"])))
    n = _integer("shards", shards, 1, total, f"{total} (the runs)")
    stop_name = f"biped-mc-stop-{uuid.uuid4().hex}"  # this call's: set only if it is abandoned
    futures = [client.submit(_run_shard, scenario, n_runs, threads, seed, i, n, as_text, stop_name, pure=False)
               for i in range(n)]
    try:
        parts = client.gather(futures)
    except BaseException:
        # Ctrl-C (or a shard's error): the workers must not go on computing what nobody will
        # read. cancel drops the shards not started; the event stops those running.
        _abandon(client, futures, stop_name)
        raise
    if as_text:
        return _merge(parts)
    return _table(*_merge_columns(parts))


def _abandon(client, futures, stop_name):
    try:
        client.cancel(futures)
    except Exception:
        pass
    try:
        from distributed import Event
        Event(stop_name, client=client).set()
    except Exception:
        pass
