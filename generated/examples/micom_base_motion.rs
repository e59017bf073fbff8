//! The MICOM mirror's base-motion scenario: the mount pitches 0.05 rad at 2 Hz, the platform's
//! analog loop holds it on its gyro, and the mirror follows on the 2:1 wire drive. Writes
//! `out/micom_base_motion.csv` and `out/micom_base_motion.png` and prints how well the line of
//! sight is held.
//!
//! ```text
//! cargo run --release -p gimbalgen-models --example micom_base_motion
//! ```

use gimbalgen_models::micom_base_motion as scenario;
use gimbalgen_models::micom_mirror as mm;
use gimbalgen_runtime::{Method, PlotOptions, save_csv, save_plot};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = mm::System::default();
    let plant = scenario::closed_loop(&model)?;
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
    println!("wrote out/micom_base_motion.csv and out/micom_base_motion.png");
    Ok(())
}
