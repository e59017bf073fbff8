//! The MICOM base-motion scenario: the line of sight is held as well as the platform, up to twice
//! the 2:1 drive's stretch, and that stretch is the static stiffness formula's under the
//! mirror's and balancer's loads.

use std::path::Path;

use gimbalgen_models::micom_mirror as mm;
use gimbalgen_runtime::Method;
use gimbalgen_sim::plant_factory::GeneratedPlants;
use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};
use gimbalgen_sim::scenario::{Prepared, Scenario};

// the wire drive's static solution, shared with the MICOM tests of gimbalgen-models
#[path = "../../generated/tests/micom_common/mod.rs"]
mod micom_common;
use micom_common::static_mirror_angle;

/// The drive error `θ_M − θ_P/2` the static wire equations give when the platform is at
/// `theta_p` and the mirror and balancer move as a rigid 2:1 drive on a perfectly stabilized
/// platform (`θ_P = −φ_E`), loaded by their inertia, friction and (the mirror's) unbalance.
fn predicted_drive_error(p: &mm::Params, t: f64, theta_p: f64) -> f64 {
    let [e, e_dot, e_ddot] = scenario::base_elevation(t);
    let ratio = p.r_P / p.r_B;
    // rigid drive: θM = −φE/2, θB = −φE r_P/r_B (the balancer turns about −g1)
    let (wm, am) = (-e_dot / 2.0, -e_ddot / 2.0);
    let (wb, ab) = (-e_dot * ratio, -e_ddot * ratio);
    let friction = |n: f64, c: f64, w: f64| n * w + c * (w / p.eps_C).tanh();
    let g = 9.80665;
    let tau_m = (p.M1 + p.m_M * p.m_u * p.m_u) * (am + e_ddot)
        + friction(p.N_M, p.C_M, wm)
        + p.m_M * g * p.m_u * (-e / 2.0 - std::f64::consts::FRAC_PI_4 + e).cos();
    let tau_b = p.B1 * (ab - e_ddot) + friction(p.N_B, p.C_B, wb);
    static_mirror_angle(p, theta_p, tau_m, tau_b) - theta_p / 2.0
}

#[test]
fn line_of_sight_is_held_to_the_platform_plus_twice_the_static_drive_stretch() {
    let model = mm::System::default();
    let p = model.params;
    let motion = BaseMotion::of(&model).unwrap();
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&model, &feedforward).unwrap();
    let traj = scenario::run(&plant, Method::rosenbrock(1e-7, 1e-10), 2.0, 2.5e-4).unwrap();
    let col = |n: &str| traj.column(n).unwrap();
    let (t, los, platform, drive, theta_p) = (
        traj.t.clone(),
        col("los_elevation"),
        col("platform_elevation"),
        col("drive_error"),
        col("theta_P"),
    );
    // the second second: two whole periods after the start-up transient
    let window: Vec<usize> = (0..t.len()).filter(|&i| t[i] > 1.0).collect();
    let rms = |f: &dyn Fn(usize) -> f64| {
        (window.iter().map(|&i| f(i).powi(2)).sum::<f64>() / window.len() as f64).sqrt()
    };
    let predicted: Vec<f64> = t
        .iter()
        .zip(&theta_p)
        .map(|(&t, &tp)| predicted_drive_error(&p, t, tp))
        .collect();
    let drive_rms = rms(&|i| drive[i]);
    let miss_rms = rms(&|i| drive[i] - predicted[i]);
    let los_rms = rms(&|i| los[i]);
    let platform_rms = rms(&|i| platform[i]);
    let base_rms = scenario::AMPLITUDE / 2f64.sqrt();
    // Stabilized: the line of sight moves by under 1 % of the base motion (measured 0.83 %).
    assert!(
        los_rms < 0.01 * base_rms,
        "line of sight {los_rms:e} rad rms"
    );
    // The line of sight is the platform's elevation plus twice the drive's stretch ...
    for &i in &window {
        assert!((los[i] - (platform[i] + 2.0 * drive[i])).abs() < 1e-12);
    }
    // ... and the stretch is what the static stiffness formula predicts from the loads: equal
    // rms to 2 % (measured 0.3 %); sample by sample within a third of it (the wire's own modes
    // ring at a few hundred Hz on top, and the formula takes the drive as quasi-static).
    assert!(
        (drive_rms / rms(&|i| predicted[i]) - 1.0).abs() < 0.02,
        "stretch {drive_rms:e} rad rms, formula {:e}",
        rms(&|i| predicted[i])
    );
    assert!(
        miss_rms < 0.35 * drive_rms,
        "formula misses by {miss_rms:e}"
    );
    // The platform loop is friction-limited (it is a PD law on the gyro's integrated rate):
    // the platform's error is most of the line of sight's.
    assert!(platform_rms > 0.8 * los_rms);
}

