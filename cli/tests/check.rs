//! `gimbalgen check`: the summary of every shipped spec names its parts and prints the same
//! operation counts as the compiled modules.

mod common;

use common::{gimbalgen, spec, temp_dir};

#[test]
fn check_prints_the_op_counts_of_the_compiled_modules() {
    use gimbalgen_models as m;
    let counts = [
        (
            "simple_pendulum",
            m::simple_pendulum::RHS_OPS,
            m::simple_pendulum::MASS_MATRIX_OPS,
        ),
        (
            "pivot_accel_pendulum",
            m::pivot_accel_pendulum::RHS_OPS,
            m::pivot_accel_pendulum::MASS_MATRIX_OPS,
        ),
        (
            "double_pendulum",
            m::double_pendulum::RHS_OPS,
            m::double_pendulum::MASS_MATRIX_OPS,
        ),
        (
            "rate_gyro",
            m::rate_gyro::RHS_OPS,
            m::rate_gyro::MASS_MATRIX_OPS,
        ),
        (
            "gimbal_chain",
            m::gimbal_chain::RHS_OPS,
            m::gimbal_chain::MASS_MATRIX_OPS,
        ),
    ];
    let dir = temp_dir("check-op-counts");
    for (model, rhs, mass) in counts {
        let out = gimbalgen(&dir, ["check".as_ref(), spec(model).as_os_str()])
            .ok()
            .stdout;
        assert!(
            out.contains(&format!("valid spec of model `{model}`")),
            "{out}"
        );
        assert!(
            out.contains(&format!("\n  rhs          {rhs} ops (")),
            "{model}:\n{out}"
        );
        assert!(
            out.contains(&format!("\n  mass_matrix  {mass} ops (")),
            "{model}:\n{out}"
        );
        for f in ["forcing", "outputs", "energy"] {
            assert!(
                out.contains(&format!("\n  {f:<12} ")),
                "{model} lacks {f}:\n{out}"
            );
        }
    }
}

#[test]
fn check_lists_states_inputs_outputs_and_parameters_with_units() {
    let dir = temp_dir("check-simple-pendulum");
    let out = gimbalgen(
        &dir,
        ["check".as_ref(), spec("simple_pendulum").as_os_str()],
    )
    .ok()
    .stdout;
    for line in [
        "bodies (1):",
        "coordinates (1: 1 free, 0 prescribed, 0 locked):",
        "states (2): theta [rad], theta_dot [rad/s]",
        "inputs (1): tau [N m]",
        "outputs (1): x_bob [m]",
        "  m = 1 kg",
        "  l = 1 m",
    ] {
        assert!(out.contains(line), "missing `{line}`:\n{out}");
    }
}

#[test]
fn check_tells_free_from_prescribed_coordinates() {
    let dir = temp_dir("check-rate-gyro");
    let out = gimbalgen(&dir, ["check".as_ref(), spec("rate_gyro").as_os_str()])
        .ok()
        .stdout;
    assert!(
        out.contains("coordinates (3: 1 free, 2 prescribed, 0 locked):"),
        "{out}"
    );
    assert!(out.contains("  beta: body gimbal, axis x, free"), "{out}");
    assert!(
        out.contains("  psi: body case, axis z, prescribed: position Omega*t"),
        "{out}"
    );
}

#[test]
fn a_long_flat_sum_passes_and_a_too_long_formula_is_quoted_briefly() {
    let dir = temp_dir("long-formula");
    let text = std::fs::read_to_string(spec("simple_pendulum")).unwrap();
    let with_output = |value: &str| text.replace("\"-l*sin(theta)\"", &format!("\"{value}\""));
    let sum = vec!["theta"; 201].join(" + ");
    std::fs::write(dir.join("sum.json"), with_output(&sum)).unwrap();
    gimbalgen(&dir, ["check", "sum.json"]).ok();
    let huge = vec!["theta"; 200_000].join(" + ");
    std::fs::write(dir.join("huge.json"), with_output(&huge)).unwrap();
    let run = gimbalgen(&dir, ["check", "huge.json"]).failed();
    assert!(
        run.stderr.starts_with(
            "error: huge.json: outputs[0].value: formula has 199999 operators, more than the \
             10000 a formula may have"
        ) && run.stderr.len() < 400,
        "{}",
        &run.stderr[..run.stderr.len().min(1000)]
    );
}
