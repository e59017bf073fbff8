//! The new user's path on a spec that is neither shipped nor compiled
//! (`examples/walkthrough/`: a camera's elevation axis with an unbalanced payload, a cable
//! spring and a viscous bearing), start to finish, as the README's walk-through shows it, on a
//! temporary copy: check → trim → linearize → analyze (poles, Bode plot, margins) → a PID step
//! scenario → a 200-run Monte Carlo sweep over the PID's proportional gain. Every number is
//! checked against the closed forms of the one-axis model
//! `J θ̈ = T − b θ̇ − k θ + m g e cos θ` (`J` about the axis: `J_cm + m e²`).

mod common;

use common::{gimbalgen, temp_dir};
use nalgebra::Complex;
use serde_json::Value;
use std::path::Path;

/// The spec's parameters: m, e, J about the centre of mass, b, k; g of the SI units.
const M: f64 = 4.0;
const E: f64 = 0.001;
const J_CM: f64 = 0.06;
const B: f64 = 0.05;
const K: f64 = 0.02;
const G: f64 = 9.80665;

/// The walk-through's folder, copied to a fresh temporary one.
fn copy_walkthrough(test: &str) -> std::path::PathBuf {
    let dir = temp_dir(test);
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/walkthrough");
    for entry in std::fs::read_dir(source).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
    }
    dir
}

/// The number after `name` on the line of the report that starts with it.
fn value(report: &str, name: &str) -> f64 {
    report
        .lines()
        .find(|l| l.split_whitespace().next() == Some(name))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no value of {name} in\n{report}"))
}

