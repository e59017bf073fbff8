//! The equations report, read back the way a reviewer's tool would: the Markdown formulas are
//! parsed with the spec's own formula parser and evaluated, and must give what the evaluator
//! computes — the balloon model's A, B, C, D at the zero operating point (for the default and
//! for changed parameters), its mass matrix, forcing and right-hand side at random states — and
//! the closed forms of the pendulums (kinematics, mass matrix, linearized frequency). The LaTeX
//! document is checked for balanced structure and the same equations.

#[allow(dead_code)] // the shared helpers: this file uses the random source only
mod common;

use std::collections::HashMap;
use std::path::Path;

use common::Rng;
use gimbalgen_codegen::emit::{latex, markdown};
use gimbalgen_codegen::report::{EquationsReport, OperatingPoint};
use gimbalgen_codegen::{DerivedModel, Evaluator};

const G: f64 = 9.80665;

fn load(name: &str) -> DerivedModel {
    let path = format!(
        "{}/../model-spec/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let spec = gimbalgen_spec::load(Path::new(&path)).expect("shipped spec loads");
    DerivedModel::derive(&spec).expect("shipped spec derives")
}

fn report_at_zero(name: &str) -> (DerivedModel, String) {
    let model = load(name);
    let report = EquationsReport::new(&model, &OperatingPoint::zero(&model)).unwrap();
    (model, markdown::render(&report))
}

/// The `lhs = formula` lines of the text block under the heading `## {title}`.
fn block<'a>(doc: &'a str, title: &str) -> Vec<(&'a str, &'a str)> {
    let heading = format!("\n## {title}\n");
    let start = doc
        .find(&heading)
        .unwrap_or_else(|| panic!("no section `{title}`"));
    let rest = &doc[start + heading.len()..];
    let open = rest.find("```text\n").expect("a text block") + "```text\n".len();
    let close = rest[open..].find("```").expect("a closed block");
    rest[open..open + close]
        .lines()
        .map(|l| {
            l.split_once(" = ")
                .unwrap_or_else(|| panic!("not `a = b`: {l}"))
        })
        .collect()
}

/// Evaluates a block: each temporary in order, then every equation, with `values` for the
/// model's names. Returns the equations' values by left-hand side.
fn evaluate(lines: &[(&str, &str)], values: &HashMap<String, f64>) -> HashMap<String, f64> {
    let mut temps: HashMap<String, f64> = HashMap::new();
    let mut out = HashMap::new();
    for &(lhs, formula) in lines {
        let ast = gimbalgen_spec::parse_formula(formula)
            .unwrap_or_else(|e| panic!("`{formula}` does not parse: {e}"));
        let v =
            gimbalgen_spec::eval_ast(&ast, &|n| temps.get(n).or_else(|| values.get(n)).copied())
                .unwrap_or_else(|e| panic!("{lhs} = {formula}: {e}"));
        let is_temp = lhs.starts_with('w') && lhs[1..].bytes().all(|b| b.is_ascii_digit());
        if is_temp {
            temps.insert(lhs.to_string(), v);
        } else {
            out.insert(lhs.to_string(), v);
        }
    }
    out
}

/// Parameter values by name.
fn param_values(eval: &Evaluator) -> HashMap<String, f64> {
    let params = &eval.model.layout.params;
    params
        .iter()
        .zip(&eval.params)
        .map(|(p, &v)| (p.name.clone(), v))
        .collect()
}

/// `|a - b|` within `rel` of the larger magnitude, or of `scale` for entries near zero.
fn close(a: f64, b: f64, rel: f64, scale: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(scale)
}

/// Checks a printed matrix against a dense row-major one: every printed entry within `rel`,
/// every entry not printed exactly zero.
fn check_matrix(
    printed: &HashMap<String, f64>,
    name: &str,
    rows: &[String],
    cols: &[String],
    dense: &[f64],
) -> usize {
    // Entries that are zero in exact arithmetic come out as roundoff on one side.
    let scale = dense.iter().fold(0.0f64, |m, v| m.max(v.abs())) * 1e-3;
    let mut listed = 0;
    for (i, r) in rows.iter().enumerate() {
        for (j, c) in cols.iter().enumerate() {
            let want = dense[i * cols.len() + j];
            match printed.get(&format!("{name}[{r}, {c}]")) {
                Some(&got) => {
                    listed += 1;
                    assert!(
                        close(got, want, 1e-9, scale),
                        "{name}[{r}, {c}]: report {got}, evaluator {want}"
                    );
                }
                None => assert_eq!(want, 0.0, "{name}[{r}, {c}] is not in the report"),
            }
        }
    }
    listed
}

fn names(list: &[gimbalgen_codegen::model::Signal]) -> Vec<String> {
    list.iter().map(|s| s.name.clone()).collect()
}

