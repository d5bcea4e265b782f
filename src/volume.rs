//! A CT volume as read from disk: voxel samples of one element type plus the voxel size.

use poresph_network::grid::{Dims, Grid};
use std::path::PathBuf;

/// Voxel samples in their on-disk element type.
#[derive(Clone, Debug)]
pub enum Samples {
    /// 8-bit unsigned intensities (or a 0/1 segmentation).
    U8(Grid<u8>),
    /// 16-bit unsigned intensities.
    U16(Grid<u16>),
    /// 32-bit float intensities.
    F32(Grid<f32>),
}

impl Samples {
    /// Shape of the volume.
    pub fn dims(&self) -> Dims {
        match self {
            Samples::U8(g) => g.dims(),
            Samples::U16(g) => g.dims(),
            Samples::F32(g) => g.dims(),
        }
    }

    /// Element type name as used in sidecars: `uint8`, `uint16`, `float32`.
    pub fn dtype_name(&self) -> &'static str {
        match self {
            Samples::U8(_) => "uint8",
            Samples::U16(_) => "uint16",
            Samples::F32(_) => "float32",
        }
    }

    /// Sample `i` (C order) as f64.
    pub fn value_f64(&self, i: usize) -> f64 {
        match self {
            Samples::U8(g) => g.as_slice()[i] as f64,
            Samples::U16(g) => g.as_slice()[i] as f64,
            Samples::F32(g) => g.as_slice()[i] as f64,
        }
    }
}

/// A CT volume with its metadata.
#[derive(Clone, Debug)]
pub struct Volume {
    /// The voxel values.
    pub samples: Samples,
    /// Edge length of a (cubic) voxel in metres, when known from the file, sidecar or flag.
    pub voxel_size_m: Option<f64>,
    /// Sample value that marks pore space in a binary (already segmented) image.
    pub pore_value: Option<f64>,
    /// File or directory it came from, for messages.
    pub source: PathBuf,
}

impl Volume {
    /// Shape of the volume.
    pub fn dims(&self) -> Dims {
        self.samples.dims()
    }

    /// Pore mask of a binary image: `true` where the sample equals `pore_value`.
    /// `None` when the volume has no `pore_value` (grayscale: segment it first).
    pub fn pore_mask(&self) -> Option<Grid<bool>> {
        let pv = self.pore_value?;
        Some(match &self.samples {
            // Compare in the sample type (vectorises); a non-integer pore value matches nothing.
            Samples::U8(g) => match u8::try_from(pv as i64).ok().filter(|&p| p as f64 == pv) {
                Some(p) => g.map(|&v| v == p),
                None => g.map(|_| false),
            },
            Samples::U16(g) => g.map(|&v| v as f64 == pv),
            Samples::F32(g) => g.map(|&v| v as f64 == pv),
        })
    }
}
