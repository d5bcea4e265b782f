//! Why a sample cannot be generated: a parameter out of its valid range, or a shape that does not
//! fit its box. Lengths are in voxels.

pub use crate::range::Range;
use poresph_network::grid::Axis;

/// Why a sample cannot be generated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenerateError {
    /// A scalar parameter outside its range.
    #[error("{parameter} must be {range}, got {value}")]
    OutOfRange {
        /// The parameter, in words ("target porosity", "blobiness", ...).
        parameter: &'static str,
        /// Its value.
        value: f64,
        /// Where it must lie.
        range: Range,
    },
    /// A box shape with a zero extent or too many voxels to count.
    #[error("invalid box dims {zyx:?}: {why}")]
    Dims {
        /// `[nz, ny, nx]` asked for.
        zyx: [usize; 3],
        /// What is wrong.
        why: &'static str,
    },
    /// A box too large for the memory.
    #[error("cannot allocate a box of {} voxels ({}×{}×{}); give smaller dims", zyx[0] * zyx[1] * zyx[2], zyx[0], zyx[1], zyx[2])]
    TooLarge {
        /// `[nz, ny, nx]` asked for.
        zyx: [usize; 3],
    },
    /// Random sequential addition of non-overlapping spheres jammed before the target.
    #[error(
        "non-overlapping pack jammed at solid fraction {reached:.3} (target {target:.3}): random sequential addition cannot exceed ≈ 0.38; use --overlapping or a higher porosity"
    )]
    Jammed {
        /// Solid fraction reached.
        reached: f64,
        /// Solid fraction asked for.
        target: f64,
    },
    /// Blobs whose Gaussian filter would be wider than the box.
    #[error(
        "blobiness {blobiness:e} gives σ = {sigma:.4e} voxels, wider than the box ({widest} voxels): give blobiness ≥ {least:.4e}"
    )]
    BlobsWiderThanBox {
        /// Blobiness asked for.
        blobiness: f64,
        /// The filter's σ (voxels).
        sigma: f64,
        /// The box's largest extent (voxels).
        widest: usize,
        /// The smallest blobiness that fits.
        least: f64,
    },
    /// A lattice with no cell, cells of one voxel, or (cylinders) no length.
    #[error("a {lattice} needs at least 1 cell of at least 2 voxels and a length ≥ 1, got {cells} cells of {cell_voxels} voxels, length {length}")]
    TooSmallLattice {
        /// "sphere array" or "cylinder array".
        lattice: &'static str,
        /// Cells per side.
        cells: usize,
        /// Voxels per cell.
        cell_voxels: usize,
        /// Length along the cylinders (the box extent for spheres).
        length: usize,
    },
    /// Cylinders of an array that would overlap.
    #[error("solid fraction {solid_fraction} out of range: cylinders of radius {radius:.3} overlap (touching at radius {touching:.3})")]
    CylindersOverlap {
        /// Solid fraction asked for.
        solid_fraction: f64,
        /// The cylinders' radius (voxels).
        radius: f64,
        /// The radius at which neighbours touch (voxels).
        touching: f64,
    },
    /// A tube that leaves no solid wall all round.
    #[error(
        "tube of radius {radius} centred at ({}, {}) does not fit inside the {}×{} cross-section (needs a solid wall all round)",
        centre[0], centre[1], section[0], section[1]
    )]
    TubeDoesNotFit {
        /// Radius (voxels).
        radius: f64,
        /// Centre in the cross-section (voxels).
        centre: [f64; 2],
        /// Cross-section extents (voxels).
        section: [usize; 2],
    },
    /// A square duct that leaves no solid wall all round.
    #[error(
        "square duct of side {side} needs a cross-section of at least {need}×{need} voxels, got {}×{}",
        section[0],
        section[1],
        need = side + 2
    )]
    DuctDoesNotFit {
        /// Side (voxels).
        side: usize,
        /// Cross-section extents (voxels).
        section: [usize; 2],
    },
    /// Plates whose gap and period do not tile the box.
    #[error("plates need 0 < gap < period and the extent along {normal} ({extent}) a multiple of the period; got gap {gap}, period {period}")]
    PlatesDoNotTile {
        /// The plates' normal.
        normal: Axis,
        /// The box extent along it (voxels).
        extent: usize,
        /// Gap (voxels).
        gap: usize,
        /// Period (voxels).
        period: usize,
    },
}

/// `Ok` when `value` lies in `range`.
pub(crate) fn require(parameter: &'static str, value: f64, range: Range) -> Result<(), GenerateError> {
    if range.contains(value) {
        Ok(())
    } else {
        Err(GenerateError::OutOfRange { parameter, value, range })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_out_of_range_parameter_names_itself_and_its_range() {
        let e = require("blobiness", -1.0, Range::Positive).unwrap_err();
        assert_eq!(e.to_string(), "blobiness must be finite and > 0, got -1");
    }
}
