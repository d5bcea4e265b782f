//! A configuration field and what is wrong with it, typed: [`ConfigError`], carried by
//! [`crate::SphError::Config`] and [`crate::solid::SolidError::Config`], and the checks that
//! produce it.

use crate::kernel::KernelKind;
use std::fmt;

/// What a scalar configuration value must be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Requirement {
    /// Finite.
    Finite,
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// At least 1 (a count).
    AtLeastOne,
    /// An even count of at least 4.
    EvenAtLeastFour,
}

impl Requirement {
    /// Whether `value` meets the requirement (NaN never does).
    pub fn holds(self, value: f64) -> bool {
        match self {
            Requirement::Finite => value.is_finite(),
            Requirement::Positive => value.is_finite() && value > 0.0,
            Requirement::NonNegative => value.is_finite() && value >= 0.0,
            Requirement::AtLeastOne => value >= 1.0,
            Requirement::EvenAtLeastFour => value >= 4.0 && value % 2.0 == 0.0,
        }
    }
}

impl fmt::Display for Requirement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Requirement::Finite => "finite",
            Requirement::Positive => "finite and > 0",
            Requirement::NonNegative => "finite and ≥ 0",
            Requirement::AtLeastOne => "≥ 1",
            Requirement::EvenAtLeastFour => "an even count ≥ 4",
        })
    }
}

/// What needs a periodic flow axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeriodicUse {
    /// A solute inlet: the periodic face is the inlet and the outlet.
    Inlet,
    /// Tracer paths: they run from the inlet face to the outlet face.
    TracerPaths,
}

/// What is wrong with a configuration field.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigProblem {
    /// A scalar breaks its requirement.
    #[error("must be {must}, got {value}")]
    OutOfRange {
        /// The value given (a count converted to f64).
        value: f64,
        /// What it must be.
        must: Requirement,
    },
    /// A vector with the wrong number of components.
    #[error("needs {expected} components, got {got}")]
    Components {
        /// The run's dimension.
        expected: usize,
        /// Components given.
        got: usize,
    },
    /// A vector component is NaN or infinite.
    #[error("component {component} is {value}, not finite")]
    NotFinite {
        /// Index of the component.
        component: usize,
        /// Its value.
        value: f64,
    },
    /// A box whose max does not exceed its min on some axis.
    #[error("max must exceed min on every axis")]
    EmptyBox,
    /// A periodic axis too short for the kernel: a particle would meet its own image.
    #[error("periodic axis {axis} is {length_m:.4e} m long, shorter than two kernel supports (2 × {support_m:.4e} m)")]
    PeriodicTooShort {
        /// The axis (0 = x).
        axis: usize,
        /// Its length (m).
        length_m: f64,
        /// The kernel support radius (m).
        support_m: f64,
    },
    /// SPH runs in two or three dimensions.
    #[error("SPH runs in 2-D or 3-D, not {dim}-D")]
    Dimension {
        /// The dimension asked for.
        dim: usize,
    },
    /// A kernel length whose support spans at most one particle spacing (no neighbours) or more
    /// than [`crate::kernel::MAX_SUPPORT_OVER_DX`].
    #[error(
        "{h_over_dx} gives the {kernel:?} kernel a support of {support:.3} particle spacings; it must be in (1, {max}], i.e. h/Δx in ({:.3}, {:.3}]",
        1.0 / kernel.support_factor(),
        max / kernel.support_factor()
    )]
    KernelSupport {
        /// The kernel.
        kernel: KernelKind,
        /// h/Δx given.
        h_over_dx: f64,
        /// Its support in particle spacings.
        support: f64,
        /// The largest support accepted, in particle spacings.
        max: f64,
    },
    /// An axis index beyond the run's dimension.
    #[error("is {axis}, but the run is {dim}-D")]
    AxisBeyondDimension {
        /// The axis given.
        axis: usize,
        /// The run's dimension.
        dim: usize,
    },
    /// Something that needs the flow axis periodic on a run where it is not.
    #[error("{} needs the flow axis {axis} periodic", match use_ {
        PeriodicUse::Inlet => "an inlet (its face is the inlet and the outlet)",
        PeriodicUse::TracerPaths => "tracer paths (they run from the inlet face to the outlet face)",
    })]
    NotPeriodic {
        /// The flow axis.
        axis: usize,
        /// What needs it periodic.
        use_: PeriodicUse,
    },
    /// A stop rule with no rule at all.
    #[error("no stopping rule: give end_time, max_steps or steady")]
    NoStopRule,
    /// The automatic sound speed has no length to work with.
    #[error("cannot estimate a reference length: give one")]
    NoReferenceLength,
    /// The automatic sound speed overflows.
    #[error(
        "the flow scales overflow (body force {force:e} m/s², ν = {nu:e} m²/s, L = {length_m:e} m give U = fL²/(8ν) = {velocity:e} m/s): no finite sound speed; check the body force, viscosity, density and lengths"
    )]
    FlowScalesOverflow {
        /// Body force per unit mass (m/s²).
        force: f64,
        /// Kinematic viscosity (m²/s).
        nu: f64,
        /// Reference length (m).
        length_m: f64,
        /// Reference velocity (m/s).
        velocity: f64,
    },
    /// The automatic sound speed finds neither a velocity nor a force.
    #[error(
        "automatic choice found no velocity or force scale (no body force, fluid and walls at rest); give sound_speed.reference_velocity or a fixed sound speed"
    )]
    NoFlowScale,
}

