//! Steady Stokes flow through the lattice by the two-relaxation-time (TRT) lattice Boltzmann
//! method, and the permeability it gives.
//!
//! Scheme (lattice units, Δx = Δt = 1, c_s² = 1/3): every time step each node takes the 19
//! populations streamed to it along the [`Domain`] link table (in place, in one array, by
//! the AA pattern of the `stream` module: even steps collide in the node's own slots, odd
//! steps stream in and out), then relaxes them in opposite pairs (Ginzburg, Verhaeghe &
//! d'Humières 2008, Commun. Comput. Phys. 3:427): the symmetric half f⁺ towards e⁺ = wᵢ ρ
//! with ω⁺ = 1/τ⁺, the antisymmetric half f⁻ towards e⁻ = 3 wᵢ cᵢ·j with ω⁻ = 1/τ⁻, where
//! Λ = (τ⁺ − ½)(τ⁻ − ½) is held at [`LbmParams::magic`]. The equilibrium is the linear
//! (Stokes) one, so there is no inertia at any velocity. The body force F acts on the image's
//! nodes only, by Guo's term restricted to the linear order: (1 − ω⁻/2) 3 wᵢ cᵢ·F with
//! j = Σ fᵢ cᵢ + F/2.
//!
//! With Λ = 3/16 halfway bounce-back puts a plane wall exactly midway between the fluid and
//! the solid node for Poiseuille flow, and for any Λ the steady solution (hence k) does not
//! depend on τ⁺ — which is what makes TRT, unlike single-relaxation BGK, usable as a
//! permeability reference (BGK's k drifts with viscosity).
//!
//! Permeability: k = μ q L / Δp with μ = ν = (τ⁺ − ½)/3 (ρ₀ = 1), q the Darcy velocity (mean
//! flux density over the image's volume, solid included), L the image length, and
//! Δp = F L + p̄_in − p̄_out, where p̄ = ρ̄/3 is the mean pressure on the buffer layer just
//! before the inlet face and just after the outlet face (the buffer's own small loss is not
//! charged to the sample). With no buffer Δp = F L.

use crate::domain::{Domain, Lateral};
use crate::error::LbmError;
use crate::inlet::{aitken, mirrored, Inlet, Stop};
use crate::lattice::{C, Q, W};
use crate::stream::{Populations, CHUNK};
use poresph_network::grid::{Axis, Grid};
use rayon::prelude::*;

/// Largest accepted τ⁺. The symmetric populations relax at ω⁺ = 1/τ⁺ per step while
/// τ⁻ − ½ = Λ/(τ⁺ − ½) → 0 takes the antisymmetric ones to the stability edge ω⁻ = 2, where the
/// force term (1 − ω⁻/2) vanishes: on a 4-voxel duct τ⁺ = 10³ still gave k to 1e-4 of τ⁺ = 10
/// (41 000 steps), 10⁶ left k five orders of magnitude off after 200 000 steps, and from
/// about 10¹⁶ τ⁻ rounds to ½ exactly and nothing is driven.
pub const TAU_MAX: f64 = 1000.0;

