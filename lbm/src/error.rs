//! Errors of the lattice Boltzmann crate.

/// Why a lattice Boltzmann run could not produce a permeability.
#[derive(Debug, thiserror::Error)]
pub enum LbmError {
    /// The image has no pore voxel.
    #[error("the image has no pore voxels (all solid): there is no pore space to flow through")]
    AllSolid,
    /// The image has no solid voxel and the lateral faces are mirrors: nothing resists the flow.
    #[error("the image has no solid voxels: between free-slip mirror faces nothing resists the flow and k is unbounded; use no-slip lateral walls (lateral = wall) for the permeability of a duct of the image's section")]
    NoSolid,
    /// A parameter is out of its range.
    #[error("invalid lattice Boltzmann parameter: {name} must be {must}, got {value}")]
    InvalidParameter {
        /// Which parameter (`tau`, `the magic parameter`, ...).
        name: &'static str,
        /// Its range, in words.
        must: String,
        /// What it was.
        value: f64,
    },
    /// The convergence checks do not fit the step limit.
    #[error("invalid lattice Boltzmann parameter: need check_every ≥ 1 and max_steps ≥ check_every, got {check_every} and {max_steps}")]
    InvalidCheckInterval {
        /// Steps between convergence checks.
        check_every: usize,
        /// Step limit.
        max_steps: usize,
    },
    /// The lattice is too large for 32-bit streaming indices.
    #[error("{nodes} fluid nodes (pore voxels plus buffer layers) need more than 2³² streaming indices; crop or coarsen the image, or use fewer buffer layers")]
    TooLarge {
        /// Fluid nodes of the lattice.
        nodes: usize,
    },
    /// The levels of a refinement study are not strictly increasing within 1 ..= 8.
    #[error("refinement levels {levels:?}: a study needs one or more strictly increasing levels of 1 to 8 nodes per voxel edge")]
    InvalidRefinement {
        /// The levels asked for.
        levels: Vec<usize>,
    },
    /// The image refined to `nodes_per_voxel` lattice nodes per voxel edge does not fit in memory.
    #[error("the lattice of {dims} × {nodes_per_voxel}³ nodes does not fit in memory")]
    RefinedTooLarge {
        /// Lattice nodes per voxel edge asked for.
        nodes_per_voxel: usize,
        /// The image's shape (voxels).
        dims: poresph_network::grid::Dims,
    },
    /// A population became NaN or infinite.
    #[error("the run diverged at step {step} (non-finite populations); lower the body force or raise tau")]
    Diverged {
        /// Time step at which the check found it.
        step: usize,
    },
}
