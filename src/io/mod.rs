//! Reading and writing CT volumes: raw (+ JSON sidecar), and later TIFF stacks.

pub mod raw;
pub mod raw_write;
pub mod sidecar;

use crate::volume::Volume;
use std::path::{Path, PathBuf};

/// Why a volume could not be read or written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused (missing file, permissions, ...).
    #[error("{path}: {source}")]
    Os {
        /// File concerned.
        path: PathBuf,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The file is readable but its content is not what it claims to be.
    #[error("{path}: {message}")]
    Format {
        /// File concerned.
        path: PathBuf,
        /// What is wrong, in words a user can act on.
        message: String,
    },
}

impl IoError {
    /// A format error for `path`.
    pub fn format(path: &Path, message: impl Into<String>) -> Self {
        IoError::Format { path: path.to_path_buf(), message: message.into() }
    }
    /// An OS error for `path`.
    pub fn os(path: &Path, source: std::io::Error) -> Self {
        IoError::Os { path: path.to_path_buf(), source }
    }
}

/// Overrides from the command line; each wins over what the file or sidecar says.
#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    /// `[nz, ny, nx]`.
    pub dims: Option<[usize; 3]>,
    /// `uint8`, `uint16` or `float32`.
    pub dtype: Option<String>,
    /// Voxel edge in metres.
    pub voxel_size_m: Option<f64>,
    /// Sample value of pore voxels in a binary image.
    pub pore_value: Option<f64>,
}

/// Reads a volume, choosing the format from the path.
pub fn read_volume(path: &Path, opts: &ReadOptions) -> Result<Volume, IoError> {
    raw::read_raw(path, opts)
}
