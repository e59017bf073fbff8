"""A sweep's runs as tasks of an existing engine, Dask distributed: ``sweep(client, path, out)``
splits the sweep into shards (``i/N``), runs each shard as one task — in Rust, with the GIL
released, on the worker's threads — and merges the shards' rows into ``out``, byte for byte
the file ``gimbalgen sweep`` writes on one machine (and the statistics beside it). No
scheduler of our own: any ``dask.distributed.Client`` (a LocalCluster, or a cluster's).

Needs ``dask[distributed]`` on the client and the workers, and gimbalgen importable on the
workers."""

import os
import pathlib
import tempfile

from ._studies import merge


def run_shard(sweep_path, shard, threads=None):
    """One task: the rows of shard ``shard`` (``"i/N"``) of the sweep as its CSV text."""
    from ._studies import sweep

    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "shard.csv"
        sweep(sweep_path, shard=shard, out=out, threads=threads, frame=False)
        return out.read_text()


def sweep(client, sweep_path, out, shards=None, threads_per_task=None, frame=None):
    """Runs the sweep file at ``sweep_path`` on ``client``'s workers in ``shards`` tasks (by
    default one per worker thread) and writes the merged rows to ``out`` and the statistics
    beside it, as ``gimbalgen sweep`` writes them: a ``SweepResult``. The sweep file's
    relative paths resolve on the workers as on the client (give an absolute path, or run the
    workers in the same folder)."""
    path = os.path.abspath(os.fspath(sweep_path))
    n = shards or max(1, sum(client.nthreads().values()))
    names = [f"{i}/{n}" for i in range(1, n + 1)]
    futures = client.map(run_shard, [path] * n, names, [threads_per_task] * n, pure=False)
    texts = client.gather(futures)
    with tempfile.TemporaryDirectory() as tmp:
        files = []
        for i, text in enumerate(texts, start=1):
            f = pathlib.Path(tmp) / f"shard_{i}of{n}.csv"
            f.write_text(text)
            files.append(f)
        return merge(files, out=out, frame=frame)