/// Parameters of a permeability run. All in lattice units (Δx = Δt = 1).
#[derive(Clone, Debug, serde::Serialize)]
pub struct LbmParams {
    /// Symmetric relaxation time τ⁺ in (½, [`TAU_MAX`]]; ν = (τ⁺ − ½)/3. k does not depend on it (TRT);
    /// it sets how fast the flow settles: momentum diffuses faster with a larger τ⁺, pressure
    /// with a smaller one. Default 0.8: on a 60³ Leopard crop it took 2200 steps to a change of
    /// 1e-5, against 3500 at 0.6, 2600 at 0.7, 2500 at 1.0 and 5100 at 1.5.
    pub tau: f64,
    /// Λ = (τ⁺ − ½)(τ⁻ − ½) > 0. Default 3/16: halfway bounce-back exact for plane Poiseuille.
    pub magic: f64,
    /// All-fluid layers before and after the image along the flow axis (reservoirs that
    /// spread the flow over the faces like the uniform face pressure of a pore network;
    /// the solid parts of the end faces are free-slip for them, see the `domain` module);
    /// 0 makes the image one period of a periodic medium. Default 8: k still rises with
    /// the buffer while the reservoir restricts the approach to the face's openings, and
    /// measured against 24 layers, 3 / 6 / 12 layers gave −5.5 / −1.5 / −0.3 % on the
    /// Leopard 100³ sandstone along z (few, wide openings on its faces) and −4.9 / −1.4 /
    /// −0.3 % on a tube at 45° (R = 6); blobs 128³ along x (many small openings) moved by
    /// about 1 % from 3 to 12 layers.
    pub buffer: usize,
    /// What the faces parallel to the flow are. Default [`Lateral::Mirror`].
    pub lateral: Lateral,
    /// What the faces normal to the flow are: `buffer` reservoirs or the image's mirror
    /// image as the rest of a period ([`Inlet`]; `buffer` is then ignored). Default
    /// [`Inlet::Buffer`].
    pub inlet: Inlet,
    /// When a run is converged ([`Stop`]). Default [`Stop::Change`].
    pub stop: Stop,
    /// Body force per unit volume along the flow axis. The equilibrium is linear, so k does
    /// not depend on it; it only sets the size of the density (pressure) variations, which
    /// must stay small for the lattice to be nearly incompressible. Default 1e-6.
    pub force: f64,
    /// Stop when k changed by less than this, relative, over each of two successive check
    /// intervals. Default 1e-6.
    pub tolerance: f64,
    /// Steps between convergence checks. Default 100.
    pub check_every: usize,
    /// Give up (result marked not converged) after this many steps. Default 200 000.
    pub max_steps: usize,
    /// Also return the flow field ([`LbmResult::field`]). Default false.
    pub field: bool,
}

impl Default for LbmParams {
    fn default() -> Self {
        LbmParams {
            tau: 0.8,
            magic: 3.0 / 16.0,
            buffer: 8,
            lateral: Lateral::Mirror,
            inlet: Inlet::Buffer,
            stop: Stop::Change,
            force: 1e-6,
            tolerance: 1e-6,
            check_every: 100,
            max_steps: 200_000,
            field: false,
        }
    }
}

impl LbmParams {
    fn validate(&self) -> Result<(), LbmError> {
        let bad = |name, must: &str, value| Err(LbmError::InvalidParameter { name, must: must.to_string(), value });
        if !(self.tau > 0.5 && self.tau <= TAU_MAX) {
            return bad("tau", &format!("in (0.5, {TAU_MAX}]"), self.tau);
        }
        if !(self.magic.is_finite() && self.magic > 0.0) {
            return bad("the magic parameter", "finite and > 0", self.magic);
        }
        if !(self.force.is_finite() && self.force > 0.0) {
            return bad("the body force", "finite and > 0", self.force);
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad("the tolerance", "finite and > 0", self.tolerance);
        }
        if self.check_every == 0 || self.max_steps < self.check_every {
            return Err(LbmError::InvalidCheckInterval { check_every: self.check_every, max_steps: self.max_steps });
        }
        Ok(())
    }

    /// Kinematic viscosity ν = (τ⁺ − ½)/3 (lattice units; also μ, as ρ₀ = 1).
    pub fn viscosity(&self) -> f64 {
        (self.tau - 0.5) / 3.0
    }
}

/// State reported at each convergence check.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Time steps done.
    pub step: usize,
    /// Current permeability estimate (voxel²).
    pub k_voxel2: f64,
    /// Relative change of k since the previous check.
    pub change: f64,
}

