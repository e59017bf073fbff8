//! A scenario's `model` may be a spec path, and a spec run through the evaluator gives the
//! compiled model's results: every shipped scenario (`scenarios/*.json`) run with `run
//! --evaluator` on a copy whose `model` is its spec's path equals the compiled run in every
//! trajectory sample and every summary metric (as a one-point grid `sweep`, whose rows carry
//! the metrics at full precision) to 1e-10, and every shipped sweep file likewise; a spec path
//! is relative to the scenario file, and `--model`'s to the current folder; a spec whose digest
//! differs from the compiled one runs through the evaluator and says so (and its edited default
//! takes effect), as does a spec no compiled model has; a missing spec, an unknown name and bad
//! parameter values give the errors they should (the last the compiled model's).
//!
//! Every scenario runs whole (the MICOM ones, 4,001 samples at 2 kHz, take a few seconds through
//! the evaluator, about 8× slower than compiled); a sweep file's Monte Carlo runs 24 of its
//! draws, to keep the test modest.

mod common;

use common::{gimbalgen, spec, temp_dir};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

const TOLERANCE: f64 = 1e-10;

/// Whether `a` and `b` agree to [`TOLERANCE`] (relative above 1, absolute below).
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= TOLERANCE * b.abs().max(1.0)
}

fn shipped_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// Shipped files: (file stem, JSON).
type Files = Vec<(String, Value)>;

/// The shipped scenario and sweep files, sweep files being those with a `scenario`.
fn shipped() -> (Files, Files) {
    let mut files: Vec<PathBuf> = std::fs::read_dir(shipped_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .filter(|p| !p.to_string_lossy().ends_with(".schema.json"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| {
            let stem = f.file_stem().unwrap().to_str().unwrap().to_string();
            let json: Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
            (stem, json)
        })
        .partition(|(_, j)| j.get("scenario").is_none())
}

fn write_json(path: &Path, value: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(value).unwrap()).unwrap();
}

/// `scenario` with its `model` replaced by the path of the model's shipped spec.
fn on_spec(mut scenario: Value) -> Value {
    let model = scenario["model"].as_str().unwrap().to_string();
    scenario["model"] = json!(spec(&model).canonicalize().unwrap());
    scenario
}

/// A CSV file as its header and cells (text).
fn cells(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// Fails unless the CSV files `a` and `b` have the same header and shape, and every numeric
/// cell agrees to [`TOLERANCE`] (other cells, e.g. a sweep row's error, are equal).
fn assert_same_csv(a: &Path, b: &Path) {
    let ((ha, ra), (hb, rb)) = (cells(a), cells(b));
    assert_eq!(ha, hb, "{} vs {}", a.display(), b.display());
    assert_eq!(ra.len(), rb.len(), "{} vs {}", a.display(), b.display());
    assert!(!ra.is_empty(), "{} has no rows", a.display());
    for (k, (x, y)) in ra.iter().zip(&rb).enumerate() {
        assert_eq!(x.len(), y.len(), "row {k} of {}", a.display());
        for (p, q) in x.iter().zip(y) {
            match (p.parse::<f64>(), q.parse::<f64>()) {
                (Ok(p), Ok(q)) => assert!(
                    close(p, q) || (p.is_nan() && q.is_nan()),
                    "row {k} of {}: {p} vs {q}",
                    a.display()
                ),
                _ => assert_eq!(p, q, "row {k} of {}", a.display()),
            }
        }
    }
}

/// Fails unless two reports are the same text but for the `wrote` lines (other folders) and
/// numbers within [`TOLERANCE`].
fn assert_same_report(a: &str, b: &str) {
    let lines = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.starts_with("wrote "))
            .map(String::from)
            .collect()
    };
    let (la, lb) = (lines(a), lines(b));
    assert_eq!(la.len(), lb.len(), "{a}\n---\n{b}");
    for (x, y) in la.iter().zip(&lb) {
        let (wx, wy): (Vec<&str>, Vec<&str>) = (
            x.split_whitespace().collect(),
            y.split_whitespace().collect(),
        );
        assert_eq!(wx.len(), wy.len(), "{x}\n{y}");
        for (p, q) in wx.iter().zip(&wy) {
            match (p.parse::<f64>(), q.parse::<f64>()) {
                (Ok(p), Ok(q)) => assert!(close(p, q), "{x}\n{y}"),
                _ => assert_eq!(p, q, "{x}\n{y}"),
            }
        }
    }
}

