//! `gimbalgen analyze`: the hanging pendulum's poles, frequency response and step response
//! against their closed forms, the Bode plot written, and the channel option errors.

mod common;

use common::{Csv, gimbalgen, spec, temp_dir};

const G: f64 = 9.80665;

#[test]
fn the_hanging_pendulum_has_its_closed_form_poles_response_and_step() {
    let dir = temp_dir("analyze-pendulum");
    let run = gimbalgen(
        &dir,
        [
            "analyze",
            spec("simple_pendulum").to_str().unwrap(),
            "--trim",
            "--from",
            "tau",
            "--to",
            "theta",
        ],
    )
    .ok();
    // m = l = 1: θ'' = τ − g sin θ, poles ±j√g.
    let w0 = G.sqrt();
    assert!(run.stdout.contains(&format!("±{w0:.5}")), "{}", run.stdout);
    assert!(run.stdout.contains("rank 2 of 2"), "{}", run.stdout);
    assert!(
        run.stdout.contains("transmission zeros: none"),
        "{}",
        run.stdout
    );
    let bode = Csv::read(&dir.join("out/simple_pendulum_tau_theta_bode.csv"));
    assert_eq!(
        bode.header,
        [
            "omega [rad/s]",
            "f [Hz]",
            "magnitude [dB]",
            "phase [deg]",
            "re [rad/N/m]",
            "im [rad/N/m]"
        ]
    );
    assert_eq!(bode.rows.len(), 400);
    for r in &bode.rows {
        let h = 1.0 / (G - r[0] * r[0]);
        assert!((r[4] - h).abs() <= 1e-12 * h.abs(), "{r:?}");
        assert!((r[2] - 20.0 * h.abs().log10()).abs() < 1e-9);
        let phase = if r[0] < w0 { 0.0 } else { -180.0 };
        assert!((r[3] - phase).abs() < 1e-9, "{r:?}");
    }
    let step = Csv::read(&dir.join("out/simple_pendulum_tau_theta_response.csv"));
    for r in &step.rows {
        let t = r[0];
        assert!((r[1] - (1.0 - (w0 * t).cos()) / G).abs() < 1e-11, "{r:?}");
        assert!((r[2] - (w0 * t).sin() / w0).abs() < 1e-11, "{r:?}");
    }
    let png = std::fs::read(dir.join("out/simple_pendulum_tau_theta_bode.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn an_unknown_channel_name_is_an_error_naming_the_option() {
    let dir = temp_dir("analyze-errors");
    let pendulum = spec("simple_pendulum");
    let p = pendulum.to_str().unwrap();
    let run = gimbalgen(&dir, ["analyze", p, "--from", "tau", "--to", "thetaa"]).failed();
    assert!(
        run.stderr
            .contains("unknown output or state `thetaa` in --to (did you mean `theta`?)"),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["analyze", p, "--from", "tua", "--to", "theta"]).failed();
    assert!(
        run.stderr
            .contains("unknown input `tua` in --from (did you mean `tau`?)"),
        "{}",
        run.stderr
    );
    let run = gimbalgen(&dir, ["analyze", p, "--from", "tau"]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(run.stderr.contains("--to"), "{}", run.stderr);
}
