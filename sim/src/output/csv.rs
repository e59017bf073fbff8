//! A trajectory as CSV: a header `t [s],<states>,<inputs>,<outputs>`, each column labelled
//! `name [unit]` (bare `name` for a signal without a unit; [`column_label`], read back by
//! [`split_label`]), then one row per sample with every number in Rust's shortest round-trip
//! form, so reading a file back gives the exact values. The numbers are in the model's units
//! (display units apply to summaries and plots only). [`write_csv`] writes a whole trajectory,
//! [`CsvWriter`] one sample at a time as a run produces them.

use super::{OutputError, create_parent};
use gimbalgen_runtime::Trajectory;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A column's header: `name [unit]`, or `name` when `unit` is empty.
pub fn column_label(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

/// A header field split into its name and unit: `theta [rad]` → (`theta`, `Some("rad")`),
/// `theta` → (`theta`, `None`).
pub fn split_label(label: &str) -> (&str, Option<&str>) {
    let label = label.trim();
    match label.strip_suffix(']').and_then(|l| l.rsplit_once(" [")) {
        Some((name, unit)) => (name.trim_end(), Some(unit)),
        None => (label, None),
    }
}

/// The column headers of `traj`'s CSV: `t [s]`, then every state, input and output labelled
/// with its unit ([`column_label`]).
pub fn header_labels(traj: &Trajectory) -> Vec<String> {
    traj.signal_names()
        .map(|name| column_label(name, traj.unit(name).unwrap_or("")))
        .collect()
}

/// Writes `traj` as CSV to `w`.
///
/// Names containing a comma, a quote or a line break are quoted (RFC 4180). Non-finite numbers
/// are written as `NaN`, `inf` and `-inf`.
pub fn write_csv<W: Write>(traj: &Trajectory, mut w: W) -> io::Result<()> {
    write_header(&mut w, &header_labels(traj))?;
    for (j, t) in traj.t.iter().enumerate() {
        let rows = [&traj.x, &traj.u, &traj.y];
        let values = rows.iter().filter_map(|r| r.get(j)).flatten();
        write_row(&mut w, *t, values)?;
    }
    w.flush()
}

fn write_header<W: Write>(w: &mut W, labels: &[String]) -> io::Result<()> {
    for (i, name) in labels.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        write_field(w, name)?;
    }
    w.write_all(b"\n")
}

fn write_row<'a, W: Write>(
    w: &mut W,
    t: f64,
    values: impl Iterator<Item = &'a f64>,
) -> io::Result<()> {
    write!(w, "{t}")?;
    for v in values {
        write!(w, ",{v}")?;
    }
    w.write_all(b"\n")
}

/// A trajectory's CSV file written sample by sample, in the format of [`write_csv`]: the file
/// is created (with its folder) and the header written when it is made, so a path that
/// cannot be written is reported before a run starts.
pub struct CsvWriter {
    path: PathBuf,
    w: BufWriter<File>,
    rows: u64,
}

impl CsvWriter {
    /// Creates `path` with the header of the signals of `signals` (a trajectory, typically
    /// still empty, with the names and units of the run: `t`, states, inputs, outputs).
    pub fn create(path: impl AsRef<Path>, signals: &Trajectory) -> Result<Self, OutputError> {
        let path = path.as_ref().to_path_buf();
        create_parent(&path)?;
        let file = File::create(&path).map_err(|source| io_error(&path, source))?;
        let mut w = BufWriter::new(file);
        write_header(&mut w, &header_labels(signals)).map_err(|source| io_error(&path, source))?;
        Ok(Self { path, w, rows: 0 })
    }

    /// Appends the sample `(t, x, u, y)`.
    pub fn push(&mut self, t: f64, x: &[f64], u: &[f64], y: &[f64]) -> Result<(), OutputError> {
        let values = x.iter().chain(u).chain(y);
        write_row(&mut self.w, t, values).map_err(|source| io_error(&self.path, source))?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Writes out what is buffered; the file stays open for more rows.
    pub fn flush(&mut self) -> Result<(), OutputError> {
        self.w
            .flush()
            .map_err(|source| io_error(&self.path, source))
    }
}

fn io_error(path: &Path, source: io::Error) -> OutputError {
    OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `traj` as CSV to the file `path`, creating its folder if needed.
pub fn save_csv(traj: &Trajectory, path: impl AsRef<Path>) -> Result<(), OutputError> {
    let path = path.as_ref();
    create_parent(path)?;
    let file = File::create(path).map_err(|source| io_error(path, source))?;
    write_csv(traj, BufWriter::new(file)).map_err(|source| io_error(path, source))
}

fn write_field<W: Write>(w: &mut W, name: &str) -> io::Result<()> {
    if name.contains([',', '"', '\n', '\r']) {
        write!(w, "\"{}\"", name.replace('"', "\"\""))
    } else {
        w.write_all(name.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_split_back_into_name_and_unit() {
        for (name, unit) in [
            ("theta_P1", "rad"),
            ("T_A", "ft lb"),
            ("x", ""),
            ("a [b", "N m/rad"),
        ] {
            let label = column_label(name, unit);
            let (n, u) = split_label(&label);
            assert_eq!((n, u.unwrap_or("")), (name, unit), "{label}");
        }
        assert_eq!(column_label("t", "s"), "t [s]");
        assert_eq!(split_label(" x_bob [m] "), ("x_bob", Some("m")));
        assert_eq!(split_label("odd]"), ("odd]", None));
    }
}
