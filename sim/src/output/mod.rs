//! Writing trajectories out: CSV files ([`csv`]), a bounded copy of a long run for its plot
//! ([`decimate`]) and, with the default feature `plot`, PNG/SVG plots (`plot`: time plots and
//! overlays; `histogram`, `envelope`: a sweep's metrics and runs; drawn through `figure`, with
//! tick labels from `ticks` and legends laid out by `legend`), and why that can fail
//! ([`OutputError`]).

pub mod csv;
pub mod decimate;
#[cfg(feature = "plot")]
pub mod envelope;
#[cfg(feature = "plot")]
pub(crate) mod figure;
#[cfg(feature = "plot")]
pub mod histogram;
#[cfg(feature = "plot")]
pub mod legend;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod ticks;

use std::path::{Path, PathBuf};

/// Why a trajectory could not be written as CSV or drawn as a plot.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating or writing the file failed.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A signal to plot is not in the trajectory.
    #[error("no signal named `{name}` in the trajectory; available: {available}")]
    UnknownSignal {
        /// The name asked for.
        name: String,
        /// The trajectory's signal names, comma separated.
        available: String,
    },
    /// The plot file's extension names no supported format.
    #[error("cannot tell the plot format of `{}`: use a file name ending in .png or .svg", path.display())]
    UnsupportedFormat {
        /// The file.
        path: PathBuf,
    },
    /// The plot has nothing to draw.
    #[error("nothing to plot: {reason}")]
    NothingToPlot {
        /// What is missing.
        reason: String,
    },
    /// The drawing library failed.
    #[error("drawing `{}` failed: {message}", path.display())]
    Draw {
        /// The file.
        path: PathBuf,
        /// The drawing library's message.
        message: String,
    },
}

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
