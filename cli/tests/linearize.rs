//! `gimbalgen linearize`: the matrices it prints equal the compiled balloon model's
//! `jacobians` and `output_jacobians` (a second computation: emitted Rust against the tape
//! evaluator) at the zero point and at a point with nonzero angles, rates and a nonzero
//! vertical balloon acceleration; the table names the states and inputs; the files it writes
//! are the library's exports; and a singular mass matrix, a non-finite entry and an unknown
//! name are errors with status 1.

mod common;

use common::{gimbalgen, spec, temp_dir};
use gimbalgen_models::balloon_pointing as balloon;
use std::collections::HashMap;

/// The CSV blocks of `linearize --format csv`: name → (column names, rows of (name, values)).
type Blocks = HashMap<String, (Vec<String>, Vec<(String, Vec<f64>)>)>;

fn csv_blocks(text: &str) -> Blocks {
    let mut out = HashMap::new();
    for block in text.split("\n\n").filter(|b| !b.starts_with("units,")) {
        let mut lines = block.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| {
                let mut f = l.split(',');
                let name = f.next().unwrap().to_string();
                (name, f.map(|v| v.parse().unwrap()).collect())
            })
            .collect();
        out.insert(header[0].clone(), (header[1..].to_vec(), rows));
    }
    out
}

/// Every entry within 1e-9 of the larger magnitude (or of the matrix's largest entry, for
/// entries that are zero in exact arithmetic and roundoff on one side).
fn assert_matrix_close<const R: usize, const C: usize>(
    name: &str,
    got: &[(String, Vec<f64>)],
    want: &[[f64; C]; R],
) {
    assert_eq!(got.len(), R, "{name} rows");
    let scale = want.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())) * 1e-3;
    for (i, (row, values)) in got.iter().enumerate() {
        assert_eq!(values.len(), C, "{name} columns");
        for j in 0..C {
            let (g, w) = (values[j], want[i][j]);
            assert!(
                (g - w).abs() <= 1e-9 * g.abs().max(w.abs()).max(scale),
                "{name}[{row}][{j}]: linearize {g}, compiled {w}"
            );
        }
    }
}

/// `linearize` as CSV at the point `args` sets, against the compiled model at `x`, `u`.
fn check_against_compiled(test: &str, args: &[&str], x: [f64; 16], u: [f64; 8]) {
    let dir = temp_dir(test);
    let path = spec("balloon_pointing");
    let mut all = vec!["linearize", path.to_str().unwrap(), "--format", "csv"];
    all.extend_from_slice(args);
    let out = gimbalgen(&dir, all).ok().stdout;
    let blocks = csv_blocks(&out);
    let p = balloon::Params::default();
    let mut a = [[0.0; balloon::N_STATES]; balloon::N_STATES];
    let mut b = [[0.0; balloon::N_INPUTS]; balloon::N_STATES];
    balloon::jacobians(0.0, &x, &u, &p, &mut a, &mut b);
    let mut c = [[0.0; balloon::N_STATES]; balloon::N_OUTPUTS];
    let mut d = [[0.0; balloon::N_INPUTS]; balloon::N_OUTPUTS];
    balloon::output_jacobians(0.0, &x, &u, &p, &mut c, &mut d);
    assert_eq!(blocks["A"].0, balloon::STATE_NAMES);
    assert_eq!(blocks["B"].0, balloon::INPUT_NAMES);
    let rows: Vec<&str> = blocks["C"].1.iter().map(|r| r.0.as_str()).collect();
    assert_eq!(rows, balloon::OUTPUT_NAMES);
    assert_matrix_close("A", &blocks["A"].1, &a);
    assert_matrix_close("B", &blocks["B"].1, &b);
    assert_matrix_close("C", &blocks["C"].1, &c);
    assert_matrix_close("D", &blocks["D"].1, &d);
    assert_eq!(blocks["x0"].1[0].1, x);
    assert_eq!(blocks["u0"].1[0].1, u);
}

#[test]
fn linearize_balloon_at_zero_equals_the_compiled_jacobians() {
    check_against_compiled("lin-zero", &[], [0.0; 16], [0.0; 8]);
}

#[test]
fn linearize_balloon_off_zero_with_vertical_acceleration_equals_the_compiled_jacobians() {
    let mut x = [0.0; 16];
    let mut u = [0.0; 8];
    let name = |list: &[&str], n: &str| list.iter().position(|s| *s == n).unwrap();
    x[name(&balloon::STATE_NAMES, "theta_C2")] = 0.05;
    x[name(&balloon::STATE_NAMES, "theta_P2")] = -0.1;
    x[name(&balloon::STATE_NAMES, "omega_P3")] = 0.02;
    u[name(&balloon::INPUT_NAMES, "a_B1")] = 3.0;
    u[name(&balloon::INPUT_NAMES, "Omega_B1")] = 0.01;
    check_against_compiled(
        "lin-point",
        &[
            "--at",
            "theta_C2=0.05",
            "--at",
            "theta_P2=-0.1",
            "--state",
            "omega_P3=0.02",
            "--input",
            "a_B1=3",
            "--input",
            "Omega_B1=0.01",
        ],
        x,
        u,
    );
}

