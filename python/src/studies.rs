//! Scenario and sweep files from Python, run on the compiled models as `gimbalgen run` and
//! `gimbalgen sweep` run them (`gimbalgen_sim`'s `Prepared`, `SweepSpec` and `run_sweep`),
//! with the GIL released: `run` returns the trajectory and the summary, `sweep` the rows
//! (one per run: its varied parameters, its metrics, its error) and the column statistics,
//! and writes the same two CSV files as the CLI when given `out`; `merge` joins shard files
//! as `gimbalgen sweep --merge` does.

use crate::errors;
use gimbalgen_sim::plant_factory::GeneratedPlants;
use gimbalgen_sim::scenario::{PlantKind, Prepared, Scenario, ScenarioError, ScenarioRun};
use gimbalgen_sim::sweep::{
    ColumnStats, Shard, SweepSpec, SweepTable, collect_sweep, write_statistics_csv,
};

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// Per-run budgets over the files'.
#[derive(Clone, Copy)]
struct Budgets {
    max_steps: Option<usize>,
    max_wall_s: Option<f64>,
}

/// The folder a file's relative paths start from.
fn base_dir(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The plants of the compiled model `name`.
fn plants(name: &str) -> Result<GeneratedPlants, String> {
    gimbalgen_models::find_model(name)
        .map(GeneratedPlants)
        .ok_or_else(|| {
            format!(
                "no compiled model `{name}`; the compiled models are: {}",
                crate::model::compiled_names().join(", ")
            )
        })
}

fn plant_kind(plant: Option<&str>) -> PyResult<Option<PlantKind>> {
    match plant {
        None => Ok(None),
        Some("nonlinear") => Ok(Some(PlantKind::Nonlinear)),
        Some("linear") => Ok(Some(PlantKind::Linear)),
        Some(other) => Err(PyValueError::new_err(format!(
            "plant `{other}`: give nonlinear or linear"
        ))),
    }
}

/// An error in the file at `path`, naming it.
fn in_file(path: &Path) -> impl Fn(ScenarioError) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// Runs the scenario file at `path` (on `plant`, else the scenario's): a dict with the
/// scenario's and model's names, the plant, `trajectory` (as `simulate` returns it),
/// `metrics` (name → value), `report` (the CLI's summary table) and `rhs_evaluations`.
#[pyfunction]
#[pyo3(signature = (path, plant=None, max_steps=None, max_wall_s=None))]
pub fn run<'py>(
    py: Python<'py>,
    path: PathBuf,
    plant: Option<&str>,
    max_steps: Option<usize>,
    max_wall_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let kind = plant_kind(plant)?;
    let budgets = Budgets {
        max_steps,
        max_wall_s,
    };
    let (scenario, run, kind) = py
        .detach(|| run_file(&path, kind, budgets))
        .map_err(errors::scenario)?;
    let d = PyDict::new(py);
    d.set_item("scenario", &scenario.name)?;
    d.set_item("model", &scenario.model)?;
    d.set_item(
        "plant",
        match kind {
            PlantKind::Nonlinear => "nonlinear",
            PlantKind::Linear => "linear",
        },
    )?;
    d.set_item(
        "trajectory",
        crate::simulation::trajectory_dict(py, &run.run.trajectory)?,
    )?;
    let metrics = PyDict::new(py);
    for (name, value) in run.summary.metrics() {
        metrics.set_item(name, value)?;
    }
    d.set_item("metrics", metrics)?;
    d.set_item("report", run.summary.to_string())?;
    d.set_item("rhs_evaluations", run.run.rhs_evaluations)?;
    Ok(d)
}

fn run_file(
    path: &Path,
    kind: Option<PlantKind>,
    budgets: Budgets,
) -> Result<(Scenario, ScenarioRun, PlantKind), String> {
    let mut scenario = Scenario::load(path).map_err(|e| e.to_string())?;
    scenario.max_steps = budgets.max_steps.or(scenario.max_steps);
    scenario.max_wall_s = budgets.max_wall_s.or(scenario.max_wall_s);
    let factory = plants(&scenario.model)?;
    let prepared =
        Prepared::new(&scenario, &base_dir(path), &factory, kind).map_err(in_file(path))?;
    let run = prepared.run(None, None).map_err(|e| e.to_string())?;
    let kind = prepared.kind();
    Ok((scenario, run, kind))
}

