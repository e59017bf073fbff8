//! The MICOM mirror's base-motion scenario: the mount pitches 0.05 rad at 2 Hz, the platform's
//! analog loop holds it on its gyro, and the mirror follows on the 2:1 wire drive. Writes
//! `out/micom_base_motion.csv` and `out/micom_base_motion.png` and prints how well the line of
//! sight is held.
//!
//! ```text
//! cargo run --release -p gimbalgen-sim --example micom_base_motion
//! ```

use gimbalgen_models::micom_mirror as mm;
use gimbalgen_runtime::Method;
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
    Ok(())
}
