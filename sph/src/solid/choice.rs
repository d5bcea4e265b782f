//! Rigid or elastic: the decision a scene makes before any solid array exists.
//!
//! The expected strain of the solid under the scene's pore pressure is ε = p / E, p the largest
//! pressure difference the fluid can put on the solid (for a body-force-driven sample, the
//! pressure drop ρ0 |f| L the body force stands for over the sample length L; see
//! [`pore_pressure_scale`]). Deformation changes pore sizes, and with them the permeability, by
//! a relative amount of order ε: below [`DEFAULT_STRAIN_TOLERANCE`] = 1e-6 that is four orders
//! below the ~1 % discretisation error of an SPH permeability, while an elastic solid would cost
//! its sub-steps (quartz at Δx = 1 µm: ~1000 per fluid step). So `auto` picks rigid there and
//! elastic above; the result says which and why.

use serde::{Deserialize, Serialize};

use super::material::ElasticMaterial;

/// Strain below which `auto` keeps the solid rigid (see the module docs).
pub const DEFAULT_STRAIN_TOLERANCE: f64 = 1e-6;

/// What the user asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelRequest {
    /// Fixed walls.
    Rigid,
    /// An elastic solid, whatever the strain.
    Elastic,
    /// Rigid where the expected strain is below the tolerance, elastic above (the default).
    #[default]
    Auto,
}

/// The solid model a run uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SolidModel {
    /// Fixed wall particles; no solid arrays are allocated.
    Rigid,
    /// A sub-cycled elastic SPH solid.
    Elastic,
}

/// Why [`SolidModel`] was chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChoiceReason {
    /// The user asked for it.
    Requested,
    /// `auto`: expected strain below the tolerance.
    StrainBelowTolerance,
    /// `auto`: expected strain at or above the tolerance.
    StrainAboveTolerance,
}

/// The decision and the numbers behind it (reported as they are: SI, strain dimensionless).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelChoice {
    /// The model used.
    pub model: SolidModel,
    /// Why.
    pub reason: ChoiceReason,
    /// Pore-pressure scale p the estimate used (Pa).
    pub pore_pressure_pa: f64,
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Expected strain ε = p / E.
    pub expected_strain: f64,
    /// The tolerance ε was compared with.
    pub strain_tolerance: f64,
}

impl ModelChoice {
    /// One line for the user: which model, why, and the numbers.
    pub fn explain(&self) -> String {
        let model = match self.model {
            SolidModel::Rigid => "rigid",
            SolidModel::Elastic => "elastic",
        };
        let why = match self.reason {
            ChoiceReason::Requested => "as requested",
            ChoiceReason::StrainBelowTolerance => "auto: expected strain below the tolerance",
            ChoiceReason::StrainAboveTolerance => "auto: expected strain at or above the tolerance",
        };
        format!(
            "solid {model} ({why}; expected strain p/E = {:.3e} Pa / {:.3e} Pa = {:.3e}, tolerance {:.1e})",
            self.pore_pressure_pa, self.youngs_modulus_pa, self.expected_strain, self.strain_tolerance
        )
    }
}

/// Pressure drop ρ0 |f| L (Pa) that a body force f (m/s²) on a fluid of density ρ0 (kg/m³)
/// represents over a length L (m): the pore-pressure scale of a body-force-driven sample.
pub fn pore_pressure_scale(fluid_density: f64, body_force: f64, length: f64) -> f64 {
    fluid_density * body_force.abs() * length
}

/// Decides the model for `request` with the material and the scene's pore-pressure scale
/// `pore_pressure` (Pa), against `tolerance` (e.g. [`DEFAULT_STRAIN_TOLERANCE`]).
pub fn choose_model(
    request: ModelRequest,
    material: &ElasticMaterial,
    pore_pressure: f64,
    tolerance: f64,
) -> ModelChoice {
    let e = material.youngs_modulus;
    let strain = pore_pressure.abs() / e;
    let (model, reason) = match request {
        ModelRequest::Rigid => (SolidModel::Rigid, ChoiceReason::Requested),
        ModelRequest::Elastic => (SolidModel::Elastic, ChoiceReason::Requested),
        ModelRequest::Auto if strain < tolerance => (SolidModel::Rigid, ChoiceReason::StrainBelowTolerance),
        ModelRequest::Auto => (SolidModel::Elastic, ChoiceReason::StrainAboveTolerance),
    };
    ModelChoice {
        model,
        reason,
        pore_pressure_pa: pore_pressure.abs(),
        youngs_modulus_pa: e,
        expected_strain: strain,
        strain_tolerance: tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartz_is_rigid_and_clay_elastic_under_the_same_flow() {
        // 1 kPa across the sample: quartz (95 GPa) strains 1e-8, a clay aggregate (10 MPa) 1e-4.
        let p = pore_pressure_scale(998.2, 1e4, 1e-4);
        assert!((p - 998.2).abs() < 1e-9);
        let quartz = ElasticMaterial::new(95e9, 0.08).unwrap();
        let clay = ElasticMaterial::new(10e6, 0.3).unwrap();
        let q = choose_model(ModelRequest::Auto, &quartz, p, DEFAULT_STRAIN_TOLERANCE);
        let c = choose_model(ModelRequest::Auto, &clay, p, DEFAULT_STRAIN_TOLERANCE);
        assert_eq!((q.model, q.reason), (SolidModel::Rigid, ChoiceReason::StrainBelowTolerance));
        assert_eq!((c.model, c.reason), (SolidModel::Elastic, ChoiceReason::StrainAboveTolerance));
        assert!(q.explain().contains("rigid") && c.explain().contains("elastic"));
        let forced = choose_model(ModelRequest::Elastic, &quartz, p, DEFAULT_STRAIN_TOLERANCE);
        assert_eq!((forced.model, forced.reason), (SolidModel::Elastic, ChoiceReason::Requested));
    }
}
