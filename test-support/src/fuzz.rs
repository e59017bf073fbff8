//! An in-process mutation fuzzer for JSON inputs (specs, scenarios, sweeps), on stable Rust:
//! [`Mutator`] changes a seed file structurally — numbers to extremes, values to other types,
//! keys deleted or given twice, subtrees spliced in from elsewhere, formulas edited — or byte by
//! byte, and [`campaign`] feeds deduplicated mutants to a target, turning a panic into a test
//! failure that prints the input.
//!
//! The number of inputs per campaign is its CI default unless the environment variable
//! `GIMBALGEN_FUZZ_INPUTS` gives another (e.g. `GIMBALGEN_FUZZ_INPUTS=1000000` for a long run);
//! `GIMBALGEN_FUZZ_SEED` changes the seed. A run is deterministic for a seed.

use std::collections::HashSet;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::panic::{AssertUnwindSafe, catch_unwind};

use serde_json::{Map, Number, Value};

use crate::Rng;

/// Numbers that break naive code: zeros, signs, extremes, subnormals, huge integers.
const NUMBERS: &[f64] = &[
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    -1e-300,
    5e-324,
    1e-12,
    1e15,
    1e300,
    -1e300,
    f64::MAX,
    4294967296.0,
    1e20,
];

/// Strings that break naive code: empty, non-finite spellings, formulas that divide by zero
/// or leave their domain, names of every kind, nested and long formulas, odd characters.
const STRINGS: &[&str] = &[
    "",
    " ",
    "NaN",
    "inf",
    "-1e999",
    "1/0",
    "0/0",
    "sqrt(-1)",
    "ln(0)",
    "asin(2)",
    "x",
    "t",
    "g",
    "pi",
    "base",
    "-z",
    "z",
    "y",
    "x_dot",
    "revolute",
    "fixed",
    "gimbal",
    "universal",
    "nonlinear",
    "linear",
    "dopri5",
    "rk4",
    "../x.png",
    "/tmp/x.png",
    "a.png",
    "((((((((((x))))))))))",
    "1e308 * 1e308",
    "θ",
    "\u{feff}",
    "2^1e9",
    "-(-(-(1)))",
];

/// Characters and fragments spliced into text (JSON structure and formula syntax).
const FRAGMENTS: &[&str] = &[
    "{", "}", "[", "]", ",", ":", "\"", "-", "0", "1e999", "null", "true", "(", ")", "/0", "^",
    "*", "+", "sin(", ".", "e", "_dot", "\\u00e9", "\\u202e", "\\u0000", " ", "\n",
];

/// A seeded mutator of JSON texts.
pub struct Mutator {
    rng: Rng,
}

impl Mutator {
    /// A mutator with its own deterministic random sequence.
    pub fn new(seed: u64) -> Mutator {
        Mutator {
            rng: Rng::new(seed),
        }
    }

    /// A random index below `n` (0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.rng.uniform(0.0, n as f64) as usize).min(n.saturating_sub(1))
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// A mutant of `text` (`parsed` is its JSON value, if it is JSON), with `donors` (the
    /// corpus' values) to splice from: one to three structural mutations, or (one time in
    /// five, and for text that is not JSON) byte-level ones.
    pub fn mutate(&mut self, text: &str, parsed: Option<&Value>, donors: &[Value]) -> String {
        match parsed {
            Some(value) if self.below(5) != 0 => {
                let mut value = value.clone();
                let donor = (!donors.is_empty()).then(|| self.pick(donors).clone());
                let mut duplicate = None;
                for _ in 0..1 + self.below(3) {
                    duplicate = duplicate.or(self.mutate_value(&mut value, donor.as_ref()));
                }
                let mut out = if self.below(2) == 0 {
                    value.to_string()
                } else {
                    format!("{value:#}")
                };
                if let Some(key) = duplicate {
                    // a key twice: serde_json's `Value` cannot hold it, so it goes in as text
                    let needle = format!("\"{key}\":");
                    if let Some(at) = out.find(&needle) {
                        out.insert_str(at, &format!("{needle} 0, "));
                    }
                }
                out
            }
            _ => self.mutate_bytes(text),
        }
    }

