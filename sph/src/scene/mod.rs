//! Scenes: what is simulated, before any particle moves.
//!
//! Stages, each a plain value passed to the next:
//! [`domain`] (the box and its periodic axes) + [`geometry`] (where the solid is) →
//! [`seeding`] (fluid and wall particles on a lattice) → the solver; [`reference`] gives the
//! analytic or published permeability the run is scored against.

pub mod domain;
pub mod geometry;
pub mod reference;
pub mod seeding;

pub use domain::Domain;
pub use geometry::{Occupancy, PoreSpace};
pub use seeding::{seed, SeedError, Seeding};
