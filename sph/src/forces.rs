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
//! Wall neighbours enter every sum with their Adami pressure and density, and in the viscous
//! term either with their Adami extrapolated velocity (see [`crate::walls`]) or, where the
//! scene gives its wall surface, by Morris's mirror (Morris, Fox & Zhu 1997 §2.3): the wall
//! particle moves at −(d_j/d_i)(v_i − u_wall) + u_wall with d_i, d_j the distances of the two
//! particles to the surface along their line, so v_i − v_j = β (v_i − u_wall) with
//! β = min(β_max, 1 + d_j/d_i) ([`crate::wall_surface`]). Every particle gathers its own sum in a fixed neighbour
//! order, so the result does not depend on the thread count; pairwise terms are antisymmetric,
//! so fluid–fluid forces conserve momentum to round-off.
//!
//! With a diffusing solute the same loops gather its Cleary–Monaghan sums ([`SoluteIn`]), so
//! the diffusion stage needs no neighbour pass of its own.

use rayon::prelude::*;

use crate::config::ViscosityModel;
use crate::kernel::shapes::Shape;
use crate::kernel::{with_shape, Kernel};
use crate::neighbours::{NeighbourList, PairValues};
use crate::solute::diffusion::radial;
use crate::space::{norm2, MinImage, Space};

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

/// What a pair term needs of the particle on the other side, packed into one cache line
/// (D = 3: 8 × f64 = 64 bytes) so each neighbour costs one memory fetch.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(crate) struct PairState<const D: usize> {
    pub x: [f64; D],
    pub v: [f64; D],
    /// p/ρ² (Pa·m⁶/kg²).
    pub p_rho2: f64,
    /// 1/ρ (m³/kg).
    pub inv_rho: f64,
}

/// Packs positions, velocities, densities and pressures into `out` (resized, reused).
pub(crate) fn pack<const D: usize>(
    x: &[[f64; D]],
    v: &[[f64; D]],
    rho: &[f64],
    p: &[f64],
    out: &mut Vec<PairState<D>>,
) {
    out.resize(x.len(), PairState { x: [0.0; D], v: [0.0; D], p_rho2: 0.0, inv_rho: 0.0 });
    out.par_iter_mut().enumerate().for_each(|(i, s)| {
        let inv = 1.0 / rho[i];
        *s = PairState { x: x[i], v: v[i], p_rho2: p[i] * inv * inv, inv_rho: inv };
    });
}

/// Per-particle sums, accumulated pair by pair.
struct Sums<const D: usize> {
    acc: [f64; D],
    shift: [f64; D],
    /// Solute: Σ_j w_j k_ij (c_j − c_i) and Σ_j w_j k_ij with k_ij = K_ij/m (see [`SoluteIn`]).
    sol: f64,
    solk: f64,
}

impl<const D: usize> Sums<D> {
    fn new(acc: [f64; D]) -> Self {
        Sums { acc, shift: [0.0; D], sol: 0.0, solk: 0.0 }
    }
}

/// The solute's part of the force pass: the diffusion sums of [`crate::solute`]'s operator,
/// rate_i = m [Σ_j K_ij/m (c_j − c_i) + ½ Σ_w K_iw/m (c̄_w − c_i)], gathered over the same pairs
/// as the forces. K_ij takes the Morris viscous factor of the pair where the viscosity model
/// has it (−[`radial`] to the bit), else [`radial`]: the same bits as the solute's own pass.
#[derive(Clone, Copy)]
pub(crate) struct SoluteIn<'a> {
    /// C/C0 of the fluid particles (solver order).
    pub c: &'a [f64],
    /// The walls' mirror values c̄_w (one per wall particle).
    pub mirror: &'a [f64],
    /// Skip pairs straddling the periodic face of this axis: (axis, half the box length).
    pub cut: Option<(usize, f64)>,
}

/// What a pair term takes beyond the other particle's packed state: Morris's β of a wall pair
/// (1 otherwise), and with a solute the other side's concentration and the pair's weight in
/// the diffusion sum (1 fluid, ½ wall).
#[derive(Clone, Copy)]
struct Extra {
    beta: f64,
    c: f64,
    weight: f64,
}

