//! Feeds truncated and mutated specs (the shipped ones, and one with speeds, a state order and
//! Dahl friction), and mutated formulas, to the loader, validator and formula parser: every
//! input must give a value or an error, never a panic.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use gimbalgen_spec::{eval_ast, from_str, parameter_values, parse_formula};
use serde_json::Value;

/// A deterministic xorshift generator, so a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Fragments that make JSON and formulas interesting when spliced in.
const FRAGMENTS: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "-",
    "0",
    "1e999",
    "-1",
    "null",
    "true",
    "\"x\"",
    "[0, 0, 0]",
    "\"base\"",
    "(",
    ")",
    "/0",
    "^",
    "*",
    "sin(",
    "atan2(1)",
    ".",
    "e",
    "_dot",
    "\\u00e9",
    "θ",
    " ",
    "\n",
    "\"type\": \"fixed\"",
    "{\"name\": \"q\", \"locked\": 1}",
];

/// Values that make a spec field interesting when substituted.
fn interesting_value(rng: &mut Rng) -> Value {
    let texts = [
        "",
        "x",
        "base",
        "-g",
        "1/0",
        "1/(2-2)",
        "(",
        "theta",
        "t",
        "g",
        "pi",
        "ln(0)",
        "sqrt(-1)",
        "m",
        "bob",
        "theta_dot",
        "-z",
        "w",
        "revolute",
        "fixed",
        "gimbal",
        "universal",
        "linear",
        "nonlinear",
        "w_p1",
        "az",
        "payload",
    ];
    match rng.below(6) {
        0 => Value::from(*rng.pick(&texts)),
        1 => Value::from([0.0, -1.0, 1e300, 0.5, -1e-300][rng.below(5)]),
        2 => serde_json::json!([0, 0, 0]),
        3 => Value::Null,
        4 => {
            serde_json::json!({ "name": "q", "prescribed": { "position": "t", "rate": "1", "acceleration": "0" }, "locked": 0 })
        }
        _ => serde_json::json!([]),
    }
}

/// The shipped specs and the test spec that uses speeds, a state order and Dahl friction.
fn fuzzed_specs() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    assert!(out.len() >= 5);
    out.push((
        "tests/data/instrument_rates.json".to_string(),
        include_str!("data/instrument_rates.json").to_string(),
    ));
    out
}

/// Load `text`; on success exercise everything downstream. Panics become test failures that
/// show the input.
fn load_without_panic(text: &str, what: &str) {
    let result = catch_unwind(AssertUnwindSafe(|| match from_str(text, "fuzz.json") {
        Ok(spec) => {
            let values = parameter_values(&spec).expect("a valid spec has parameter values");
            assert!(values.iter().all(|(_, v)| v.is_finite()));
            for c in spec.coordinates() {
                let _ = spec.lookup_name(&c.rate_name());
            }
            let states = spec.state_names();
            let mut sorted = states.clone();
            sorted.sort();
            let mut default = spec.default_state_order();
            default.sort();
            assert_eq!(sorted, default, "a valid spec's states are a permutation");
            for name in spec.speed_names() {
                assert!(spec.lookup_name(&name).is_some(), "speed {name} resolves");
            }
            for (_, name) in spec.auxiliary_states() {
                assert!(spec.lookup_name(name).is_some(), "state {name} resolves");
            }
            serde_json::to_string(&spec).expect("a spec serializes");
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(
                !e.diagnostics.is_empty() && shown.starts_with("fuzz.json"),
                "{shown}"
            );
        }
    }));
    if result.is_err() {
        panic!("panic on {what}:\n{text}");
    }
}

fn parse_without_panic(text: &str) {
    let result = catch_unwind(|| {
        if let Ok(ast) = parse_formula(text) {
            let _ = eval_ast(&ast, &|_| Some(0.5));
            let again = parse_formula(&ast.to_string()).expect("a printed formula parses");
            assert_eq!(again, ast);
        }
    });
    if result.is_err() {
        panic!("panic parsing formula {text:?}");
    }
}

