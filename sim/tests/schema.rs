//! The JSON Schemas of scenario and sweep files: the committed `scenarios/*.schema.json` are
//! what the types generate; every shipped scenario and sweep validates against them; the
//! schema has every field the parser accepts (each file, and files using every variant of the
//! format, parsed and written back with all their fields and defaults, still validate: a field
//! missing from the schema is an unknown property there); `$schema` is accepted; and the
//! validator itself rejects unknown fields and wrong types.
//!
//! The validator here is a small one for the keywords schemars writes; it fails on any keyword
//! it does not know, so that a schema it cannot check is not passed unchecked.

use gimbalgen_sim::scenario::Scenario;
use gimbalgen_sim::schema::{scenario_schema, sweep_schema};
use gimbalgen_sim::sweep::SweepSpec;
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios")
}

/// `Ok` if `value` satisfies `schema` (whose `$defs` are in `root`), else where and why not.
fn validate(root: &Value, schema: &Value, value: &Value, at: &str) -> Result<(), String> {
    let Some(map) = schema.as_object() else {
        return match schema {
            Value::Bool(true) => Ok(()),
            _ => Err(format!("{at}: schema `{schema}` admits nothing")),
        };
    };
    for (key, rule) in map {
        match key.as_str() {
            "description" | "title" | "default" | "format" | "$schema" | "$defs" | "examples" => {}
            "$ref" => {
                let name = rule.as_str().unwrap().strip_prefix("#/$defs/").unwrap();
                validate(root, &root["$defs"][name], value, at)?;
            }
            "type" => {
                let types: Vec<&str> = match rule {
                    Value::String(t) => vec![t.as_str()],
                    Value::Array(ts) => ts.iter().map(|t| t.as_str().unwrap()).collect(),
                    _ => panic!("type {rule}"),
                };
                if !types.iter().any(|t| has_type(value, t)) {
                    return Err(format!("{at}: `{value}` is not of type {rule}"));
                }
            }
            "properties" => {
                if let Some(obj) = value.as_object() {
                    for (k, v) in obj {
                        if let Some(s) = rule.get(k) {
                            validate(root, s, v, &format!("{at}.{k}"))?;
                        }
                    }
                }
            }
            "required" => {
                if let Some(obj) = value.as_object() {
                    for r in rule.as_array().unwrap() {
                        if !obj.contains_key(r.as_str().unwrap()) {
                            return Err(format!("{at}: `{r}` is required"));
                        }
                    }
                }
            }
            "additionalProperties" => {
                if let Some(obj) = value.as_object() {
                    let known = map.get("properties").and_then(Value::as_object);
                    for (k, v) in obj {
                        if known.is_some_and(|p| p.contains_key(k)) {
                            continue;
                        }
                        match rule {
                            Value::Bool(false) => {
                                return Err(format!("{at}: unknown property `{k}`"));
                            }
                            other => validate(root, other, v, &format!("{at}.{k}"))?,
                        }
                    }
                }
            }
            "items" => {
                if let Some(items) = value.as_array() {
                    let skip = map
                        .get("prefixItems")
                        .and_then(Value::as_array)
                        .map_or(0, Vec::len);
                    for (i, v) in items.iter().enumerate().skip(skip) {
                        validate(root, rule, v, &format!("{at}[{i}]"))?;
                    }
                }
            }
            "prefixItems" => {
                if let Some(items) = value.as_array() {
                    for (i, (s, v)) in rule.as_array().unwrap().iter().zip(items).enumerate() {
                        validate(root, s, v, &format!("{at}[{i}]"))?;
                    }
                }
            }
            "minItems" | "maxItems" => {
                if let Some(items) = value.as_array() {
                    let n = rule.as_u64().unwrap() as usize;
                    let ok = if key == "minItems" {
                        items.len() >= n
                    } else {
                        items.len() <= n
                    };
                    if !ok {
                        return Err(format!("{at}: {} items breaks {key} {n}", items.len()));
                    }
                }
            }
            "minimum" => {
                if let Some(x) = value.as_f64()
                    && x < rule.as_f64().unwrap()
                {
                    return Err(format!("{at}: {x} is below the minimum {rule}"));
                }
            }
            "enum" => {
                if !rule.as_array().unwrap().contains(value) {
                    return Err(format!("{at}: `{value}` is not one of {rule}"));
                }
            }
            "const" => {
                if rule != value {
                    return Err(format!("{at}: `{value}` is not {rule}"));
                }
            }
            "oneOf" | "anyOf" => {
                let results: Vec<Result<(), String>> = rule
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|s| validate(root, s, value, at))
                    .collect();
                let passed = results.iter().filter(|r| r.is_ok()).count();
                let ok = if key == "oneOf" {
                    passed == 1
                } else {
                    passed >= 1
                };
                if !ok {
                    let why: Vec<String> = results.into_iter().filter_map(Result::err).collect();
                    return Err(format!(
                        "{at}: {passed} alternatives of {key} match: {}",
                        why.join("; ")
                    ));
                }
            }
            other => panic!("the test's validator does not know the keyword `{other}`"),
        }
    }
    Ok(())
}