#[test]
fn a_new_spec_goes_from_check_to_a_monte_carlo_sweep_without_a_rebuild() {
    let dir = copy_walkthrough("new-user-walkthrough");
    let spec = "elevation_stage.json";
    let j = J_CM + M * E * E;

    // check: the spec is valid and its units are known.
    let check = gimbalgen(&dir, ["check", spec]).ok();
    assert!(
        check
            .stdout
            .contains("valid spec of model `elevation_stage`")
    );

    // trim: the torque that holds the payload at 0.3 rad.
    let theta: f64 = 0.3;
    let trim = gimbalgen(
        &dir,
        [
            "trim",
            spec,
            "--at",
            "theta=0.3",
            "--fix",
            "theta",
            "--free-input",
            "T_el",
        ],
    )
    .ok();
    let hold = value(&trim.stdout, "T_el");
    let expected = K * theta - M * G * E * theta.cos();
    assert!((hold - expected).abs() < 1e-12, "{hold} vs {expected}");

    // linearize there: A = [[0, 1], [−(k + m g e sin θ)/J, −b/J]], B = [0, 1/J].
    let at_hold = format!("T_el={hold:e}");
    gimbalgen(
        &dir,
        [
            "linearize",
            spec,
            "--at",
            "theta=0.3",
            "--input",
            &at_hold,
            "-o",
            "lin.json",
        ],
    )
    .ok();
    let lin: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lin.json")).unwrap()).unwrap();
    let stiffness = K + M * G * E * theta.sin();
    let a = |r: usize, c: usize| lin["A"][r][c].as_f64().unwrap();
    for (got, want) in [
        (a(0, 0), 0.0),
        (a(0, 1), 1.0),
        (a(1, 0), -stiffness / j),
        (a(1, 1), -B / j),
        (lin["B"][1][0].as_f64().unwrap(), 1.0 / j),
    ] {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }

    // analyze: the poles of J s² + b s + k_eff, the Bode plot, the margins of the channel.
    let analysis = gimbalgen(
        &dir,
        [
            "analyze",
            spec,
            "--at",
            "theta=0.3",
            "--input",
            &at_hold,
            "--from",
            "T_el",
            "--to",
            "elevation",
            "--output-dir",
            "analysis",
        ],
    )
    .ok();
    let pole = Complex::new(
        -B / (2.0 * j),
        (stiffness / j - (B / (2.0 * j)).powi(2)).sqrt(),
    );
    let line = analysis
        .stdout
        .lines()
        .find(|l| {
            l.contains('±')
                && l.split_whitespace()
                    .next()
                    .is_some_and(|c| c.parse::<f64>().is_ok())
        })
        .unwrap_or_else(|| panic!("no complex pole in\n{}", analysis.stdout));
    let cells: Vec<&str> = line.split_whitespace().collect();
    let re: f64 = cells[0].parse().unwrap();
    let im: f64 = cells[1].trim_start_matches('±').parse().unwrap();
    assert!((re - pole.re).abs() < 1e-5 * pole.norm(), "{line}");
    assert!((im - pole.im).abs() < 1e-5 * pole.norm(), "{line}");
    // The gain crossover: |L(jω)| = 1 for L = (1/J)/(−ω² + b/J jω + k_eff/J).
    let l = |w: f64| 1.0 / (Complex::new(stiffness - j * w * w, B * w));
    let (mut lo, mut hi) = (1.5, 100.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if l(mid).norm() > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let margin = l(lo).arg().to_degrees() + 180.0;
    let shown = analysis
        .stdout
        .lines()
        .find(|l| l.contains("phase margin"))
        .unwrap();
    let numbers: Vec<f64> = shown
        .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .filter_map(|s| s.parse().ok())
        .collect();
    assert!((numbers[0] - margin).abs() < 1e-4, "{shown} vs {margin}°");
    assert!((numbers[1] - lo).abs() < 1e-4 * lo, "{shown} vs {lo} rad/s");
    let bode = dir.join("analysis/elevation_stage_T_el_elevation_bode.png");
    assert!(std::fs::metadata(&bode).unwrap().len() > 1000);
    // The CSV files carry units: the responses are the elevation's, in rad.
    let responses =
        std::fs::read_to_string(dir.join("analysis/elevation_stage_T_el_elevation_response.csv"))
            .unwrap();
    assert_eq!(
        responses.lines().next(),
        Some("t [s],step [rad],impulse [rad]")
    );

    // run: the PID step, through the evaluator (no compiled model has this spec).
    let step = gimbalgen(&dir, ["run", "elevation_step.json", "--out", "step"]).ok();
    assert!(
        step.stderr.contains("running it through the evaluator"),
        "{}",
        step.stderr
    );
    let final_elevation = step
        .stdout
        .lines()
        .find(|l| l.starts_with("elevation "))
        .and_then(|l| l.split_whitespace().last())
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or_else(|| panic!("no elevation summary in\n{}", step.stdout));
    // The integrator takes out the unbalance's torque: the step ends at its command.
    assert!((final_elevation - 0.1).abs() < 1e-3, "{}", step.stdout);
    assert!(dir.join("step/elevation_step.png").exists());

    // sweep: 200 draws of the proportional gain, all of them run.
    let sweep = gimbalgen(
        &dir,
        ["sweep", "elevation_kp_sweep.json", "-o", "sweep/rows.csv"],
    )
    .ok();
    assert!(sweep.stdout.contains("200 runs in"), "{}", sweep.stdout);
    assert!(sweep.stdout.contains("(0 failed)"), "{}", sweep.stdout);
    let kp = sweep
        .stdout
        .lines()
        .find(|l| l.starts_with("controller.pid[0].kp "))
        .unwrap_or_else(|| panic!("no kp column in\n{}", sweep.stdout));
    let cells: Vec<&str> = kp.split_whitespace().collect();
    assert_eq!(cells[1], "200", "{kp}");
    let (low, high): (f64, f64) = (cells[4].parse().unwrap(), cells[8].parse().unwrap());
    assert!(
        (10.0..11.0).contains(&low) && (29.0..30.0).contains(&high),
        "{kp}"
    );
    assert!(dir.join("sweep/rows_histograms.png").exists());
}
