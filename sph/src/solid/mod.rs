//! Elastic solid: total-Lagrangian SPH with the Bonet–Lok kernel-gradient correction,
//! St Venant–Kirchhoff stress, hourglass control and sub-cycled time stepping.
//!
//! Stages, each a file:
//! [`particles`] (reference positions by grain, density, volume, clamps) and
//! [`material`] (E, ν; stresses, energy) → [`reference`] (bonds and corrections, once) →
//! per evaluation [`deformation`] (F, Green strain, stress) → [`forces`] (f = −∂U/∂x) +
//! [`hourglass`] → [`body`] (the velocity-Verlet sub-step and the sub-cycled advance).
//! [`choice`] decides rigid or elastic for a scene; [`grains`] reports per grain.
//!
//! A rigid solid has none of this: it is the fluid's fixed wall particles, and no solid array
//! exists. An elastic one enters the fluid step only when a scene has it
//! ([`crate::Simulation::with_solid`]): its particles are walls whose velocity is the solid's
//! (Adami 2012 walls take wall velocities), and the fluid's force on them is their reaction.
//!
//! References: Bonet & Lok 1999 (CMAME 180, "Variational and momentum preservation aspects of
//! SPH formulations"); Ganzenmüller 2015 (CMAME 286, hourglass control); Bonet & Wood,
//! *Nonlinear Continuum Mechanics* (St Venant–Kirchhoff).

pub mod bench;
pub mod body;
pub mod choice;
pub mod config;
pub(crate) mod deformation;
pub mod error;
pub(crate) mod forces;
pub mod grains;
pub(crate) mod hourglass;
pub mod material;
pub mod particles;
pub(crate) mod reference;

pub use body::{ElasticSolid, SolidSetup};
pub use choice::{choose_model, ChoiceReason, ModelChoice, ModelRequest, SolidModel};
pub use config::{Bonds, SolidConfig};
pub use error::SolidError;
pub use grains::{grain_report, GrainReport, PressureBasis};
pub use material::{ElasticMaterial, Material, QUARTZ, QUARTZ_DENSITY};
pub use particles::SolidParticles;

#[cfg(test)]
mod tests;
