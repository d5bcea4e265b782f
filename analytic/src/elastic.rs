//! Exact and published values for linear elastic solids: the references the SPH solid
//! (`poresph_sph::solid`) is checked against. SI units (m, Pa, kg/m³, s). Formulas and values
//! with provenance: `../shared/reference/ground-truth.md` §9.
//!
//! "Plane strain" is what a 2-D solid run computes (the out-of-plane strain is zero), so the
//! 2-D references below are the plane-strain ones.

use std::f64::consts::PI;

/// First root of cos(kL)·cosh(kL) = −1: the clamped–free beam's first bending mode, k₁L.
pub const CANTILEVER_K1L: f64 = 1.875_104_068_711_961;

/// Lamé's first parameter λ = Eν / ((1 + ν)(1 − 2ν)) (Pa) for Young's modulus `e` (Pa) and
/// Poisson's ratio `nu` (−1 < ν < 1/2).
pub fn lame_lambda(e: f64, nu: f64) -> f64 {
    e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
}

/// Shear modulus μ = E / (2(1 + ν)) (Pa).
pub fn shear_modulus(e: f64, nu: f64) -> f64 {
    e / (2.0 * (1.0 + nu))
}

/// Bulk modulus K = E / (3(1 − 2ν)) (Pa).
pub fn bulk_modulus(e: f64, nu: f64) -> f64 {
    e / (3.0 * (1.0 - 2.0 * nu))
}

/// Angular frequency ω₁ (rad/s) of the first bending mode of a cantilever plate (clamped at one
/// end, plane strain): ω₁² = E H² k₁⁴ / (12 ρ (1 − ν²)), k₁ = [`CANTILEVER_K1L`]/L. Thin-plate
/// (Euler–Bernoulli) theory, exact as H/L → 0.
pub fn cantilever_plate_omega(length: f64, thickness: f64, density: f64, e: f64, nu: f64) -> f64 {
    let k = CANTILEVER_K1L / length;
    (e * thickness * thickness * k.powi(4) / (12.0 * density * (1.0 - nu * nu))).sqrt()
}

/// Period 2π/ω₁ (s) of [`cantilever_plate_omega`]. L = 0.2 m, H = 0.02 m, ρ = 1000 kg/m³,
/// E = 2 MPa, ν = 0.3975 give 0.25403 s (the literature's 0.2541 s takes k₁L = 1.875).
pub fn cantilever_plate_period(length: f64, thickness: f64, density: f64, e: f64, nu: f64) -> f64 {
    2.0 * PI / cantilever_plate_omega(length, thickness, density, e, nu)
}

/// First-mode shape of a clamped–free beam of length `length` at distance `x` from the clamp
/// (dimensionless, 0 at the clamp, 1 at the tip):
/// f(x) = (sin kL + sinh kL)(cos kx − cosh kx) − (cos kL + cosh kL)(sin kx − sinh kx), divided
/// by f(L); k = [`CANTILEVER_K1L`]/L. Gray, Monaghan & Swift 2001 §5.1 start their plate from
/// the velocity v_y = v_tip·f(x).
pub fn cantilever_mode_shape(x: f64, length: f64) -> f64 {
    let kl = CANTILEVER_K1L;
    let k = kl / length;
    let f = |x: f64| {
        let kx = k * x;
        (kl.sin() + kl.sinh()) * (kx.cos() - kx.cosh()) - (kl.cos() + kl.cosh()) * (kx.sin() - kx.sinh())
    };
    f(x) / f(length)
}

/// Radial displacement u_r (m) at radius `r` of a thick-walled cylinder (inner radius `a`,
/// outer `b`, internal pressure `p` (Pa), free outer surface), plane strain (Lamé):
/// u_r = (1 + ν) p a² / (E (b² − a²)) · [(1 − 2ν) r + b²/r].
pub fn lame_radial_displacement(r: f64, a: f64, b: f64, p: f64, e: f64, nu: f64) -> f64 {
    (1.0 + nu) * p * a * a / (e * (b * b - a * a)) * ((1.0 - 2.0 * nu) * r + b * b / r)
}

/// Modulus of uniaxial stress σ = M ε along x (Pa): M = E in 3-D; in plane strain (2-D, the
/// lateral in-plane face free, ε_zz = 0) M = E / (1 − ν²). Hooke's law.
pub fn uniaxial_modulus(e: f64, nu: f64, dimension: usize) -> f64 {
    if dimension == 2 {
        e / (1.0 - nu * nu)
    } else {
        e
    }
}

