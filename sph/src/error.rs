//! Errors of the SPH solver: bad configuration or input (before a run) and blow-up (during one).

use crate::problem::{ConfigError, ConfigProblem};
use std::fmt;

/// A per-particle quantity that went non-finite or out of bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Position (m).
    Position,
    /// Velocity (m/s).
    Velocity,
    /// Acceleration (m/s²).
    Acceleration,
    /// Density (kg/m³).
    Density,
    /// Relative density deviation |ρ − ρ0|/ρ0 (dimensionless).
    DensityDeviation,
    /// Pressure (Pa).
    Pressure,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Quantity::Position => "position (m)",
            Quantity::Velocity => "velocity (m/s)",
            Quantity::Acceleration => "acceleration (m/s²)",
            Quantity::Density => "density (kg/m³)",
            Quantity::DensityDeviation => "relative density deviation |ρ−ρ0|/ρ0",
            Quantity::Pressure => "pressure (Pa)",
        };
        f.write_str(s)
    }
}

/// Everything that can go wrong in `poresph-sph`.
#[derive(Debug, thiserror::Error)]
pub enum SphError {
    /// A configuration field is out of range (NaN, non-positive, wrong length, ...).
    /// Its message carries the field's own, so it is not also the error's `source`: a chain
    /// printed with `{:#}` names the problem once.
    #[error("invalid SPH config field {0}")]
    Config(ConfigError),
    /// No fluid particle was given.
    #[error("invalid SPH particle input: no fluid particles")]
    NoFluid,
    /// Per-particle arrays of different lengths.
    #[error("invalid SPH particle input: {values} {kind} velocities for {particles} {kind} particles")]
    LengthMismatch {
        /// "fluid" or "wall".
        kind: &'static str,
        /// Velocities given.
        values: usize,
        /// Particles given.
        particles: usize,
    },
    /// A position or velocity component is NaN or infinite.
    #[error("invalid SPH particle input: {what} {index} is not finite: {value:?}")]
    NotFinite {
        /// "fluid position", "wall velocity", ...
        what: &'static str,
        /// Index of the particle in its input array.
        index: usize,
        /// Its components.
        value: Vec<f64>,
    },
    /// The initial density of a fluid particle is beyond the run's density error limit.
    #[error(
        "invalid SPH particle input: initial density at fluid particle {particle} is {ratio:.3} × ρ0 (limit ±{:.0} %): particles overlap, or dx = {dx_m:e} m does not match the seeding spacing",
        limit * 100.0
    )]
    InitialDensity {
        /// Input index of the particle.
        particle: usize,
        /// Its density over ρ0.
        ratio: f64,
        /// The limit on |ρ − ρ0|/ρ0 (`SimConfig::density_error`).
        limit: f64,
        /// The configured particle spacing (m).
        dx_m: f64,
    },
    /// The initial concentration of a fluid particle is NaN or infinite.
    #[error(
        "invalid SPH particle input: initial concentration of fluid particle {particle} at {position:?} is {value}"
    )]
    InitialConcentration {
        /// Input index of the particle.
        particle: usize,
        /// Its position (m).
        position: Vec<f64>,
        /// The concentration given.
        value: f64,
    },
    /// Tracer paths were asked for but no fluid particle moves downstream.
    #[error("invalid SPH particle input: no fluid particle moves downstream along axis {axis}: no tracer paths can start (is the flow developed?)")]
    NoTracerPaths {
        /// The flow axis (0 = x).
        axis: usize,
    },
    /// The run blew up: a field went non-finite or beyond its safety bound.
    #[error(
        "SPH blow-up at step {step} (t = {time:.6e} s): {quantity} of {kind} particle {particle} is {value:e}{hint}"
    )]
    BlowUp {
        /// Step number (1 = first step; 0 = initial state).
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// Original (input-order) index of the particle.
        particle: usize,
        /// "fluid" or "wall".
        kind: &'static str,
        /// The offending quantity.
        quantity: Quantity,
        /// Its value.
        value: f64,
        /// A hint at the cause, empty or starting with "; ".
        hint: String,
    },
    /// The elastic solid refused its input or blew up.
    #[error(transparent)]
    Solid(#[from] crate::solid::SolidError),
}

impl SphError {
    pub(crate) fn config(field: &'static str, problem: ConfigProblem) -> Self {
        SphError::Config(ConfigError::new(field, problem))
    }
}

impl From<ConfigError> for SphError {
    fn from(e: ConfigError) -> Self {
        SphError::Config(e)
    }
}
