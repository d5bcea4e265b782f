//! Errors of the elastic solid: bad material or particles (before a run) and a solid that cannot
//! be stepped (sub-step budget) or blew up (during one).

/// Everything that can go wrong in [`crate::solid`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SolidError {
    /// Young's modulus not finite and > 0.
    #[error("invalid solid material: Young's modulus must be finite and > 0 Pa, got {pa}")]
    YoungsModulus {
        /// The modulus given (Pa).
        pa: f64,
    },
    /// Poisson's ratio outside (−1, 0.5).
    #[error("invalid solid material: Poisson's ratio must be in (−1, 0.5) (0.5 is incompressible: infinite wave speed), got {nu}")]
    PoissonRatio {
        /// The ratio given.
        nu: f64,
    },
    /// A solid configuration field ([`super::SolidConfig`]) is out of range.
    /// Its message carries the field's own, so it is not also the error's `source`.
    #[error("invalid solid config field {0}")]
    Config(crate::problem::ConfigError),
    /// No solid particle was given.
    #[error("invalid solid particles: no solid particles")]
    NoParticles,
    /// A per-particle array (or the load) of the wrong length.
    #[error("invalid solid particles: {values} {what} values for {particles} particles")]
    Lengths {
        /// "density", "volume", "load", ...
        what: &'static str,
        /// Values given.
        values: usize,
        /// Particles.
        particles: usize,
    },
    /// A per-particle value that is not finite (or, for density and volume, not > 0).
    #[error("invalid solid particles: {what} of particle {particle} is {value:?}, must be {must}")]
    BadValue {
        /// "position (m)", "velocity (m/s)", "density (kg/m³)", "volume (m³)" or "load (N)".
        what: &'static str,
        /// Input-order index of the particle.
        particle: usize,
        /// Its components (one for a scalar).
        value: Vec<f64>,
        /// What it must be.
        must: crate::problem::Requirement,
    },
    /// Two particles at the same reference position.
    #[error("invalid solid particles: solid particles {first} and {second} coincide at {position:?}")]
    Coincide {
        /// Input-order index of the first.
        first: usize,
        /// Input-order index of the second.
        second: usize,
        /// Their position (m).
        position: Vec<f64>,
    },
    /// A particle's reference neighbourhood does not span D dimensions (a grain one particle
    /// thick, a lone particle): its kernel-gradient correction matrix is singular, so its
    /// deformation gradient is undefined.
    #[error(
        "solid particle {particle} (grain {grain}) has {neighbours} reference neighbours that do not span \
         {dimension}-D (correction matrix condition number {condition:.3e}, limit {limit:.0e}): the grain is \
         too thin for an elastic SPH solid at this spacing; make it rigid or refine"
    )]
    ThinGrain {
        /// Input-order index of the particle.
        particle: usize,
        /// Its grain.
        grain: u32,
        /// Bonded neighbours within the kernel support.
        neighbours: usize,
        /// Spatial dimension.
        dimension: usize,
        /// ‖M‖_F ‖M⁻¹‖_F of the correction matrix M (∞ when singular).
        condition: f64,
        /// The largest accepted.
        limit: f64,
    },
    /// Sub-cycling the solid inside one fluid step would take more sub-steps than allowed.
    #[error(
        "the elastic solid needs {needed} sub-steps of {solid_dt:.3e} s per fluid step of {fluid_dt:.3e} s \
         (limit {limit}; P-wave speed {wave_speed:.4e} m/s): the solid is too stiff for this fluid step; \
         treat it as rigid or raise solid.max_substeps"
    )]
    TooManySubsteps {
        /// Sub-steps one fluid step would need.
        needed: u64,
        /// The limit ([`super::SolidConfig::max_substeps`]).
        limit: u64,
        /// Stable solid step (s).
        solid_dt: f64,
        /// Fluid step (s).
        fluid_dt: f64,
        /// Solid P-wave speed (m/s).
        wave_speed: f64,
    },
    /// A solid particle's position or velocity went non-finite, or its deformation gradient
    /// inverted (det F ≤ 0).
    #[error("elastic solid blew up at t = {time:.6e} s: {what} of solid particle {particle} is {value:e}")]
    BlowUp {
        /// Simulated time (s).
        time: f64,
        /// Input-order index of the particle.
        particle: usize,
        /// "position (m)", "velocity (m/s)" or "det F".
        what: &'static str,
        /// The value.
        value: f64,
    },
}

impl From<crate::problem::ConfigError> for SolidError {
    fn from(e: crate::problem::ConfigError) -> Self {
        SolidError::Config(e)
    }
}