/// Result of one permeability run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LbmResult {
    /// Flow axis.
    pub axis: Axis,
    /// Whether a D3Q19 path links the inlet face to the outlet face; if not, k = 0 and no
    /// time step was run.
    pub percolating: bool,
    /// Permeability in voxel² (times the voxel size squared gives m²).
    pub k_voxel2: f64,
    /// Whether the convergence rule was met before `max_steps`.
    pub converged: bool,
    /// Time steps run.
    pub steps: usize,
    /// Relative change of k over the last check interval.
    pub change: f64,
    /// Fluid nodes of the lattice (pore voxels kept plus buffer nodes).
    pub fluid_nodes: usize,
    /// Pore voxels dropped as cut off from the flow.
    pub dropped_pore_voxels: usize,
    /// Darcy velocity q (lattice units).
    pub darcy_velocity: f64,
    /// Pressure drop Δp across the image, force included (lattice units).
    pub pressure_drop: f64,
    /// Largest |u| / c_s over the lattice at the end (the Mach number; the linear equilibrium
    /// has no inertia, but compressibility errors grow with it).
    pub max_mach: f64,
    /// With [`LbmParams::field`]: per image voxel (C order, x fastest), the velocity per unit
    /// driving, μ u L / Δp (voxel²; zero in solid and dropped voxels). It is Darcy's law
    /// resolved in space: its flow-axis component averaged over the image is k, and times
    /// (pressure gradient / viscosity) it is the velocity in m/s.
    #[serde(skip)]
    pub field: Option<Vec<[f32; 3]>>,
    /// With [`LbmParams::field`]: per image voxel, the driving pressure per unit driving,
    /// (p − F s) L / Δp (voxel; zero in solid and dropped voxels), with p = (ρ − 1)/3 and s the
    /// node's position along the flow axis: the body force F stands for a pressure gradient,
    /// so the difference of this field between two voxels is what drives flow between them,
    /// in the units of [`LbmResult::field`] (mean gradient 1 across the image, μ = 1). Only
    /// differences are meaningful.
    #[serde(skip)]
    pub pressure: Option<Vec<f32>>,
}

/// The relaxation rates and the per-direction force term of the image's nodes.
struct Collision {
    w_plus: f64,
    w_minus: f64,
    /// F along the flow axis as an (x, y, z) vector.
    force: [f64; 3],
    /// (1 − ω⁻/2) 3 wᵢ cᵢ·F.
    force_term: [f64; Q],
}

impl Collision {
    fn new(p: &LbmParams, axis: Axis) -> Self {
        let tau_minus = 0.5 + p.magic / (p.tau - 0.5);
        let w_minus = 1.0 / tau_minus;
        let mut force = [0.0; 3];
        force[axis.xyz_index()] = p.force;
        let mut force_term = [0.0; Q];
        for i in 0..Q {
            let cf: f64 = (0..3).map(|k| C[i][k] as f64 * force[k]).sum();
            force_term[i] = (1.0 - 0.5 * w_minus) * 3.0 * W[i] * cf;
        }
        Collision { w_plus: 1.0 / p.tau, w_minus, force, force_term }
    }

    /// Density and flux density j = Σ gᵢ cᵢ (+ F/2 on forced nodes) of incoming populations.
    fn moments(&self, g: &[f64; Q], forced: bool) -> (f64, [f64; 3]) {
        let mut rho = 0.0;
        let mut j = [0.0; 3];
        for i in 0..Q {
            rho += g[i];
            for k in 0..3 {
                j[k] += g[i] * C[i][k] as f64;
            }
        }
        if forced {
            for k in 0..3 {
                j[k] += 0.5 * self.force[k];
            }
        }
        (rho, j)
    }

    /// TRT relaxation of incoming populations `g`: the post-collision ones.
    fn relax(&self, g: &[f64; Q], forced: bool) -> [f64; Q] {
        let (rho, j) = self.moments(g, forced);
        let mut out = [0.0; Q];
        out[0] = g[0] - self.w_plus * (g[0] - W[0] * rho);
        for i in (1..Q).step_by(2) {
            let cj = C[i][0] as f64 * j[0] + C[i][1] as f64 * j[1] + C[i][2] as f64 * j[2];
            let sym = self.w_plus * (0.5 * (g[i] + g[i + 1]) - W[i] * rho);
            let anti = self.w_minus * (0.5 * (g[i] - g[i + 1]) - 3.0 * W[i] * cj);
            let ft = if forced { self.force_term[i] } else { 0.0 };
            out[i] = g[i] - sym - anti + ft;
            out[i + 1] = g[i + 1] - sym + anti - ft;
        }
        out
    }
}

