//! Writing headerless raw volumes (`.raw`, little endian, C order) with their JSON sidecar.

use super::sidecar::{write_sidecar, Sidecar};
use super::IoError;
use poresph_network::grid::Grid;
use std::io::Write;
use std::path::Path;

/// A voxel type that has a raw on-disk form.
pub trait RawElement: Copy {
    /// Sidecar `dtype` name.
    const DTYPE: &'static str;
    /// Appends the little-endian bytes of `self`.
    fn put(self, out: &mut Vec<u8>);
}

impl RawElement for u8 {
    const DTYPE: &'static str = "uint8";
    fn put(self, out: &mut Vec<u8>) {
        out.push(self);
    }
}

impl RawElement for u32 {
    const DTYPE: &'static str = "uint32";
    fn put(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
}

/// Writes `grid` to `path` and its sidecar next to it. `sidecar.dims` and `sidecar.dtype` are
/// set from the grid; the other keys are written as given. Streams in 1 MiB blocks.
pub fn write_raw<T: RawElement>(path: &Path, grid: &Grid<T>, sidecar: &Sidecar) -> Result<(), IoError> {
    let file = std::fs::File::create(path).map_err(|e| IoError::os(path, e))?;
    let mut w = std::io::BufWriter::new(file);
    let mut buf = Vec::with_capacity(1 << 20);
    for block in grid.as_slice().chunks((1 << 20) / std::mem::size_of::<T>().max(1)) {
        buf.clear();
        block.iter().for_each(|&v| v.put(&mut buf));
        w.write_all(&buf).map_err(|e| IoError::os(path, e))?;
    }
    w.flush().map_err(|e| IoError::os(path, e))?;
    let mut meta = sidecar.clone();
    meta.dims = Some(grid.dims().zyx());
    meta.dtype = Some(T::DTYPE.to_string());
    write_sidecar(path, &meta)
}
