//! Molecular diffusion on the fluid particles: the conduction operator of Cleary & Monaghan
//! 1999 (J. Comput. Phys. 148:227) for a constant diffusivity, the Brookshaw form of the
//! Laplacian,
//!
//!   dc_i/dt = D_m Σ_j K_ij (c_j − c_i),   K_ij = −m (1/ρ_i + 1/ρ_j) r_ij·∇_iW_ij / (r_ij² + η²),
//!
//! with the kernel's η of [`crate::Kernel::viscosity_regulariser2`] (0 for the smooth kernels,
//! so K_ij = −m (1/ρ_i + 1/ρ_j) W'(r)/r ≥ 0). It is the operator of the Morris viscosity, the
//! one the flow is already validated with: first derivatives of W only (robust on disordered
//! particles, unlike ∇²W), and K_ij = K_ji bit for bit, so the solute Σ_i m c_i is conserved
//! to round-off. On a perfect lattice the operator scales the Laplacian of a quadratic by
//! [`crate::Kernel::lattice_viscous_factor`]/(σ0 Δx^D): 1.0007 (quintic, h = Δx, 2-D) and
//! 0.964 (Wendland C2, h = 1.3 Δx, 2-D): the effective diffusivity of a run is D_m times it.
//!
//! Walls take part through a zero-gradient mirror: before each pass every wall particle w takes
//! the Shepard average of its fluid neighbours with the operator's own weights,
//!
//!   c̄_w = Σ_k K_kw c_k / Σ_k K_kw,
//!
//! and each fluid–wall pair adds ½ K_iw (c̄_w − c_i). Then no solute enters the walls, to
//! round-off: Σ_i ½ K_iw (c̄_w − c_i) = ½ (c̄_w Σ_i K_iw − Σ_i K_iw c_i) = 0 for every w, so a wall
//! particle is a relay that passes solute between its fluid neighbours, the coupling
//! A_ik = ½ Σ_w K_iw K_kw / Σ_l K_lw, symmetric in i and k. The ½: a relay path i → w → k spans
//! both pair separations, and its second moment along a direction e is
//! Σ_ik A_ik (e·x_ik)² = Σ_iw K_iw (e·x_iw)² − Σ_w (Σ_i K_iw e·x_iw)²/Σ_i K_iw, the complete
//! kernel's wall-pair moment Σ_iw K_iw (e·x_iw)² wherever the wall's fluid neighbours are balanced
//! along e about it (e along a flat wall). So along a wall the section-averaged operator has the
//! full kernel's second moment, and the axial diffusivity in a gap one or two particles wide is
//! that of the open lattice, while across the wall the last term takes the moment away (no
//! flux). c̄_w is a convex combination of fluid values and the weights stay positive, so the
//! explicit update keeps its maximum principle. With an inlet the pairs straddling the
//! inlet/outlet face are skipped, fluid–wall pairs included (see [`super::InletBoundary`]).
//! Each particle gathers its own sums in list order, so the result does not depend on the
//! thread count.

use rayon::prelude::*;

use crate::forces::PairState;
use crate::kernel::shapes::Shape;
use crate::kernel::{with_shape, Kernel};
use crate::neighbours::NeighbourList;
use crate::space::{norm2, MinImage, Space};

/// The walls as the diffusion pass sees them.
#[derive(Clone, Copy)]
pub(crate) struct WallInput<'a, const D: usize> {
    /// Packed wall states (positions and 1/ρ are read).
    pub pack: &'a [PairState<D>],
    /// Wall neighbours of each fluid particle.
    pub nfw: &'a NeighbourList,
    /// Fluid neighbours of each wall particle (the same pairs as `nfw`).
    pub nwf: &'a NeighbourList,
}

/// What the diffusion pass reads.
#[derive(Clone, Copy)]
pub(crate) struct DiffusionInput<'a, const D: usize> {
    /// Packed fluid states (positions and 1/ρ are read).
    pub pack: &'a [PairState<D>],
    /// Concentrations, solver order.
    pub c: &'a [f64],
    /// Fluid–fluid neighbour lists.
    pub nff: &'a NeighbourList,
    /// The walls, when the scene has any.
    pub walls: Option<WallInput<'a, D>>,
    pub kernel: &'a Kernel,
    pub space: &'a Space<D>,
    /// Particle mass m (kg; kg/m in 2-D).
    pub mass: f64,
    /// Skip pairs straddling the periodic face of this axis: (axis, half the box length).
    pub cut: Option<(usize, f64)>,
}

/// Fills `mirror[w] = c̄_w` (the walls' zero-gradient values, 0 for a wall particle with no
/// fluid within the support), then `rate[i] = Σ_j K_ij (c_j − c_i) + ½ Σ_w K_iw (c̄_w − c_i)`
/// (concentration/m²; multiply by D_m for dc/dt), and returns
/// max_i (Σ_j K_ij + ½ Σ_w K_iw) (1/m²), the bound of the explicit update's convexity.
/// `mirror` has one entry per wall particle (empty without walls).
pub(crate) fn rates<const D: usize>(rate: &mut [f64], mirror: &mut [f64], input: &DiffusionInput<'_, D>) -> f64 {
    dispatch(Some(rate), mirror, input)
}

/// Only the walls' mirror values c̄_w of [`rates`], for the force pass that gathers the fluid
/// sums itself ([`crate::forces::SoluteIn`]).
pub(crate) fn mirror_values<const D: usize>(mirror: &mut [f64], input: &DiffusionInput<'_, D>) {
    dispatch(None, mirror, input);
}