/// The first parameter of `scenario`'s model with a numeric value, and its value in the
/// scenario (its own, or the spec's default): a one-point grid on it is the scenario itself.
fn nominal_parameter(scenario: &Value) -> (String, f64) {
    let model = scenario["model"].as_str().unwrap();
    let spec: Value = serde_json::from_str(&std::fs::read_to_string(spec(model)).unwrap()).unwrap();
    let p = spec["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["value"].is_number())
        .unwrap();
    let name = p["name"].as_str().unwrap().to_string();
    let value = scenario["parameters"][&name]
        .as_f64()
        .unwrap_or(p["value"].as_f64().unwrap());
    (name, value)
}

#[test]
fn every_shipped_scenario_runs_the_same_through_the_evaluator() {
    let (scenarios, _) = shipped();
    assert!(
        scenarios.len() >= 4,
        "{} shipped scenarios",
        scenarios.len()
    );
    let hybrid = scenarios
        .iter()
        .filter(|(s, _)| s.contains("stick_slip"))
        .count();
    assert!(hybrid >= 1, "no stick–slip scenario among the shipped ones");
    for (stem, scenario) in scenarios {
        let dir = temp_dir(&format!("evaluator-backed-{stem}"));
        let name = scenario["name"].as_str().unwrap().to_string();
        let compiled = scenario.clone();
        write_json(&dir.join("compiled.json"), &compiled);
        write_json(&dir.join("evaluated.json"), &on_spec(compiled.clone()));
        let c = gimbalgen(&dir, ["run", "compiled.json", "--no-plots", "-o", "c"]).ok();
        let e = gimbalgen(
            &dir,
            [
                "run",
                "evaluated.json",
                "--evaluator",
                "--no-plots",
                "-o",
                "e",
            ],
        )
        .ok();
        assert!(c.stderr.is_empty(), "{stem}: {}", c.stderr);
        assert!(
            e.stderr.starts_with("note: --evaluator: running") && e.stderr.contains("slower"),
            "{stem}: {}",
            e.stderr
        );
        assert_eq!(e.stderr.lines().count(), 1, "{stem}: {}", e.stderr);
        let csv = format!("{name}.csv");
        assert_same_csv(&dir.join("c").join(&csv), &dir.join("e").join(&csv));
        assert_same_report(&c.stdout, &e.stdout);
        // The summary metrics at full precision: a sweep of one run, the scenario itself.
        let (param, value) = nominal_parameter(&compiled);
        for (sweep, file) in [
            ("c_sweep.json", "compiled.json"),
            ("e_sweep.json", "evaluated.json"),
        ] {
            write_json(
                &dir.join(sweep),
                &json!({ "scenario": file, "grid": { param.clone(): [value] } }),
            );
        }
        gimbalgen(&dir, ["sweep", "c_sweep.json", "-o", "c_rows.csv"]).ok();
        gimbalgen(
            &dir,
            ["sweep", "e_sweep.json", "--evaluator", "-o", "e_rows.csv"],
        )
        .ok();
        assert_same_csv(&dir.join("c_rows.csv"), &dir.join("e_rows.csv"));
        let (_, rows) = cells(&dir.join("e_rows.csv"));
        assert_eq!(rows.len(), 1, "{stem}: one run");
        assert_eq!(
            rows[0].last().map(String::as_str),
            Some("\"\""),
            "{stem}: {:?}",
            rows[0]
        );
    }
}

#[test]
fn every_shipped_sweep_runs_the_same_through_the_evaluator() {
    let (scenarios, sweeps) = shipped();
    assert!(!sweeps.is_empty());
    for (stem, sweep) in sweeps {
        let dir = temp_dir(&format!("evaluator-backed-sweep-{stem}"));
        let file = sweep["scenario"].as_str().unwrap();
        let scenario = scenarios
            .iter()
            .find(|(s, _)| format!("{s}.json") == file)
            .map(|(_, j)| j.clone())
            .unwrap();
        write_json(&dir.join("compiled.json"), &scenario);
        write_json(&dir.join("evaluated.json"), &on_spec(scenario));
        let mut cut = sweep.clone();
        if let Some(runs) = cut.pointer_mut("/monte_carlo/runs") {
            *runs = json!(24);
        }
        for (name, target) in [("c.json", "compiled.json"), ("e.json", "evaluated.json")] {
            let mut s = cut.clone();
            s["scenario"] = json!(target);
            write_json(&dir.join(name), &s);
        }
        gimbalgen(&dir, ["sweep", "c.json", "-o", "c_rows.csv"]).ok();
        let e = gimbalgen(&dir, ["sweep", "e.json", "--evaluator", "-o", "e_rows.csv"]).ok();
        assert!(
            e.stderr.contains("through the evaluator"),
            "{stem}: {}",
            e.stderr
        );
        assert_same_csv(&dir.join("c_rows.csv"), &dir.join("e_rows.csv"));
        assert_same_csv(&dir.join("c_rows_stats.csv"), &dir.join("e_rows_stats.csv"));
        let (_, rows) = cells(&dir.join("e_rows.csv"));
        assert!(rows.len() > 1, "{stem}: {} rows", rows.len());
    }
}

/// The shipped balloon step scenario (its linear plant: fast) with `model` set.
fn balloon_step(model: &str) -> Value {
    let text = std::fs::read_to_string(shipped_dir().join("balloon_step.json")).unwrap();
    let mut scenario: Value = serde_json::from_str(&text).unwrap();
    scenario["model"] = json!(model);
    scenario
}

#[test]
fn a_spec_path_is_relative_to_the_scenario_file() {
    let dir = temp_dir("evaluator-backed-relative");
    std::fs::create_dir_all(dir.join("studies")).unwrap();
    std::fs::create_dir_all(dir.join("specs")).unwrap();
    std::fs::copy(spec("balloon_pointing"), dir.join("specs/balloon.json")).unwrap();
    write_json(
        &dir.join("studies/step.json"),
        &balloon_step("../specs/balloon.json"),
    );
    write_json(
        &dir.join("studies/named.json"),
        &balloon_step("balloon_pointing"),
    );
    // From `dir`, `../specs/balloon.json` would be outside it: only the scenario's folder finds it.
    let on_path = gimbalgen(&dir, ["run", "studies/step.json", "--no-plots", "-o", "p"]).ok();
    // The copy is the compiled spec, byte for byte: the compiled model runs, and says nothing.
    assert!(on_path.stderr.is_empty(), "{}", on_path.stderr);
    let named = gimbalgen(&dir, ["run", "studies/named.json", "--no-plots", "-o", "n"]).ok();
    assert_eq!(on_path.stdout.replace("p/", "n/"), named.stdout);
    let evaluated = gimbalgen(
        &dir,
        [
            "run",
            "studies/step.json",
            "--evaluator",
            "--no-plots",
            "-o",
            "e",
        ],
    )
    .ok();
    assert!(
        evaluated.stderr.contains("specs/balloon.json"),
        "{}",
        evaluated.stderr
    );
    assert_same_csv(
        &dir.join("n/balloon_step.csv"),
        &dir.join("e/balloon_step.csv"),
    );
}

#[test]
fn the_model_option_is_a_spec_path_from_the_current_folder_or_a_name() {
    let dir = temp_dir("evaluator-backed-model-option");
    std::fs::create_dir_all(dir.join("studies")).unwrap();
    std::fs::create_dir_all(dir.join("specs")).unwrap();
    std::fs::copy(spec("balloon_pointing"), dir.join("specs/balloon.json")).unwrap();
    write_json(
        &dir.join("studies/step.json"),
        &balloon_step("balloon_pointing"),
    );
    let args = [
        "run",
        "studies/step.json",
        "--no-plots",
        "--model",
        "specs/balloon.json",
    ];
    let compiled = gimbalgen(&dir, args).ok();
    assert!(compiled.stderr.is_empty(), "{}", compiled.stderr);
    let evaluated = gimbalgen(&dir, [&args[..], &["--evaluator", "-o", "e"]].concat()).ok();
    assert!(
        evaluated
            .stderr
            .starts_with("note: --evaluator: running `specs/balloon.json`"),
        "{}",
        evaluated.stderr
    );
    gimbalgen(&dir, ["run", "studies/step.json", "--no-plots", "-o", "n"]).ok();
    assert_same_csv(
        &dir.join("n/balloon_step.csv"),
        &dir.join("e/balloon_step.csv"),
    );
    let e = gimbalgen(&dir, ["run", "studies/step.json", "--model", "balloon"]).failed();
    assert!(
        e.stderr.contains("--model: no compiled model `balloon`")
            && e.stderr.contains("relative to the current folder"),
        "{}",
        e.stderr
    );
}

#[test]
fn an_edited_spec_runs_through_the_evaluator_and_says_so() {
    let dir = temp_dir("evaluator-backed-edited");
    let mut edited: Value =
        serde_json::from_str(&std::fs::read_to_string(spec("balloon_pointing")).unwrap()).unwrap();
    let lc = edited["parameters"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|p| p["name"] == "LC")
        .unwrap();
    assert_eq!(lc["value"], json!(350.0));
    lc["value"] = json!(380.0);
    write_json(&dir.join("edited.json"), &edited);
    write_json(&dir.join("on_edited.json"), &balloon_step("edited.json"));
    let run = gimbalgen(&dir, ["run", "on_edited.json", "--no-plots", "-o", "e"]).ok();
    assert_eq!(run.stderr.lines().count(), 1, "{}", run.stderr);
    for part in [
        "note: ",
        "edited.json` differs from the spec compiled as `balloon_pointing`",
        "running it through the evaluator",
        "8× slower",
    ] {
        assert!(run.stderr.contains(part), "no {part:?} in {}", run.stderr);
    }
    // The edited default is in force: the compiled model given LC = 380 by the scenario.
    let mut reference = balloon_step("balloon_pointing");
    reference["parameters"] = json!({ "LC": 380.0 });
    write_json(&dir.join("reference.json"), &reference);
    gimbalgen(&dir, ["run", "reference.json", "--no-plots", "-o", "r"]).ok();
    assert_same_csv(
        &dir.join("r/balloon_step.csv"),
        &dir.join("e/balloon_step.csv"),
    );
    // A spec with a new name has no compiled model at all.
    edited["name"] = json!("my_balloon");
    write_json(&dir.join("renamed.json"), &edited);
    write_json(&dir.join("on_renamed.json"), &balloon_step("renamed.json"));
    let run = gimbalgen(&dir, ["run", "on_renamed.json", "--no-plots", "-o", "m"]).ok();
    assert!(
        run.stderr.contains("no compiled model is `my_balloon`")
            && run.stderr.contains("evaluator"),
        "{}",
        run.stderr
    );
    assert!(
        run.stdout.contains("on the linear plant of my_balloon"),
        "{}",
        run.stdout
    );
    assert_same_csv(
        &dir.join("r/balloon_step.csv"),
        &dir.join("m/balloon_step.csv"),
    );
}

#[test]
fn a_missing_spec_or_unknown_model_names_the_field() {
    let dir = temp_dir("evaluator-backed-missing");
    write_json(
        &dir.join("missing.json"),
        &balloon_step("specs/nowhere.json"),
    );
    let e = gimbalgen(&dir, ["run", "missing.json"]).failed();
    for part in [
        "missing.json: scenario field `model`",
        "specs/nowhere.json",
        "cannot read the spec file",
    ] {
        assert!(e.stderr.contains(part), "no {part:?} in {}", e.stderr);
    }
    write_json(
        &dir.join("sweep.json"),
        &json!({ "scenario": "missing.json", "grid": { "LC": [350.0] } }),
    );
    let e = gimbalgen(&dir, ["sweep", "sweep.json"]).failed();
    assert!(
        e.stderr.contains("scenario field `model`") && e.stderr.contains("nowhere.json"),
        "{}",
        e.stderr
    );
    write_json(&dir.join("typo.json"), &balloon_step("balloon_pointng"));
    let e = gimbalgen(&dir, ["run", "typo.json"]).failed();
    for part in [
        "typo.json: scenario field `model`: no compiled model `balloon_pointng`",
        "balloon_pointing",
        "micom_mirror",
        "A spec file works too",
    ] {
        assert!(e.stderr.contains(part), "no {part:?} in {}", e.stderr);
    }
    write_json(&dir.join("named.json"), &balloon_step("balloon_pointing"));
    let e = gimbalgen(&dir, ["run", "named.json", "--evaluator"]).failed();
    assert!(
        e.stderr.contains("--evaluator runs a spec file"),
        "{}",
        e.stderr
    );
}

#[test]
fn bad_parameter_values_get_the_same_error_either_way() {
    let dir = temp_dir("evaluator-backed-bad-params");
    for (file, model) in [
        ("c.json", "balloon_pointing".to_string()),
        (
            "e.json",
            spec("balloon_pointing")
                .canonicalize()
                .unwrap()
                .display()
                .to_string(),
        ),
    ] {
        let mut scenario = balloon_step(&model);
        scenario["parameters"] = json!({ "IP22": -5.0 });
        write_json(&dir.join(file), &scenario);
    }
    let c = gimbalgen(&dir, ["run", "c.json"]).failed();
    // The evaluator's note comes first, then the error.
    let e = gimbalgen(&dir, ["run", "e.json", "--evaluator"]);
    assert_eq!(e.code, Some(1), "{}", e.stderr);
    assert!(e.stderr.starts_with("note: ") && !e.stderr.contains("panicked"));
    assert!(c.stderr.contains("parameters.IP22 = -5"), "{}", c.stderr);
    let (_, e_error) = e.stderr.split_once("error: ").unwrap();
    assert_eq!(
        c.stderr.replace("c.json", "e.json").strip_prefix("error: "),
        Some(e_error)
    );
}
