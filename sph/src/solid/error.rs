//! Errors of the elastic solid: bad material or particles (before a run) and a solid that cannot
//! be stepped (sub-step budget) or blew up (during one).

/// Everything that can go wrong in [`crate::solid`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SolidError {
    /// E or ν out of range.
    #[error("invalid solid material: {0}")]
    Material(String),
    /// A solid configuration field is out of range.
    #[error("invalid solid config field `{field}`: {reason}")]
    Config {
        /// The [`super::SolidConfig`] field at fault.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The particle arrays are inconsistent (lengths, non-finite or non-positive values).
    #[error("invalid solid particles: {0}")]
    Input(String),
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