/// One stream-and-collide step of the whole lattice.
fn step(dom: &Domain, col: &Collision, pop: &mut Populations) {
    let (lo, hi) = (dom.buffer as u32, (dom.buffer + dom.len) as u32);
    pop.step(dom, |n, g| col.relax(g, (lo..hi).contains(&dom.layer[n])));
}

/// Sums the check needs, over the nodes of a chunk.
#[derive(Clone, Copy, Default)]
struct Tally {
    /// Σ j along the flow axis over the image's nodes.
    flux: f64,
    /// Σ ρ and node count on the layer before the inlet face.
    rho_in: f64,
    n_in: usize,
    /// Σ ρ and node count on the layer after the outlet face.
    rho_out: f64,
    n_out: usize,
    max_u2: f64,
    finite: bool,
}

impl Tally {
    fn add(self, o: Tally) -> Tally {
        Tally {
            flux: self.flux + o.flux,
            rho_in: self.rho_in + o.rho_in,
            n_in: self.n_in + o.n_in,
            rho_out: self.rho_out + o.rho_out,
            n_out: self.n_out + o.n_out,
            max_u2: self.max_u2.max(o.max_u2),
            finite: self.finite && o.finite,
        }
    }
}

/// Moments of the populations the nodes collide next, reduced in a fixed chunk order (the
/// result does not depend on the thread count).
fn tally(dom: &Domain, col: &Collision, pop: &Populations) -> Tally {
    let a = dom.axis.xyz_index();
    let (lo, hi) = (dom.buffer as u32, (dom.buffer + dom.len) as u32);
    let (before, after) = (lo.wrapping_sub(1), hi);
    let parts: Vec<Tally> = (0..dom.nodes.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut t = Tally { finite: true, ..Tally::default() };
            for n in c * CHUNK..((c + 1) * CHUNK).min(dom.nodes) {
                let layer = dom.layer[n];
                let forced = (lo..hi).contains(&layer);
                let (rho, j) = col.moments(&pop.incoming(dom, n), forced);
                t.finite &= rho.is_finite() && j.iter().all(|v| v.is_finite());
                if forced {
                    t.flux += j[a];
                } else if dom.buffer > 0 && layer == before {
                    t.rho_in += rho;
                    t.n_in += 1;
                } else if dom.buffer > 0 && layer == after {
                    t.rho_out += rho;
                    t.n_out += 1;
                }
                t.max_u2 = t.max_u2.max((j[0] * j[0] + j[1] * j[1] + j[2] * j[2]) / (rho * rho));
            }
            t
        })
        .collect();
    parts.into_iter().fold(Tally { finite: true, ..Tally::default() }, Tally::add)
}

