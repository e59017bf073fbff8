//! The exports of a linearization, read back: the MATLAB/Octave script and the python-control
//! snippet are parsed by small parsers of their own syntax here and must give exactly the
//! balloon model's A, B, C, D (and the names); CSV likewise. When Python is installed the
//! snippet is also run — against the real numpy and python-control when they import, else
//! against stand-ins that only record what the snippet builds (so that its syntax and values
//! are still checked by Python itself). A model without inputs exports empty matrices with
//! their shapes.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use gimbalgen_codegen::{Evaluator, Linearization, linearize};

fn linearization(name: &str) -> Linearization {
    let path = format!(
        "{}/../model-spec/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let spec = gimbalgen_spec::load(Path::new(&path)).expect("shipped spec loads");
    let eval = Evaluator::from_spec(&spec).expect("shipped spec derives");
    let x = vec![0.0; eval.model.layout.states.len()];
    let u = vec![0.0; eval.model.layout.inputs.len()];
    linearize(&eval, 0.0, &x, &u).expect("regular at zero")
}

/// A matrix as read back: rows of numbers, and its shape when it has no entries.
#[derive(Debug, PartialEq)]
struct Matrix {
    rows: usize,
    cols: usize,
    values: Vec<Vec<f64>>,
}

impl Matrix {
    fn of(m: &[Vec<f64>], cols: usize) -> Matrix {
        Matrix {
            rows: m.len(),
            cols,
            values: m.to_vec(),
        }
    }
}

fn numbers(text: &str) -> Vec<f64> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap_or_else(|_| panic!("not a number: `{s}`")))
        .collect()
}

fn quoted(text: &str, quote: char) -> Vec<String> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.strip_prefix(quote)
                .and_then(|s| s.strip_suffix(quote))
                .unwrap_or_else(|| panic!("not a quoted name: {s}"))
                .to_string()
        })
        .collect()
}

/// Statements `name = value` of a script: comments dropped, a statement running until `;` (or
/// the end of the line in Python when brackets are balanced).
fn statements(script: &str, comment: char, python: bool) -> HashMap<String, String> {
    let mut out = HashMap::new();
    let mut current = String::new();
    for line in script.lines() {
        let line = line.split(comment).next().unwrap_or("").trim_end();
        if line.trim().is_empty() {
            continue;
        }
        current += line;
        current.push('\n');
        let depth: i64 = current
            .chars()
            .map(|c| match c {
                '[' | '(' | '{' => 1,
                ']' | ')' | '}' => -1,
                _ => 0,
            })
            .sum();
        let done = if python {
            depth == 0
        } else {
            depth == 0 && current.trim_end().ends_with(';')
        };
        if done {
            if let Some((name, value)) = current.split_once(" = ") {
                out.insert(name.trim().to_string(), value.trim().to_string());
            }
            current.clear();
        }
    }
    out
}

/// An all-zero matrix of the shape `r, c` (what `zeros(r, c)` and `np.zeros((r, c))` hold).
fn zeros(shape: &str) -> Matrix {
    let dims: Vec<usize> = shape
        .split(',')
        .map(|d| d.trim().parse().unwrap())
        .collect();
    Matrix {
        rows: dims[0],
        cols: dims[1],
        values: vec![vec![]; dims[0]],
    }
}

/// A MATLAB matrix: `[a, b; c, d]`, `[...]'` (a column) or `zeros(r, c)`.
fn matlab_matrix(v: &str) -> Matrix {
    let v = v.trim_end_matches(';');
    if let Some(shape) = v.strip_prefix("zeros(").and_then(|s| s.strip_suffix(')')) {
        return zeros(shape);
    }
    let inner = v
        .strip_prefix('[')
        .and_then(|s| s.strip_suffix(']'))
        .unwrap_or_else(|| panic!("not a matrix: {v}"));
    let values: Vec<Vec<f64>> = inner.split(';').map(numbers).collect();
    Matrix {
        rows: values.len(),
        cols: values[0].len(),
        values,
    }
}

/// A numpy matrix: `np.array([[a, b], [c, d]])` or `np.zeros((r, c))`.
fn numpy_matrix(v: &str) -> Matrix {
    if let Some(shape) = v
        .strip_prefix("np.zeros((")
        .and_then(|s| s.strip_suffix("))"))
    {
        return zeros(shape);
    }
    let inner = v
        .strip_prefix("np.array([")
        .and_then(|s| s.strip_suffix("])"))
        .unwrap_or_else(|| panic!("not an array: {v}"));
    let values: Vec<Vec<f64>> = inner
        .split(']')
        .filter_map(|r| r.split_once('[').map(|(_, r)| numbers(r)))
        .collect();
    Matrix {
        rows: values.len(),
        cols: values[0].len(),
        values,
    }
}