/// Turek & Hron 2006 CSM3 (dynamic elastic flag under gravity, no fluid; their finest grid):
/// the structure and its published tip response.
pub mod turek_hron {
    /// Flag length l (m), from the cylinder's centre line at x = 0.2 m to the tip at x = 0.6 m
    /// minus the part inside the cylinder: the flag spans x ∈ [0.2 + √(r² − (h/2)²), 0.6].
    pub const FLAG_LENGTH: f64 = 0.35;
    /// Flag thickness h (m).
    pub const FLAG_THICKNESS: f64 = 0.02;
    /// Cylinder centre (m).
    pub const CYLINDER_CENTRE: [f64; 2] = [0.2, 0.2];
    /// Cylinder radius (m).
    pub const CYLINDER_RADIUS: f64 = 0.05;
    /// Tip point A (m): the middle of the flag's free end.
    pub const TIP: [f64; 2] = [0.6, 0.2];
    /// Solid density ρ_s (kg/m³), CSM3.
    pub const DENSITY: f64 = 1000.0;
    /// Poisson's ratio ν_s, CSM3.
    pub const POISSON: f64 = 0.4;
    /// Shear modulus μ_s (Pa), CSM3; E = 2μ(1 + ν) = 1.4 MPa.
    pub const SHEAR_MODULUS: f64 = 0.5e6;
    /// Gravity (m/s², along −y).
    pub const GRAVITY: f64 = 2.0;
    /// CSM3 tip y-displacement mean (m): −63.607 mm.
    pub const CSM3_TIP_Y_MEAN: f64 = -63.607e-3;
    /// CSM3 tip y-displacement amplitude (m): 65.160 mm.
    pub const CSM3_TIP_Y_AMPLITUDE: f64 = 65.160e-3;
    /// CSM3 tip y-displacement frequency (Hz).
    pub const CSM3_FREQUENCY: f64 = 1.0995;
    /// CSM3 tip x-displacement mean and amplitude (m): −14.305 ± 14.305 mm.
    pub const CSM3_TIP_X_MEAN: f64 = -14.305e-3;
    /// FSI2 tip y-displacement mean (m): 1.23 mm.
    pub const FSI2_TIP_Y_MEAN: f64 = 1.23e-3;
    /// FSI2 tip y-displacement amplitude (m): 80.6 mm.
    pub const FSI2_TIP_Y_AMPLITUDE: f64 = 80.6e-3;
    /// FSI2 tip y-displacement frequency (Hz).
    pub const FSI2_FREQUENCY: f64 = 2.0;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plate_period_is_the_published_0_2541_s() {
        // Gray et al. 2001 / SPHinXsys quote 0.2541 s from k₁L = 1.875 (0.25406 s); the exact
        // root gives 0.25403 s.
        let t = cantilever_plate_period(0.2, 0.02, 1000.0, 2e6, 0.3975);
        assert!((t - 0.2541).abs() < 1e-4, "{t}");
        assert!((t - 0.254_032).abs() < 1e-6, "{t}");
    }

    #[test]
    fn k1l_is_the_root_and_the_mode_is_clamped() {
        let kl = CANTILEVER_K1L;
        assert!((kl.cos() * kl.cosh() + 1.0).abs() < 1e-13);
        let l = 0.3;
        assert_eq!(cantilever_mode_shape(0.0, l), 0.0);
        assert!((cantilever_mode_shape(l, l) - 1.0).abs() < 1e-14);
        // Clamped: zero slope at the root.
        let h = 1e-6;
        assert!(cantilever_mode_shape(h, l).abs() < 1e-9);
    }

    #[test]
    fn lame_satisfies_its_boundary_conditions() {
        // σ_rr = (λ + 2μ) du/dr + λ u/r must be −p at r = a and 0 at r = b.
        let (a, b, p, e, nu) = (0.5, 1.0, 1e3, 1e6, 0.3);
        let (lam, mu) = (lame_lambda(e, nu), shear_modulus(e, nu));
        let u = |r: f64| lame_radial_displacement(r, a, b, p, e, nu);
        let srr = |r: f64| {
            let h = 1e-6 * r;
            (lam + 2.0 * mu) * (u(r + h) - u(r - h)) / (2.0 * h) + lam * u(r) / r
        };
        assert!((srr(a) + p).abs() < 1e-5 * p, "{}", srr(a));
        assert!(srr(b).abs() < 1e-5 * p, "{}", srr(b));
    }

    #[test]
    fn moduli_are_consistent() {
        let (e, nu) = (2e6, 0.3975);
        let (lam, mu, k) = (lame_lambda(e, nu), shear_modulus(e, nu), bulk_modulus(e, nu));
        assert!((k - (lam + 2.0 * mu / 3.0)).abs() < 1e-9 * k);
        assert!((uniaxial_modulus(e, nu, 3) - mu * (3.0 * lam + 2.0 * mu) / (lam + mu)).abs() < 1e-6);
    }
}
