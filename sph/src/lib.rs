//! Weakly compressible SPH for low-Reynolds flow through porous geometry.
//!
//! The crate knows nothing of CT files: geometry arrives as an occupancy function or a voxel
//! mask from the caller.
#![warn(missing_docs)]
// Component loops `for k in 0..D` over several [f64; D] at once read like the formulas.
#![allow(clippy::needless_range_loop)]
//!
//! # Pipeline
//! Particles (fluid positions + optional [`WallParticles`]) and a [`SimConfig`] go into
//! [`Simulation::new`]; [`Simulation::step`] / [`Simulation::run`] advance them with weakly
//! compressible SPH (summation density, symmetric pressure force, Morris viscosity, Adami 2012
//! walls, kick–drift–kick with an adaptive time step and an automatic Morris sound speed) and
//! return [`StepStats`] / [`RunSummary`] (mean and superficial velocity, Darcy permeability).
//!
//! ```no_run
//! use poresph_sph::{SimConfig, Simulation, StopRule, Domain};
//! let dx = 1e-5;
//! let cfg = SimConfig {
//!     dx,
//!     body_force: Some(vec![1e-3, 0.0]),
//!     domain: Some(Domain { min: vec![0.0, 0.0], max: vec![20.0 * dx, 20.0 * dx], periodic: vec![true, true] }),
//!     ..Default::default()
//! };
//! let fluid: Vec<[f64; 2]> = (0..400).map(|i| [((i % 20) as f64 + 0.5) * dx, ((i / 20) as f64 + 0.5) * dx]).collect();
//! let mut sim = Simulation::<2>::new(cfg, fluid, None)?;
//! let summary = sim.run(StopRule { max_steps: Some(100), ..Default::default() }, |_| {})?;
//! println!("k = {:?} m²", summary.permeability);
//! # Ok::<(), poresph_sph::SphError>(())
//! ```

pub mod bench;
pub mod cells;
pub mod config;
mod density;
mod domain;
pub mod error;
mod forces;
pub mod kernel;
pub mod monitor;
pub mod morton;
pub mod neighbours;
mod particles;
pub mod problem;
pub mod scene;
pub mod simulation;
pub mod solid;
pub mod solute;
pub mod sound_speed;
pub mod space;
pub mod steady;
pub mod timestep;
pub mod wall_surface;
mod walls;

pub use config::{Cfl, SimConfig, SoundSpeed, SteadyRule, StopRule, ViscosityModel};
pub use domain::Domain;
pub use error::{Quantity, SphError};
pub use kernel::{Kernel, KernelKind};
pub use monitor::{DtLimit, RunSummary, StepStats};
pub use particles::WallParticles;
pub use problem::{ConfigError, ConfigProblem, PeriodicUse, Requirement};
pub use simulation::Simulation;
pub use solid::{ElasticMaterial, ElasticSolid, SolidConfig, SolidParticles, SolidSetup};
pub use solute::{Injection, InletBoundary, Solute, SoluteConfig};
pub use steady::{Scatter, StatisticalRule, SteadyCriterion};
pub use wall_surface::WallSurface;
