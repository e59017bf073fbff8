"""``run`` and ``sweep`` of scenario files equal ``gimbalgen run`` and ``gimbalgen sweep``: the
same summary, and the same CSV files byte for byte."""

import gimbalgen
from conftest import ROOT

SCENARIOS = ROOT / "scenarios"


def test_run_returns_the_summary_gimbalgen_run_prints(cli, tmp_path):
    result = gimbalgen.run(SCENARIOS / "balloon_step.json")
    printed = cli("run", SCENARIOS / "balloon_step.json", "--out", tmp_path, "--no-plots")
    for line in result.report.splitlines():
        assert line in printed.splitlines(), line
    assert f"on the {result.plant} plant of {result.model}:" in printed
    assert result.metrics["theta_1.final"] == result.trajectory["theta_1"].iloc[-1]


def test_sweep_writes_the_files_gimbalgen_sweep_writes(cli, tmp_path, monkeypatch):
    sweep = SCENARIOS / "balloon_step_monte_carlo.json"
    mine, theirs = tmp_path / "py" / "rows.csv", tmp_path / "cli" / "rows.csv"
    result = gimbalgen.sweep(sweep, shard="1/8", out=mine, threads=2)
    monkeypatch.setenv("RAYON_NUM_THREADS", "2")
    cli("sweep", sweep, "--shard", "1/8", "--out", theirs)
    assert mine.read_bytes() == theirs.read_bytes()
    stats = "rows_stats.csv"
    assert (mine.parent / stats).read_bytes() == (theirs.parent / stats).read_bytes()
    assert result.failures == 0 and all(r % 8 == 0 for r in result.runs)
    assert list(result.rows.columns) == ["run", *result.params, *result.metrics, "error"]
