//! Headerless raw volumes (`.raw`), shape and type from the sidecar or flags.

use super::{sidecar::read_sidecar, IoError, ReadOptions};
use crate::volume::{Samples, Volume};
use poresph_network::grid::{Dims, Grid};
use std::path::Path;

/// Reads a raw volume; dims and dtype come from `opts`, else from the sidecar.
pub fn read_raw(path: &Path, opts: &ReadOptions) -> Result<Volume, IoError> {
    let sidecar = read_sidecar(path)?.unwrap_or_default();
    let [nz, ny, nx] = opts.dims.or(sidecar.dims).ok_or_else(|| {
        IoError::format(path, "raw volume needs its shape: give --dims NZ,NY,NX or a <stem>.json sidecar with \"dims\"")
    })?;
    let dims = Dims::new(nz, ny, nx)
        .ok_or_else(|| IoError::format(path, format!("invalid dims [{nz}, {ny}, {nx}]: every extent must be ≥ 1")))?;
    let dtype = opts.dtype.clone().or(sidecar.dtype.clone()).unwrap_or_else(|| "uint8".into());
    let bytes = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    let width = match dtype.as_str() {
        "uint8" => 1,
        "uint16" => 2,
        "float32" => 4,
        other => return Err(IoError::format(path, format!("unsupported dtype '{other}' (expected uint8, uint16 or float32)"))),
    };
    if bytes.len() != dims.len() * width {
        return Err(IoError::format(
            path,
            format!("file has {} bytes but dims {dims} × {dtype} need {}", bytes.len(), dims.len() * width),
        ));
    }
    let samples = match width {
        1 => Samples::U8(Grid::from_vec(dims, bytes).expect("length checked")),
        2 => Samples::U16(Grid::from_vec(dims, bytes.chunks_exact(2).map(|c| u16::from_le_bytes([c[0], c[1]])).collect()).expect("length checked")),
        _ => Samples::F32(
            Grid::from_vec(dims, bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()).expect("length checked"),
        ),
    };
    Ok(Volume {
        samples,
        voxel_size_m: opts.voxel_size_m.or(sidecar.voxel_size_m),
        pore_value: opts.pore_value.or(sidecar.pore_value),
        source: path.to_path_buf(),
    })
}
