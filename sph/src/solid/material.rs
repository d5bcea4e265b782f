//! Solid materials: rigid, or St Venant–Kirchhoff elastic with Young's modulus E, Poisson's
//! ratio ν and a density ρ (per particle, see [`super::SolidParticles`]).
//!
//! St Venant–Kirchhoff (Bonet & Wood, *Nonlinear Continuum Mechanics*, §6.4.1): with the
//! deformation gradient F and the Green strain E = ½(FᵀF − I),
//! - strain energy density Ψ = ½ λ (tr E)² + μ E:E (J/m³),
//! - second Piola–Kirchhoff stress S = ∂Ψ/∂E = λ tr(E) I + 2μ E,
//! - first Piola–Kirchhoff stress P = ∂Ψ/∂F = F S,
//! - Cauchy stress σ = P Fᵀ / det F.
//!
//! At small strain S → σ = λ tr(ε) I + 2μ ε, Hooke's law; the one-parameter σ = K ε of the seed
//! is its isotropic part (K the bulk modulus). In 2-D the same formulas with 2 × 2 tensors are
//! plane strain (ε_zz = 0).

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

use super::error::SolidError;

/// What a solid is made of.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Material {
    /// Does not deform: the solid is a set of fixed wall particles (no solid arrays, no cost).
    Rigid,
    /// St Venant–Kirchhoff elastic.
    Elastic(ElasticMaterial),
}

/// Isotropic elastic constants. Build with [`ElasticMaterial::new`] (validated).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ElasticMaterial {
    /// Young's modulus E (Pa), > 0.
    pub youngs_modulus: f64,
    /// Poisson's ratio ν, in (−1, 0.5): at 0.5 the bulk modulus, and with it the wave speed, is
    /// infinite.
    pub poisson_ratio: f64,
}

/// Quartz from its bulk and shear moduli K = 37 GPa, μ = 44 GPa (Mavko, Mukerji & Dvorkin,
/// *The Rock Physics Handbook*, table 7.1): E = 9Kμ/(3K + μ) = 94.5 GPa,
/// ν = (3K − 2μ)/(2(3K + μ)) = 0.0742.
pub const QUARTZ: ElasticMaterial = ElasticMaterial { youngs_modulus: 94.5e9, poisson_ratio: 0.0742 };

/// Density of quartz (kg/m³), same source.
pub const QUARTZ_DENSITY: f64 = 2650.0;

impl ElasticMaterial {
    /// A validated material: E finite and > 0, −1 < ν < 0.5.
    pub fn new(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self, SolidError> {
        let m = ElasticMaterial { youngs_modulus, poisson_ratio };
        m.validate()?;
        Ok(m)
    }

    /// Checks the invariants of [`ElasticMaterial::new`] (use after deserialising).
    pub fn validate(&self) -> Result<(), SolidError> {
        let e = self.youngs_modulus;
        if !(e.is_finite() && e > 0.0) {
            return Err(SolidError::YoungsModulus { pa: e });
        }
        let nu = self.poisson_ratio;
        if !(nu.is_finite() && nu > -1.0 && nu < 0.5) {
            return Err(SolidError::PoissonRatio { nu });
        }
        Ok(())
    }

    /// Lamé's λ = Eν/((1 + ν)(1 − 2ν)) (Pa).
    pub fn lambda(&self) -> f64 {
        poresph_analytic::elastic::lame_lambda(self.youngs_modulus, self.poisson_ratio)
    }

    /// Shear modulus μ = E/(2(1 + ν)) (Pa).
    pub fn mu(&self) -> f64 {
        poresph_analytic::elastic::shear_modulus(self.youngs_modulus, self.poisson_ratio)
    }

    /// Bulk modulus K = E/(3(1 − 2ν)) (Pa).
    pub fn bulk_modulus(&self) -> f64 {
        poresph_analytic::elastic::bulk_modulus(self.youngs_modulus, self.poisson_ratio)
    }

    /// The (and SPH literature's) solid sound speed c_s = √(K/ρ) (m/s).
    pub fn sound_speed(&self, density: f64) -> f64 {
        (self.bulk_modulus() / density).sqrt()
    }

    /// Longitudinal (P-) wave speed c_p = √((λ + 2μ)/ρ) (m/s), the fastest signal in the solid:
    /// what the explicit time step must resolve.
    pub fn p_wave_speed(&self, density: f64) -> f64 {
        ((self.lambda() + 2.0 * self.mu()) / density).sqrt()
    }

    /// The two Lamé constants, for the stress evaluation.
    pub(crate) fn lame(&self) -> Lame {
        Lame { lambda: self.lambda(), mu: self.mu() }
    }
}

/// λ and μ (Pa) of a St Venant–Kirchhoff material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lame {
    pub lambda: f64,
    pub mu: f64,
}

