//! Accelerations of the fluid particles: pressure, viscosity, body force, and the optional
//! transport-velocity shift.
//!
//! With r_ij = r_i − r_j, ∇_i W_ij = W'(r) r_ij/r, V = m/ρ:
//! - pressure (seed eq. 8, symmetric): −m Σ_j (p_i/ρ_i² + p_j/ρ_j²) ∇_i W_ij;
//! - viscosity, [`ViscosityModel::Morris`] (Morris 1997 eq. 8, constant μ):
//!   m Σ_j 2μ/(ρ_iρ_j) · r W'(r)/(r² + η²) · (v_i − v_j), η from
//!   [`Kernel::viscosity_regulariser2`];
//! - viscosity, [`ViscosityModel::LaplacianW`] (seed eq. 9): m Σ_j μ/(ρ_iρ_j) (v_j − v_i) ∇²W_ij;
//! - body force f (per unit mass);
//! - transport-velocity shift (Adami 2013 eq. 13, background pressure p_b):
//!   a_b = −(p_b/m) Σ_j (V_i² + V_j²) ∇_i W_ij.
//!
//! Wall neighbours enter every sum with their Adami pressure, density and extrapolated
//! velocity (see [`crate::walls`]). Every particle gathers its own sum in a fixed neighbour
//! order, so the result does not depend on the thread count; pairwise terms are antisymmetric,
//! so fluid–fluid forces conserve momentum to round-off.

use rayon::prelude::*;

use crate::config::ViscosityModel;
use crate::kernel::Kernel;
use crate::neighbours::NeighbourList;
use crate::particles::{Fluid, Walls};
use crate::space::{norm2, Space};

/// Constants of the force evaluation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ForceParams<const D: usize> {
    pub mass: f64,
    pub mu: f64,
    pub body: [f64; D],
    /// Morris regulariser η² (m²).
    pub eta2: f64,
    pub model: ViscosityModel,
    /// Background pressure p_b for the transport-velocity shift, when enabled.
    pub background_pressure: Option<f64>,
}

/// State of the particle on the other side of a pair.
struct Other<'a, const D: usize> {
    x: &'a [f64; D],
    v: &'a [f64; D],
    rho: f64,
    p: f64,
}

/// Per-particle sums, accumulated pair by pair.
struct Sums<const D: usize> {
    acc: [f64; D],
    shift: [f64; D],
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair<const D: usize>(
    s: &mut Sums<D>,
    xi: &[f64; D],
    vi: &[f64; D],
    rhoi: f64,
    pi_r2: f64,
    o: Other<'_, D>,
    k: &Kernel,
    space: &Space<D>,
    prm: &ForceParams<D>,
) {
    let d = space.delta(xi, o.x);
    let r2 = norm2(&d);
    let r = r2.sqrt();
    if r <= 0.0 {
        // Coincident particles: the pair direction is undefined and every term vanishes by
        // symmetry (W'(0) = 0 for the smooth kernels).
        return;
    }
    let dw = k.dw_dr(r);
    let fr = dw / r; // ∇_i W = fr · r_ij
    let pres = -prm.mass * (pi_r2 + o.p / (o.rho * o.rho)) * fr;
    let visc = match prm.model {
        ViscosityModel::Morris => prm.mass * 2.0 * prm.mu / (rhoi * o.rho) * (r * dw) / (r2 + prm.eta2),
        // (v_j − v_i)∇²W = −∇²W (v_i − v_j)
        ViscosityModel::LaplacianW => -prm.mass * prm.mu / (rhoi * o.rho) * k.laplacian(r),
    };
    for a in 0..D {
        s.acc[a] += pres * d[a] + visc * (vi[a] - o.v[a]);
    }
    if let Some(pb) = prm.background_pressure {
        let vi2 = prm.mass / rhoi;
        let vj2 = prm.mass / o.rho;
        let c = -(pb / prm.mass) * (vi2 * vi2 + vj2 * vj2) * fr;
        for a in 0..D {
            s.shift[a] += c * d[a];
        }
    }
}

/// Fills `fluid.acc` (and `fluid.shift` when the transport velocity is on) from the current
/// positions, densities, pressures and `vel_eval` velocities.
pub(crate) fn accelerations<const D: usize>(
    fluid: &mut Fluid<D>,
    walls: Option<(&Walls<D>, &NeighbourList)>,
    nff: &NeighbourList,
    kernel: &Kernel,
    space: &Space<D>,
    prm: &ForceParams<D>,
) {
    let Fluid { pos, vel_eval, acc, rho, p, shift, .. } = fluid;
    let (pos, vel, rho, p) = (&*pos, &*vel_eval, &*rho, &*p);
    let eval = |i: usize| -> Sums<D> {
        let mut s = Sums { acc: prm.body, shift: [0.0; D] };
        let (xi, vi, rhoi) = (&pos[i], &vel[i], rho[i]);
        let pi_r2 = p[i] / (rhoi * rhoi);
        for &j in nff.of(i) {
            let j = j as usize;
            let o = Other { x: &pos[j], v: &vel[j], rho: rho[j], p: p[j] };
            pair(&mut s, xi, vi, rhoi, pi_r2, o, kernel, space, prm);
        }
        if let Some((w, nfw)) = walls {
            for &j in nfw.of(i) {
                let j = j as usize;
                let o = Other { x: &w.pos[j], v: &w.vel[j], rho: w.rho[j], p: w.p[j] };
                pair(&mut s, xi, vi, rhoi, pi_r2, o, kernel, space, prm);
            }
        }
        s
    };
    match shift {
        Some(sh) => acc.par_iter_mut().zip(sh.par_iter_mut()).enumerate().for_each(|(i, (a, b))| {
            let s = eval(i);
            *a = s.acc;
            *b = s.shift;
        }),
        None => acc.par_iter_mut().enumerate().for_each(|(i, a)| *a = eval(i).acc),
    }
}
