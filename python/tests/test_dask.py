"""A 1,000-run Monte Carlo as tasks of a dask.distributed LocalCluster (2 workers) merges to
a file byte-identical with ``gimbalgen sweep``'s (skipped without dask[distributed])."""

import pytest

from conftest import ROOT

distributed = pytest.importorskip("distributed", reason="dask[distributed] is not installed")


def test_monte_carlo_on_a_local_cluster_merges_to_the_cli_sweep_file(cli, tmp_path, monkeypatch):
    from gimbalgen.distributed import sweep

    path = ROOT / "scenarios" / "balloon_step_monte_carlo.json"
    mine = tmp_path / "dask" / "mc.csv"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            result = sweep(client, path, mine, shards=4, threads_per_task=1)
    assert len(result.runs) == 1000 and result.runs == sorted(result.runs)
    theirs = tmp_path / "cli" / "mc.csv"
    monkeypatch.setenv("RAYON_NUM_THREADS", "2")
    cli("sweep", path, "--out", theirs)
    assert mine.read_bytes() == theirs.read_bytes()
    assert (mine.parent / "mc_stats.csv").read_bytes() == (theirs.parent / "mc_stats.csv").read_bytes()
