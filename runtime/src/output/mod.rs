//! Writing trajectories out: CSV files ([`csv`]) and, with the `plot` feature, PNG/SVG plots
//! (`plot`).

pub mod csv;
#[cfg(feature = "plot")]
pub mod plot;

use crate::error::OutputError;
use std::path::Path;

/// Creates the folder that will hold `path`, if it names one that does not exist yet.
fn create_parent(path: &Path) -> Result<(), OutputError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|source| OutputError::Io {
                path: dir.to_path_buf(),
                source,
            })
        }
        _ => Ok(()),
    }
}