/// The radial factor g of the viscous term visc_i·g/ρ_j·(v_i − v_j), fixed per pass as a const
/// generic of the pair loop: Morris with η = 0, g = W'/r ...
const MORRIS: u8 = 0;
/// ... Morris regularised (cosine kernel), g = r·W'/(r² + η²) ...
const MORRIS_REGULARISED: u8 = 1;
/// ... or the seed's ∇²W, g = ∇²W.
const LAPLACIAN_W: u8 = 2;

/// The `cut` of a pass without one (never read: `CUT` is false).
const NO_CUT: (usize, f64) = (0, f64::INFINITY);

/// Particle i's side of its pair terms, with the factors that do not depend on j hoisted out
/// of the neighbour loop.
struct Me<const D: usize> {
    x: [f64; D],
    v: [f64; D],
    p_rho2: f64,
    /// 2mμ/ρ_i (Morris) or −mμ/ρ_i (∇²W).
    visc: f64,
    /// V_i² = (m/ρ_i)² for the transport-velocity shift.
    vol2: f64,
    inv_rho: f64,
    /// C/C0 (0 without a solute).
    c: f64,
}

impl<const D: usize> Me<D> {
    fn new(s: &PairState<D>, prm: &ForceParams<D>) -> Self {
        let visc = match prm.model {
            ViscosityModel::Morris => prm.mass * 2.0 * prm.mu * s.inv_rho,
            ViscosityModel::LaplacianW => -prm.mass * prm.mu * s.inv_rho,
        };
        let vi = prm.mass * s.inv_rho;
        Me { x: s.x, v: s.v, p_rho2: s.p_rho2, visc, vol2: vi * vi, inv_rho: s.inv_rho, c: 0.0 }
    }
}

/// Adds the pair term of neighbour `o` to the sums of particle `me`. Pairs beyond the support
/// (Verlet skin) add exact zeros, as the shapes vanish there; coincident particles have no pair
/// direction and every term vanishes by symmetry (W'(0) = 0 for smooth kernels), so they are
/// skipped (a branch that is never taken in practice). `beta` scales the viscous velocity
/// difference: 1, or Morris's β of a wall pair ([`WallPass::beta`]). `G` selects the viscous factor;
/// `SHIFT`: the transport-velocity shift is on (`prm.background_pressure` is `Some`); `WRAP` as
/// in [`MinImage::delta_if`] (skin pairs given a wrong separation still add exact zeros); `SOL`:
/// the solute's sums too; `CUT`: skipping pairs across the face `cut` = (axis, half the box
/// length), needed only for particles within the support of that face ([`MinImage::near_face`]:
/// elsewhere the straddling pairs lie beyond the support and add zeros anyway).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair<
    S: Shape,
    const D: usize,
    const G: u8,
    const SHIFT: bool,
    const WRAP: bool,
    const SOL: bool,
    const CUT: bool,
>(
    s: &mut Sums<D>,
    me: &Me<D>,
    o: &PairState<D>,
    x: Extra,
    k: S,
    image: &MinImage<D>,
    prm: &ForceParams<D>,
    (axis, half): (usize, f64),
) {
    let beta = x.beta;
    let d = image.delta_if::<WRAP>(&me.x, &o.x);
    let r2 = norm2(&d);
    if r2 == 0.0 {
        return;
    }
    let r = r2.sqrt();
    let fr = k.dw_dr_over_r(r); // ∇_i W = fr · r_ij
    let pres = -prm.mass * (me.p_rho2 + o.p_rho2) * fr;
    let g = match G {
        MORRIS => fr,
        MORRIS_REGULARISED => r * k.dw_dr(r) / (r2 + prm.eta2),
        // (v_j − v_i)∇²W = −∇²W (v_i − v_j): the sign is in `me.visc`.
        _ => k.laplacian(r),
    };
    let visc = me.visc * o.inv_rho * g * beta;
    for a in 0..D {
        s.acc[a] += pres * d[a] + visc * (me.v[a] - o.v[a]);
    }
    if let (true, Some(pb)) = (SHIFT, prm.background_pressure) {
        let vj = prm.mass * o.inv_rho;
        let c = -(pb / prm.mass) * (me.vol2 + vj * vj) * fr;
        for a in 0..D {
            s.shift[a] += c * d[a];
        }
    }
    if SOL {
        // Morris's viscous factor is −radial to the bit (the same W'(r)/r, or r W'(r)/(r² + η²)
        // with the sign in front), so it is not formed twice.
        let radial = match G {
            MORRIS | MORRIS_REGULARISED => -g,
            _ if prm.eta2 == 0.0 => radial::<S, false>(k, r2, 0.0),
            _ => radial::<S, true>(k, r2, prm.eta2),
        };
        let mut kij = (me.inv_rho + o.inv_rho) * radial;
        if CUT && (me.x[axis] - o.x[axis]).abs() > half {
            kij = 0.0;
        }
        s.sol += x.weight * (kij * (x.c - me.c));
        s.solk += x.weight * kij;
    }
}

