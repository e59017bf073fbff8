//! The MICOM mirror's base-motion scenario: the mount pitches 0.05 rad at 2 Hz, the platform's
//! analog loop holds it on its gyro, and the mirror follows on the 2:1 wire drive. Writes
//! `out/micom_base_motion.csv` and `out/micom_base_motion.png` and prints how well the line of
//! sight is held, then compares the line-of-sight error of exact stick–slip bearings
//! (`micom_mirror_stick_slip`) with the smoothed law `−C tanh(rate/ε)` at several ε.
//!
//! ```text
//! cargo run --release -p gimbalgen-sim --example micom_base_motion
//! ```

use gimbalgen_models::micom_mirror as mm;
use gimbalgen_models::micom_mirror_stick_slip as mss;
use gimbalgen_runtime::{Method, Trajectory};
use gimbalgen_sim::hybrid::StickSlip;
use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};
use gimbalgen_sim::{PlotOptions, save_csv, save_plot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = mm::System::default();
    let motion = BaseMotion::of(&model)?;
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&model, &feedforward)?;
    let traj = scenario::run(&plant, Method::rosenbrock(1e-7, 1e-10), 2.0, 5e-4)?;
    save_csv(&traj, "out/micom_base_motion.csv")?;
    save_plot(
        &traj,
        &[
            vec!["phi_E", "platform_elevation"],
            vec!["los_elevation", "drive_error"],
            vec!["T_mP", "T_mG"],
            vec!["beta_1", "beta_2"],
        ],
        "out/micom_base_motion.png",
        &PlotOptions {
            title: Some(
                "MICOM mirror: base elevation 0.05 rad at 2 Hz, platform loop on its gyro".into(),
            ),
            ..PlotOptions::default()
        },
    )?;
    let peak = |name: &str| {
        let v = traj.column(name).unwrap();
        let second = v.len() / 2;
        v[second..].iter().fold(0.0f64, |m, x| m.max(x.abs()))
    };
    println!("second second of the run, peak values:");
    for name in [
        "phi_E",
        "platform_elevation",
        "los_elevation",
        "drive_error",
        "T_mP",
        "T_mG",
        "beta_1",
        "beta_2",
        "theta_G",
    ] {
        println!("  {name:20} {:.3e}", peak(name));
    }
    println!(
        "line of sight held to {:.2} % of the base motion",
        100.0 * peak("los_elevation") / scenario::AMPLITUDE
    );
    // What the report's one-way gyro coupling leaves out: the rotors' gyroscopic reactions on
    // the platform, 2H(θ̇G + φ̇A) + Hβ̇2, and on the gimbal, −2H(θ̇P + φ̇E) + Hβ̇1 (see the case d)
    // fixture), against the motor torques that hold them.
    let p = model.params;
    let h = p.R_spin * p.spin;
    let col = |n: &str| traj.column(n).unwrap();
    let (wg, wp, b1, b2, ea) = (
        col("theta_G_dot"),
        col("theta_P_dot"),
        col("beta_1_dot"),
        col("beta_2_dot"),
        col("phi_E_dot"),
    );
    let second = traj.len() / 2;
    let (mut on_p, mut on_g) = (0.0f64, 0.0f64);
    for i in second..traj.len() {
        on_p = on_p.max((2.0 * h * wg[i] + h * b2[i]).abs());
        on_g = on_g.max((-2.0 * h * (wp[i] + ea[i]) + h * b1[i]).abs());
    }
    println!(
        "gyroscopic reactions the one-way coupling drops: {on_p:.2e} N m on the platform \
         ({:.1} % of its motor's peak), {on_g:.2e} N m on the gimbal ({:.1} % of its motor's peak)",
        100.0 * on_p / peak("T_mP"),
        100.0 * on_g / peak("T_mG")
    );
    println!("wrote out/micom_base_motion.csv and out/micom_base_motion.png");
    compare_friction_laws()
}

/// The second second's peak line-of-sight error.
fn peak_los(traj: &Trajectory) -> f64 {
    let v = traj.column("los_elevation").unwrap();
    v[v.len() / 2..].iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The same run with exact stick–slip bearings and with `tanh` at several ε (RODAS, rtol 1e-7).
fn compare_friction_laws() -> Result<(), Box<dyn std::error::Error>> {
    let method = Method::rosenbrock(1e-7, 1e-10);
    println!(
        "bearing friction law          peak LOS error   largest difference from exact   RODAS steps   events"
    );
    let exact = mss::System::default();
    let hybrid = StickSlip::new(&exact)?;
    let motion = BaseMotion::of(&hybrid)?;
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&hybrid, &feedforward)?;
    let run = scenario::run_stick_slip(&plant, method, 2.0, 5e-4)?;
    let los = peak_los(&run.trajectory);
    let exact_los = run.trajectory.column("los_elevation").unwrap();
    println!(
        "  exact stick–slip            {los:.4e} rad     -                               {:>6}        {:>4}",
        run.stats.accepted,
        run.fired.len()
    );
    for eps in [1e-3, 1e-4, 1e-5] {
        let mut model = mm::System::default();
        model.params.eps_C = eps;
        let motion = BaseMotion::of(&model)?;
        let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
        let plant = motion.closed_loop(&model, &feedforward)?;
        let traj = scenario::run(&plant, method, 2.0, 5e-4)?;
        let (_, stats) = scenario::integrate(&plant, method, 2.0)?;
        let los = traj.column("los_elevation").unwrap();
        let diff = los
            .iter()
            .zip(&exact_los)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        println!(
            "  tanh, eps = {eps:.0e} rad/s     {:.4e} rad     {diff:.2e} rad                    {:>6}",
            peak_los(&traj),
            stats.accepted
        );
    }
    Ok(())
}
