//! Force elements against their closed forms: the wire drive (the MICOM mirror's 2:1 drive,
//! with the physics-corrected report eqs. 113–115), its cancelling pretension, and Coulomb
//! friction in its exact and smoothed forms.

use gimbalgen_codegen::{Evaluator, linearize};

fn drive_spec(pretension: f64, coulomb: &str) -> String {
    format!(
        r#"{{
        "name": "wire_drive",
        "parameters": [
            {{"name": "rP", "value": 0.02}}, {{"name": "rM", "value": 0.04}}, {{"name": "rB", "value": 0.03}},
            {{"name": "K1", "value": 2.0e5}}, {{"name": "KM", "value": 3.0e5}}, {{"name": "KP", "value": 5.0e5}},
            {{"name": "C", "value": 0.05}}
        ],
        "bodies": [
            {{"name": "G", "parent": "base", "joint": {{"type": "fixed"}}, "mass": 1.0,
              "inertia": {{"xx": 0.01, "yy": 0.01, "zz": 0.01}}}},
            {{"name": "P", "parent": "G", "joint": {{"type": "revolute", "axis": "x", "coordinate": "theta_P"}},
              "mass": 0.5, "inertia": {{"xx": 2e-3, "yy": 1e-3, "zz": 1e-3}}}},
            {{"name": "M", "parent": "G", "joint": {{"type": "revolute", "axis": "x", "coordinate": "theta_M"}},
              "mass": 0.3, "inertia": {{"xx": 1e-3, "yy": 1e-3, "zz": 1e-3}}}},
            {{"name": "B", "parent": "G", "joint": {{"type": "revolute", "axis": "-x", "coordinate": "theta_B"}},
              "mass": 0.3, "inertia": {{"xx": 1e-3, "yy": 1e-3, "zz": 1e-3}}}}
        ],
        "forces": [
            {{"type": "wire_drive", "pretension": {pretension},
              "wheels": [{{"coordinate": "theta_P", "radius": "rP"}}, {{"coordinate": "theta_M", "radius": "rM"}},
                         {{"coordinate": "theta_B", "radius": "rB"}}],
              "segments": ["K1", "KM", "KP"]}}
            {coulomb}
        ]
    }}"#
    )
}

fn forcing(spec: &str, x: &[f64]) -> Vec<f64> {
    let spec = gimbalgen_spec::from_str(spec, "wire_drive.json").unwrap();
    let eval = Evaluator::from_spec(&spec).unwrap();
    let mut f = vec![0.0; 3];
    eval.forcing(0.0, x, &[], &mut f, &mut eval.workspace());
    f
}

#[test]
fn wire_drive_torques_equal_the_energy_derivation_of_the_reports_equations() {
    let (rp, rm, rb, k1, km, kp) = (0.02, 0.04, 0.03, 2.0e5, 3.0e5, 5.0e5);
    let (tp, tm, tb) = (0.013, -0.004, 0.021);
    let f = forcing(&drive_spec(0.0, ""), &[tp, tm, tb, 0.0, 0.0, 0.0]);
    // eq. 113 (mirror), eq. 114 with K_1 for the print's K_M (the platform sits between the
    // P-M and B-P segments), eq. 115 (balancer; its axis is -x, so its torque flips sign)
    let t_m = rm * (k1 * (rp * tp - rm * tm) + km * (rb * tb - rm * tm));
    let t_p = rp * (kp * (rb * tb - rp * tp) + k1 * (rm * tm - rp * tp));
    let t_b = -rb * (kp * (rb * tb - rp * tp) + km * (rb * tb - rm * tm));
    for (got, want) in f.iter().zip([t_p, t_m, t_b]) {
        assert!(
            (got - want).abs() < 1e-12 * want.abs().max(1.0),
            "{got} vs {want}"
        );
    }
}

#[test]
fn wire_drive_pretension_cancels_around_the_loop() {
    let x = [0.013, -0.004, 0.021, 0.0, 0.0, 0.0];
    let a = forcing(&drive_spec(0.0, ""), &x);
    let b = forcing(&drive_spec(800.0, ""), &x);
    for (p, q) in a.iter().zip(&b) {
        // rounding of the 800 N tension terms is all that differs
        assert!((p - q).abs() < 1e-12 * 800.0 * 0.04, "{p} vs {q}");
    }
}