    /// Applies one structural mutation somewhere in `value`; returns a key to give twice when
    /// that is the mutation chosen.
    fn mutate_value(&mut self, value: &mut Value, donor: Option<&Value>) -> Option<String> {
        let mut pointers = Vec::new();
        pointers_of(value, String::new(), &mut pointers);
        let pointer = self.pick(&pointers).clone();
        let donor_pick = donor.map(|d| {
            let mut all = Vec::new();
            pointers_of(d, String::new(), &mut all);
            let p = self.pick(&all).clone();
            d.pointer(&p).cloned().unwrap_or(Value::Null)
        });
        let kind = self.below(9);
        let slot = value.pointer_mut(&pointer)?;
        match kind {
            0 => *slot = self.number(),
            1 => *slot = Value::from(*self.pick(STRINGS)),
            2 => *slot = self.other_type(slot),
            3 => match slot {
                Value::Object(map) if !map.is_empty() => {
                    let k = self.pick(&map.keys().cloned().collect::<Vec<_>>()).clone();
                    map.remove(&k);
                }
                Value::Array(items) if !items.is_empty() => {
                    let i = self.below(items.len());
                    items.remove(i);
                }
                _ => *slot = Value::Null,
            },
            4 => match slot {
                Value::Array(items) if !items.is_empty() => {
                    let i = self.below(items.len());
                    let copy = items[i].clone();
                    items.insert(i, copy);
                }
                Value::Object(map) if !map.is_empty() => {
                    let k = self.pick(&map.keys().cloned().collect::<Vec<_>>()).clone();
                    return Some(k);
                }
                _ => {}
            },
            5 => *slot = donor_pick.unwrap_or(Value::Null),
            6 | 7 => {
                if let Value::String(s) = slot {
                    *s = self.mutate_formula(s);
                } else if let Value::Number(_) = slot {
                    *slot = Value::from(format!(
                        "{} {}",
                        slot,
                        self.pick(&["* 0", "/ 0", "- 1e308", "^ 1000"])
                    ));
                } else {
                    *slot = self.number();
                }
            }
            _ => {
                if let Value::Object(map) = slot {
                    let k = format!("{}_", self.pick(STRINGS));
                    map.insert(k, self.number());
                } else {
                    *slot = Value::Array(vec![slot.clone(), slot.clone()]);
                }
            }
        }
        None
    }

    fn number(&mut self) -> Value {
        let v = *self.pick(NUMBERS);
        let v = if self.below(2) == 0 { v } else { -v };
        Number::from_f64(v).map_or(Value::Null, Value::Number)
    }

    fn other_type(&mut self, like: &Value) -> Value {
        match self.below(6) {
            0 => Value::Null,
            1 => Value::Bool(self.below(2) == 0),
            2 => Value::Array(vec![like.clone()]),
            3 => Value::Object(Map::new()),
            4 => Value::String(like.to_string()),
            _ => Value::Array(Vec::new()),
        }
    }

    /// A formula-level mutation: an operator or function around or inside it, a term repeated,
    /// a division by zero, deep nesting or a long flat sum.
    pub fn mutate_formula(&mut self, text: &str) -> String {
        match self.below(8) {
            0 => format!("{text} / 0"),
            1 => format!("sqrt({text} - 1e9)"),
            2 => format!("({text})^{}", self.pick(&["-1", "0.5", "1e9", "x"])),
            3 => {
                let n = [10, 199, 200, 201, 5000][self.below(5)];
                format!("{}{text}{}", "(".repeat(n), ")".repeat(n))
            }
            4 => vec![text; [2, 201, 3000][self.below(3)]].join(" + "),
            5 => format!("-{text}"),
            6 => format!(
                "{text} {} {}",
                self.pick(&["+", "*", "-", "/"]),
                self.pick(STRINGS)
            ),
            _ => {
                let chars: Vec<char> = text.chars().collect();
                let at = self.below(chars.len() + 1);
                let fragment = self.pick(FRAGMENTS);
                let mut out: String = chars[..at].iter().collect();
                out.push_str(fragment);
                out.extend(&chars[at..]);
                out
            }
        }
    }

    /// One to three byte-level mutations: a character replaced, a range deleted, a fragment
    /// inserted, a range repeated, or the text cut short.
    pub fn mutate_bytes(&mut self, text: &str) -> String {
        let mut bytes = text.as_bytes().to_vec();
        for _ in 0..1 + self.below(3) {
            if bytes.is_empty() {
                break;
            }
            let at = self.below(bytes.len());
            match self.below(5) {
                0 => bytes[at] = *self.pick(b"{}[]\",:-0123456789.eExyz_ \\"),
                1 => {
                    let end = (at + 1 + self.below(8)).min(bytes.len());
                    bytes.drain(at..end);
                }
                2 => {
                    let fragment = self.pick(FRAGMENTS).as_bytes().to_vec();
                    bytes.splice(at..at, fragment);
                }
                3 => {
                    let end = (at + 1 + self.below(40)).min(bytes.len());
                    let copy = bytes[at..end].to_vec();
                    bytes.splice(at..at, copy);
                }
                _ => bytes.truncate(at),
            }
        }
        String::from_utf8_lossy(&bytes).into_owned()
    }
}

