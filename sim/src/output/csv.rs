//! A trajectory as CSV: a header `t,<states>,<inputs>,<outputs>`, then one row per sample with
//! every number in Rust's shortest round-trip form, so reading a file back gives the exact
//! values.

use super::{OutputError, create_parent};
use gimbalgen_runtime::Trajectory;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Writes `traj` as CSV to `w`.
///
/// Names containing a comma, a quote or a line break are quoted (RFC 4180). Non-finite numbers
/// are written as `NaN`, `inf` and `-inf`.
pub fn write_csv<W: Write>(traj: &Trajectory, mut w: W) -> io::Result<()> {
    let names: Vec<&str> = traj.signal_names().collect();
    for (i, name) in names.iter().enumerate() {
        if i > 0 {
            w.write_all(b",")?;
        }
        write_field(&mut w, name)?;
    }
    w.write_all(b"\n")?;
    for (j, t) in traj.t.iter().enumerate() {
        write!(w, "{t}")?;
        let rows = [&traj.x, &traj.u, &traj.y];
        for row in rows.iter().filter_map(|r| r.get(j)) {
            for v in row {
                write!(w, ",{v}")?;
            }
        }
        w.write_all(b"\n")?;
    }
    w.flush()
}

/// Writes `traj` as CSV to the file `path`, creating its folder if needed.
pub fn save_csv(traj: &Trajectory, path: impl AsRef<Path>) -> Result<(), OutputError> {
    let path = path.as_ref();
    create_parent(path)?;
    let io_error = |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::create(path).map_err(io_error)?;
    write_csv(traj, BufWriter::new(file)).map_err(io_error)
}

fn write_field<W: Write>(w: &mut W, name: &str) -> io::Result<()> {
    if name.contains([',', '"', '\n', '\r']) {
        write!(w, "\"{}\"", name.replace('"', "\"\""))
    } else {
        w.write_all(name.as_bytes())
    }
}