/// What every pair term of a pass shares: the kernel shape, the minimum image, the constants
/// and the solute's cut face (axis, half the box length).
struct PairCtx<'a, S, const D: usize> {
    shape: S,
    image: &'a MinImage<D>,
    prm: &'a ForceParams<D>,
    face: (usize, f64),
}

/// The pair terms of `me` with the particles `list` of `other`, in list order; `extra(n, j)`
/// gives what the n-th pair (partner j) takes beyond the packed state. `(wrap, cut)`: the
/// minimum image is needed (not [`MinImage::interior`]), and the solute's face cut (only with
/// `wrap`; see [`pair`]).
#[inline(always)]
fn pairs<S: Shape, const D: usize, const G: u8, const SHIFT: bool, const SOL: bool>(
    s: &mut Sums<D>,
    me: &Me<D>,
    list: &[u32],
    other: &[PairState<D>],
    extra: impl Fn(usize, usize) -> Extra,
    ctx: &PairCtx<'_, S, D>,
    (wrap, cut): (bool, bool),
) {
    let (k, image, prm, face) = (ctx.shape, ctx.image, ctx.prm, ctx.face);
    macro_rules! each {
        ($wrap:literal, $cut:literal) => {
            for (n, &j) in list.iter().enumerate() {
                let j = j as usize;
                pair::<S, D, G, SHIFT, $wrap, SOL, $cut>(s, me, &other[j], extra(n, j), k, image, prm, face);
            }
        };
    }
    match (wrap, cut) {
        (false, _) => each!(false, false),
        (true, false) => each!(true, false),
        (true, true) => each!(true, true),
    }
}

/// Fills `acc` (and `shift` when the transport velocity is on) from the packed fluid states
/// (positions, `vel_eval` velocities, densities, pressures) and, with walls, the packed wall
/// states and fluid→wall lists. With `solute`, also its diffusion rates into the slice given
/// (see [`SoluteIn`]), returning max_i m Σ_j w_j k_ij (1/m²; 0 without a solute).
#[allow(clippy::too_many_arguments)]
pub(crate) fn accelerations<const D: usize>(
    acc: &mut [[f64; D]],
    shift: Option<&mut [[f64; D]]>,
    fluid: &[PairState<D>],
    walls: Option<WallPass<'_, D>>,
    nff: &NeighbourList,
    kernel: &Kernel,
    space: &Space<D>,
    prm: &ForceParams<D>,
    solute: Option<(SoluteIn<'_>, &mut [f64])>,
) -> f64 {
    let g = viscous_factor(prm);
    let (sol, rate) = solute.map_or((None, None), |(s, r)| (Some(s), Some(r)));
    let lists = PassInput { fluid, walls, nff, space, prm, sol };
    with_shape!(kernel, |shape| match g {
        MORRIS => lists.dispatch::<_, MORRIS>(shape, acc, shift, rate),
        MORRIS_REGULARISED => lists.dispatch::<_, MORRIS_REGULARISED>(shape, acc, shift, rate),
        _ => lists.dispatch::<_, LAPLACIAN_W>(shape, acc, shift, rate),
    })
}

/// The wall side of the force pass.
#[derive(Clone, Copy)]
pub(crate) struct WallPass<'a, const D: usize> {
    /// Packed wall states.
    pub states: &'a [PairState<D>],
    /// Wall neighbours of each fluid particle.
    pub nfw: &'a NeighbourList,
    /// Per fluid–wall pair, Morris's β (v_i − v_j = β (v_i − u_wall), the packed wall velocity
    /// being u_wall); `None`: the Adami velocity is packed and β = 1.
    pub beta: Option<&'a PairValues>,
}