/// JSON pointers to every value in `value`.
fn pointers_of(value: &Value, here: String, out: &mut Vec<String>) {
    match value {
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                pointers_of(v, format!("{here}/{i}"), out);
            }
        }
        Value::Object(map) => {
            for (k, v) in map {
                let k = k.replace('~', "~0").replace('/', "~1");
                pointers_of(v, format!("{here}/{k}"), out);
            }
        }
        _ => {}
    }
    out.push(here);
}

/// How many inputs a campaign runs: `GIMBALGEN_FUZZ_INPUTS` when set, else `default`.
pub fn inputs_or(default: usize) -> usize {
    std::env::var("GIMBALGEN_FUZZ_INPUTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// What a campaign did.
#[derive(Debug, Clone, Copy)]
pub struct Campaign {
    /// Distinct inputs fed to the target.
    pub inputs: usize,
    /// Mutants skipped because they had been fed before.
    pub duplicates: usize,
}

/// Feeds `inputs` distinct mutants of the `corpus` files (name, text) to `target`, the corpus
/// itself first. A panic fails with the target's name, the seed file and the whole input;
/// `target` returns nothing (its assertions are the checks).
pub fn campaign(
    name: &str,
    corpus: &[(String, String)],
    inputs: usize,
    target: &mut dyn FnMut(&str),
) -> Campaign {
    let seed = std::env::var("GIMBALGEN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5EED_F022);
    let mut mutator = Mutator::new(seed);
    let parsed: Vec<Option<Value>> = corpus
        .iter()
        .map(|(_, t)| serde_json::from_str(t).ok())
        .collect();
    let donors: Vec<Value> = parsed.iter().flatten().cloned().collect();
    let mut seen = HashSet::new();
    let mut stats = Campaign {
        inputs: 0,
        duplicates: 0,
    };
    let mut attempts = 0;
    while stats.inputs < inputs && attempts < 4 * inputs + corpus.len() {
        attempts += 1;
        let k = attempts % corpus.len();
        let (file, text) = &corpus[k];
        let input = if attempts <= corpus.len() {
            text.clone()
        } else {
            mutator.mutate(text, parsed[k].as_ref(), &donors)
        };
        let mut h = DefaultHasher::new();
        input.hash(&mut h);
        if !seen.insert(h.finish()) {
            stats.duplicates += 1;
            continue;
        }
        stats.inputs += 1;
        if catch_unwind(AssertUnwindSafe(|| target(&input))).is_err() {
            panic!(
                "{name}: panic on input {} (a mutant of {file}, seed {seed}); the input:\n{input}",
                stats.inputs
            );
        }
    }
    eprintln!(
        "{name}: {} inputs, {} duplicates skipped",
        stats.inputs, stats.duplicates
    );
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutants_differ_and_are_reproducible() {
        let seed = r#"{"a": [1, 2, {"b": "x + 1"}], "c": "d"}"#;
        let value: Value = serde_json::from_str(seed).unwrap();
        let donors = [value.clone()];
        let run = |s| {
            let mut m = Mutator::new(s);
            (0..200)
                .map(|_| m.mutate(seed, Some(&value), &donors))
                .collect::<Vec<_>>()
        };
        let a = run(7);
        assert_eq!(a, run(7));
        let distinct: HashSet<&String> = a.iter().collect();
        assert!(distinct.len() > 100, "{}", distinct.len());
        // some mutant gives a key twice
        assert!(a.iter().any(|m| m.contains(": 0, \"")), "{a:?}");
    }

    #[test]
    #[should_panic(expected = "a mutant of seed.json")]
    fn a_panicking_target_fails_with_its_input() {
        let corpus = [("seed.json".to_string(), "{\"a\": 1}".to_string())];
        let mut count = 0;
        campaign("test", &corpus, 100, &mut |_| {
            count += 1;
            assert!(count < 5, "the target broke");
        });
    }
}
