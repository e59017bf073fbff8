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
use gimbalgen_sim::analysis::{Channel, LinearSystem, Signal, Siso};
use gimbalgen_sim::reports::balloon_pointing_law::PointingGains;
use nalgebra::{Complex, DMatrix, DVector, RowDVector};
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
    /// Whether the channel is the open loop of the balloon report's pointing law around it,
    /// its rate taken from this state (see [`pointing_loop`]), rather than the plant alone.
    rate_loop: Option<&'static str>,
}

/// The channels, chosen where the numbers are well-conditioned:
/// * the balloon trimmed at rest, its fine-elevation motor `T_E` to the pointing angle
///   `theta_2`: the model is undamped (every pole on the imaginary axis), so the loop's phase
///   is 0° or −180° everywhere and its margins are degenerate; poles, zeros and the response
///   (off the resonances) are compared;
/// * the same balloon channel in the loop of the report's pointing law (crossover 6.28 rad/s,
///   phase margin 65°, the rate from `omega_P2`): margins are well defined there and compared;
/// * the MICOM mirror trimmed under a held base elevation `phi_E = 0.3` rad, its platform motor
///   `T_mP` to the platform's inertial elevation: damped, a phase margin of 91.5° at
///   1.3e-3 rad/s, finite zeros; everything is compared, margins included.
const CASES: [Case; 3] = [
    Case {
        model: "balloon_pointing",
        point: &["--trim"],
        from: "T_E",
        to: "theta_2",
        margins: false,
        step: 0.5,
        rate_loop: None,
    },
    Case {
        model: "balloon_pointing",
        point: &["--trim"],
        from: "T_E",
        to: "theta_2",
        margins: true,
        step: 0.05,
        rate_loop: Some("omega_P2"),
    },
    Case {
        model: "micom_mirror",
        point: &["--trim", "--input", "phi_E=0.3"],
        from: "T_mP",
        to: "platform_elevation",
        margins: true,
        step: 0.05,
        rate_loop: None,
    },
];

/// The pointing law's `(K_P, K_I, K_R)` on the fine-elevation axis as balloon_step.json
/// designs it and the spec's `IP22` they
/// are designed for.
fn pointing_gains() -> (f64, f64, f64, f64) {
    let spec: Value =
        serde_json::from_str(&std::fs::read_to_string(spec("balloon_pointing")).unwrap()).unwrap();
    let inertia = spec["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "IP22")
        .unwrap()["value"]
        .as_f64()
        .unwrap();
    // The crossover and margins of scenarios/balloon_step.json (the listing's namelist).
    let scenario: Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/balloon_step.json"),
        )
        .unwrap(),
    )
    .unwrap();
    let law = &scenario["controller"]["pointing_law"];
    let margin = law["phase_margin_deg"][1].as_f64().unwrap();
    let wc = law["crossover"].as_f64().unwrap();
    let gains = PointingGains::from_crossover(wc, [margin; 3], [inertia; 3]).unwrap();
    (gains.kp[1], gains.ki[1], gains.kr[1], inertia)
}

/// The gain crossover and phase margin of the pointing loop on a rigid body `1/(I s²)`,
/// `I = IP22`:
/// `L = (K_R/I)(s² + K_P s + K_I)/s³`, `|L(jω)| = 1` by bisection. At the balloon's crossover
/// (about 28.7 rad/s) its pendulum and flex modes (below 4.3 rad/s) are far below, so the
/// balloon's loop crosses over there too.
fn rigid_body_crossover() -> (f64, f64) {
    let (kp, ki, kr, inertia) = pointing_gains();
    let l = |w: f64| {
        let s = Complex::new(0.0, w);
        (s * s + s * kp + ki) * (kr / inertia) / (s * s * s)
    };
    let (mut lo, mut hi) = (1.0, 1000.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if l(m).norm() > 1.0 {
            lo = m;
        } else {
            hi = m;
        }
    }
    (lo, l(lo).arg().to_degrees() + 180.0)
}

