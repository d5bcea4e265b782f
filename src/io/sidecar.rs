//! The JSON sidecar `<stem>.json` that gives a raw volume its shape and metadata.
//!
//! Same form as `../shared/datasets-real/*/*.json`: `dims` = `[nz, ny, nx]`, `dtype`,
//! `voxel_size_m` (may be null), `pore_value` (may be null), optionally `default_crop` (the crop
//! `poresph compare` takes by default). Other keys are kept but ignored.

use super::IoError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The keys poresph reads from a sidecar.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Sidecar {
    /// `[nz, ny, nx]`.
    pub dims: Option<[usize; 3]>,
    /// `uint8` (default), `uint16` or `float32`.
    pub dtype: Option<String>,
    /// Voxel edge in metres.
    pub voxel_size_m: Option<f64>,
    /// Sample value of pore voxels in a binary image.
    pub pore_value: Option<f64>,
    /// Sub-volume `Z0:Z1,Y0:Y1,X0:X1` (half-open voxel ranges) that `poresph compare` runs on
    /// when no `--crop` is given: a shipped sample's crop small enough for SPH.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default_crop: Option<String>,
    /// Everything else in the file.
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

/// Path of the sidecar of `volume`: same directory, `<stem>.json` (a `.raw.gz` drops both endings).
pub fn sidecar_path(volume: &Path) -> PathBuf {
    let name = volume.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let stem = name.strip_suffix(".gz").unwrap_or(&name);
    let stem = stem.rsplit_once('.').map(|(s, _)| s).unwrap_or(stem);
    volume.with_file_name(format!("{stem}.json"))
}

/// Reads the sidecar of `volume`, `Ok(None)` if there is none.
pub fn read_sidecar(volume: &Path) -> Result<Option<Sidecar>, IoError> {
    let path = sidecar_path(volume);
    if !path.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&path).map_err(|e| IoError::os(&path, e))?;
    serde_json::from_str(&text).map(Some).map_err(|e| IoError::format(&path, format!("invalid sidecar JSON: {e}")))
}

/// Writes `sidecar` next to `volume`.
pub fn write_sidecar(volume: &Path, sidecar: &Sidecar) -> Result<(), IoError> {
    let path = sidecar_path(volume);
    let text = serde_json::to_string_pretty(sidecar).expect("sidecar serialises");
    std::fs::write(&path, text).map_err(|e| IoError::os(&path, e))
}