/// The viscous factor `G` of the pair loops for the configured model.
fn viscous_factor<const D: usize>(prm: &ForceParams<D>) -> u8 {
    match prm.model {
        ViscosityModel::Morris if prm.eta2 == 0.0 => MORRIS,
        ViscosityModel::Morris => MORRIS_REGULARISED,
        ViscosityModel::LaplacianW => LAPLACIAN_W,
    }
}

/// The fluid's force on the wall particles `first..first + out.len()` (N; N/m in 2-D): for each
/// such wall particle w, −m Σ_{f ∈ nwf(w)} a_{f←w}, where a_{f←w} is the wall term of fluid
/// particle f's acceleration computed by the same `pair` as in [`accelerations`] (same packed
/// states, so the same value). Fluid and walls thus exchange momentum pair by pair: the fluid's
/// and the walls' momentum changes cancel to round-off. The transport-velocity shift is an
/// advection correction, not a force, and has no reaction.
#[allow(clippy::too_many_arguments)]
pub(crate) fn wall_reactions<const D: usize>(
    out: &mut [[f64; D]],
    first: usize,
    fluid: &[PairState<D>],
    walls: &[PairState<D>],
    nwf: &NeighbourList,
    kernel: &Kernel,
    space: &Space<D>,
    prm: &ForceParams<D>,
) {
    fn run<S: Shape, const D: usize, const G: u8>(
        shape: S,
        out: &mut [[f64; D]],
        first: usize,
        fluid: &[PairState<D>],
        walls: &[PairState<D>],
        nwf: &NeighbourList,
        image: &MinImage<D>,
        prm: &ForceParams<D>,
    ) {
        out.par_iter_mut().enumerate().for_each(|(s, f)| {
            let w = first + s;
            let mut total = [0.0; D];
            for &i in nwf.of(w) {
                let me = Me::new(&fluid[i as usize], prm);
                let mut term = Sums::new([0.0; D]);
                let x = Extra { beta: 1.0, c: 0.0, weight: 0.0 };
                pair::<S, D, G, false, true, false, false>(&mut term, &me, &walls[w], x, shape, image, prm, NO_CUT);
                for a in 0..D {
                    total[a] -= prm.mass * term.acc[a];
                }
            }
            *f = total;
        });
    }
    let image = space.min_image();
    let g = viscous_factor(prm);
    with_shape!(kernel, |shape| match g {
        MORRIS => run::<_, D, MORRIS>(shape, out, first, fluid, walls, nwf, &image, prm),
        MORRIS_REGULARISED => run::<_, D, MORRIS_REGULARISED>(shape, out, first, fluid, walls, nwf, &image, prm),
        _ => run::<_, D, LAPLACIAN_W>(shape, out, first, fluid, walls, nwf, &image, prm),
    })
}

/// What the force pass reads.
struct PassInput<'a, const D: usize> {
    fluid: &'a [PairState<D>],
    walls: Option<WallPass<'a, D>>,
    nff: &'a NeighbourList,
    space: &'a Space<D>,
    prm: &'a ForceParams<D>,
    sol: Option<SoluteIn<'a>>,
}