/// The matrices of a linearization by name, with their column counts.
fn expected(lin: &Linearization) -> Vec<(&'static str, Matrix)> {
    let (ns, ni) = (lin.states.len(), lin.inputs.len());
    vec![
        ("A", Matrix::of(&lin.a, ns)),
        ("B", Matrix::of(&lin.b, ni)),
        ("C", Matrix::of(&lin.c, ns)),
        ("D", Matrix::of(&lin.d, ni)),
        ("M", Matrix::of(&lin.m, ns)),
        ("K", Matrix::of(&lin.k, ns)),
        ("Cu", Matrix::of(&lin.c_u, ni)),
    ]
}

fn check_matlab(lin: &Linearization) {
    let script = lin.to_matlab();
    let s = statements(&script, '%', false);
    for (name, want) in expected(lin) {
        let got = matlab_matrix(&s[name]);
        assert_eq!(got, want, "{name} of {}", lin.model);
    }
    let cell = |k: &str| {
        let v = &s[k];
        quoted(
            v.trim_end_matches(';')
                .trim_start_matches('{')
                .trim_end_matches('}'),
            '\'',
        )
    };
    assert_eq!(cell("state_names"), lin.states);
    assert_eq!(cell("input_names"), lin.inputs);
    assert_eq!(cell("output_names"), lin.outputs);
    assert_eq!(cell("state_units"), lin.state_units);
    assert_eq!(cell("input_units"), lin.input_units);
    assert_eq!(cell("output_units"), lin.output_units);
    for (name, list) in ["State", "Input", "Output"]
        .iter()
        .zip(["state", "input", "output"])
    {
        assert!(
            script.contains(&format!(
                "'{name}Name', {list}_names, '{name}Unit', {list}_units"
            )),
            "{script}"
        );
    }
    let column = |k: &str| numbers(s[k].trim_start_matches('[').trim_end_matches("]';"));
    assert_eq!(column("x0"), lin.x);
    assert_eq!(column("u0"), lin.u);
}

fn check_python_text(lin: &Linearization) {
    let script = lin.to_python();
    let s = statements(&script, '#', true);
    for (name, want) in expected(lin) {
        assert_eq!(numpy_matrix(&s[name]), want, "{name} of {}", lin.model);
    }
    let list = |k: &str| quoted(s[k].trim_start_matches('[').trim_end_matches(']'), '"');
    assert_eq!(list("state_names"), lin.states);
    assert_eq!(list("input_names"), lin.inputs);
    assert_eq!(list("output_names"), lin.outputs);
    assert!(script.contains("sys = control.ss(A, B, C, D, states=state_names"));
}

#[test]
fn matlab_script_of_the_balloon_reads_back_to_its_matrices_and_names() {
    check_matlab(&linearization("balloon_pointing"));
}

#[test]
fn python_snippet_of_the_balloon_reads_back_to_its_matrices_and_names() {
    check_python_text(&linearization("balloon_pointing"));
}

#[test]
fn exports_of_a_model_without_inputs_keep_the_empty_shapes() {
    let lin = linearization("gimbal_chain");
    assert!(lin.inputs.is_empty());
    check_matlab(&lin);
    check_python_text(&lin);
    assert!(
        lin.to_matlab().contains("B = zeros(16, 0);"),
        "{}",
        lin.to_matlab()
    );
}

/// A CSV block: its column names, then each row's name and numbers.
type CsvBlock = (Vec<String>, Vec<(String, Vec<f64>)>);

#[test]
fn csv_blocks_of_the_balloon_read_back_to_its_matrices() {
    let lin = linearization("balloon_pointing");
    let csv = lin.to_csv();
    let mut blocks: HashMap<String, CsvBlock> = HashMap::new();
    let (numeric, units) = csv.rsplit_once("\n\n").unwrap();
    // The last block: every signal's name, then its unit.
    let (names, units) = units.split_once('\n').unwrap();
    let names: Vec<&str> = names.split(',').skip(1).collect();
    let units: Vec<&str> = units.trim_end().split(',').skip(1).collect();
    assert_eq!(
        names,
        lin.signals_with_units().map(|p| p.0).collect::<Vec<_>>()
    );
    assert_eq!(
        units,
        lin.signals_with_units().map(|p| p.1).collect::<Vec<_>>()
    );
    let unit_of = |n: &str| units[names.iter().position(|m| *m == n).unwrap()];
    // balloon_pointing.json: a gimbal angle, a torque motor, a pointing angle.
    assert_eq!(
        (unit_of("theta_P1"), unit_of("T_A"), unit_of("theta_1")),
        ("rad", "ft lb", "rad")
    );
    for block in numeric.split("\n\n") {
        let mut lines = block.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| {
                let (name, rest) = l.split_once(',').unwrap_or((l, ""));
                (name.to_string(), numbers(rest))
            })
            .collect();
        blocks.insert(header[0].clone(), (header[1..].to_vec(), rows));
    }
    for (name, want) in expected(&lin) {
        let (cols, rows) = &blocks[name];
        assert_eq!(cols.len(), want.cols, "{name}");
        let values: Vec<Vec<f64>> = rows.iter().map(|r| r.1.clone()).collect();
        assert_eq!(values, want.values, "{name}");
    }
    assert_eq!(blocks["A"].0, lin.states);
    assert_eq!(blocks["B"].0, lin.inputs);
    let row_names: Vec<String> = blocks["C"].1.iter().map(|r| r.0.clone()).collect();
    assert_eq!(row_names, lin.outputs);
    assert_eq!(blocks["x0"].1[0].1, lin.x);
}

