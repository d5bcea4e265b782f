//! Voxel grids, connected-component labeling of the pore and solid phases, pore-network
//! extraction and the Darcy solve.
//!
//! Data flows one way: a segmented [`Grid<bool>`](grid::Grid) (`true` = pore) becomes
//! [`Labels`](labeling::Labels), then a pore network, then a per-axis permeability.
//! The crate knows nothing of file formats; `poresph` (the root crate) reads CT volumes
//! and segments them.
//!
//! Network pipeline: [`distance_transform`](distance_transform::distance_transform) →
//! [`watershed`](watershed::watershed) → [`extract`](extract::extract) →
//! [`permeability`](permeability::permeability) (which trims, assembles with
//! [`conductance`] and solves with [`solve`]); then, for a tracer,
//! [`transport`](transport::transport) (advection–diffusion between pores, breakthrough).
#![warn(missing_docs)]
// Loops `for k in 0..3` over several per-axis arrays at once read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod classify;
pub mod conductance;
pub mod direct_check;
pub mod distance_transform;
pub mod error;
pub mod extract;
pub mod face_split;
pub mod gaussian;
pub mod grid;
mod huge_pages;
pub mod labeling;
mod lines;
pub mod permeability;
pub mod pipeline;
pub mod point_flux;
pub mod solve;
pub mod transport;
pub mod trim;
pub mod validity;
pub mod voxel_conduction;
pub mod watershed;
pub mod weak_flux;
