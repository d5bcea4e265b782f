//! Second pass of a solid evaluation: the elastic forces f = −∂U/∂x and the hourglass penalty.
//!
//! The strain energy of the particles is U = Σ_i V_i Ψ(F_i) ([`super::material`], F_i from
//! [`super::deformation`]). Differentiating F_i = Σ_j V_j (x_j − x_i) ⊗ L_i ∇_i W_ij with
//! respect to x_k and using ∇_i W_ik = −∇_k W_ki gives the exact gradient (Bonet & Lok 1999;
//! the total-Lagrangian force of Ganzenmüller 2015 eq. 13):
//!
//! f_i = −∂U/∂x_i = V_i Σ_j V_j (P_i L_i + P_j L_j) ∇_i W_ij,
//!
//! antisymmetric in i ↔ j, so internal forces conserve linear momentum exactly; with the
//! correction they also conserve angular momentum (Bonet & Lok 1999 §3). The `forces_are_the_
//! energy_gradient` test checks f against finite differences of U.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use super::hourglass;
use super::reference::Reference;
use crate::space::MinImage;

/// What the force pass reads.
pub(crate) struct ForceInput<'a, const D: usize> {
    pub reference: &'a Reference<D>,
    pub pos: &'a [[f64; D]],
    /// Reference volumes V_i.
    pub vol: &'a [f64],
    pub def_grad: &'a [SMatrix<f64, D, D>],
    /// P_i L_i (Pa).
    pub pl: &'a [SMatrix<f64, D, D>],
    pub image: MinImage<D>,
    /// ½ α E (Pa); 0 switches the hourglass term off.
    pub hourglass: f64,
}

impl<const D: usize> ForceInput<'_, D> {
    /// Elastic + hourglass force on particle i (N; N/m in 2-D), summed in bond order.
    #[inline]
    pub fn force(&self, i: usize) -> SVector<f64, D> {
        let xi = &self.pos[i];
        let (pli, fi) = (&self.pl[i], &self.def_grad[i]);
        let mut elastic = SVector::<f64, D>::zeros();
        let mut hg = SVector::<f64, D>::zeros();
        for b in self.reference.of(i) {
            let j = b.j as usize;
            let x0 = SVector::<f64, D>::from(b.x0);
            elastic += (pli + self.pl[j]) * x0 * b.vfr;
            if self.hourglass > 0.0 {
                let xij = SVector::<f64, D>::from(self.image.delta(xi, &self.pos[j]));
                hg += hourglass::pair(b, &xij, fi, &self.def_grad[j]);
            }
        }
        (elastic + hg * self.hourglass) * self.vol[i]
    }

    /// The forces of every particle into `out`.
    pub fn all(&self, out: &mut [[f64; D]]) {
        out.par_iter_mut().enumerate().for_each(|(i, f)| *f = self.force(i).into());
    }
}