impl<const D: usize> PassInput<'_, D> {
    /// [`Self::run`] for the shift and solute settings; `rate` is `Some` exactly when `self.sol`.
    fn dispatch<S: Shape, const G: u8>(
        &self,
        shape: S,
        acc: &mut [[f64; D]],
        shift: Option<&mut [[f64; D]]>,
        rate: Option<&mut [f64]>,
    ) -> f64 {
        match (shift.is_some(), rate.is_some()) {
            (false, false) => self.run::<S, G, false, false>(shape, acc, shift, rate),
            (true, false) => self.run::<S, G, true, false>(shape, acc, shift, rate),
            (false, true) => self.run::<S, G, false, true>(shape, acc, shift, rate),
            (true, true) => self.run::<S, G, true, true>(shape, acc, shift, rate),
        }
    }

    /// The force pass for one kernel shape, viscous factor `G`, shift and solute setting;
    /// `shift` is `Some` exactly when `SHIFT`, `rate` and `self.sol` exactly when `SOL`.
    fn run<S: Shape, const G: u8, const SHIFT: bool, const SOL: bool>(
        &self,
        shape: S,
        acc: &mut [[f64; D]],
        shift: Option<&mut [[f64; D]]>,
        rate: Option<&mut [f64]>,
    ) -> f64 {
        let image = self.space.min_image();
        let prm = self.prm;
        let reach = shape.support();
        let (c, mirror, cut) = self.sol.map_or((&[][..], &[][..], None), |s| (s.c, s.mirror, s.cut));
        let ctx = PairCtx { shape, image: &image, prm, face: cut.unwrap_or(NO_CUT) };
        let eval = |i: usize| -> Sums<D> {
            let mut s = Sums::new(prm.body);
            let mut me = Me::new(&self.fluid[i], prm);
            if SOL {
                me.c = c[i];
            }
            let wrap = !image.interior(&me.x, reach);
            let cut_here = SOL && wrap && cut.is_some_and(|(a, _)| image.near_face(&me.x, a, reach));
            let fluid = |_, j: usize| Extra { beta: 1.0, c: if SOL { c[j] } else { 0.0 }, weight: 1.0 };
            pairs::<S, D, G, SHIFT, SOL>(&mut s, &me, self.nff.of(i), self.fluid, fluid, &ctx, (wrap, cut_here));
            if let Some(w) = self.walls {
                let (list, mode) = (w.nfw.of(i), (true, cut_here));
                let wall = |j: usize| if SOL { mirror[j] } else { 0.0 };
                match w.beta {
                    None => {
                        let x = |_, j| Extra { beta: 1.0, c: wall(j), weight: 0.5 };
                        pairs::<S, D, G, SHIFT, SOL>(&mut s, &me, list, w.states, x, &ctx, mode);
                    }
                    Some(beta) => {
                        let b = w.nfw.values_of(beta, i);
                        let x = |n: usize, j| Extra { beta: b[n], c: wall(j), weight: 0.5 };
                        pairs::<S, D, G, SHIFT, SOL>(&mut s, &me, list, w.states, x, &ctx, mode);
                    }
                }
            }
            s
        };
        let mass = prm.mass;
        match (shift, rate) {
            (Some(sh), Some(r)) => acc
                .par_iter_mut()
                .zip(sh.par_iter_mut())
                .zip(r.par_iter_mut())
                .enumerate()
                .map(|(i, ((a, b), q))| {
                    let s = eval(i);
                    (*a, *b, *q) = (s.acc, s.shift, mass * s.sol);
                    mass * s.solk
                })
                .reduce(|| 0.0, f64::max),
            (None, Some(r)) => acc
                .par_iter_mut()
                .zip(r.par_iter_mut())
                .enumerate()
                .map(|(i, (a, q))| {
                    let s = eval(i);
                    (*a, *q) = (s.acc, mass * s.sol);
                    mass * s.solk
                })
                .reduce(|| 0.0, f64::max),
            (Some(sh), None) => {
                acc.par_iter_mut().zip(sh.par_iter_mut()).enumerate().for_each(|(i, (a, b))| {
                    let s = eval(i);
                    *a = s.acc;
                    *b = s.shift;
                });
                0.0
            }
            (None, None) => {
                acc.par_iter_mut().enumerate().for_each(|(i, a)| *a = eval(i).acc);
                0.0
            }
        }
    }
}