impl Lame {
    /// Green strain E = ½(FᵀF − I).
    #[inline(always)]
    pub fn green_strain<const D: usize>(f: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
        (f.transpose() * f - SMatrix::<f64, D, D>::identity()) * 0.5
    }

    /// Second Piola–Kirchhoff stress S = λ tr(E) I + 2μ E (Pa).
    #[inline(always)]
    pub fn second_piola<const D: usize>(&self, e: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
        SMatrix::<f64, D, D>::identity() * (self.lambda * e.trace()) + e * (2.0 * self.mu)
    }

    /// Strain energy density Ψ = ½ λ (tr E)² + μ E:E (J/m³; J/m² per metre of depth in 2-D).
    #[inline(always)]
    pub fn energy_density<const D: usize>(&self, e: &SMatrix<f64, D, D>) -> f64 {
        let tr = e.trace();
        0.5 * self.lambda * tr * tr + self.mu * e.component_mul(e).sum()
    }

    /// First Piola–Kirchhoff stress P = F S (Pa) from F.
    #[inline(always)]
    pub fn first_piola<const D: usize>(&self, f: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
        f * self.second_piola(&Self::green_strain(f))
    }
}

/// Cauchy stress σ = P Fᵀ / det F (Pa, tension positive) from the first Piola–Kirchhoff stress.
pub fn cauchy_stress<const D: usize>(p: &SMatrix<f64, D, D>, f: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    p * f.transpose() / determinant(f)
}

/// det F for D = 2 or 3 (nalgebra's `determinant` needs a `DimMin` bound that a const generic
/// D does not carry); NaN for other D.
#[inline(always)]
pub fn determinant<const D: usize>(f: &SMatrix<f64, D, D>) -> f64 {
    match D {
        2 => f[(0, 0)] * f[(1, 1)] - f[(0, 1)] * f[(1, 0)],
        3 => {
            f[(0, 0)] * (f[(1, 1)] * f[(2, 2)] - f[(1, 2)] * f[(2, 1)])
                - f[(0, 1)] * (f[(1, 0)] * f[(2, 2)] - f[(1, 2)] * f[(2, 0)])
                + f[(0, 2)] * (f[(1, 0)] * f[(2, 1)] - f[(1, 1)] * f[(2, 0)])
        }
        _ => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3;

    #[test]
    fn first_piola_is_the_energy_derivative() {
        let m = ElasticMaterial::new(2e6, 0.3975).unwrap().lame();
        let f = Matrix3::new(1.01, 0.02, -0.01, 0.005, 0.98, 0.03, 0.0, -0.02, 1.02);
        let p = m.first_piola(&f);
        let psi = |f: &Matrix3<f64>| m.energy_density(&Lame::green_strain(f));
        let h = 1e-6;
        for a in 0..3 {
            for b in 0..3 {
                let (mut fp, mut fm) = (f, f);
                fp[(a, b)] += h;
                fm[(a, b)] -= h;
                let d = (psi(&fp) - psi(&fm)) / (2.0 * h);
                assert!((d - p[(a, b)]).abs() < 1e-6 * p.norm(), "{a}{b}: {d} vs {}", p[(a, b)]);
            }
        }
    }

    #[test]
    fn small_strain_is_hooke_and_rotation_is_stress_free() {
        let mat = ElasticMaterial::new(1e7, 0.25).unwrap();
        let m = mat.lame();
        // Uniaxial stress state: ε_xx = e, ε_yy = ε_zz = −ν e gives σ_xx = E e, others 0.
        let e = 1e-7;
        let f = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0 + e, 1.0 - 0.25 * e, 1.0 - 0.25 * e));
        let s = cauchy_stress(&m.first_piola(&f), &f);
        assert!((s[(0, 0)] / (1e7 * e) - 1.0).abs() < 1e-6, "{}", s[(0, 0)]);
        assert!(s[(1, 1)].abs() < 1e-6 * s[(0, 0)]);
        let (c, sn) = (0.6f64, 0.8f64);
        let r = Matrix3::new(c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0);
        assert!(m.first_piola(&r).norm() < 1e-9);
    }

    #[test]
    fn bad_constants_are_refused_by_name() {
        assert!(matches!(ElasticMaterial::new(0.0, 0.3), Err(SolidError::YoungsModulus { .. })));
        assert!(matches!(ElasticMaterial::new(1e6, 0.5), Err(SolidError::PoissonRatio { .. })));
        assert!(matches!(ElasticMaterial::new(f64::NAN, 0.3), Err(SolidError::YoungsModulus { .. })));
        assert!(ElasticMaterial::new(1e6, 0.499).is_ok());
    }
}