#[test]
fn stiff_method_takes_fewer_steps_than_dormand_prince_and_both_agree() {
    // The smoothed Coulomb law is steep at rest (C/eps_C up to 2000 N m s/rad): Dormand-Prince
    // is held to its stability limit there (measured: 33,837 steps), RODAS with the loop's
    // exact Jacobian is not (4,372). And a second computation path: two integrators of
    // different kinds reach the same state.
    let model = mm::System::default();
    let motion = BaseMotion::of(&model).unwrap();
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&model, &feedforward).unwrap();
    let (x_dp, dp) = scenario::integrate(&plant, Method::dopri5(1e-6, 1e-9), 1.0).unwrap();
    let (x_rb, rb) = scenario::integrate(&plant, Method::rosenbrock(1e-6, 1e-9), 1.0).unwrap();
    assert!(rb.accepted * 5 < dp.accepted, "RODAS {rb:?} vs DP5 {dp:?}");
    for (i, (a, b)) in x_dp.iter().zip(&x_rb).enumerate() {
        let scale = if mm::STATE_NAMES[i].ends_with("_dot") {
            1e-1
        } else {
            1e-3
        };
        assert!(
            (a - b).abs() < 1e-3 * scale,
            "{}: DP5 {a:e}, RODAS {b:e}",
            mm::STATE_NAMES[i]
        );
    }
}

#[test]
fn digital_loops_at_2_khz_hold_the_line_of_sight_as_the_analog_loops_do() {
    // `scenarios/micom_base_motion.json` (what `gimbalgen run` runs): the same PD laws on the
    // gyro pick-offs, sampled at 2 kHz with a zero-order hold, base motion from sine profiles.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let file = Scenario::load(&dir.join("micom_base_motion.json")).unwrap();
    let factory = GeneratedPlants(&gimbalgen_models::micom_mirror::Family);
    let digital = Prepared::new(&file, &dir, &factory, None)
        .unwrap()
        .run(None, None)
        .unwrap()
        .run
        .trajectory;
    let model = mm::System::default();
    let motion = BaseMotion::of(&model).unwrap();
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&model, &feedforward).unwrap();
    let analog = scenario::run(&plant, Method::rosenbrock(1e-7, 1e-10), 2.0, 5e-4).unwrap();
    let rms_after_1s = |traj: &gimbalgen_runtime::Trajectory, name: &str| {
        let (t, v) = (&traj.t, traj.column(name).unwrap());
        let w: Vec<f64> = (0..t.len()).filter(|&i| t[i] > 1.0).map(|i| v[i]).collect();
        (w.iter().map(|x| x * x).sum::<f64>() / w.len() as f64).sqrt()
    };
    for name in ["los_elevation", "platform_elevation", "drive_error"] {
        let (d, a) = (rms_after_1s(&digital, name), rms_after_1s(&analog, name));
        assert!(
            (d / a - 1.0).abs() < 0.05,
            "{name}: digital {d:e}, analog {a:e} rms"
        );
    }
}

#[test]
fn a_model_without_the_studys_inputs_is_an_error_naming_the_missing_one() {
    let model = gimbalgen_test_support::models::Forced { a: 1.0 };
    let err = BaseMotion::of(&model).unwrap_err().to_string();
    assert!(err.contains("`phi_E`"), "{err}");
    assert!(err.contains("force"), "{err}");
}
