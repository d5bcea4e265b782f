//! Parameters of the elastic solid: kernel, hourglass control, time step, damping, body force,
//! sub-step budget.

use serde::{Deserialize, Serialize};

use super::error::SolidError;
use crate::kernel::KernelKind;
use crate::problem::{finite_vector, require, ConfigError, Requirement};

/// Which reference neighbours are bonded (enter each other's deformation gradient and forces).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bonds {
    /// Only particles of the same grain: grains are separate bodies (the default).
    #[default]
    WithinGrain,
    /// All solid neighbours: the skeleton is one continuum (cemented contacts).
    Continuum,
}

/// Parameters of an elastic solid. `Default` is Wendland C2 at h = 1.0 Δx, hourglass α = 0.1,
/// CFL 0.5, no damping, no body force; `dx` must be set by the caller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SolidConfig {
    /// Reference particle spacing Δx (m): sets the kernel length h = `h_over_dx`·Δx.
    pub dx: f64,
    /// Kernel of the solid (its own; the fluid's may differ). Default Wendland C2.
    pub kernel: KernelKind,
    /// h/Δx (default 1.0: Wendland support 2 Δx, the 3^D − 1 nearest lattice neighbours). The
    /// deformation gradient is first-order accurate at free surfaces, and that error, which
    /// softens bending, grows with the support: the oscillating plate's period at 4 (8)
    /// particles across is +18 % (+5.9 %) at h = 1.0 Δx and +29 % (+8.5 %) at 1.3 Δx, with 8
    /// instead of 14 bonds per particle in 2-D (a sub-step costs 40 % less).
    pub h_over_dx: f64,
    /// Ganzenmüller 2015 hourglass coefficient α (dimensionless, ≥ 0; default 0.1, the
    /// TrixiParticles.jl default): penalises separations that the particle's deformation
    /// gradient does not predict (zero-energy modes). Exactly zero force for affine
    /// deformations; for bending it adds a stiffness of order α against the curvature term
    /// (see the plate benchmark for its measured effect on the period).
    pub hourglass: f64,
    /// Solid time-step factor: dt ≤ cfl·h/(c_p + |v|max), c_p the P-wave speed (default 0.5;
    /// the oscillating plate runs the same period to 1e-6 at 0.3–0.8 and blows up at 1.0 with
    /// an inverted deformation gradient).
    pub cfl: f64,
    /// Mass-proportional damping γ (1/s): a −γ v term, for dynamic relaxation to a static
    /// state (default 0: undamped). Breaks momentum conservation when > 0.
    pub damping: f64,
    /// Body force per unit mass on the solid (m/s², length D), e.g. gravity; `None`: none.
    pub body_force: Option<Vec<f64>>,
    /// Which neighbours are bonded (default within each grain).
    pub bonds: Bonds,
    /// Most sub-steps the solid may take inside one fluid step before
    /// [`SolidError::TooManySubsteps`] (default 10 000).
    pub max_substeps: u64,
}

impl Default for SolidConfig {
    fn default() -> Self {
        SolidConfig {
            dx: f64::NAN,
            kernel: KernelKind::WendlandC2,
            h_over_dx: 1.0,
            hourglass: 0.1,
            cfl: 0.5,
            damping: 0.0,
            body_force: None,
            bonds: Bonds::WithinGrain,
            max_substeps: 10_000,
        }
    }
}

impl SolidConfig {
    /// Checks every field for a `dim`-dimensional solid; names the first bad one.
    pub fn validate(&self, dim: usize) -> Result<(), SolidError> {
        require("dx", self.dx, Requirement::Positive)?;
        require("h_over_dx", self.h_over_dx, Requirement::Positive)?;
        self.kernel.check_h_over_dx(self.h_over_dx).map_err(|p| ConfigError::new("h_over_dx", p))?;
        require("cfl", self.cfl, Requirement::Positive)?;
        require("hourglass", self.hourglass, Requirement::NonNegative)?;
        require("damping", self.damping, Requirement::NonNegative)?;
        if let Some(g) = &self.body_force {
            finite_vector("body_force", g, dim)?;
        }
        require("max_substeps", self.max_substeps as f64, Requirement::AtLeastOne)?;
        Ok(())
    }
}