fn has_type(value: &Value, t: &str) -> bool {
    match t {
        "null" => value.is_null(),
        "boolean" => value.is_boolean(),
        "object" => value.is_object(),
        "array" => value.is_array(),
        "string" => value.is_string(),
        "number" => value.is_number(),
        "integer" => value.is_i64() || value.is_u64(),
        _ => panic!("type {t}"),
    }
}

fn schema(text: &str) -> Value {
    serde_json::from_str(text).unwrap()
}

fn check(schema: &Value, value: &Value, what: &str) {
    if let Err(e) = validate(schema, schema, value, "") {
        panic!("{what} does not validate against its schema: {e}");
    }
}

/// Files with their text parsed as JSON.
type Files = Vec<(PathBuf, Value)>;

/// The shipped files: (scenarios, sweeps).
fn shipped() -> (Files, Files) {
    let mut scenario_files = Vec::new();
    let mut sweep_files = Vec::new();
    for entry in std::fs::read_dir(scenarios()).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if !name.ends_with(".json") || name.ends_with(".schema.json") {
            continue;
        }
        let value: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        if value.get("monte_carlo").is_some() || value.get("grid").is_some() {
            sweep_files.push((path, value));
        } else {
            scenario_files.push((path, value));
        }
    }
    assert!(scenario_files.len() >= 4 && !sweep_files.is_empty());
    (scenario_files, sweep_files)
}

#[test]
fn the_committed_schemas_are_what_the_types_generate() {
    for (file, generated) in [
        ("scenario.schema.json", scenario_schema()),
        ("sweep.schema.json", sweep_schema()),
    ] {
        let path = scenarios().join(file);
        if std::env::var_os("GIMBALGEN_BLESS").is_some() {
            std::fs::write(&path, &generated).unwrap();
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == generated,
            "scenarios/{file} is out of date with the types; regenerate it with\n  \
             GIMBALGEN_BLESS=1 cargo test --release -p gimbalgen-sim --test schema\nand commit it."
        );
    }
}

#[test]
fn every_shipped_scenario_and_sweep_validates_as_written_and_as_parsed_with_every_field() {
    let scenario_schema = schema(&scenario_schema());
    let sweep_schema = schema(&sweep_schema());
    let (scenario_files, sweep_files) = shipped();
    for (path, value) in &scenario_files {
        let what = path.display().to_string();
        check(&scenario_schema, value, &what);
        let parsed = Scenario::load(path).unwrap();
        check(
            &scenario_schema,
            &serde_json::to_value(&parsed).unwrap(),
            &format!("{what} written back"),
        );
    }
    for (path, value) in &sweep_files {
        let what = path.display().to_string();
        check(&sweep_schema, value, &what);
        let parsed = SweepSpec::load(path).unwrap();
        check(
            &sweep_schema,
            &serde_json::to_value(&parsed).unwrap(),
            &format!("{what} written back"),
        );
    }
}

/// A scenario with a PID loop, every profile kind, and `stop_when`.
const EVERY_PROFILE: &str = r#"{
  "$schema": "scenario.schema.json",
  "name": "all", "model": "m", "duration": 1, "sample_time": 0.1,
  "integrator": { "method": "rk4", "step": 0.01 },
  "max_steps": 1000, "max_wall_s": 5,
  "stop_when": "x > 1",
  "plant": { "kind": "linear", "state": { "x": 0 }, "inputs": { "u": 0 }, "scheduled_inputs": ["u"] },
  "inputs": {
    "a": 1.5,
    "b": { "step": { "at": 1, "before": 0, "after": 2 } },
    "c": { "ramp": { "start": 0, "slope": 1, "initial": 0, "end": 2 } },
    "d": { "sine": { "amplitude": 1, "frequency": 2, "phase": 0, "offset": 0 } },
    "e": { "intervals": [{ "from": 0, "to": 1, "coefficients": [1, 2] }] },
    "f": { "piecewise_linear": [[0, 0], [1, 1]] },
    "g": { "table": { "csv": "t.csv", "time": "t", "column": "v" } },
    "h": { "sum": [1, { "product": [2, 3] }] },
    "i": { "scaled": { "gain": 2, "profile": { "delayed": { "delay": 1, "profile": 1 } } } }
  },
  "controller": { "pid": [{ "input": "u", "measured": "x", "command": 1, "rate": "v",
                            "kp": 1, "ki": 2, "kd": 3, "error_limit": 1, "integral_limit": 1,
                            "anti_windup": false, "output_limit": 1, "slew_rate": 1 }] },
  "summary": { "signals": [{ "signal": "x", "target": 1 }], "band": 0.05 },
  "plots": [{ "file": "a.png", "title": "t", "panels": [["x"]] }]
}"#;

