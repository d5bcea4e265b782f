//! Sub-volumes of an image: `--crop Z0:Z1,Y0:Y1,X0:X1` (half-open voxel ranges, z, y, x order
//! as the image's own `[nz, ny, nx]`).

use poresph_network::grid::{Dims, Grid};
use serde::Serialize;
use std::ops::Range;

/// A box of voxels `[z0, z1) × [y0, y1) × [x0, x1)`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Crop {
    /// Ranges along z, y, x (voxels, half-open).
    pub zyx: [Range<usize>; 3],
}

/// Where a run's crop came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CropSource {
    /// The `--crop` flag.
    Flag,
    /// The image sidecar's `default_crop` (`poresph compare` without `--crop`).
    Sidecar,
}

impl std::fmt::Display for CropSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            CropSource::Flag => "--crop",
            CropSource::Sidecar => "default_crop",
        })
    }
}

/// Why a crop was refused.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum CropError {
    /// Not three `A:B` ranges.
    #[error("crop '{text}' is not Z0:Z1,Y0:Y1,X0:X1 (three half-open voxel ranges, e.g. 0:40,0:40,0:40)")]
    Syntax {
        /// What was given.
        text: String,
    },
    /// A range is empty or runs past the image.
    #[error("crop range {axis} {start}:{end} is empty or runs past the image's {extent} voxels along {axis}")]
    OutOfRange {
        /// Axis name.
        axis: &'static str,
        /// Range start.
        start: usize,
        /// Range end.
        end: usize,
        /// Image extent along that axis.
        extent: usize,
    },
}

impl std::str::FromStr for Crop {
    type Err = CropError;
    fn from_str(text: &str) -> Result<Self, CropError> {
        let syntax = || CropError::Syntax { text: text.to_string() };
        let ranges: Vec<Range<usize>> = text
            .split(',')
            .map(|part| {
                let (a, b) = part.trim().split_once(':').ok_or_else(syntax)?;
                Ok(a.trim().parse().map_err(|_| syntax())?..b.trim().parse().map_err(|_| syntax())?)
            })
            .collect::<Result<_, CropError>>()?;
        let zyx: [Range<usize>; 3] = ranges.try_into().map_err(|_| syntax())?;
        Ok(Crop { zyx })
    }
}

impl std::fmt::Display for Crop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [z, y, x] = &self.zyx;
        write!(f, "{}:{},{}:{},{}:{}", z.start, z.end, y.start, y.end, x.start, x.end)
    }
}

impl Crop {
    /// The whole of an image of shape `dims`.
    pub fn whole(dims: Dims) -> Self {
        Crop { zyx: [0..dims.nz, 0..dims.ny, 0..dims.nx] }
    }

    /// Checks the crop against an image of shape `dims`; returns the cropped shape.
    pub fn dims_in(&self, dims: Dims) -> Result<Dims, CropError> {
        for (k, (r, extent)) in self.zyx.iter().zip(dims.zyx()).enumerate() {
            if r.start >= r.end || r.end > extent {
                return Err(CropError::OutOfRange { axis: ["z", "y", "x"][k], start: r.start, end: r.end, extent });
            }
        }
        let [z, y, x] = &self.zyx;
        Ok(Dims::new(z.len(), y.len(), x.len()).expect("non-empty ranges"))
    }

    /// The cropped copy of `grid`.
    pub fn apply<T: Clone>(&self, grid: &Grid<T>) -> Result<Grid<T>, CropError> {
        let dims = self.dims_in(grid.dims())?;
        let [z, y, x] = &self.zyx;
        Ok(Grid::from_fn(dims, |k, j, i| grid.get(z.start + k, y.start + j, x.start + i).clone()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_crops_and_cuts_the_box() {
        let c: Crop = "1:3, 0:2,2:4".parse().unwrap();
        assert_eq!(c.zyx, [1..3, 0..2, 2..4]);
        assert_eq!(c.to_string(), "1:3,0:2,2:4");
        let g = Grid::from_fn(Dims::new(4, 4, 4).unwrap(), |z, y, x| 100 * z + 10 * y + x);
        let cut = c.apply(&g).unwrap();
        assert_eq!(cut.dims().zyx(), [2, 2, 2]);
        assert_eq!(*cut.get(0, 0, 0), 102);
        assert_eq!(*cut.get(1, 1, 1), 213);
        for bad in ["1:3,0:2", "a:b,0:1,0:1", "1-3,0:1,0:1"] {
            assert!(matches!(bad.parse::<Crop>(), Err(CropError::Syntax { .. })), "{bad}");
        }
        let past: Crop = "0:5,0:1,0:1".parse().unwrap();
        assert_eq!(past.apply(&g).unwrap_err(), CropError::OutOfRange { axis: "z", start: 0, end: 5, extent: 4 });
        assert!("2:2,0:1,0:1".parse::<Crop>().unwrap().apply(&g).is_err());
    }
}
