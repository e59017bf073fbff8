//! The linear analysis against python-control: for the balloon and MICOM linearizations (as
//! `gimbalgen linearize --trim` writes them), the poles, one channel's transmission zeros, its
//! gain and phase margins, its frequency response at 20 frequencies and its step and impulse
//! responses at 201 samples, from gimbalgen-sim's
//! analysis and from python-control/numpy (`tests/python/analysis_reference.py`), agree to
//! 1e-8 relative. A pole or zero below 1e-6 ‖A‖ is compared absolutely, to 1e-14 ‖A‖ (about
//! 50 ε‖A‖, what a backward-stable eigensolver guarantees): the MICOM matrix has ‖A‖ ≈ 2e6, and
//! its exact zero eigenvalues come out as ±1e-11 in both codes.
//!
//! Python comes from `$GIMBALGEN_PYTHON` (`.ci/run` creates a venv with pinned numpy, scipy and
//! python-control and sets it); without it the test prints that it is skipped and passes.

mod common;

use common::{gimbalgen, spec, temp_dir};
use gimbalgen_sim::analysis::frequency::{evaluate, log_grid};
use gimbalgen_sim::analysis::margins::margins;
use gimbalgen_sim::analysis::poles::eigenvalues;
use gimbalgen_sim::analysis::time_response::{Excitation, time_response};
use gimbalgen_sim::analysis::zeros::zeros;
use gimbalgen_sim::analysis::{Channel, LinearSystem, Signal};
use nalgebra::Complex;
use serde_json::{Value, json};
use std::io::Write;
use std::process::{Command, Stdio};

/// One linearization and channel to compare.
struct Case {
    model: &'static str,
    /// The operating-point options of `linearize`.
    point: &'static [&'static str],
    from: &'static str,
    /// An output name.
    to: &'static str,
    /// Whether the loop's margins are well-conditioned enough to compare.
    margins: bool,
    /// The sample step of the step and impulse responses (s), 200 of them.
    step: f64,
}

/// The channels, chosen where the numbers are well-conditioned:
/// * the balloon trimmed at rest, its fine-elevation motor `T_E` to the pointing angle
///   `theta_2`: the model is undamped (every pole on the imaginary axis), so the loop's phase
///   is 0° or −180° everywhere and its margins are degenerate; poles, zeros and the response
///   (off the resonances) are compared;
/// * the MICOM mirror trimmed under a held base elevation `phi_E = 0.3` rad, its platform motor
///   `T_mP` to the platform's inertial elevation: damped, a phase margin of 91.5° at
///   1.3e-3 rad/s, finite zeros; everything is compared, margins included.
const CASES: [Case; 2] = [
    Case {
        model: "balloon_pointing",
        point: &["--trim"],
        from: "T_E",
        to: "theta_2",
        margins: false,
        step: 0.5,
    },
    Case {
        model: "micom_mirror",
        point: &["--trim", "--input", "phi_E=0.3"],
        from: "T_mP",
        to: "platform_elevation",
        margins: true,
        step: 0.05,
    },
];

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn signals(v: &Value) -> Vec<Signal> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|n| Signal {
            name: n.as_str().unwrap().into(),
            unit: String::new(),
        })
        .collect()
}

fn pairs(v: &Value) -> Vec<Complex<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|p| Complex::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// The largest distance from each of `ours` to its nearest unused one of `theirs`, relative to
/// `max(|theirs|, floor)`; the lists must be as long.
fn worst_match(ours: &[Complex<f64>], theirs: &[Complex<f64>], floor: f64) -> f64 {
    assert_eq!(ours.len(), theirs.len(), "{ours:?}\nvs\n{theirs:?}");
    let mut used = vec![false; theirs.len()];
    let mut worst = 0.0f64;
    for z in ours {
        let (k, d) = theirs
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, w)| (k, (z - w).norm()))
            .min_by(|p, q| p.1.total_cmp(&q.1))
            .unwrap();
        used[k] = true;
        worst = worst.max(d / theirs[k].norm().max(floor));
    }
    worst
}