/// A configuration field and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{field}`: {problem}")]
pub struct ConfigError {
    /// The field (dotted for nested ones, e.g. `stop.end_time`), or the derived quantity, at fault.
    pub field: &'static str,
    /// What is wrong with it.
    pub problem: ConfigProblem,
}

impl ConfigError {
    /// The error for `field`.
    pub fn new(field: &'static str, problem: ConfigProblem) -> Self {
        ConfigError { field, problem }
    }
}

/// `Ok` when `value` of `field` meets `must`.
pub(crate) fn require(field: &'static str, value: f64, must: Requirement) -> Result<(), ConfigError> {
    if must.holds(value) {
        Ok(())
    } else {
        Err(ConfigError::new(field, ConfigProblem::OutOfRange { value, must }))
    }
}

/// `Ok` when the vector `field` has `dim` finite components.
pub(crate) fn finite_vector(field: &'static str, v: &[f64], dim: usize) -> Result<(), ConfigError> {
    let problem = if v.len() != dim {
        ConfigProblem::Components { expected: dim, got: v.len() }
    } else {
        match v.iter().position(|x| !x.is_finite()) {
            Some(component) => ConfigProblem::NotFinite { component, value: v[component] },
            None => return Ok(()),
        }
    };
    Err(ConfigError::new(field, problem))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn requirements_refuse_nan_and_their_boundary() {
        assert!(!Requirement::Positive.holds(0.0) && !Requirement::Positive.holds(f64::NAN));
        assert!(Requirement::NonNegative.holds(0.0) && !Requirement::NonNegative.holds(f64::INFINITY));
        assert!(!Requirement::AtLeastOne.holds(0.0) && Requirement::AtLeastOne.holds(1.0));
        let e = finite_vector("g", &[1.0, f64::NAN], 2).unwrap_err();
        assert!(matches!(e.problem, ConfigProblem::NotFinite { component: 1, .. }), "{e}");
        assert_eq!(
            finite_vector("g", &[1.0], 2),
            Err(ConfigError::new("g", ConfigProblem::Components { expected: 2, got: 1 }))
        );
        assert_eq!(
            require("dx", -1.0, Requirement::Positive).unwrap_err().to_string(),
            "`dx`: must be finite and > 0, got -1"
        );
    }
}