#[test]
fn linearize_prints_a_and_b_as_tables_with_names() {
    let dir = temp_dir("lin-table");
    let path = spec("balloon_pointing");
    let out = gimbalgen(&dir, ["linearize", path.to_str().unwrap()])
        .ok()
        .stdout;
    assert!(out.contains("A = df/dx"), "{out}");
    assert!(out.contains("B = df/du"), "{out}");
    let header = |after: &str| {
        let at = out.find(after).unwrap();
        out[at..].lines().nth(1).unwrap().to_string()
    };
    let a_cols = header("A = df/dx");
    let a_cols: Vec<&str> = a_cols.split_whitespace().collect();
    assert_eq!(a_cols, balloon::STATE_NAMES);
    let b_cols = header("B = df/du");
    let b_cols: Vec<&str> = b_cols.split_whitespace().collect();
    assert_eq!(b_cols, balloon::INPUT_NAMES);
    for s in balloon::STATE_NAMES {
        assert!(
            out.lines().any(|l| l.starts_with(&format!("{s} "))),
            "no row {s}"
        );
    }
}

#[test]
fn linearize_writes_the_library_exports_by_file_extension() {
    let dir = temp_dir("lin-files");
    let path = spec("balloon_pointing");
    let s = gimbalgen_spec::load(&path).unwrap();
    let eval = gimbalgen_codegen::Evaluator::from_spec(&s).unwrap();
    let lin = gimbalgen_codegen::linearize(&eval, 0.0, &[0.0; 16], &[0.0; 8]).unwrap();
    for (file, want) in [
        ("out/balloon.m", lin.to_matlab()),
        ("out/balloon.py", lin.to_python()),
        ("out/balloon.json", lin.to_json()),
        ("out/balloon.csv", lin.to_csv()),
    ] {
        let run = gimbalgen(&dir, ["linearize", path.to_str().unwrap(), "-o", file]).ok();
        assert!(
            run.stdout.starts_with(&format!("wrote {file}")),
            "{}",
            run.stdout
        );
        let got = std::fs::read_to_string(dir.join(file)).unwrap();
        assert_eq!(got, want, "{file}");
    }
    // --format wins over the extension.
    gimbalgen(
        &dir,
        [
            "linearize",
            path.to_str().unwrap(),
            "--format",
            "m",
            "-o",
            "x.txt",
        ],
    )
    .ok();
    assert_eq!(
        std::fs::read_to_string(dir.join("x.txt")).unwrap(),
        lin.to_matlab()
    );
}

#[test]
fn linearize_json_names_the_signals() {
    let dir = temp_dir("lin-json");
    let path = spec("simple_pendulum");
    let out = gimbalgen(
        &dir,
        [
            "linearize",
            path.to_str().unwrap(),
            "--format",
            "json",
            "--param",
            "l=2",
            "--at",
            "theta=0",
        ],
    )
    .ok()
    .stdout;
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["states"], serde_json::json!(["theta", "theta_dot"]));
    assert_eq!(v["inputs"], serde_json::json!(["tau"]));
    // The spec's initial theta is 0.5; the point asked for is the bottom. ω² = g / l there.
    assert_eq!(v["operating_point"]["x"], serde_json::json!([0.0, 0.0]));
    let a10 = v["A"][1][0].as_f64().unwrap();
    assert!((a10 + 9.80665 / 2.0).abs() < 1e-12, "{a10}");
}

#[test]
fn linearize_at_a_singular_mass_matrix_is_an_error() {
    let dir = temp_dir("lin-singular");
    let path = spec("simple_pendulum");
    let run = gimbalgen(
        &dir,
        ["linearize", path.to_str().unwrap(), "--param", "l=0"],
    )
    .failed();
    assert!(
        run.stderr.contains("mass matrix is singular"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("simple_pendulum.json"),
        "{}",
        run.stderr
    );
}

#[test]
fn linearize_with_a_non_finite_entry_is_an_error() {
    let dir = temp_dir("lin-nan");
    let text = r#"{
  "name": "root_output",
  "gravity": [0, 0, "-g"],
  "bodies": [{ "name": "bob", "parent": "base", "mass": 1.0, "com": [0, 0, -1.0],
               "joint": { "type": "revolute", "axis": "y", "coordinate": "theta" } }],
  "outputs": [{ "name": "r", "value": "sqrt(theta)" }]
}"#;
    std::fs::write(dir.join("root.json"), text).unwrap();
    // sqrt is 0 at theta = 0, its slope infinite.
    let run = gimbalgen(&dir, ["linearize", "root.json", "--at", "theta=0"]).failed();
    assert!(run.stderr.contains("C[0][0]"), "{}", run.stderr);
    assert!(run.stderr.contains("inf"), "{}", run.stderr);
    // Below 0 the output itself is not a number: that is what the error names.
    let run = gimbalgen(&dir, ["linearize", "root.json", "--at", "theta=-1"]).failed();
    assert!(
        run.stderr
            .contains("output `r` is NaN at this operating point"),
        "{}",
        run.stderr
    );
}

#[test]
fn linearize_with_an_unknown_state_lists_the_states() {
    let dir = temp_dir("lin-unknown");
    let path = spec("simple_pendulum");
    let run = gimbalgen(
        &dir,
        ["linearize", path.to_str().unwrap(), "--at", "thta=1"],
    )
    .failed();
    assert!(run.stderr.contains("theta, theta_dot"), "{}", run.stderr);
}