#[test]
fn analysis_numbers_equal_python_control_on_the_balloon_and_micom() {
    let Some(python) = std::env::var_os("GIMBALGEN_PYTHON") else {
        println!(
            "skipped: GIMBALGEN_PYTHON is not set (.ci/run sets it to a venv with python-control)"
        );
        return;
    };
    let dir = temp_dir("analyze-python-control");
    let script =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python/analysis_reference.py");
    for case in CASES {
        let file = format!("{}.json", case.model);
        let mut args = vec![
            "linearize".to_string(),
            spec(case.model).display().to_string(),
        ];
        args.extend(case.point.iter().map(|s| s.to_string()));
        args.extend(["-o".into(), file.clone()]);
        gimbalgen(&dir, &args).ok();
        let lin: Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(&file)).unwrap()).unwrap();
        let sys = LinearSystem::from_rows(
            &matrix(&lin["A"]),
            &matrix(&lin["B"]),
            &matrix(&lin["C"]),
            &matrix(&lin["D"]),
            signals(&lin["states"]),
            signals(&lin["inputs"]),
            signals(&lin["outputs"]),
        )
        .unwrap();
        let input = sys.inputs.iter().position(|s| s.name == case.from).unwrap();
        let output = sys.outputs.iter().position(|s| s.name == case.to).unwrap();
        let siso = sys.siso(input, Channel::Output(output));
        let ours_poles = eigenvalues(&sys.a);
        let ours_zeros = zeros(&siso).unwrap();
        let ours_margins = margins(&siso).unwrap();
        // 20 frequencies over the band of the poles, none at a pole.
        let mags: Vec<f64> = ours_poles
            .iter()
            .map(|p| p.norm())
            .filter(|m| *m > 1e-6)
            .collect();
        let lo = mags.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = mags.iter().copied().fold(0.0, f64::max);
        let omega = log_grid(lo * 0.317, hi * 3.17, 20).unwrap();
        let request = json!({
            "A": lin["A"], "B": lin["B"], "C": lin["C"], "D": lin["D"],
            "b": siso.b.iter().collect::<Vec<_>>(),
            "c": siso.c.iter().collect::<Vec<_>>(),
            "d": siso.d,
            "omega": omega,
            "t": (0..=200).map(|k| k as f64 * case.step).collect::<Vec<_>>(),
            "check_omega": ours_margins.gain_crossovers.iter().map(|c| c.omega).collect::<Vec<_>>(),
        });
        let mut child = Command::new(&python)
            .arg(&script)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("GIMBALGEN_PYTHON runs");
        child
            .stdin
            .take()
            .unwrap()
            .write_all(request.to_string().as_bytes())
            .unwrap();
        let done = child.wait_with_output().unwrap();
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
        let reference: Value = serde_json::from_slice(&done.stdout).unwrap();
        let a_norm = sys.a.norm();
        let pole_error = worst_match(&ours_poles, &pairs(&reference["poles"]), 1e-6 * a_norm);
        let zero_error = worst_match(&ours_zeros, &pairs(&reference["zeros"]), 1e-6 * a_norm);
        let mut response_error = 0.0f64;
        for (w, want) in omega.iter().zip(pairs(&reference["response"])) {
            let got = evaluate(&siso, Complex::new(0.0, *w)).unwrap();
            response_error = response_error.max((got - want).norm() / want.norm());
        }
        // Step and impulse responses, relative to their largest value.
        let mut time_error = 0.0f64;
        for (excitation, key) in [(Excitation::Step, "step"), (Excitation::Impulse, "impulse")] {
            let ours = time_response(&siso, excitation, case.step, 200).unwrap();
            let theirs: Vec<f64> = reference[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect();
            assert_eq!(ours.y.len(), theirs.len());
            let scale = theirs.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (p, q) in ours.y.iter().zip(&theirs) {
                time_error = time_error.max((p - q).abs() / scale);
            }
        }
        assert!(
            time_error < 1e-8,
            "{}: time responses differ by {time_error:e}",
            case.model
        );
        println!(
            "{}: {} -> {}: step/impulse {time_error:e}, poles {pole_error:e}, zeros {zero_error:e}, response {response_error:e}",
            case.model, case.from, case.to
        );
        if case.margins {
            // python-control also lists the crossing at ω = 0 (a static gain): only ω > 0 count.
            let positive = |key: &str| -> Vec<(f64, f64)> {
                reference[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                    .filter(|(w, _)| *w > 0.0)
                    .collect()
            };
            for (ours, theirs) in [
                (&ours_margins.phase_crossovers, positive("gain_margins")),
                (&ours_margins.gain_crossovers, positive("phase_margins")),
            ] {
                assert_eq!(ours.len(), theirs.len(), "{ours:?} vs {theirs:?}");
                for (c, (w, m)) in ours.iter().zip(theirs) {
                    let error = ((c.omega - w) / w).abs().max(((c.margin - m) / m).abs());
                    println!(
                        "  crossing at {} rad/s, margin {}: {error:e}",
                        c.omega, c.margin
                    );
                    assert!(error < 1e-8, "{c:?} vs ({w}, {m})");
                }
            }
            // Our crossovers, evaluated by python-control: |L| = 1 there, and the phase margin
            // is its phase's.
            let checked = pairs(&reference["check_response"]);
            for (c, h) in ours_margins.gain_crossovers.iter().zip(&checked) {
                assert!(
                    (h.norm() - 1.0).abs() < 1e-12,
                    "|L| = {} at {}",
                    h.norm(),
                    c.omega
                );
                let pm = h.arg().to_degrees().rem_euclid(360.0) - 180.0;
                assert!(
                    (pm - c.margin).abs() < 1e-9 * c.margin.abs(),
                    "{pm} vs {c:?}"
                );
            }
        }
        assert!(
            pole_error < 1e-8,
            "{}: poles differ by {pole_error:e}",
            case.model
        );
        assert!(
            zero_error < 1e-8,
            "{}: zeros differ by {zero_error:e}",
            case.model
        );
        assert!(
            response_error < 1e-8,
            "{}: responses differ by {response_error:e}",
            case.model
        );
    }
}
