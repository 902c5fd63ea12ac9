"""biped.mc: Monte Carlo campaigns, in this process or spread over a dask cluster."""
from . import _biped
from ._result import table


def _run_shard(scenario, runs, threads, seed, i, n):
    return _biped._mc_shard(scenario, runs, threads, seed, i, n, header=(i == 0))


def _merge(texts):
    """Shards' samples.csv texts (shard 0 with the header) as one file in index
    order, as `biped mc-merge` joins them: the rows are those of `biped mc`."""
    header, _, first = texts[0].partition("\n")
    rows = [line for t in [first] + list(texts[1:]) for line in t.splitlines() if line]
    rows.sort(key=lambda line: int(line.split(",", 1)[0]))
    return header + "\n" + "".join(r + "\n" for r in rows)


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
    arrays; ``as_text=True`` returns the samples.csv text itself.
    """
    from . import load_scenario, Scenario
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    if runs is not None and (not isinstance(runs, int) or isinstance(runs, bool) or runs < 1):
        raise ValueError(f"runs: must be a positive integer, got {runs!r}")
    if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool) or seed < 0 or seed >= 2**64):
        raise ValueError(f"seed: must be an integer in 0..2^64-1, got {seed!r}")
    if not isinstance(threads, int) or isinstance(threads, bool) or threads < 1:
        raise ValueError(f"threads: must be a positive integer, got {threads!r}")
    n_runs = runs or 0
    if client is None:
        text = _biped._mc_shard(scenario, n_runs, threads, seed, 0, 1)
    else:
        n = shards or max(1, len(client.scheduler_info()["workers"]))
        if not isinstance(n, int) or n < 1:
            raise ValueError(f"shards: must be a positive integer, got {n!r}")
        futures = [client.submit(_run_shard, scenario, n_runs, threads, seed, i, n, pure=False) for i in range(n)]
        text = _merge(client.gather(futures))
    return text if as_text else table(text)
