//! Reading and writing CT volumes.
//!
//! One entry point, [`read_volume`], picks the format from the path:
//!
//! | path | format | module |
//! |---|---|---|
//! | `*.tif`, `*.tiff` | multi-page TIFF stack, page = z | [`tiff`] |
//! | a directory | 2-D TIFF slices, natural sort of names | [`slices`] |
//! | `*.raw` | headerless C-order samples + `<stem>.json` sidecar | [`raw`] |
//! | `*.raw.gz` | the same, gzip-compressed | [`raw`] |
//!
//! Every reader allocates the output buffer once, at its final size, and decodes straight into
//! it (no second copy of the volume). Float volumes are checked for NaN / infinity on the way in.
//! Writers: [`tiff::write_stack`] (u8/u16/u32/f32 stacks for Fiji/ImageJ and ParaView) and
//! [`raw::write_raw`] (+ [`sidecar::write_sidecar`]).

pub mod alpha_table;
pub mod centres;
pub mod dtype;
pub mod raw;
pub mod sidecar;
pub mod slices;
pub mod tiff;

/// A temporary file holding `text`, for the readers' unit tests.
#[cfg(test)]
pub(crate) fn temp_text_file(text: &str) -> tempfile::NamedTempFile {
    let mut f = tempfile::NamedTempFile::new().unwrap();
    std::io::Write::write_all(&mut f, text.as_bytes()).unwrap();
    f
}

use crate::volume::{Samples, Volume};
use std::path::{Path, PathBuf};

/// Why a volume could not be read or written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused (missing file, permissions, ...). The OS error is part of
    /// the message, not a `source`, so `{:#}` chains do not print it twice.
    #[error("{path}: {error}")]
    Os {
        /// File concerned.
        path: PathBuf,
        /// Underlying error.
        error: std::io::Error,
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
    pub fn os(path: &Path, error: std::io::Error) -> Self {
        IoError::Os { path: path.to_path_buf(), error }
    }
}

/// Overrides from the command line; each wins over what the file or sidecar says.
#[derive(Clone, Debug, Default)]
pub struct ReadOptions {
    /// `[nz, ny, nx]` (raw only).
    pub dims: Option<[usize; 3]>,
    /// `uint8`, `uint16` or `float32` (raw only).
    pub dtype: Option<String>,
    /// Voxel edge in metres; wins over sidecar and TIFF resolution tags.
    pub voxel_size_m: Option<f64>,
    /// Sample value of pore voxels in a binary image.
    pub pore_value: Option<f64>,
}

/// The on-disk formats [`read_volume`] understands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// One multi-page TIFF file.
    TiffStack,
    /// A directory of 2-D TIFF slices.
    TiffSlices,
    /// Headerless raw samples.
    Raw,
    /// Gzip-compressed raw samples.
    RawGz,
}

impl Format {
    /// Format of `path` from its extension (or from being a directory).
    pub fn of(path: &Path) -> Result<Format, IoError> {
        if path.is_dir() {
            return Ok(Format::TiffSlices);
        }
        let name = path.file_name().map(|n| n.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
        if name.ends_with(".tif") || name.ends_with(".tiff") {
            Ok(Format::TiffStack)
        } else if name.ends_with(".raw.gz") {
            Ok(Format::RawGz)
        } else if name.ends_with(".raw") {
            Ok(Format::Raw)
        } else {
            Err(IoError::format(
                path,
                "unknown volume format: expected a .tif/.tiff stack, a directory of TIFF slices, .raw or .raw.gz",
            ))
        }
    }
}

/// Reads a volume, choosing the format from the path (see the module table).
///
/// Errors name the file and say what is wrong: missing or inconsistent sidecar, byte count not
/// matching dims × dtype, unsupported TIFF sample format, truncated data, NaN in float data.
pub fn read_volume(path: &Path, opts: &ReadOptions) -> Result<Volume, IoError> {
    if !path.exists() {
        return Err(IoError::os(path, std::io::Error::new(std::io::ErrorKind::NotFound, "no such file or directory")));
    }
    let volume = match Format::of(path)? {
        Format::TiffStack => tiff::read_stack(path, opts)?,
        Format::TiffSlices => slices::read_slices(path, opts)?,
        Format::Raw | Format::RawGz => raw::read_raw(path, opts)?,
    };
    check_finite(&volume)?;
    check_voxel_size(&volume, opts)?;
    Ok(volume)
}

/// The voxel edge lengths accepted, in metres: from 1 pm (far below nano-CT's ~10 nm) to 1 m
/// (voxel units, as synthetic samples may use; medical CT is ~0.5 mm). Outside it the value is
/// almost surely in the wrong unit (2.25 typed for 2.25 µm), and at 1e-300 or 1e300 m the
/// conductances under- or overflow into a solver error that does not say why.
pub const VOXEL_SIZE_RANGE_M: (f64, f64) = (1e-12, 1.0);

/// Whether `v` can be a voxel edge length in metres (see [`VOXEL_SIZE_RANGE_M`]).
pub fn is_voxel_size(v: f64) -> bool {
    (VOXEL_SIZE_RANGE_M.0..=VOXEL_SIZE_RANGE_M.1).contains(&v)
}

/// Rejects a voxel size from the file's metadata (sidecar `voxel_size_m`, TIFF resolution
/// tags) outside [`VOXEL_SIZE_RANGE_M`] (zero, negative, infinite, or in the wrong unit):
/// every length, area and permeability scales with it.
fn check_voxel_size(volume: &Volume, opts: &ReadOptions) -> Result<(), IoError> {
    let Some(v) = volume.voxel_size_m.filter(|&v| !is_voxel_size(v)) else { return Ok(()) };
    let origin = match (opts.voxel_size_m, Format::of(&volume.source)) {
        (Some(_), _) => "the voxel size override".to_string(),
        (None, Ok(Format::Raw | Format::RawGz)) => {
            format!("voxel_size_m in {}", sidecar::sidecar_path(&volume.source).display())
        }
        (None, _) => "the TIFF resolution tags".to_string(),
    };
    Err(IoError::format(
        &volume.source,
        format!(
            "{origin} is {v:e} m: a voxel size must be a positive length in metres, from {:e} to {:e} m; fix it or override it with --voxel-size",
            VOXEL_SIZE_RANGE_M.0, VOXEL_SIZE_RANGE_M.1
        ),
    ))
}

/// Rejects float volumes holding NaN or ±∞: no threshold or histogram means anything with them.
fn check_finite(volume: &Volume) -> Result<(), IoError> {
    use rayon::prelude::*;
    let Samples::F32(grid) = &volume.samples else { return Ok(()) };
    let data = grid.as_slice();
    let Some(first) = data.par_iter().position_first(|v| !v.is_finite()) else { return Ok(()) };
    let nan = data.par_iter().filter(|v| v.is_nan()).count();
    let inf = data.par_iter().filter(|v| v.is_infinite()).count();
    let (z, y, x) = grid.dims().coords(first);
    Err(IoError::format(
        &volume.source,
        format!("float data contains {nan} NaN and {inf} infinite values (first at voxel z={z}, y={y}, x={x}); mask or replace them first"),
    ))
}
