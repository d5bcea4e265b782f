//! SPH on a segmented image, prepared and checked by the pore network.
//!
//! Stages, each a plain value passed on ([`run::run_image`] runs them in order):
//! [`crop`] (the sub-volume) → [`fluid`] (which pore voxels carry the flow) →
//! [`network_flow`] (the network on the same voxels and boundary conditions) → [`driving`]
//! (body force, peak velocity and lengths chosen from it) → [`scene`] (particles on a K³
//! sub-lattice per voxel, mirror-periodic along the flow, symmetry planes laterally) →
//! [`initial_field`] (the network's flow mapped onto the particles, sampled by
//! [`cell_velocity`], and [`initial_density`]: its pressure put into their density; or
//! [`ladder`]: a coarse stage's steady field) → [`solid`] (rigid, or an
//! elastic solid coupled to the fluid, chosen from the expected strain) → the solver
//! ([`deformation_k`]: with an elastic solid, optionally k re-measured against it frozen) →
//! [`voxel_field`] (the particles' steady flow on the voxels) and [`particle_flux`] (their
//! flows between the network's pores, step by step) → [`throat_check`] (throat by throat
//! against the network) and [`advisor`] (is K enough for the throats that carry the flow);
//! [`seed_cost`] adds up the stages' steps beside the same run from rest.

pub mod advisor;
pub mod cell_velocity;
pub mod crop;
pub mod deformation_k;
pub mod driving;
pub mod fluid;
pub mod initial_density;
pub mod initial_field;
pub mod ladder;
pub mod network_flow;
pub mod particle_flux;
pub mod run;
pub mod scene;
pub mod seed_cost;
pub mod solid;
pub mod throat_check;
pub mod voxel_field;

pub use run::{run_image, ImageRun, ImageRunError, ImageRunOutput, ImageRunParams, Progress, Seed, WallModel};
