//! The README's shell blocks are run as written, and its shown output is real.
//!
//! Every line of a ```` ```sh ```` block is a command. `cargo run --release -p gimbalgen -- ARGS`
//! lines run the built `gimbalgen` with `ARGS` in a temporary copy of `model-spec/` and
//! `scenarios/`, and must succeed. The other cargo commands are checked for what they name:
//! `cargo test --workspace --release` and every `--example` must be run by `.ci/run` as written,
//! a bench must exist. A ```` ```text ```` block is the output of the `gimbalgen` command
//! before it: each of its lines must be a line of that command's output, in order (a line
//! ending in `...` stands for a line that starts with what comes before the dots), indentation
//! aside.

mod common;

use std::path::{Path, PathBuf};

use common::{gimbalgen, temp_dir};

/// The workspace's top folder.
fn top() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A fenced block of the README: its info string, its lines, and the line it starts at.
struct Block {
    info: String,
    lines: Vec<String>,
    at: usize,
}

fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in text.lines().enumerate() {
        let fence = line.trim_start().strip_prefix("```");
        match (fence, open.take()) {
            (Some(_), Some(block)) => out.push(block),
            (Some(info), None) => {
                open = Some(Block {
                    info: info.trim().to_string(),
                    lines: Vec::new(),
                    at: i + 1,
                })
            }
            (None, Some(mut block)) => {
                block.lines.push(line.trim_start().to_string());
                open = Some(block);
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "README.md: a code block is not closed");
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let dest = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &dest);
        } else {
            std::fs::copy(&path, &dest).unwrap();
        }
    }
}

/// Whether `line` is in `output` at or after line `from`; returns the line after it.
fn find_line(output: &[&str], from: usize, line: &str) -> Option<usize> {
    // compared without the indentation, which the README's lists add to a block
    let found = match line.strip_suffix("...") {
        Some(prefix) => output[from..]
            .iter()
            .position(|l| l.trim().starts_with(prefix.trim())),
        None => output[from..].iter().position(|l| l.trim() == line.trim()),
    };
    found.map(|k| from + k + 1)
}

#[test]
fn every_readme_command_runs_and_every_shown_output_is_what_it_prints() {
    let readme = std::fs::read_to_string(top().join("README.md")).unwrap();
    let ci = std::fs::read_to_string(top().join(".ci/run")).unwrap();
    let dir = temp_dir("readme");
    copy_dir(&top().join("model-spec"), &dir.join("model-spec"));
    copy_dir(&top().join("scenarios"), &dir.join("scenarios"));
    copy_dir(
        &top().join("examples/walkthrough"),
        &dir.join("examples/walkthrough"),
    );

    let mut last_output: Option<(usize, String)> = None;
    let mut ran = 0;
    for block in blocks(&readme) {
        match block.info.as_str() {
            "sh" => {
                for line in &block.lines {
                    let at = format!("README.md:{}: `{line}`", block.at);
                    if let Some(args) = line.strip_prefix("cargo run --release -p gimbalgen -- ") {
                        let run = gimbalgen(&dir, args.split_whitespace());
                        assert_eq!(run.code, Some(0), "{at} failed:\n{}", run.stderr);
                        last_output = Some((block.at, run.stdout));
                        ran += 1;
                    } else if line == "cargo test --workspace --release" {
                        assert!(ci.lines().any(|l| l == line), "{at}: .ci/run must run it");
                    } else if line.starts_with("cargo run --release -p ") {
                        assert!(
                            line.contains(" --example "),
                            "{at}: not a command this test knows"
                        );
                        assert!(ci.lines().any(|l| l == line), "{at}: .ci/run must run it");
                    } else if let Some(rest) = line.strip_prefix("cargo bench -p gimbalgen-benches")
                    {
                        if let Some(bench) = rest.trim().strip_prefix("--bench ") {
                            let file = top().join(format!("benches/benches/{bench}.rs"));
                            assert!(file.exists(), "{at}: no {}", file.display());
                        }
                    } else if !line.is_empty() && !line.starts_with('#') {
                        panic!("{at}: not a command this test knows how to check");
                    }
                }
            }
            "text" => {
                let (from, output) = last_output
                    .as_ref()
                    .unwrap_or_else(|| panic!("README.md:{}: output before any command", block.at));
                let output: Vec<&str> = output.lines().collect();
                let mut next = 0;
                for line in &block.lines {
                    next = find_line(&output, next, line).unwrap_or_else(|| {
                        panic!(
                            "README.md:{}: `{line}` is not in the output of the command at line \
                             {from} (from its line {next} on):\n{}",
                            block.at,
                            output.join("\n")
                        )
                    });
                }
            }
            _ => {}
        }
    }
    assert!(ran >= 5, "only {ran} gimbalgen commands found in README.md");
}