#[test]
fn balloon_markdown_linearization_evaluates_to_the_evaluators_a_b_c_d() {
    let model = load("balloon_pointing");
    let report = EquationsReport::new(&model, &OperatingPoint::zero(&model)).unwrap();
    let doc = markdown::render(&report);
    let (states, inputs) = (names(&model.layout.states), names(&model.layout.inputs));
    let outputs = names(&model.outputs);
    let (ns, ni, no) = (states.len(), inputs.len(), outputs.len());
    // The default parameters, then changed ones: the formulas are in the parameters.
    let changes: [&[(&str, f64)]; 2] = [
        &[],
        &[
            ("LC", 200.0),
            ("WP", 1500.0),
            ("TCE", 0.3),
            ("IP12", 5.0),
            ("IG13", 7.0),
            ("KGC", 140.0),
        ],
    ];
    for change in changes {
        let mut eval = Evaluator::new(model.clone());
        for &(n, v) in change {
            assert!(eval.set_param(n, v), "{n}");
        }
        let values = param_values(&eval);
        let (x, u) = (vec![0.0; ns], vec![0.0; ni]);
        let mut ws = eval.workspace();
        let (mut a, mut b) = (vec![0.0; ns * ns], vec![0.0; ns * ni]);
        eval.jacobians(0.0, &x, &u, &mut a, &mut b, &mut ws);
        let (mut c, mut d) = (vec![0.0; no * ns], vec![0.0; no * ni]);
        eval.output_jacobians(0.0, &x, &u, &mut c, &mut d, &mut ws);

        let ab = evaluate(&block(&doc, "Linearized state equations"), &values);
        let listed_a = check_matrix(&ab, "A", &states, &states, &a);
        let listed_b = check_matrix(&ab, "B", &states, &inputs, &b);
        assert_eq!(listed_a + listed_b, ab.len(), "every equation is an entry");
        // The report's structure: the cable, gondola and instrument angles all couple.
        assert!(listed_a >= 64, "{listed_a} entries of A");
        let cd = evaluate(&block(&doc, "Linearized outputs"), &values);
        check_matrix(&cd, "C", &outputs, &states, &c);
        check_matrix(&cd, "D", &outputs, &inputs, &d);
    }
    // The formulas are in the parameters, not numbers: the mass of the instrument appears.
    let lines = block(&doc, "Linearized state equations");
    assert!(lines.iter().any(|(_, f)| f.contains("WP / 32.2")), "{doc}");
    assert!(lines.iter().any(|(_, f)| f.contains("cos(TCE)")));
}

#[test]
fn balloon_markdown_mass_matrix_forcing_and_rhs_match_the_evaluator_at_random_states() {
    let (model, doc) = report_at_zero("balloon_pointing");
    let eval = Evaluator::new(model.clone());
    let l = &model.layout;
    let (states, inputs) = (names(&l.states), names(&l.inputs));
    let coords: Vec<String> = l
        .coordinate_states
        .iter()
        .map(|&s| states[s].clone())
        .collect();
    let nq = coords.len();
    let mass_lines = block(&doc, "Mass matrix");
    let forcing_lines = block(&doc, "Forcing");
    let rhs_lines = block(&doc, "Right-hand side");
    let mut rng = Rng::new(0x5eed_1234);
    let mut ws = eval.workspace();
    for _ in 0..5 {
        let x: Vec<f64> = states.iter().map(|_| rng.uniform(-0.6, 0.6)).collect();
        let u: Vec<f64> = inputs.iter().map(|_| rng.uniform(-2.0, 2.0)).collect();
        let mut values = param_values(&eval);
        values.extend(states.iter().cloned().zip(x.iter().copied()));
        values.extend(inputs.iter().cloned().zip(u.iter().copied()));
        values.insert("t".into(), 0.0);

        let mut mass = vec![0.0; nq * nq];
        eval.mass_matrix(0.0, &x, &u, &mut mass, &mut ws);
        let printed = evaluate(&mass_lines, &values);
        for i in 0..nq {
            for j in i..nq {
                let key = format!("M[{}, {}]", coords[i], coords[j]);
                let got = printed.get(&key).copied().unwrap_or(0.0);
                assert!(close(got, mass[i * nq + j], 1e-9, 1e-9), "{key}");
            }
        }
        let mut f = vec![0.0; nq];
        eval.forcing(0.0, &x, &u, &mut f, &mut ws);
        let printed = evaluate(&forcing_lines, &values);
        for (k, c) in coords.iter().enumerate() {
            assert!(
                close(printed[&format!("f[{c}]")], f[k], 1e-9, 1e-6),
                "f[{c}]"
            );
        }
        let mut xdot = vec![0.0; states.len()];
        eval.rhs(0.0, &x, &u, &mut xdot, &mut ws);
        let printed = evaluate(&rhs_lines, &values);
        for (k, s) in states.iter().enumerate() {
            let got = printed[&format!("d/dt {s}")];
            assert!(
                close(got, xdot[k], 1e-9, 1e-9),
                "d/dt {s}: {got} vs {}",
                xdot[k]
            );
        }
    }
}

