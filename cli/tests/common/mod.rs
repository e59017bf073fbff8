//! Helpers for the CLI tests: run the built `gimbalgen` binary in a fresh folder, find the
//! shipped specs, read CSV files back.

#![allow(dead_code)] // each test file uses some of these

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A shipped model: its name and its input names, read from its spec.
pub struct Shipped {
    pub name: String,
    pub inputs: Vec<String>,
}

/// Every spec in `model-spec/models/`, sorted by file name.
pub fn shipped_models() -> Vec<Shipped> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|f| {
            let spec: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
            let inputs = spec["inputs"]
                .as_array()
                .map(Vec::as_slice)
                .unwrap_or_default();
            Shipped {
                name: spec["name"].as_str().unwrap().to_string(),
                inputs: inputs
                    .iter()
                    .map(|i| i["name"].as_str().unwrap().to_string())
                    .collect(),
            }
        })
        .collect()
}

/// The shipped spec of `model`.
pub fn spec(model: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../model-spec/models")
        .join(format!("{model}.json"))
}

/// A fresh, empty folder for one test.
pub fn temp_dir(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The result of one run.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    /// Panics with the output unless the run succeeded.
    pub fn ok(self) -> Run {
        assert_eq!(
            self.code,
            Some(0),
            "stdout:\n{}\nstderr:\n{}",
            self.stdout,
            self.stderr
        );
        self
    }

    /// Panics unless the run failed with status 1 and an `error: ` message, without a panic.
    pub fn failed(self) -> Run {
        assert_eq!(
            self.code,
            Some(1),
            "stdout:\n{}\nstderr:\n{}",
            self.stdout,
            self.stderr
        );
        assert!(
            self.stderr.starts_with("error: "),
            "stderr:\n{}",
            self.stderr
        );
        assert!(
            !self.stderr.contains("panicked"),
            "stderr:\n{}",
            self.stderr
        );
        self
    }
}

/// Runs `gimbalgen` with `args` in the folder `dir`.
pub fn gimbalgen<I, S>(dir: &Path, args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let Output {
        status,
        stdout,
        stderr,
    } = Command::new(env!("CARGO_BIN_EXE_gimbalgen"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the gimbalgen binary runs");
    Run {
        code: status.code(),
        stdout: String::from_utf8(stdout).unwrap(),
        stderr: String::from_utf8(stderr).unwrap(),
    }
}

/// A CSV file: its header and its rows of numbers.
pub struct Csv {
    pub header: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Csv {
    pub fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap().split(',').map(String::from).collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        Csv { header, rows }
    }

    /// The value of column `name` (labelled `name [unit]` or `name`) in the last row.
    pub fn last(&self, name: &str) -> f64 {
        let bare = |h: &str| h.split_once(" [").map_or(h, |(n, _)| n).to_string();
        let i = self.header.iter().position(|h| bare(h) == name).unwrap();
        self.rows.last().unwrap()[i]
    }
}
