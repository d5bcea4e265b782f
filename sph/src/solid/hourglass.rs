//! Hourglass control: Ganzenmüller 2015 ("An hourglass control algorithm for Lagrangian SPH",
//! CMAME 286, eqs. 17–24; the form of TrixiParticles.jl's `PenaltyForceGanzenmueller`).
//!
//! The deformation gradient of [`super::deformation`] is a weighted fit: particle motions that
//! leave every F_i unchanged (zig-zag, "hourglass" modes) cost no strain energy and are not
//! resisted. The penalty compares each actual separation x_ij = x_i − x_j with the one the two
//! particles' gradients predict, F_i X_ij and F_j X_ij:
//!
//! δ_ij = ((F_i + F_j) X_ij − 2 x_ij) · x̂_ij,
//! f_i += ½ α E V_i V_j W(R)/R² · δ_ij x̂_ij,
//!
//! (W at the reference distance R = |X_ij|). It vanishes for affine motions, is antisymmetric
//! in i ↔ j (momentum is conserved) and acts along the pair (angular momentum too).

use nalgebra::{SMatrix, SVector};

use super::reference::Bond;

/// The hourglass force on i from bond `b` to j (N; N/m in 2-D) divided by ½αE·V_i (so the
/// caller multiplies once per particle): V_j W/R² · δ_ij x̂_ij.
#[inline(always)]
pub(crate) fn pair<const D: usize>(
    b: &Bond<D>,
    xij: &SVector<f64, D>,
    fi: &SMatrix<f64, D, D>,
    fj: &SMatrix<f64, D, D>,
) -> SVector<f64, D> {
    let r2 = xij.norm_squared();
    if r2 == 0.0 {
        return SVector::zeros();
    }
    let x0 = SVector::<f64, D>::from(b.x0);
    let predicted = (fi + fj) * x0;
    // δ x̂ = (predicted·x − 2|x|²) x / |x|².
    let c = (predicted.dot(xij) - 2.0 * r2) / r2;
    xij * (b.vhw * c)
}
