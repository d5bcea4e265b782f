//! Adami, Hu & Adams 2012 generalised wall boundary condition for fixed wall particles.
//!
//! For each wall particle w, from its fluid neighbours f (r_wf = r_w − r_f):
//! - pressure (eq. 27): p_w = [Σ_f p_f W_wf + (g − a_w)·Σ_f ρ_f r_wf W_wf] / Σ_f W_wf, with g the
//!   body force per unit mass and a_w the wall's acceleration (0 for fixed walls; an elastic
//!   solid's particles set theirs, see `Walls::acc`);
//! - density from the inverse equation of state, ρ_w = ρ0 + p_w/c²;
//! - no-slip velocity (eqs. 22–23): u_w = 2 u_wall − ũ, ũ = Σ_f v_f W_wf / Σ_f W_wf (Shepard);
//! - a mirror particle (beyond a symmetry plane, standing for the reflected fluid) is the exact
//!   image of the fluid particle at its reflection: that particle's pressure and density, and
//!   its velocity with the components normal to the mirrored planes negated, so the plane
//!   carries no flow through it and no shear (a symmetry plane: free slip). A Shepard average
//!   would smooth the velocity along the plane and drag on a curved profile.
//!
//! A wall particle with no fluid neighbour gets p = 0, ρ = ρ0, u = u_wall (it exerts nothing).

use rayon::prelude::*;

use crate::density::Eos;
use crate::kernel::shapes::Shape;
use crate::kernel::{with_shape, Kernel};
use crate::neighbours::NeighbourList;
use crate::particles::{Fluid, Walls};
use crate::space::{norm2, Space};

/// Updates wall pressure, density and extrapolated velocity from the fluid (uses the fluid's
/// `vel_eval`, the velocity at the force-evaluation time). The solid wall particles
/// `0..morris_walls` carry their surface velocity instead, for Morris's mirror in the force pass
/// (0: none; an elastic solid's particles, appended after the fixed walls, stay Adami's).
#[allow(clippy::too_many_arguments)]
pub(crate) fn extrapolate<const D: usize>(
    walls: &mut Walls<D>,
    nwf: &NeighbourList,
    fluid: &Fluid<D>,
    kernel: &Kernel,
    space: &Space<D>,
    body: &[f64; D],
    eos: Eos,
    morris_walls: usize,
) {
    with_shape!(kernel, |shape| extrapolate_with(shape, walls, nwf, fluid, space, body, eos, morris_walls))
}

/// [`extrapolate`] for one kernel shape.
#[allow(clippy::too_many_arguments)]
fn extrapolate_with<S: Shape, const D: usize>(
    shape: S,
    walls: &mut Walls<D>,
    nwf: &NeighbourList,
    fluid: &Fluid<D>,
    space: &Space<D>,
    body: &[f64; D],
    eos: Eos,
    morris_walls: usize,
) {
    let image = space.min_image();
    let Walls { pos, surface_vel, mirror, partner, acc, vel, rho, p } = walls;
    let surface_vel = surface_vel.as_deref();
    let mirror = mirror.as_deref();
    let partner = partner.as_deref();
    let acc = acc.as_deref();
    vel.par_iter_mut().zip(rho.par_iter_mut()).zip(p.par_iter_mut()).enumerate().for_each(|(w, ((u, rw), pw))| {
        let xw = &pos[w];
        let mut sw = 0.0;
        let mut sp = 0.0;
        let mut srr = [0.0; D];
        let mut sv = [0.0; D];
        for &f in nwf.of(w) {
            let f = f as usize;
            let d = image.delta(xw, &fluid.pos[f]);
            let wk = shape.w(norm2(&d).sqrt());
            sw += wk;
            sp += fluid.p[f] * wk;
            let rw = fluid.rho[f] * wk;
            for k in 0..D {
                srr[k] += rw * d[k];
                sv[k] += fluid.vel_eval[f][k] * wk;
            }
        }
        let uw = surface_vel.map_or([0.0; D], |s| s[w]);
        let axes = mirror.map_or(0, |m| m[w]);
        let twin = partner.map_or(u32::MAX, |q| q[w]);
        if axes != 0 && twin != u32::MAX {
            let f = twin as usize;
            *pw = fluid.p[f];
            for k in 0..D {
                let flip = if axes & (1 << k) != 0 { -1.0 } else { 1.0 };
                u[k] = flip * fluid.vel_eval[f][k];
            }
        } else if sw > 0.0 {
            let aw = acc.map_or([0.0; D], |a| a[w]);
            let g_dot: f64 = (0..D).map(|k| (body[k] - aw[k]) * srr[k]).sum();
            *pw = (sp + g_dot) / sw;
            if axes != 0 {
                // A mirror particle whose image found no fluid particle: the reflected average.
                for k in 0..D {
                    let flip = if axes & (1 << k) != 0 { -1.0 } else { 1.0 };
                    u[k] = flip * sv[k] / sw;
                }
            } else if w < morris_walls {
                *u = uw;
            } else {
                for k in 0..D {
                    u[k] = 2.0 * uw[k] - sv[k] / sw;
                }
            }
        } else {
            *pw = 0.0;
            *u = uw;
        }
        *rw = eos.density(*pw);
    });
}