#[test]
fn table_shows_names_and_the_pendulum_frequency() {
    let lin = linearization("simple_pendulum");
    let t = lin.to_table();
    let line = t
        .lines()
        .find(|l| l.starts_with("theta_dot ") && l.contains('-'))
        .unwrap_or_else(|| panic!("no theta_dot row of A:\n{t}"));
    // l = 1 m: d/dt theta_dot = -g theta
    assert!(line.contains("-9.80665"), "{t}");
    assert!(t.contains("tau"), "{t}");
}

/// Python modules that stand in for numpy and python-control: they record what the snippet
/// builds.
const STUB_NUMPY: &str = "class _A(list):\n    def tolist(self):\n        return [list(r) if isinstance(r, list) else r for r in self]\n\ndef array(x):\n    return _A(x)\n\ndef asarray(x):\n    return _A(x)\n\ndef zeros(shape):\n    return _A([[0.0] * shape[1] for _ in range(shape[0])])\n";
const STUB_CONTROL: &str = "class _Sys:\n    pass\n\ndef ss(A, B, C, D, states=None, inputs=None, outputs=None, name=None):\n    s = _Sys()\n    s.A, s.B, s.C, s.D = A, B, C, D\n    s.state_labels, s.input_labels, s.output_labels = states, inputs, outputs\n    return s\n";
/// Runs the snippet and prints what `sys` holds: a line `key:v1,v2,...` per matrix row (each
/// number's `repr`, which reads back exactly) and per name list.
const HARNESS: &str = "import sys as _s\nimport numpy as np\nexec(open(_s.argv[1]).read())\nfor k, m in (('A', sys.A), ('B', sys.B)):\n    for r in np.asarray(m).tolist():\n        print(k + ':' + ','.join(repr(float(v)) for v in r))\nprint('states:' + ','.join(sys.state_labels))\nprint('inputs:' + ','.join(sys.input_labels))\n";

fn python_works(dir: &Path, path: &[PathBuf], modules: &str) -> bool {
    let mut cmd = Command::new("python3");
    cmd.args(["-c", &format!("import {modules}")])
        .current_dir(dir);
    if !path.is_empty() {
        cmd.env("PYTHONPATH", std::env::join_paths(path).unwrap());
    }
    cmd.output().is_ok_and(|o| o.status.success())
}

#[test]
fn python_runs_the_snippet_and_builds_a_and_b() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("export-python");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    if !python_works(&dir, &[], "json") {
        println!("note: python3 is not installed; the snippet was checked by parsing only");
        return;
    }
    let real = python_works(&dir, &[], "numpy, control");
    let mut path = Vec::new();
    if real {
        println!("running the snippet with the installed numpy and python-control");
    } else {
        println!(
            "note: numpy or python-control does not import here; running the snippet with \
             stand-ins that record what it builds (the real library is not exercised)"
        );
        let stubs = dir.join("stubs");
        std::fs::create_dir_all(&stubs).unwrap();
        std::fs::write(stubs.join("numpy.py"), STUB_NUMPY).unwrap();
        std::fs::write(stubs.join("control.py"), STUB_CONTROL).unwrap();
        path.push(stubs);
    }
    let lin = linearization("balloon_pointing");
    std::fs::write(dir.join("balloon.py"), lin.to_python()).unwrap();
    std::fs::write(dir.join("harness.py"), HARNESS).unwrap();
    let mut cmd = Command::new("python3");
    cmd.args(["harness.py", "balloon.py"]).current_dir(&dir);
    if !path.is_empty() {
        cmd.env("PYTHONPATH", std::env::join_paths(&path).unwrap());
    }
    let out = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "python failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = |k: &str| -> Vec<&str> {
        stdout
            .lines()
            .filter_map(|l| l.strip_prefix(k).and_then(|l| l.strip_prefix(':')))
            .collect()
    };
    let matrix = |k: &str| lines(k).into_iter().map(numbers).collect::<Vec<_>>();
    assert_eq!(matrix("A"), lin.a);
    assert_eq!(matrix("B"), lin.b);
    let names = |k: &str| lines(k)[0].split(',').map(String::from).collect::<Vec<_>>();
    assert_eq!(names("states"), lin.states);
    assert_eq!(names("inputs"), lin.inputs);
}
