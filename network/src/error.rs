//! Errors of the network crate.

use crate::grid::Axis;
use crate::solve::SolveFailure;

/// Why nothing flows through a sample along an axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NoFlowPath {
    /// The image (or crop) has no pore voxel.
    #[error("the image has no pore space")]
    NoPoreSpace,
    /// No 26-connected pore component touches both faces normal to the axis.
    #[error("none of the {pore_voxels} pore voxels is in a 26-connected component spanning the {axis} axis")]
    NoSpanningComponent {
        /// Flow axis.
        axis: Axis,
        /// Pore voxels in the image.
        pore_voxels: u64,
    },
    /// No cluster of network pores joins the two faces (components may still span through
    /// edge or corner contacts, which carry no flow).
    #[error(
        "no cluster of pores connects the {axis}- face to the {axis}+ face ({clusters} clusters, none spanning; \
         pore voxels that meet only at an edge or a corner carry no flow)"
    )]
    NoSpanningCluster {
        /// Flow axis.
        axis: Axis,
        /// Pore clusters of the network.
        clusters: usize,
    },
}

/// Written to JSON reports as its sentence.
impl serde::Serialize for NoFlowPath {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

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
        reason: NoFlowPath,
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
    /// No flow crosses the sample between the two faces at the given drop.
    #[error("transport: no flow through the {axis} faces at a drop of {pressure_drop_pa:.4e} Pa")]
    NoThroughFlow {
        /// Flow axis.
        axis: Axis,
        /// Pressure drop across the sample (Pa).
        pressure_drop_pa: f64,
    },
    /// Nothing enters through the inlet face (no advective or diffusive transfer from it).
    #[error("transport: no flow enters through the inlet face")]
    NoInflow,
    /// Nothing leaves through the outlet face.
    #[error("transport: no flow leaves through the outlet face (outflow {outflow_m3_s:e} m³/s)")]
    NoOutflow {
        /// Volumetric flow out (m³/s).
        outflow_m3_s: f64,
    },
    /// faer's sparse LU of the implicit step's matrix failed.
    #[error("transport: sparse LU of the implicit step failed: {message}")]
    SparseLu {
        /// faer's report.
        message: String,
    },
}
