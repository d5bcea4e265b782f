//! A passive solute carried by the fluid particles: advection is the particles' own motion,
//! molecular diffusion the Cleary–Monaghan operator between fluid particles, completed at walls
//! by a zero-gradient mirror that passes no solute into them ([`diffusion`](self)). Added to a running [`crate::Simulation`] with
//! [`crate::Simulation::add_solute`]; absent (no arrays, no stage) otherwise.
//!
//! Inputs: D_m, the inlet (the periodic face of the flow axis, step or pulse injection, flux or
//! reservoir boundary, [`SoluteConfig`]), the initial concentration. Outputs: C/C0 per
//! particle, the outlet record ([`OutletSample`]: flux-weighted concentration per interval, the
//! breakthrough), tracer paths ([`TracerPath`]) and plume moments ([`plume_moments`]). The
//! analysis of the breakthrough (moments, D_L, files) is the caller's.
//!
//! The diffusive time-step limit, dt ≤ C_d w²/D_m ([`DIFFUSIVE_CFL`]), joins the flow's limits
//! and is reported as [`crate::DtLimit::Diffusive`] when it binds.

pub mod bench;
pub mod cases;
pub mod config;
pub(crate) mod diffusion;
pub mod moments;
pub mod outlet;
pub mod paths;
pub mod stage;
mod state;

pub use config::{Injection, InjectionParseError, InletBoundary, SoluteConfig, DIFFUSIVE_CFL};
pub use moments::{plume_moments, PlumeMoments};
pub use outlet::OutletSample;
pub use paths::TracerPath;
pub use stage::{SoluteSpec, SoluteStage, StageError};
pub use state::Solute;
