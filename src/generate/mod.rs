//! Synthetic binary samples (pore = `true`) with known porosity and, where one exists, the
//! analytic permeability: the test beds for the network and SPH solvers.
//!
//! Every generator takes a parameter struct in voxel units and returns a [`Sample`]: the pore
//! mask, a record of the generator and its parameters, and the analytic permeability in voxel²
//! (multiply by the voxel size squared for m²; [`Sample::sidecar`] does). Voxel `(z, y, x)` has
//! its centre at `(z + ½, y + ½, x + ½)`; shapes are rasterised by testing voxel centres.
//! The formulas live in [`poresph_analytic`] so the network and SPH tests share them.

pub mod blobs;
pub mod ducts;
pub mod error;
pub mod lattices;
pub mod measured;
pub mod packs;

use crate::io::sidecar::Sidecar;
use poresph_network::grid::{Axis, Dims, Grid};
use serde::Serialize;
use serde_json::{json, Value};

pub use error::{GenerateError, Range};

/// Known permeability of a generated sample, in voxel².
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Analytic {
    /// The axis `permeability_voxel2` applies to (the main flow direction of the geometry).
    pub axis: Axis,
    /// Darcy permeability along `axis`, voxel².
    pub permeability_voxel2: f64,
    /// Permeability along x, y, z where known (0 for a blocked direction), voxel².
    pub per_axis_voxel2: [Option<f64>; 3],
    /// The formula, with symbols in voxel units.
    pub formula: String,
    /// Where the formula or table comes from.
    pub source: String,
}

/// A generated sample.
#[derive(Clone, Debug)]
pub struct Sample {
    /// `true` = pore.
    pub pore: Grid<bool>,
    /// Generator name, e.g. `"tube"`.
    pub kind: &'static str,
    /// The generator's parameters (voxel units), as written to the sidecar.
    pub parameters: Value,
    /// Analytic permeability, where one exists.
    pub analytic: Option<Analytic>,
}

impl Sample {
    /// The volume as written to disk: 1 = pore, 0 = solid.
    pub fn to_u8(&self) -> Grid<u8> {
        self.pore.map(|&p| p as u8)
    }

    /// Sidecar for [`to_u8`](Self::to_u8) written raw, voxel edge `voxel_size_m` metres: dims,
    /// dtype uint8, pore_value 1, measured porosity,
    /// `generator` {kind, parameters} and `analytic` {permeability_m2, permeability_voxel2,
    /// axis, per_axis_m2, formula, source} or null.
    pub fn sidecar(&self, voxel_size_m: f64) -> Sidecar {
        let mut s = Sidecar {
            dims: Some(self.pore.dims().zyx()),
            dtype: Some("uint8".into()),
            voxel_size_m: Some(voxel_size_m),
            pore_value: Some(1.0),
            ..Default::default()
        };
        let h2 = voxel_size_m * voxel_size_m;
        s.extra.insert("dims_order".into(), json!("[nz, ny, nx]; C order, x varies fastest"));
        s.extra.insert("solid_value".into(), json!(0));
        s.extra.insert("porosity".into(), json!(self.pore.fraction_true()));
        s.extra.insert("generator".into(), json!({ "kind": self.kind, "parameters": self.parameters }));
        let analytic = self.analytic.as_ref().map(|a| {
            let [kx, ky, kz] = a.per_axis_voxel2.map(|k| k.map(|k| k * h2));
            json!({
                "axis": a.axis,
                "permeability_m2": a.permeability_voxel2 * h2,
                "permeability_voxel2": a.permeability_voxel2,
                "per_axis_m2": { "x": kx, "y": ky, "z": kz },
                "formula": a.formula,
                "source": a.source,
            })
        });
        s.extra.insert("analytic".into(), analytic.unwrap_or(Value::Null));
        s
    }
}

/// The two axes perpendicular to `axis`, in `[z, y, x]` order.
pub(crate) fn transverse(axis: Axis) -> [Axis; 2] {
    match axis {
        Axis::Z => [Axis::Y, Axis::X],
        Axis::Y => [Axis::Z, Axis::X],
        Axis::X => [Axis::Z, Axis::Y],
    }
}

/// Coordinate of voxel `(z, y, x)` along `axis`.
#[inline]
pub(crate) fn coord(axis: Axis, z: usize, y: usize, x: usize) -> usize {
    match axis {
        Axis::Z => z,
        Axis::Y => y,
        Axis::X => x,
    }
}

/// Per-axis array `[x, y, z]` with `along` on `axis` and `across` on the other two.
pub(crate) fn per_axis(axis: Axis, along: Option<f64>, across: Option<f64>) -> [Option<f64>; 3] {
    Axis::ALL.map(|a| if a == axis { along } else { across })
}

/// Checks a box shape given as `[nz, ny, nx]`.
pub(crate) fn dims_of(zyx: [usize; 3]) -> Result<Dims, GenerateError> {
    Dims::checked(zyx[0], zyx[1], zyx[2]).map_err(|why| GenerateError::Dims { zyx, why })
}

/// A grid of `dims` filled with `value`, or an error instead of an abort when a box too large
/// for the memory was asked for.
pub(crate) fn try_grid<T: Clone>(dims: Dims, value: T) -> Result<Grid<T>, GenerateError> {
    Grid::try_filled(dims, value).ok_or(GenerateError::TooLarge { zyx: [dims.nz, dims.ny, dims.nx] })
}

/// Builds the mask in parallel over z-planes from a per-voxel predicate (true = pore).
pub(crate) fn mask_from_fn(
    dims: Dims,
    pore: impl Fn(usize, usize, usize) -> bool + Sync,
) -> Result<Grid<bool>, GenerateError> {
    use rayon::prelude::*;
    let mut grid = try_grid(dims, false)?;
    grid.as_mut_slice().par_chunks_mut(dims.slice_len()).enumerate().for_each(|(z, plane)| {
        for y in 0..dims.ny {
            for x in 0..dims.nx {
                plane[y * dims.nx + x] = pore(z, y, x);
            }
        }
    });
    Ok(grid)
}