#[test]
fn pendulum_report_gives_the_closed_forms() {
    let (_, doc) = report_at_zero("simple_pendulum");
    let (m, l, theta, w) = (3.0, 2.0, 0.4f64, -0.7);
    let values: HashMap<String, f64> = [
        ("m", m),
        ("l", l),
        ("theta", theta),
        ("theta_dot", w),
        ("tau", 0.0),
        ("t", 0.0),
    ]
    .map(|(n, v)| (n.to_string(), v))
    .into();
    let kin = evaluate(&block(&doc, "Kinematics"), &values);
    assert_eq!(kin["omega_bob[y]"], w);
    // The bob at (0, 0, -l) in the body's axes moves at l θ̇ along ∓x.
    assert!((kin["v_bob[x]"].abs() - l * w.abs()).abs() < 1e-15);
    let mass = evaluate(&block(&doc, "Mass matrix"), &values);
    assert!((mass["M[theta, theta]"] - m * l * l).abs() < 1e-12);
    let lin = evaluate(&block(&doc, "Linearized state equations"), &values);
    assert_eq!(lin["A[theta, theta_dot]"], 1.0);
    // ω² = g / l
    assert!((lin["A[theta_dot, theta]"] + G / l).abs() < 1e-12);
    assert!((lin["B[theta_dot, tau]"] - 1.0 / (m * l * l)).abs() < 1e-15);
}

#[test]
fn double_pendulum_kinematics_is_the_planar_closed_form() {
    let (_, doc) = report_at_zero("double_pendulum");
    let lines = block(&doc, "Kinematics");
    let mut rng = Rng::new(77);
    for _ in 0..5 {
        let (q1, q2, w1, w2) = (
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        );
        let (l1, lc1, lc2) = (1.3, 0.6, 0.35);
        let values: HashMap<String, f64> = [
            ("theta1", q1),
            ("theta2", q2),
            ("theta1_dot", w1),
            ("theta2_dot", w2),
            ("l1", l1),
            ("lc1", lc1),
            ("lc2", lc2),
        ]
        .map(|(n, v)| (n.to_string(), v))
        .into();
        let k = evaluate(&lines, &values);
        assert_eq!(k["omega_link1[y]"], w1);
        assert!((k["omega_link2[y]"] - (w1 + w2)).abs() < 1e-14);
        for body in ["link1", "link2"] {
            assert_eq!(k[&format!("omega_{body}[x]")], 0.0);
            assert_eq!(k[&format!("omega_{body}[z]")], 0.0);
            assert!(k[&format!("v_{body}[y]")].abs() < 1e-15);
        }
        let speed2 = |b: &str| {
            ["x", "y", "z"]
                .iter()
                .map(|a| k[&format!("v_{b}[{a}]")].powi(2))
                .sum::<f64>()
        };
        assert!((speed2("link1") - (lc1 * w1).powi(2)).abs() < 1e-12);
        let want = (l1 * w1).powi(2)
            + (lc2 * (w1 + w2)).powi(2)
            + 2.0 * l1 * lc2 * w1 * (w1 + w2) * q2.cos();
        assert!((speed2("link2") - want).abs() < 1e-12 * want.max(1.0));
    }
}

#[test]
fn latex_report_is_balanced_and_has_the_markdown_equations() {
    let model = load("balloon_pointing");
    let report = EquationsReport::new(&model, &OperatingPoint::zero(&model)).unwrap();
    let tex = latex::render(&report);
    let md = markdown::render(&report);
    assert!(tex.starts_with("\\documentclass{article}"));
    assert!(tex.trim_end().ends_with("\\end{document}"));
    let mut depth = 0i64;
    let mut prev = ' ';
    for ch in tex.chars() {
        if prev != '\\' {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            assert!(depth >= 0, "a `}}` closes nothing");
        }
        prev = if prev == '\\' && ch == '\\' { ' ' } else { ch };
    }
    assert_eq!(depth, 0, "unbalanced braces");
    assert_eq!(
        tex.matches("\\left").count(),
        tex.matches("\\right").count()
    );
    let envs = tex.matches("\\begin{align*}").count();
    assert_eq!(envs, tex.matches("\\end{align*}").count());
    assert_eq!(envs, report.sections.len());
    // One `&=` line per Markdown equation line.
    let md_lines: usize = report
        .sections
        .iter()
        .map(|s| block(&md, &s.title).len())
        .sum();
    assert_eq!(tex.matches(" &= ").count(), md_lines);
    assert!(tex.contains(
        "\\frac{\\partial \\dot{x}_{\\Omega_{\\mathrm{C2}}}}{\\partial \\theta_{\\mathrm{C2}}}"
    ));
}

#[test]
fn an_operating_point_of_the_wrong_size_is_an_error() {
    let model = load("simple_pendulum");
    let op = OperatingPoint {
        t: 0.0,
        x: vec![0.0],
        u: vec![],
    };
    let e = EquationsReport::new(&model, &op).unwrap_err();
    assert!(
        e.to_string().contains("expected 2 states and 1 inputs"),
        "{e}"
    );
}