/// Every string leaf of a JSON value (the formulas and names of a spec).
fn strings(value: &Value, out: &mut Vec<String>) {
    match value {
        Value::String(s) => out.push(s.clone()),
        Value::Array(items) => items.iter().for_each(|v| strings(v, out)),
        Value::Object(map) => map.values().for_each(|v| strings(v, out)),
        _ => {}
    }
}

/// Pointers to every leaf and container of a JSON value.
fn pointers(value: &Value, here: String, out: &mut Vec<String>) {
    match value {
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                pointers(v, format!("{here}/{i}"), out);
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                pointers(v, format!("{here}/{k}"), out);
            }
        }
        _ => {}
    }
    out.push(here);
}

#[test]
fn truncated_specs_never_panic() {
    for (file, text) in fuzzed_specs() {
        for end in (0..text.len()).step_by(7) {
            if let Some(prefix) = text.get(..end) {
                load_without_panic(prefix, &format!("{file} cut at byte {end}"));
            }
        }
    }
}

#[test]
fn byte_mutated_specs_never_panic() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    for (file, text) in fuzzed_specs() {
        for round in 0..1000 {
            let mut bytes = text.clone().into_bytes();
            for _ in 0..1 + rng.below(3) {
                let at = rng.below(bytes.len());
                match rng.below(4) {
                    0 => bytes[at] = *rng.pick(b"{}[]\",:-0123456789.eExyz_ "),
                    1 => {
                        let end = (at + 1 + rng.below(8)).min(bytes.len());
                        bytes.drain(at..end);
                    }
                    2 => {
                        let fragment = rng.pick(FRAGMENTS).as_bytes().to_vec();
                        bytes.splice(at..at, fragment);
                    }
                    _ => {
                        let end = (at + 1 + rng.below(40)).min(bytes.len());
                        let copy = bytes[at..end].to_vec();
                        bytes.splice(at..at, copy);
                    }
                }
                if bytes.is_empty() {
                    break;
                }
            }
            let mutated = String::from_utf8_lossy(&bytes);
            load_without_panic(&mutated, &format!("{file} mutation {round}"));
        }
    }
}

#[test]
fn structurally_mutated_specs_never_panic() {
    let mut rng = Rng(0xdead_beef_cafe_f00d);
    for (file, text) in fuzzed_specs() {
        let original: Value = serde_json::from_str(&text).unwrap();
        let mut all = Vec::new();
        pointers(&original, String::new(), &mut all);
        for round in 0..600 {
            let mut spec = original.clone();
            for _ in 0..1 + rng.below(2) {
                let pointer = rng.pick(&all).clone();
                if let Some(slot) = spec.pointer_mut(&pointer) {
                    *slot = interesting_value(&mut rng);
                }
            }
            load_without_panic(
                &spec.to_string(),
                &format!("{file} structural mutation {round}"),
            );
        }
    }
}

#[test]
fn mutated_formulas_never_panic() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut formulas = Vec::new();
    for (_, text) in fuzzed_specs() {
        strings(&serde_json::from_str(&text).unwrap(), &mut formulas);
    }
    formulas
        .extend(["atan2(sin(x), cos(y))^-2", "-(-(-a))", "min(a, max(b, c))"].map(String::from));
    for formula in &formulas {
        let chars: Vec<char> = formula.chars().collect();
        for end in 0..=chars.len() {
            parse_without_panic(&chars[..end].iter().collect::<String>());
        }
        for _ in 0..60 {
            let mut text = chars.clone();
            for _ in 0..1 + rng.below(3) {
                let at = rng.below(text.len() + 1);
                let fragment: Vec<char> = rng.pick(FRAGMENTS).chars().collect();
                match rng.below(3) {
                    0 if at < text.len() => {
                        text.remove(at);
                    }
                    1 if at < text.len() => text[at] = fragment[0],
                    _ => {
                        text.splice(at..at, fragment);
                    }
                }
            }
            parse_without_panic(&text.iter().collect::<String>());
        }
    }
}
