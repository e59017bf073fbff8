//! Joining the CSV files of a sweep's shards again ([`merge`]).

use super::table::{SweepRow, SweepTable};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Why shard files could not be merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MergeError {
    /// A file could not be read or is not a sweep table.
    #[error("{file}: {reason}")]
    File {
        /// The file (and line).
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// Two files have different columns.
    #[error("{file} has other columns than {first}; merge only shards of one sweep")]
    Columns {
        /// The first file.
        first: String,
        /// The file that differs.
        file: String,
    },
    /// A run appears twice.
    #[error("run {run} is in {first} and in {second}; merge each shard once")]
    Duplicate {
        /// The run.
        run: usize,
        /// Where it was first.
        first: String,
        /// Where it appeared again.
        second: String,
    },
}

/// Reads shard CSV files written by [`SweepTable::write_csv`] and joins them, sorted by run.
/// Fails on unreadable files, files of different sweeps (other columns) and runs that appear
/// twice.
pub fn merge(files: &[PathBuf]) -> Result<SweepTable, MergeError> {
    let mut merged: Option<(String, SweepTable)> = None;
    let mut seen: BTreeMap<usize, String> = BTreeMap::new();
    for path in files {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| MergeError::File {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        let table = parse_table(&text, &file)?;
        for row in &table.rows {
            if let Some(first) = seen.insert(row.run, file.clone()) {
                return Err(MergeError::Duplicate {
                    run: row.run,
                    first,
                    second: file,
                });
            }
        }
        match &mut merged {
            None => merged = Some((file, table)),
            Some((first, m)) => {
                if m.params != table.params || m.metrics != table.metrics {
                    return Err(MergeError::Columns {
                        first: first.clone(),
                        file,
                    });
                }
                m.rows.extend(table.rows);
            }
        }
    }
    let (_, mut table) = merged.ok_or_else(|| MergeError::File {
        file: "(none)".into(),
        reason: "no shard files were given".into(),
    })?;
    table.rows.sort_by_key(|r| r.run);
    Ok(table)
}

/// Parses one sweep CSV file.
fn parse_table(text: &str, file: &str) -> Result<SweepTable, MergeError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let bad = |line: usize, reason: String| MergeError::File {
        file: format!("{file}:{}", line + 1),
        reason,
    };
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad(0, "the file is empty".into()))?;
    let columns: Vec<&str> = header.split(',').collect();
    if columns.first() != Some(&"run") || columns.last() != Some(&"error") {
        return Err(bad(
            0,
            "not a sweep table: the header must run from `run` to `error`".into(),
        ));
    }
    let inner = &columns[1..columns.len() - 1];
    // Metric names are `<signal>.<metric>`; a sweep variable is a parameter's name (no dot)
    // or a path into the scenario, which starts with one of its fields (or `params.`).
    let fields = crate::schema::scenario_fields();
    let variable = |c: &&&str| {
        let c: &str = c;
        let first = c.split(['.', '[']).next().unwrap_or(c);
        !c.contains('.')
            || c.contains('[')
            || first == "params"
            || fields.iter().any(|f| f == first)
    };
    let n_params = inner.iter().take_while(variable).count();
    let params: Vec<String> = inner[..n_params].iter().map(|s| s.to_string()).collect();
    let metrics: Vec<String> = inner[n_params..].iter().map(|s| s.to_string()).collect();
    let mut rows = Vec::new();
    for (n, line) in lines {
        let numbers = inner.len() + 1;
        let mut fields = line.splitn(numbers + 1, ',');
        let mut values = Vec::with_capacity(numbers);
        for _ in 0..numbers {
            let field = fields
                .next()
                .ok_or_else(|| bad(n, "too few columns".into()))?;
            let v: f64 = field
                .trim()
                .parse()
                .map_err(|_| bad(n, format!("`{field}` is not a number")))?;
            values.push(v);
        }
        let error = fields
            .next()
            .unwrap_or("")
            .trim()
            .trim_matches('"')
            .replace("\"\"", "\"");
        let run = values[0];
        if !(run >= 0.0 && run.fract() == 0.0) {
            return Err(bad(n, format!("run index `{run}` is not a whole number")));
        }
        rows.push(SweepRow {
            run: run as usize,
            params: values[1..=n_params].to_vec(),
            metrics: values[n_params + 1..].to_vec(),
            error: (!error.is_empty()).then_some(error),
        });
    }
    Ok(SweepTable {
        params,
        metrics,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::parse_table;
    use crate::sweep::{SweepRow, SweepTable};

    #[test]
    fn a_written_table_parses_back_exactly() {
        let table = SweepTable {
            params: vec![
                "IP11".into(),
                "initial_state.theta_P1".into(),
                "controller.pid[0].kp".into(),
            ],
            metrics: vec!["theta_1.peak".into(), "T_A.time_at_limit".into()],
            rows: vec![
                SweepRow {
                    run: 3,
                    params: vec![79.5, 0.1 + 0.2, 3.0],
                    metrics: vec![f64::NAN, 1.25],
                    error: None,
                },
                SweepRow {
                    run: 4,
                    params: vec![1.0, 2.0, 4.0],
                    metrics: vec![f64::NAN, f64::NAN],
                    error: Some("simulation failed: \"x\", y".into()),
                },
            ],
        };
        let mut buf = Vec::new();
        table.write_csv(&mut buf).unwrap();
        let back = parse_table(&String::from_utf8(buf).unwrap(), "t.csv").unwrap();
        assert_eq!(back.params, table.params);
        assert_eq!(back.metrics, table.metrics);
        assert_eq!(back.rows[0].params, table.rows[0].params);
        assert!(back.rows[0].metrics[0].is_nan());
        assert_eq!(back.rows[1].error, table.rows[1].error);
    }
}