/// Permeability (voxel²) of the pore space `mask` (`true` = pore) along `axis`.
/// `progress` is called at every convergence check.
pub fn permeability(
    mask: &Grid<bool>,
    axis: Axis,
    params: &LbmParams,
    progress: &mut dyn FnMut(Progress),
) -> Result<LbmResult, LbmError> {
    params.validate()?;
    let pore = mask.count_true();
    if pore == 0 {
        return Err(LbmError::AllSolid);
    }
    if pore == mask.dims().len() && params.lateral == Lateral::Mirror {
        return Err(LbmError::NoSolid);
    }
    let doubled;
    let (lattice, buffer) = match params.inlet {
        Inlet::Buffer => (mask, params.buffer),
        Inlet::Mirror => {
            let dims = mask.dims().len();
            doubled = mirrored(mask, axis).ok_or(LbmError::TooLarge { nodes: dims.saturating_mul(2) })?;
            (&doubled, 0)
        }
    };
    let dom = Domain::new(lattice, axis, buffer, params.lateral)?;
    let mut result = LbmResult {
        axis,
        percolating: dom.percolating,
        k_voxel2: 0.0,
        converged: true,
        steps: 0,
        change: 0.0,
        fluid_nodes: dom.nodes,
        dropped_pore_voxels: if params.inlet == Inlet::Mirror { dom.dropped / 2 } else { dom.dropped },
        darcy_velocity: 0.0,
        pressure_drop: 0.0,
        max_mach: 0.0,
        field: None,
        pressure: None,
    };
    if !dom.percolating {
        return Ok(result);
    }
    let col = Collision::new(params, axis);
    let mut pop = Populations::at_rest(&dom);
    let (mut k_prev, mut calm_checks) = (f64::NAN, 0);
    // The last three checks' k, oldest first (NaN until three were made).
    let mut history = [f64::NAN; 3];
    result.converged = false;
    while result.steps < params.max_steps {
        for _ in 0..params.check_every {
            step(&dom, &col, &mut pop);
        }
        result.steps += params.check_every;
        let t = tally(&dom, &col, &pop);
        if !t.finite {
            return Err(LbmError::Diverged { step: result.steps });
        }
        let q = t.flux / (dom.len * dom.area) as f64;
        let mut dp = params.force * dom.len as f64;
        if t.n_in > 0 && t.n_out > 0 {
            dp += (t.rho_in / t.n_in as f64 - t.rho_out / t.n_out as f64) / 3.0;
        }
        let k_now = params.viscosity() * q * dom.len as f64 / dp;
        history = [history[1], history[2], k_now];
        let k = match params.stop {
            Stop::Aitken if history[0].is_finite() => aitken(history[0], history[1], history[2]),
            _ => k_now,
        };
        let change = ((k - k_prev) / k).abs();
        (result.k_voxel2, result.change, result.darcy_velocity, result.pressure_drop) = (k, change, q, dp);
        result.max_mach = (3.0 * t.max_u2).sqrt();
        progress(Progress { step: result.steps, k_voxel2: k, change });
        calm_checks = if change < params.tolerance { calm_checks + 1 } else { 0 };
        if calm_checks >= 2 {
            result.converged = true;
            break;
        }
        k_prev = k;
    }
    if params.field {
        let (u, p) = flow_field(lattice.dims().len(), &dom, &col, &pop, params, result.pressure_drop);
        (result.field, result.pressure) = match params.inlet {
            Inlet::Buffer => (Some(u), Some(p)),
            Inlet::Mirror => (Some(first_half(&u, mask, axis)), Some(first_half(&p, mask, axis))),
        };
    }
    Ok(result)
}

/// The values of a field on the mirrored lattice ([`Inlet::Mirror`]) at the image's own
/// voxels, the first half of the period.
fn first_half<T: Copy>(field: &[T], mask: &Grid<bool>, axis: Axis) -> Vec<T> {
    let d = mask.dims();
    let zyx = d.zyx();
    let mut twice = zyx;
    twice[axis.dims_index()] *= 2;
    (0..d.len())
        .map(|i| {
            let (z, y, x) = d.coords(i);
            field[(z * twice[1] + y) * twice[2] + x]
        })
        .collect()
}

/// μ u L / Δp and (p − F s) L / Δp per image voxel ([`LbmResult::field`],
/// [`LbmResult::pressure`]) for the pressure drop `dp` across the image.
fn flow_field(
    voxels: usize,
    dom: &Domain,
    col: &Collision,
    pop: &Populations,
    params: &LbmParams,
    dp: f64,
) -> (Vec<[f32; 3]>, Vec<f32>) {
    let scale = dom.len as f64 / dp;
    let mut u = vec![[0.0f32; 3]; voxels];
    let mut p = vec![0.0f32; voxels];
    for n in 0..dom.nodes {
        if dom.voxel[n] == u32::MAX {
            continue;
        }
        // Image nodes are the forced ones. u = j / ρ₀ with ρ₀ = 1, as in the Darcy velocity q
        // (the linear scheme's velocity); s is the node centre's distance from the inlet face.
        let (rho, j) = col.moments(&pop.incoming(dom, n), true);
        let s = (dom.layer[n] - dom.buffer as u32) as f64 + 0.5;
        u[dom.voxel[n] as usize] = j.map(|v| (v * params.viscosity() * scale) as f32);
        p[dom.voxel[n] as usize] = (((rho - 1.0) / 3.0 - params.force * s) * scale) as f32;
    }
    (u, p)
}
