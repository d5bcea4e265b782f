//! The reference configuration, computed once: bonded neighbour pairs with their kernel data,
//! and the Bonet–Lok kernel-gradient correction of each particle.
//!
//! Total-Lagrangian SPH evaluates every kernel on the reference positions X, so none of this
//! changes during a run (no neighbour search after set-up). For a pair i–j with X_ij = X_i − X_j,
//! R = |X_ij|: ∇_i W_ij = (W'(R)/R) X_ij. The correction (Bonet & Lok 1999, eq. 19 there with the
//! reference positions):
//!
//! L_i = M_i⁻¹,  M_i = Σ_j V_j (X_j − X_i) ⊗ ∇_i W_ij = −Σ_j V_j (W'/R) X_ij ⊗ X_ij,
//!
//! makes the corrected gradient L_i ∇_i W_ij reproduce the gradient of any linear field exactly,
//! at free surfaces too, so an affine deformation x = F X gives F_i = F at every particle
//! (see [`super::deformation`]). M_i is symmetric positive definite when i's bonded neighbours
//! span D dimensions; a grain one particle thick does not, which is [`SolidError::ThinGrain`].

use nalgebra::SMatrix;
use rayon::prelude::*;

use super::config::Bonds;
use super::error::SolidError;
use super::particles::SolidParticles;
use crate::cells::CellList;
use crate::kernel::Kernel;
use crate::neighbours::{Cutoff, NeighbourList};
use crate::space::{norm2, Space};

/// Largest accepted ‖M‖_F ‖M⁻¹‖_F of a correction matrix. A particle inside a lattice has
/// about D (M ∝ I); at an edge or corner of a lattice block a few times that; a grain two
/// particles thick about 10. A line of particles (in 3-D also a sheet) is singular.
pub const CONDITION_LIMIT: f64 = 1e3;

/// One bonded reference pair, seen from particle i.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Bond<const D: usize> {
    /// X_i − X_j (m), minimum image on periodic axes.
    pub x0: [f64; D],
    /// V_j W'(R)/R (1/m²): V_j ∇_i W_ij = vfr · X_ij.
    pub vfr: f64,
    /// V_j W(R)/R² (1/m²), the hourglass weight.
    pub vhw: f64,
    /// The neighbour j.
    pub j: u32,
}

/// Bonds in CSR form and one correction matrix per particle.
#[derive(Clone, Debug)]
pub(crate) struct Reference<const D: usize> {
    /// `offsets[i]..offsets[i+1]` indexes `bonds` for particle i.
    pub offsets: Vec<u32>,
    pub bonds: Vec<Bond<D>>,
    /// L_i = M_i⁻¹.
    pub correction: Vec<SMatrix<f64, D, D>>,
}

impl<const D: usize> Reference<D> {
    /// Bonds within the kernel support (filtered by `bonds`) and the corrections.
    pub fn build(p: &SolidParticles<D>, kernel: &Kernel, space: &Space<D>, bonds: Bonds) -> Result<Self, SolidError> {
        let support = kernel.support_radius();
        let mut cells = CellList::new();
        cells.build(&p.positions, support, space);
        let mut list = NeighbourList::new();
        list.build(&p.positions, &p.positions, &cells, space, Cutoff::Uniform(support), true);
        let image = space.min_image();
        let mut offsets = Vec::with_capacity(p.len() + 1);
        let mut all = Vec::with_capacity(list.pairs());
        offsets.push(0u32);
        for i in 0..p.len() {
            let xi = &p.positions[i];
            // Sorted neighbour order: the bond order, and with it every sum, does not depend on
            // the cell list.
            let mut js: Vec<u32> = list.of(i).to_vec();
            js.sort_unstable();
            for j in js {
                let ju = j as usize;
                if bonds == Bonds::WithinGrain && p.grain[ju] != p.grain[i] {
                    continue;
                }
                let x0 = image.delta(xi, &p.positions[ju]);
                let r = norm2(&x0).sqrt();
                if r == 0.0 {
                    return Err(SolidError::Coincide { first: i, second: ju, position: xi.to_vec() });
                }
                let v = p.volume[ju];
                all.push(Bond { x0, vfr: v * kernel.dw_dr(r) / r, vhw: v * kernel.w(r) / (r * r), j });
            }
            offsets.push(all.len() as u32);
        }
        let correction: Vec<Result<SMatrix<f64, D, D>, SolidError>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let bonds = &all[offsets[i] as usize..offsets[i + 1] as usize];
                let mut m = SMatrix::<f64, D, D>::zeros();
                for b in bonds {
                    let x = nalgebra::SVector::<f64, D>::from(b.x0);
                    m -= x * x.transpose() * b.vfr;
                }
                let inv = m.try_inverse();
                let condition = inv.map_or(f64::INFINITY, |inv| m.norm() * inv.norm());
                match inv {
                    Some(inv) if condition <= CONDITION_LIMIT => Ok(inv),
                    _ => Err(SolidError::ThinGrain {
                        particle: i,
                        grain: p.grain[i],
                        neighbours: bonds.len(),
                        dimension: D,
                        condition,
                        limit: CONDITION_LIMIT,
                    }),
                }
            })
            .collect();
        let correction = correction.into_iter().collect::<Result<Vec<_>, _>>()?;
        Ok(Reference { offsets, bonds: all, correction })
    }

    /// Bonds of particle i.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[Bond<D>] {
        &self.bonds[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
}