#[test]
fn wire_damping_adds_minus_c_times_the_stretch_rate_to_each_segment_tension() {
    // c_k ė_k in each tension: the generalized forces are −Σ c_k ė_k ∂e_k/∂q, a symmetric
    // damping matrix; with equal rates of the wire at every wheel nothing stretches.
    let (rp, rm, rb, c) = (0.02, 0.04, 0.03, [30.0, 50.0, 70.0]);
    let damped = drive_spec(0.0, "").replace(
        r#""segments": ["K1", "KM", "KP"]"#,
        r#""segments": ["K1", "KM", "KP"], "damping": [30, 50, 70]"#,
    );
    assert_ne!(damped, drive_spec(0.0, ""));
    let (wp, wm, wb) = (0.7, -0.2, 0.4);
    let x = [0.0, 0.0, 0.0, wp, wm, wb];
    let f = forcing(&damped, &x);
    let undamped = forcing(&drive_spec(0.0, ""), &x);
    let (xp, xm, xb) = (rp * wp, rm * wm, rb * wb);
    let (e1, e2, e3) = (xp - xm, xm - xb, xb - xp); // P→M, M→B, B→P
    let want = [
        -rp * (c[0] * e1 - c[2] * e3),
        -rm * (c[1] * e2 - c[0] * e1),
        -rb * (c[2] * e3 - c[1] * e2),
    ];
    for i in 0..3 {
        let got = f[i] - undamped[i];
        assert!((got - want[i]).abs() < 1e-12, "{i}: {got} vs {}", want[i]);
    }
    let rigid = forcing(&damped, &[0.0, 0.0, 0.0, 0.5, 0.5 * rp / rm, 0.5 * rp / rb]);
    let rigid_undamped = forcing(
        &drive_spec(0.0, ""),
        &[0.0, 0.0, 0.0, 0.5, 0.5 * rp / rm, 0.5 * rp / rb],
    );
    for (a, b) in rigid.iter().zip(&rigid_undamped) {
        assert!((a - b).abs() < 1e-12);
    }
}

#[test]
fn two_to_one_drive_is_unloaded_when_the_mirror_turns_half_the_platform_angle() {
    // r_M = 2 r_P: the wire is unstretched (all segments equal) at θ_M = θ_P / 2
    let spec = drive_spec(0.0, "");
    let tp = 0.05;
    let f = forcing(
        &spec,
        &[tp, tp * 0.02 / 0.04, tp * 0.02 / 0.03, 0.0, 0.0, 0.0],
    );
    assert!(f.iter().all(|v| v.abs() < 1e-12), "{f:?}");
    // and a mirror lagging the 2:1 ratio is pulled forward
    let f = forcing(
        &spec,
        &[tp, 0.9 * tp / 2.0, tp * 0.02 / 0.03, 0.0, 0.0, 0.0],
    );
    assert!(f[1] > 0.0);
}

#[test]
fn coulomb_friction_is_minus_c_sign_of_the_rate_and_flagged_nonsmooth() {
    let c = r#", {"type": "coulomb", "coordinate": "theta_M", "torque": "C"}"#;
    let spec = drive_spec(0.0, c);
    for (rate, expected) in [(0.3, -0.05), (-2.0, 0.05), (0.0, 0.0)] {
        let f = forcing(&spec, &[0.0, 0.0, 0.0, 0.0, rate, 0.0]);
        assert_eq!(f[1], expected, "rate {rate}");
    }
    let parsed = gimbalgen_spec::from_str(&spec, "x.json").unwrap();
    let eval = Evaluator::from_spec(&parsed).unwrap();
    let lin = linearize(&eval, 0.0, &[0.0, 0.0, 0.0, 0.0, 0.3, 0.0], &[]).unwrap();
    assert_eq!(lin.nonsmooth.len(), 1);
    assert!(lin.nonsmooth[0].contains("Coulomb friction on `theta_M`"));
}

#[test]
fn smoothed_coulomb_friction_is_minus_c_tanh_rate_over_epsilon() {
    let c = r#", {"type": "coulomb", "coordinate": "theta_M", "torque": "C", "smoothing": 0.01}"#;
    let f = forcing(&drive_spec(0.0, c), &[0.0, 0.0, 0.0, 0.0, 0.004, 0.0]);
    assert!((f[1] + 0.05 * (0.4f64).tanh()).abs() < 1e-15);
    let parsed = gimbalgen_spec::from_str(&drive_spec(0.0, c), "x.json").unwrap();
    assert!(
        Evaluator::from_spec(&parsed)
            .unwrap()
            .model
            .nonsmooth
            .is_empty()
    );
}