/// Runs the sweep file at `path` (only `shard`, `"i/N"`, when given) in parallel on
/// `threads` threads (all cores when `None`): a dict with `params` and `metrics` (the column
/// names), `runs` (run indices), `values` (one row per run: parameters then metrics),
/// `errors` (per run, `None` or the message) and `statistics` (per column: name, count,
/// mean, std_dev, min, max). With `out`, writes the rows there and the statistics beside it
/// (`<stem>_stats.csv`), byte for byte as `gimbalgen sweep` writes them.
#[pyfunction]
#[pyo3(signature = (path, shard=None, out=None, threads=None, max_steps=None, max_wall_s=None))]
pub fn sweep<'py>(
    py: Python<'py>,
    path: PathBuf,
    shard: Option<&str>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    max_steps: Option<usize>,
    max_wall_s: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let shard: Shard = match shard {
        None => Shard::ALL,
        Some(s) => s.parse().map_err(PyValueError::new_err)?,
    };
    let budgets = Budgets {
        max_steps,
        max_wall_s,
    };
    let table = py
        .detach(|| {
            let work = || sweep_file(&path, shard, budgets);
            match threads {
                None => work(),
                Some(n) => rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| format!("cannot start {n} threads: {e}"))?
                    .install(work),
            }
        })
        .map_err(errors::scenario)?;
    table_dict(py, &table, out.as_deref())
}

/// Merges the shard CSV files `files` (written by `sweep(..., shard=..., out=...)` or
/// `gimbalgen sweep --shard`) into one table, as `gimbalgen sweep --merge` does: a dict as
/// `sweep` returns it, and with `out` the rows and statistics files `gimbalgen sweep --merge`
/// writes.
#[pyfunction]
#[pyo3(signature = (files, out=None))]
pub fn merge<'py>(
    py: Python<'py>,
    files: Vec<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let table = py
        .detach(|| gimbalgen_sim::sweep::merge(&files))
        .map_err(errors::scenario)?;
    table_dict(py, &table, out.as_deref())
}

/// A sweep table as a dict (see [`sweep`]), its files written to `out` when given.
fn table_dict<'py>(
    py: Python<'py>,
    table: &SweepTable,
    out: Option<&Path>,
) -> PyResult<Bound<'py, PyDict>> {
    let stats = table.statistics();
    if let Some(out) = out {
        py.detach(|| write_files(table, &stats, out))
            .map_err(errors::scenario)?;
    }
    let d = PyDict::new(py);
    d.set_item("params", &table.params)?;
    d.set_item("metrics", &table.metrics)?;
    let runs: Vec<usize> = table.rows.iter().map(|r| r.run).collect();
    d.set_item("runs", runs)?;
    let values: Vec<Vec<f64>> = table
        .rows
        .iter()
        .map(|r| r.params.iter().chain(&r.metrics).copied().collect())
        .collect();
    d.set_item("values", values)?;
    let errors: Vec<Option<String>> = table.rows.iter().map(|r| r.error.clone()).collect();
    d.set_item("errors", errors)?;
    let columns = stats
        .iter()
        .map(|s| {
            let c = PyDict::new(py);
            c.set_item("name", &s.name)?;
            c.set_item("count", s.count)?;
            c.set_item("mean", s.mean)?;
            c.set_item("std_dev", s.std_dev)?;
            c.set_item("min", s.min)?;
            c.set_item("max", s.max)?;
            Ok(c)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("statistics", columns)?;
    Ok(d)
}

fn sweep_file(path: &Path, shard: Shard, budgets: Budgets) -> Result<SweepTable, String> {
    let spec = SweepSpec::load(path).map_err(|e| e.to_string())?;
    let scenario_path = base_dir(path).join(&spec.scenario);
    let mut scenario = Scenario::load(&scenario_path).map_err(|e| e.to_string())?;
    spec.apply_to(&mut scenario);
    scenario.max_steps = budgets.max_steps.or(scenario.max_steps);
    scenario.max_wall_s = budgets.max_wall_s.or(scenario.max_wall_s);
    let factory = plants(&scenario.model)?;
    let prepared = Prepared::new(&scenario, &base_dir(&scenario_path), &factory, spec.plant)
        .map_err(in_file(&scenario_path))?;
    let plan = spec.plan(&prepared).map_err(in_file(path))?;
    collect_sweep(&prepared, &plan, shard, &|| {}).map_err(in_file(path))
}

/// Writes the rows to `out` and the statistics beside it, creating the folder.
fn write_files(table: &SweepTable, stats: &[ColumnStats], out: &Path) -> Result<(), String> {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("sweep");
    let stats_path = out.with_file_name(format!("{stem}_stats.csv"));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(write_error(dir))?;
    }
    let mut rows = Vec::new();
    table.write_csv(&mut rows).map_err(write_error(out))?;
    std::fs::write(out, rows).map_err(write_error(out))?;
    let mut text = Vec::new();
    write_statistics_csv(stats, &mut text).map_err(write_error(&stats_path))?;
    std::fs::write(&stats_path, text).map_err(write_error(&stats_path))
}

/// The message of a failed write of `path`.
fn write_error(path: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("cannot write `{}`: {e}", path.display())
}
