//! Direct voxel Stokes reference: the permeability of a segmented image by the D3Q19
//! two-relaxation-time lattice Boltzmann method, one lattice node per pore voxel.
//!
//! This is the yardstick a pore network is checked against on samples with no exact answer
//! (random blobs, rock images): it resolves the Stokes flow in every voxel instead of
//! lumping pores and throats, at a few hundred times the network's cost.
//! [`domain`] turns the image into a lattice with its boundaries and links; `stream` (private:
//! its in-place update is only sound on a lattice [`domain`] built) holds the one population
//! array and streams it in place by the AA pattern; [`solver`] collides, runs to a steady
//! state and reports k; [`inlet`] holds the faces normal to the flow (reservoirs or the
//! mirror-periodic period) and the stopping rules; [`convergence`] extrapolates k from solves
//! on several lattices and [`study`] runs them (the refinement study).
#![warn(missing_docs)]
// Loops `for k in 0..3` over several per-axis arrays at once read like the formulas.
#![allow(clippy::needless_range_loop)]

pub mod convergence;
pub mod domain;
pub mod error;
pub mod inlet;
pub mod lattice;
pub mod solver;
mod stream;
pub mod study;

pub use domain::Lateral;
pub use error::LbmError;
pub use inlet::{Inlet, Stop};
pub use solver::{permeability, LbmParams, LbmResult, Progress};
pub use study::{refinement_study, AxisStudy, Level, StudyEvent, StudyGap};
