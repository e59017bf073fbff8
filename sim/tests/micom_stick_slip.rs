//! The MICOM base-motion scenario with exact stick–slip bearings (`micom_mirror_stick_slip`
//! run by `StickSlip`): no chattering, and RODAS and Dormand–Prince agree on the line of sight.

use gimbalgen_models::micom_mirror_stick_slip as mss;
use gimbalgen_runtime::Method;
use gimbalgen_sim::hybrid::StickSlip;
use gimbalgen_sim::reports::micom_base_motion::{self as scenario, BaseMotion};

#[test]
fn exact_stick_slip_holds_the_line_of_sight_without_chattering_and_both_integrators_agree() {
    let model = mss::System::default();
    let hybrid = StickSlip::new(&model).unwrap();
    assert_eq!(hybrid.coordinates().count(), 4);
    let motion = BaseMotion::of(&hybrid).unwrap();
    let feedforward = |t: f64, u: &mut [f64]| motion.feedforward(t, u);
    let plant = motion.closed_loop(&hybrid, &feedforward).unwrap();
    let t_end = 1.0;
    let mut los = Vec::new();
    for (name, method) in [
        ("RODAS", Method::rosenbrock(1e-7, 1e-10)),
        ("Dormand–Prince", Method::dopri5(1e-7, 1e-10)),
    ] {
        let run = scenario::run_stick_slip(&plant, method, t_end, 1e-3).unwrap();
        let l = run.trajectory.column("los_elevation").unwrap();
        let peak = l[l.len() / 2..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        println!(
            "{name}: {} steps ({} rejected), {} event instants, peak LOS error {peak:.4e} rad in the second half",
            run.stats.accepted,
            run.stats.rejected,
            run.fired.len()
        );
        // a bearing sticks and breaks away a few times per base cycle (2 Hz): no chattering
        assert!(
            run.fired.len() < 100,
            "{name}: {} event instants",
            run.fired.len()
        );
        assert!(
            run.stats.accepted < 10_000,
            "{name}: {} steps",
            run.stats.accepted
        );
        assert!(peak < 1e-3, "{name}: LOS error {peak}");
        los.push(l);
    }
    let diff = los[0]
        .iter()
        .zip(&los[1])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let peak = los[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    println!("largest LOS difference between the integrators: {diff:.3e} rad (peak {peak:.3e})");
    assert!(diff < 1e-6 * peak, "{diff} vs peak {peak}");
}