/// The open loop `L(s)` of the balloon report's pointing law on one axis, broken at the
/// torque: the law is `T = −K_R (K_P θ + K_I ∫θ + ω)` (eq. 50 with a zero command), so
/// `L = K_R (K_P P_θ + K_I P_θ / s + P_ω)` where `P_θ`, `P_ω` are the plant's channels from
/// the torque to the angle and to the rate. One integrator state `z` (`ż = θ`) is appended to
/// the plant's. The gains are the listing's design ([`PointingGains::from_crossover`]) for
/// `WC = 6.28 rad/s` and `PM = 65°` with the instrument inertia `IP22` (the 65° is the outer
/// loop's, broken at the rate command; this loop, broken at the torque, is the inner one).
fn pointing_loop(sys: &LinearSystem, input: usize, angle: usize, rate: usize) -> Siso {
    let (kp, ki, kr, _) = pointing_gains();
    let plant = sys.siso(input, Channel::Output(angle));
    let n = sys.n_states();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&sys.a);
    a.view_mut((n, 0), (1, n)).copy_from(&plant.c);
    let mut b = DVector::zeros(n + 1);
    b.rows_mut(0, n).copy_from(&plant.b);
    b[n] = plant.d;
    let mut c = RowDVector::zeros(n + 1);
    c.columns_mut(0, n).copy_from(&(&plant.c * (kr * kp)));
    c[rate] += kr;
    c[n] = kr * ki;
    Siso {
        a,
        b,
        c,
        d: kr * kp * plant.d,
    }
}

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
/// `max(|theirs|, floor)` (a tenth of that for a root of a close pair); the lists must be as
/// long.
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
        // A root with another within 1e-4 of its size is a split double root: a rounding δ in
        // the matrices moves it by about √δ, so it is known to √ε ≈ 1.5e-8 where a simple
        // root is known to about ε; its error counts a tenth (micom's two equal 1000 rad/s
        // gyro filters give the zeros -1000 ± 1.6e-5j).
        let size = theirs[k].norm().max(floor);
        let double = theirs
            .iter()
            .enumerate()
            .any(|(j, w)| j != k && (w - theirs[k]).norm() < 1e-4 * size);
        let weight = if double { 0.1 } else { 1.0 };
        worst = worst.max(weight * d / size);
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
        let siso = match case.rate_loop {
            None => sys.siso(input, Channel::Output(output)),
            Some(rate) => {
                let rate = sys.states.iter().position(|s| s.name == rate).unwrap();
                pointing_loop(&sys, input, output, rate)
            }
        };
        let ours_poles = eigenvalues(&siso.a);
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
        // The poles compared are the channel's system's: the plant's, or the loop's with its
        // integrator (whose B, C, D are then the channel's own).
        let (big_b, big_c, big_d) = match case.rate_loop {
            None => (lin["B"].clone(), lin["C"].clone(), lin["D"].clone()),
            Some(_) => (
                json!(siso.b.iter().map(|v| vec![*v]).collect::<Vec<_>>()),
                json!([siso.c.iter().collect::<Vec<_>>()]),
                json!([[siso.d]]),
            ),
        };
        let a_rows: Vec<Vec<f64>> = siso
            .a
            .row_iter()
            .map(|r| r.iter().copied().collect())
            .collect();
        let request = json!({
            "A": a_rows, "B": big_b, "C": big_c, "D": big_d,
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
        let a_norm = siso.a.norm();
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
            // On the balloon's pointing loop (undamped resonances at 0.353 and 4.262 rad/s) its
            // polynomial root finding also lists "phase crossovers" at 0.35291 and 4.2617,
            // 4.2624 rad/s where its own frequency response is not real (|Im L|/|L| = 0.97 and
            // 0.33): a reference crossing counts only where python-control's own L(jω) is one
            // (real and negative, or of magnitude 1, to 1e-6), and the dropped ones are printed.
            let positive = |key: &str, genuine: fn(Complex<f64>) -> bool| -> Vec<(f64, f64)> {
                let values = pairs(&reference[format!("{key}_response")]);
                reference[key]
                    .as_array()
                    .unwrap()
                    .iter()
                    .zip(values)
                    .map(|(p, h)| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap(), h))
                    .filter(|(w, _, _)| *w > 0.0)
                    .filter(|&(w, m, h)| {
                        let keep = genuine(h);
                        if !keep {
                            println!("  python-control's {key} entry ({w}, {m}) dropped: L = {h}");
                        }
                        keep
                    })
                    .map(|(w, m, _)| (w, m))
                    .collect()
            };
            let real_negative = |h: Complex<f64>| h.re < 0.0 && h.im.abs() <= 1e-6 * h.norm();
            let unit = |h: Complex<f64>| (h.norm() - 1.0).abs() <= 1e-6;
            for (ours, theirs) in [
                (
                    &ours_margins.phase_crossovers,
                    positive("gain_margins", real_negative),
                ),
                (
                    &ours_margins.gain_crossovers,
                    positive("phase_margins", unit),
                ),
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
            if case.rate_loop.is_some() {
                let (w, pm) = rigid_body_crossover();
                let c = ours_margins.phase_margin().unwrap();
                assert!(
                    ((c.omega - w) / w).abs() < 1e-4 && (c.margin - pm).abs() < 1e-3,
                    "the loop crosses over at {c:?}, a rigid body at {w} rad/s with {pm}°"
                );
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
