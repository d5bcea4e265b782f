//! The 3-D penalty of a neck that opens: Stokes flow through a hyperboloid of one sheet,
//! exact, against its own lubrication integral.
//!
//! In oblate spheroidal coordinates (z = c λ ζ, ρ = c √((1 + λ²)(1 − ζ²))) the wall ζ = cos α
//! is a hyperboloid with throat radius a = c sin α and asymptotic half-angle α; α = 90° is a
//! thin plate with a round hole (Sampson). The stream function ψ = A (ζ − ζ₀)² (ζ + 2ζ₀)
//! satisfies E⁴ψ = 0 with no slip on the wall, and the pressure drop is
//!
//! ```text
//! R_exact = Δp / Q = 3μ sin³α / (a³ (1 − cos α)² (1 + 2 cos α)),
//! ```
//!
//! 3μ/a³ at α = 90° (Sampson). The lubrication integral ∫ 8μ / (π r⁴) dz of the same wall,
//! r² = a² + z² tan²α, is 4μ / (a³ tan α), so
//!
//! ```text
//! F(α) = R_exact / R_lubrication = 3 sin³α tan α / (4 (1 − cos α)² (1 + 2 cos α))
//!      = 1 + α²/3 + O(α⁴),
//! ```
//!
//! 1.10 / 1.28 / 1.69 at α = 30 / 45 / 60°: what the flow turning around the walls costs
//! beyond the sum over sections. The slender limit is the known second-order correction
//! (4/3) r′² of a slowly varying tube, integrated over the hyperboloid.
//!
//! A wall of curvature κ along the flow at a gap of radius a matches the hyperboloid with
//! r ≈ a + κ z²/2, i.e. tan²α = a κ (measured in bench/archive/2026-12-18-wide-open-conduits.md;
//! the derivation in bench/archive/2026-12-17-neck-model-branch-experiment.md).

/// F(α) of the module docs for tan α = `tan_alpha` ≥ 0 (1 for a wall that does not turn).
pub(crate) fn penalty(tan_alpha: f64) -> f64 {
    if tan_alpha < 1e-4 {
        // F − 1 = α²/3 < 4e-9: below round-off of the closed form's cancellation.
        return 1.0;
    }
    let alpha = tan_alpha.atan();
    let one_minus_cos = 2.0 * (alpha / 2.0).sin().powi(2);
    3.0 * alpha.sin().powi(3) * tan_alpha / (4.0 * one_minus_cos.powi(2) * (1.0 + 2.0 * alpha.cos()))
}

/// F(α) of a section of exact conductance `stokes` (voxel⁴) between walls of curvature `kappa`
/// along the flow (1/voxel): tan²α = a κ, a = (8 S/π)^¼ the radius of the circle of the same
/// conductance.
pub(crate) fn penalty_at(stokes: f64, kappa: f64) -> f64 {
    let a = (8.0 * stokes.max(0.0) / std::f64::consts::PI).powf(0.25);
    penalty((a * kappa).max(0.0).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Exact resistance of the hyperboloid (module docs), a = 1, μ = 1.
    fn exact(alpha: f64) -> f64 {
        3.0 * alpha.sin().powi(3) / ((1.0 - alpha.cos()).powi(2) * (1.0 + 2.0 * alpha.cos()))
    }

    #[test]
    fn penalty_is_exact_over_lubrication_of_the_same_wall() {
        for deg in [10.0f64, 30.0, 45.0, 60.0, 80.0] {
            let alpha = deg.to_radians();
            let t = alpha.tan();
            // ∫ 8/(π r⁴) dz with r² = 1 + z² t², midpoint rule on z = tan(θ)/t, θ ∈ (−π/2, π/2).
            let n = 200_000;
            let lub: f64 = (0..n)
                .map(|k| {
                    let th = -PI / 2.0 + PI * (k as f64 + 0.5) / n as f64;
                    let z = th.tan() / t;
                    let dz = PI / n as f64 / (t * th.cos().powi(2));
                    8.0 / (PI * (1.0 + z * z * t * t).powi(2)) * dz
                })
                .sum();
            assert!((lub * t / 4.0 - 1.0).abs() < 1e-6, "{deg}°: lubrication {lub}");
            assert!((penalty(t) / (exact(alpha) / lub) - 1.0).abs() < 1e-6, "{deg}°");
        }
        // Sampson's hole in a thin plate, 3/a³.
        assert!((exact(PI / 2.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_slender_neck_costs_alpha_squared_over_three() {
        for alpha in [0.01f64, 0.05, 0.1] {
            // Next term O(α⁴): relative error of the α²/3 term below α² here.
            let excess = penalty(alpha.tan()) - 1.0;
            assert!((excess / (alpha * alpha / 3.0) - 1.0).abs() < alpha * alpha, "α = {alpha}: {excess}");
        }
        assert_eq!(penalty(0.0), 1.0);
    }

    #[test]
    fn a_wall_that_does_not_turn_adds_nothing() {
        assert_eq!(penalty_at(100.0, 0.0), 1.0);
        // a = (8 · 2π / π)^¼ = 2, κ = 1/2: tan²α = 1, α = 45°.
        let f = penalty_at(2.0 * PI, 0.5);
        assert!((f - penalty(1.0)).abs() < 1e-12 && (f - 1.2803).abs() < 1e-3, "{f}");
    }
}
