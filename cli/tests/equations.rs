//! `gimbalgen equations`: the linearized equations of the balloon model in the Markdown report,
//! parsed with the spec's formula parser and evaluated at the default parameters, equal the
//! compiled model's `jacobians` at the zero point (a second computation: emitted Rust); a
//! pendulum's report at a chosen point gives its closed form; LaTeX goes to a file; a broken
//! spec is an error naming the line.

mod common;

use common::{gimbalgen, spec, temp_dir};
use gimbalgen_models::balloon_pointing as balloon;
use std::collections::HashMap;

/// The `lhs = formula` lines of the text block under `## {title}`.
fn block<'a>(doc: &'a str, title: &str) -> Vec<(&'a str, &'a str)> {
    let heading = format!("\n## {title}\n");
    let start = doc.find(&heading).expect("the section") + heading.len();
    let rest = &doc[start..];
    let open = rest.find("```text\n").expect("a text block") + "```text\n".len();
    let close = rest[open..].find("```").expect("a closed block");
    rest[open..open + close]
        .lines()
        .map(|l| l.split_once(" = ").expect("`a = b`"))
        .collect()
}

/// Evaluates a block's temporaries and equations with `values` for the model's names.
fn evaluate(lines: &[(&str, &str)], values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let mut known = values.clone();
    let mut out = HashMap::new();
    for &(lhs, formula) in lines {
        let ast =
            gimbalgen_spec::parse_formula(formula).unwrap_or_else(|e| panic!("`{formula}`: {e}"));
        let v = gimbalgen_spec::eval_ast(&ast, &|n| known.get(n).copied())
            .unwrap_or_else(|e| panic!("{lhs} = {formula}: {e}"));
        known.insert(lhs.to_string(), v);
        out.insert(lhs.to_string(), v);
    }
    out
}

#[test]
fn balloon_report_coefficients_equal_the_compiled_a_and_b() {
    let dir = temp_dir("eq-balloon");
    let path = spec("balloon_pointing");
    let doc = gimbalgen(&dir, ["equations", path.to_str().unwrap()])
        .ok()
        .stdout;
    let p = balloon::Params::default();
    let values: HashMap<String, f64> = balloon::PARAM_NAMES
        .iter()
        .map(|n| n.to_string())
        .zip(p.to_array())
        .collect();
    let printed = evaluate(&block(&doc, "Linearized state equations"), &values);
    let (x, u) = ([0.0; balloon::N_STATES], [0.0; balloon::N_INPUTS]);
    let mut a = [[0.0; balloon::N_STATES]; balloon::N_STATES];
    let mut b = [[0.0; balloon::N_INPUTS]; balloon::N_STATES];
    balloon::jacobians(0.0, &x, &u, &p, &mut a, &mut b);
    let mut listed = 0;
    for (name, cols, m) in [
        (
            "A",
            &balloon::STATE_NAMES[..],
            a.iter().map(|r| r.to_vec()).collect::<Vec<_>>(),
        ),
        (
            "B",
            &balloon::INPUT_NAMES[..],
            b.iter().map(|r| r.to_vec()).collect(),
        ),
    ] {
        let scale = m.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs())) * 1e-3;
        for (i, row) in balloon::STATE_NAMES.iter().enumerate() {
            for (j, col) in cols.iter().enumerate() {
                let want = m[i][j];
                match printed.get(&format!("{name}[{row}, {col}]")) {
                    Some(&got) => {
                        listed += 1;
                        assert!(
                            (got - want).abs() <= 1e-9 * got.abs().max(want.abs()).max(scale),
                            "{name}[{row}, {col}]: report {got}, compiled {want}"
                        );
                    }
                    None => assert!(
                        want.abs() <= 1e-9 * scale,
                        "{name}[{row}, {col}] = {want} is missing from the report"
                    ),
                }
            }
        }
    }
    assert!(listed > 50, "only {listed} entries");
}

#[test]
fn pendulum_report_at_a_point_gives_the_closed_form() {
    let dir = temp_dir("eq-pendulum");
    let path = spec("simple_pendulum");
    let doc = gimbalgen(
        &dir,
        ["equations", path.to_str().unwrap(), "--at", "theta=0.5"],
    )
    .ok()
    .stdout;
    let values: HashMap<String, f64> = [("m", 2.0), ("l", 0.7)]
        .map(|(n, v)| (n.to_string(), v))
        .into();
    let lin = evaluate(&block(&doc, "Linearized state equations"), &values);
    let want = -9.80665 / 0.7 * 0.5f64.cos();
    assert!((lin["A[theta_dot, theta]"] - want).abs() < 1e-12, "{doc}");
    assert!(doc.contains("theta = 0.5 (other states 0)"), "{doc}");
}

#[test]
fn equations_latex_goes_to_a_file() {
    let dir = temp_dir("eq-latex");
    let path = spec("balloon_pointing");
    let run = gimbalgen(
        &dir,
        [
            "equations",
            path.to_str().unwrap(),
            "--format",
            "latex",
            "-o",
            "doc/balloon.tex",
        ],
    )
    .ok();
    assert!(
        run.stdout.starts_with("wrote doc/balloon.tex"),
        "{}",
        run.stdout
    );
    let tex = std::fs::read_to_string(dir.join("doc/balloon.tex")).unwrap();
    assert!(tex.starts_with("\\documentclass{article}"));
    assert!(tex.contains("\\subsection*{Linearized state equations}"));
    assert!(tex.trim_end().ends_with("\\end{document}"));
}

#[test]
fn equations_of_a_broken_spec_name_the_line() {
    let dir = temp_dir("eq-broken");
    std::fs::write(
        dir.join("broken.json"),
        "{\n  \"name\": \"broken\",\n  \"bodies\": [\n    { \"name\": \"bob\" \"parent\": \"base\" }\n  ]\n}\n",
    )
    .unwrap();
    let run = gimbalgen(&dir, ["equations", "broken.json"]).failed();
    assert!(run.stderr.contains("broken.json:4:"), "{}", run.stderr);
}