#[test]
fn files_using_every_variant_validate_with_every_field() {
    let scenario_schema = schema(&scenario_schema());
    let mut texts = vec![EVERY_PROFILE.to_string()];
    for (integrator, controller) in [
        (
            r#"{ "method": "rosenbrock", "rtol": 1e-6, "atol": 1e-9, "max_step": 0.1 }"#,
            r#"{ "open_loop": { "u": { "step": { "at": 1, "after": 1 } } } }"#,
        ),
        (
            r#"{ "method": "dopri5", "rtol": 1e-6, "atol": 1e-9, "max_step": 0.1 }"#,
            r#"null"#,
        ),
    ] {
        texts.push(format!(
            r#"{{ "name": "v", "model": "m", "duration": 1, "sample_time": 0.1,
                  "integrator": {integrator}, "controller": {controller} }}"#
        ));
    }
    for text in &texts {
        let parsed = Scenario::from_json(text, Path::new("v.json")).unwrap();
        let written = serde_json::to_value(&parsed).unwrap();
        check(&scenario_schema, &serde_json::from_str(text).unwrap(), text);
        check(&scenario_schema, &written, &format!("{text} written back"));
    }
    let sweep_schema = schema(&sweep_schema());
    let sweep = r#"{ "$schema": "sweep.schema.json", "scenario": "s.json", "plant": "linear",
                     "max_steps": 10, "max_wall_s": 1,
                     "monte_carlo": { "runs": 2, "seed": 1, "parameters": {
                       "a": { "uniform": { "low": 0, "high": 1 } }, "b": { "relative_uniform": 0.1 },
                       "c": { "normal": { "mean": 0, "std_dev": 1 } }, "d": { "relative_normal": 0.1 } } } }"#;
    let parsed: SweepSpec = serde_json::from_str(sweep).unwrap();
    check(&sweep_schema, &serde_json::from_str(sweep).unwrap(), sweep);
    check(
        &sweep_schema,
        &serde_json::to_value(&parsed).unwrap(),
        sweep,
    );
    let grid = json!({ "scenario": "s.json", "grid": { "controller.pid[0].kp": [1, 2] } });
    check(&sweep_schema, &grid, "a grid sweep");
}

#[test]
fn the_schema_rejects_what_the_parser_rejects() {
    let scenario_schema = schema(&scenario_schema());
    let base: Value = serde_json::from_str(EVERY_PROFILE).unwrap();
    let with = |edit: &dyn Fn(&mut Map<String, Value>)| {
        let mut v = base.clone();
        edit(v.as_object_mut().unwrap());
        v
    };
    let bad = [
        with(&|m| {
            m.insert("sample_tme".into(), json!(0.1));
        }),
        with(&|m| {
            m.insert("duration".into(), json!("long"));
        }),
        with(&|m| {
            m.remove("model");
        }),
        with(&|m| {
            m["controller"]["pid"][0]
                .as_object_mut()
                .unwrap()
                .insert("kq".into(), json!(1));
        }),
        with(&|m| {
            m.insert("integrator".into(), json!({ "method": "euler" }));
        }),
        with(&|m| {
            m.insert(
                "inputs".into(),
                json!({ "a": { "stpe": { "at": 1, "after": 1 } } }),
            );
        }),
    ];
    for v in bad {
        let text = v.to_string();
        assert!(
            Scenario::from_json(&text, Path::new("bad.json")).is_err(),
            "the parser takes {text}"
        );
        assert!(
            validate(&scenario_schema, &scenario_schema, &v, "").is_err(),
            "the schema takes {text}"
        );
    }
}
