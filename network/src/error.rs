//! Errors of the network crate.

use crate::grid::Axis;
use crate::solve::SolveFailure;

/// Why extraction or a solve could not produce a result.
#[derive(Debug, thiserror::Error)]
pub enum NetworkError {
    /// The image has no pore voxel.
    #[error("the image has no pore voxels (all solid): there is no pore space to extract")]
    AllSolid,
    /// Voxel size not positive and finite.
    #[error("voxel size must be a positive length in metres, got {0}")]
    InvalidVoxelSize(f64),
    /// Viscosity not positive and finite.
    #[error("viscosity must be a positive value in Pa·s, got {0}")]
    InvalidViscosity(f64),
    /// The linear solve failed or did not balance.
    #[error("flow solve along {axis} failed: {reason}")]
    Solve {
        /// Flow axis.
        axis: Axis,
        /// What went wrong.
        reason: SolveFailure,
    },
    /// The flow axis has no spanning pore cluster.
    #[error("the {axis} axis does not percolate: {reason}")]
    NotPercolating {
        /// Flow axis.
        axis: Axis,
        /// Why.
        reason: String,
    },
    /// A physical or numerical input out of range.
    #[error("{name} must be {must}, got {value}")]
    InvalidParameter {
        /// Which input.
        name: &'static str,
        /// What it must be.
        must: &'static str,
        /// What it was.
        value: f64,
    },
    /// The transport solve could not run.
    #[error("transport: {0}")]
    Transport(String),
}
