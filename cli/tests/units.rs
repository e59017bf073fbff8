//! Units end to end: the CSV headers of `simulate` and `run`, the `linearize` exports (and the
//! `.py` one running under python-control), the summary's units and per-signal metrics, and
//! display units against their closed-form factors.
//!
//! The python-control check reads the interpreter from `$GIMBALGEN_PYTHON` (`.ci/run` sets it
//! to a venv with python-control); without it that part says it is skipped.

mod common;

use common::{Csv, gimbalgen, spec, temp_dir};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// 1 rad in arcseconds: 180 · 3600 / π = 206264.806247…
const ARCSEC_PER_RAD: f64 = 206_264.806_247_096_36;

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// The units `spec` declares for its inputs and outputs, by name (the spec file is the truth).
fn declared_units(model: &str) -> Vec<(String, String)> {
    let spec: Value = serde_json::from_str(&std::fs::read_to_string(spec(model)).unwrap()).unwrap();
    let mut out = Vec::new();
    for list in ["inputs", "outputs"] {
        for s in spec[list].as_array().unwrap() {
            let unit = s["unit"].as_str().unwrap_or("").to_string();
            out.push((s["name"].as_str().unwrap().to_string(), unit));
        }
    }
    out
}

#[test]
fn run_writes_a_unit_on_every_column_it_has_one_for() {
    let dir = temp_dir("units-run-csv");
    let scenario = scenarios().join("balloon_step.json");
    gimbalgen(
        &dir,
        ["run", scenario.to_str().unwrap(), "--no-plots", "-o", "o"],
    )
    .ok();
    let csv = Csv::read(&dir.join("o/balloon_step.csv"));
    assert_eq!(csv.header[0], "t [s]");
    for (name, unit) in declared_units("balloon_pointing") {
        assert!(
            csv.header.contains(&format!("{name} [{unit}]")),
            "{name}: {:?}",
            csv.header
        );
    }
    // The pointing law's signals: commands in the angles' unit, torques in the inputs'.
    for label in [
        "theta_com_1 [rad]",
        "integrator_3 [rad s]",
        "T_P2 [ft lb]",
        "theta_P1 [rad]",
    ] {
        assert!(
            csv.header.iter().any(|h| h == label),
            "{label}: {:?}",
            csv.header
        );
    }
    assert!(
        csv.header.iter().all(|h| h.ends_with(']')),
        "{:?}",
        csv.header
    );
    assert_eq!(csv.rows.len(), 301);
}

#[test]
fn linearize_exports_name_every_unit() {
    let dir = temp_dir("units-exports");
    let path = spec("simple_pendulum");
    for file in ["p.m", "p.py", "p.json"] {
        gimbalgen(
            &dir,
            ["linearize", path.to_str().unwrap(), "--trim", "-o", file],
        )
        .ok();
    }
    let m = std::fs::read_to_string(dir.join("p.m")).unwrap();
    for line in [
        "state_units = {'rad', 'rad/s'};",
        "input_units = {'N m'};",
        "output_units = {'m'};",
        "'StateName', state_names, 'StateUnit', state_units",
        "'InputUnit', input_units",
        "'OutputUnit', output_units);",
    ] {
        assert!(m.contains(line), "{line} not in\n{m}");
    }
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("p.json")).unwrap()).unwrap();
    assert_eq!(json["state_units"], serde_json::json!(["rad", "rad/s"]));
    assert_eq!(json["input_units"], serde_json::json!(["N m"]));
    assert_eq!(json["output_units"], serde_json::json!(["m"]));
    let py = std::fs::read_to_string(dir.join("p.py")).unwrap();
    assert!(py.contains("    \"tau\": \"N m\",\n"), "{py}");

    let Some(python) = std::env::var_os("GIMBALGEN_PYTHON") else {
        println!("skipped running p.py: GIMBALGEN_PYTHON is not set (.ci/run sets it)");
        return;
    };
    let check = "exec(open('p.py').read())\n\
                 print(sys.state_labels, sys.input_labels, sys.output_labels)\n\
                 print([units[n] for n in sys.state_labels + sys.input_labels + sys.output_labels])\n";
    let out = std::process::Command::new(python)
        .args(["-c", check])
        .current_dir(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout,
        "['theta', 'theta_dot'] ['tau'] ['x_bob']\n['rad', 'rad/s', 'N m', 'm']\n"
    );
}

