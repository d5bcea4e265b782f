//! First pass of a solid evaluation: deformation gradient, Green strain and stress per particle.
//!
//! With the reference bonds of [`super::reference`] (X_ij = X_i − X_j, ∇_i W_ij = (W'/R) X_ij,
//! L_i the Bonet–Lok correction) and the current positions x (x_ji = x_j − x_i):
//!
//! F_i = Σ_j V_j x_ji ⊗ (L_i ∇_i W_ij) = [Σ_j V_j (W'/R) x_ji ⊗ X_ij] L_i,
//!
//! exact for every affine motion x = F X + c (rigid rotations included). Then the
//! St Venant–Kirchhoff stresses of [`super::material`]: E = ½(FᵀF − I), S = λ tr E I + 2μE,
//! P = F S; the force pass reads P_i L_i, stored here.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::material::{determinant, Lame};
use super::reference::Reference;
use crate::space::MinImage;

/// Fills `def_grad` (F_i) and `pl` (P_i L_i, Pa) for every particle. Returns the first particle
/// whose F is inverted or not finite (det F ≤ 0 or NaN), with det F.
pub(crate) fn deformation<const D: usize>(
    reference: &Reference<D>,
    pos: &[[f64; D]],
    image: &MinImage<D>,
    lame: Lame,
    def_grad: &mut [SMatrix<f64, D, D>],
    pl: &mut [SMatrix<f64, D, D>],
) -> Option<(usize, f64)> {
    def_grad.par_iter_mut().zip(pl.par_iter_mut()).enumerate().for_each(|(i, (f, pli))| {
        let xi = &pos[i];
        let mut a = SMatrix::<f64, D, D>::zeros();
        for b in reference.of(i) {
            let j = b.j as usize;
            let xji = SVector::<f64, D>::from(image.delta(&pos[j], xi));
            let x0 = SVector::<f64, D>::from(b.x0);
            a += xji * x0.transpose() * b.vfr;
        }
        let l = &reference.correction[i];
        *f = a * l;
        *pli = lame.first_piola(f) * l;
    });
    def_grad.iter().enumerate().find_map(|(i, f)| {
        let det = determinant(f);
        (det.is_nan() || det <= 0.0).then_some((i, det))
    })
}