fn dispatch<const D: usize>(rate: Option<&mut [f64]>, mirror: &mut [f64], input: &DiffusionInput<'_, D>) -> f64 {
    let eta2 = input.kernel.viscosity_regulariser2();
    with_shape!(input.kernel, |shape| match (eta2 == 0.0, input.cut.is_some()) {
        (true, false) => pass::<_, D, false, false>(shape, rate, mirror, input, eta2),
        (true, true) => pass::<_, D, false, true>(shape, rate, mirror, input, eta2),
        (false, false) => pass::<_, D, true, false>(shape, rate, mirror, input, eta2),
        (false, true) => pass::<_, D, true, true>(shape, rate, mirror, input, eta2),
    })
}

/// One side of a pair sum: the particles on the other side, their values and the lists.
struct Side<'a, const D: usize> {
    pack: &'a [PairState<D>],
    values: &'a [f64],
    lists: &'a NeighbourList,
}

/// The pass for one kernel shape; `REG`: η > 0; `CUT`: an inlet face is cut.
fn pass<S: Shape, const D: usize, const REG: bool, const CUT: bool>(
    shape: S,
    rate: Option<&mut [f64]>,
    mirror: &mut [f64],
    input: &DiffusionInput<'_, D>,
    eta2: f64,
) -> f64 {
    let image = input.space.min_image();
    let reach = shape.support();
    let (axis, half) = input.cut.unwrap_or((0, f64::INFINITY));
    // (Σ_j k_ij (v_j − v_i), Σ_j k_ij) of `me` against `other`; only a particle within the
    // support of the cut face has pairs across it within the support.
    let sums = |me: &PairState<D>, vi: f64, list: &[u32], other: &Side<'_, D>| {
        if image.interior(&me.x, reach) {
            row::<S, D, REG, false, false>(shape, &image, me, vi, other, list, eta2, axis, half)
        } else if CUT && image.near_face(&me.x, axis, reach) {
            row::<S, D, REG, true, true>(shape, &image, me, vi, other, list, eta2, axis, half)
        } else {
            row::<S, D, REG, true, false>(shape, &image, me, vi, other, list, eta2, axis, half)
        }
    };
    let fluid = Side { pack: input.pack, values: input.c, lists: input.nff };
    if let Some(w) = &input.walls {
        mirror.par_iter_mut().enumerate().for_each(|(j, out)| {
            let (s, k) = sums(&w.pack[j], 0.0, w.nwf.of(j), &fluid);
            *out = if k > 0.0 { s / k } else { 0.0 };
        });
    }
    let Some(rate) = rate else { return 0.0 };
    let walls = input.walls.as_ref().map(|w| Side { pack: w.pack, values: &*mirror, lists: w.nfw });
    let mass = input.mass;
    rate.par_iter_mut()
        .enumerate()
        .map(|(i, out)| {
            let me = &input.pack[i];
            let ci = input.c[i];
            let (mut s, mut k) = sums(me, ci, fluid.lists.of(i), &fluid);
            if let Some(w) = &walls {
                let (sw, kw) = sums(me, ci, w.lists.of(i), w);
                s += 0.5 * sw;
                k += 0.5 * kw;
            }
            *out = mass * s;
            mass * k
        })
        .reduce(|| 0.0, f64::max)
}

/// The radial factor of K_ij/(m (1/ρ_i + 1/ρ_j)) at squared separation `r2` > 0 (1/m^(D+2)):
/// −W'(r)/r, or −r W'(r)/(r² + η²) when `REG`. The one formula of both diffusion passes (this
/// module's and the one folded into the force pass, [`crate::forces`]), so K_ij is the same
/// bits in each and the walls' relay stays exactly conservative.
#[inline(always)]
pub(crate) fn radial<S: Shape, const REG: bool>(shape: S, r2: f64, eta2: f64) -> f64 {
    if REG {
        let r = r2.sqrt();
        -r * shape.dw_dr(r) / (r2 + eta2)
    } else {
        -shape.dw_dr_over_r(r2.sqrt())
    }
}

/// (Σ_j k_ij (v_j − v_i), Σ_j k_ij) over one list into `other` with k_ij = K_ij / m; each pair
/// term is formed as k_ij (v_j − v_i), exactly antisymmetric in i and j (k_ij = k_ji bit for bit:
/// the separation is negated exactly, the sum of 1/ρ commutes), and a uniform neighbourhood
/// adds exact zeros. `WRAP` as in
/// [`MinImage::delta_if`]; `CUT`: pairs whose plain separation along `axis` exceeds `half` (the
/// minimum image crosses the face) add nothing.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn row<S: Shape, const D: usize, const REG: bool, const WRAP: bool, const CUT: bool>(
    shape: S,
    image: &MinImage<D>,
    me: &PairState<D>,
    ci: f64,
    other: &Side<'_, D>,
    list: &[u32],
    eta2: f64,
    axis: usize,
    half: f64,
) -> (f64, f64) {
    let (mut s, mut k) = (0.0, 0.0);
    for &j in list {
        let j = j as usize;
        let o = &other.pack[j];
        let d = image.delta_if::<WRAP>(&me.x, &o.x);
        let r2 = norm2(&d);
        // Coincident particles: no direction, and W'(r)/r is finite, but the regularised form
        // would divide 0 by η²; both add nothing meaningful, so skip (never taken in practice).
        if r2 == 0.0 {
            continue;
        }
        let mut kij = (me.inv_rho + o.inv_rho) * radial::<S, REG>(shape, r2, eta2);
        if CUT && (me.x[axis] - o.x[axis]).abs() > half {
            kij = 0.0;
        }
        s += kij * (other.values[j] - ci);
        k += kij;
    }
    (s, k)
}
