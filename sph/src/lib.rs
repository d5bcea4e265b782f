//! Weakly compressible SPH for low-Reynolds flow through porous geometry.
//!
//! The crate knows nothing of CT files: geometry arrives as an occupancy function or a voxel
//! mask from the caller.
#![warn(missing_docs)]
pub mod scene;
