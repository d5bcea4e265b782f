//! Scenes: what is simulated, before any particle moves.
//!
//! Stages, each a plain value passed to the next:
//! [`spec`] (what the user wrote) → [`layout`]: [`domain`] (the box and its periodic axes) + [`geometry`] (where the solid is) →
//! [`seeding`] (fluid and wall particles on a lattice; [`solid_seed`] the elastic solid where a
//! scene has one) → the solver; [`poresph_analytic`] gives the
//! analytic or published permeability the run is scored against.

pub mod bench;
pub mod cases;
pub mod geometry;
pub mod layout;
pub mod outcome;
pub mod seeding;
pub mod simulate;
pub mod solid_seed;
pub mod spec;

pub use geometry::{Occupancy, PoreSpace};
pub use layout::{layout, Layout, Reference, SceneError};
pub use outcome::RunOutcome;
pub use seeding::{seed, SeedError, Seeding};
pub use simulate::{prepare, sim_config, Prepared};
pub use solid_seed::{seed_solid, SolidCounts, SolidSeeding};
pub use spec::{FieldError, SceneSpec};