#[test]
fn a_disturbance_run_reports_no_step_metrics_and_shows_angles_in_arcseconds() {
    let dir = temp_dir("units-disturbance");
    let scenario = scenarios().join("balloon_disturbance.json");
    let out = gimbalgen(
        &dir,
        ["run", scenario.to_str().unwrap(), "--no-plots", "-o", "o"],
    )
    .ok()
    .stdout;
    let rows = out.lines().filter(|l| l.starts_with("theta_"));
    assert!(
        rows.clone().count() == 6 && rows.clone().all(|l| !l.contains('%')),
        "{out}"
    );
    assert!(
        out.contains("T_A              at its limit [-10, 10] ft lb for 0.000 s"),
        "{out}"
    );
    // The CSV stays in rad; the summary's peak is that value in arcsec.
    let csv = Csv::read(&dir.join("o/balloon_disturbance.csv"));
    let column = csv
        .header
        .iter()
        .position(|h| h == "theta_1 [rad]")
        .unwrap();
    let peak_rad = csv
        .rows
        .iter()
        .map(|r| r[column])
        .fold(0.0f64, |p, v| if v.abs() > p.abs() { v } else { p });
    let line = out.lines().find(|l| l.starts_with("theta_1 ")).unwrap();
    let fields: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(fields[1], "arcsec", "{line}");
    let peak: f64 = fields[2].parse().unwrap();
    let want = peak_rad * ARCSEC_PER_RAD;
    assert!(
        (peak - want).abs() <= 1e-6 * want.abs(),
        "{peak} arcsec vs {want}"
    );
    // theta_C2 keeps rad and asks for no rms.
    let c2 = out.lines().find(|l| l.starts_with("theta_C2 ")).unwrap();
    assert!(c2.contains(" rad ") && c2.trim_end().ends_with('-'), "{c2}");
}

#[test]
fn a_display_unit_of_another_quantity_is_an_error_naming_the_field() {
    let dir = temp_dir("units-bad-display");
    let text = std::fs::read_to_string(scenarios().join("balloon_step.json")).unwrap();
    let text = text.replacen(
        "\"plots\"",
        "\"display_units\": { \"theta_1\": \"ft\" },\n  \"plots\"",
        1,
    );
    std::fs::write(dir.join("s.json"), text).unwrap();
    let err = gimbalgen(&dir, ["run", "s.json"]).failed().stderr;
    assert!(
        err.contains("`display_units.theta_1`: cannot show `theta_1` (rad) in `ft`: they measure"),
        "{err}"
    );
    let path = spec("simple_pendulum");
    let err = gimbalgen(
        &dir,
        [
            "simulate",
            path.to_str().unwrap(),
            "--display-unit",
            "tau=deg",
        ],
    )
    .failed()
    .stderr;
    assert!(
        err.contains("--display-unit.tau: cannot show `tau` (N m) in `deg`"),
        "{err}"
    );
}

#[test]
fn simulate_plots_in_a_display_unit_and_keeps_the_csv_in_the_models() {
    let dir = temp_dir("units-simulate-display");
    let path = spec("simple_pendulum");
    gimbalgen(
        &dir,
        [
            "simulate",
            path.to_str().unwrap(),
            "--duration",
            "1",
            "--display-unit",
            "theta=deg",
            "--plot",
            "p.svg",
            "--csv",
            "p.csv",
        ],
    )
    .ok();
    let csv = Csv::read(&dir.join("p.csv"));
    assert_eq!(csv.header[1], "theta [rad]");
    // simple_pendulum starts at theta = 0.5 rad.
    assert_eq!(csv.rows[0][1], 0.5);
    assert!(std::fs::metadata(dir.join("p.svg")).unwrap().len() > 1000);
}
