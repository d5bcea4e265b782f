//! Per-grain read-out: displacement, the fluid's force, mean stress, pore pressure and the
//! effective stress (Terzaghi).
//!
//! Sign convention of soil mechanics here: stresses compression-positive. The grain's mean
//! stress is σ_m = −tr(σ̄)/D with σ̄ = Σ v σ / Σ v the average of the particles' Cauchy stress
//! (tension positive) over the grain's current volume (v = J V, J = det F); in 2-D (plane
//! strain) the in-plane mean. The effective stress σ' = σ_m − p is what the skeleton carries
//! beyond the pore pressure: 0 for a grain at rest in a fluid at uniform pressure (σ = −p I).
//!
//! Which p ([`PressureBasis`]):
//! - a **closed** grain (a free body: nothing clamped or on a symmetry plane, bonded to no
//!   other grain, not through a periodic face onto itself) takes the pore pressure it carries,
//!   the virial of the fluid's pressure forces f_b about its centroid y_c:
//!   p = −Σ_b f_b·(y_b − y_c) / (D Σ v). At static equilibrium the virial of all external
//!   forces equals Σ V τ (τ = P Fᵀ = J σ; f = −∂U/∂x with F linear in the positions), so a
//!   grain at rest in a uniform pressure has σ' = 0 at any resolution and any E, and a linear
//!   pressure field adds nothing to p (the lever arms sum to zero about the centroid). The
//!   fluid pushes on particles up to the kernel support deep, so this p is below the fluid's
//!   pressure by the same surface-layer factor as σ_m (1 − 1.55 Δx/L for a lattice-aligned
//!   square grain of side L, sph/tests/effective_stress.rs);
//! - any other grain (the frame: clamped, on a symmetry plane, periodic, or bonded on) has no
//!   such balance (its supports carry load too); it takes the mean Adami wall pressure over
//!   its wetted particles (those with fluid neighbours), and σ' carries that surface-layer
//!   bias: −1.55 p Δx/L at rest for the square grain.

use std::collections::BTreeMap;

use nalgebra::SMatrix;
use serde::Serialize;

use super::body::ElasticSolid;
use super::material::determinant;

/// Which pore pressure a grain's effective stress subtracts (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PressureBasis {
    /// The virial of the fluid's pressure forces (a closed grain): σ' = 0 at rest exactly.
    Virial,
    /// The mean wall pressure on the wetted particles (the frame, or a grain through a periodic
    /// face or bonded to another): σ' first order in Δx / grain size at rest.
    WettedMean,
}

/// One grain's numbers (SI; forces in N/m and volumes in m² in 2-D).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GrainReport {
    /// Grain id.
    pub grain: u32,
    /// Particles in the grain.
    pub particles: usize,
    /// Of which clamped.
    pub clamped_particles: usize,
    /// Reference volume Σ V (m³).
    pub volume_m3: f64,
    /// Volume-weighted mean displacement (m), length D.
    pub mean_displacement_m: Vec<f64>,
    /// Largest particle displacement |x − X| (m).
    pub max_displacement_m: f64,
    /// Total force of the fluid on the grain (N), length D; `None` without a fluid.
    pub fluid_force_n: Option<Vec<f64>>,
    /// Mean stress σ_m = −tr(σ̄)/D over the current volume (Pa, compression positive).
    pub mean_stress_pa: f64,
    /// Mean pore pressure on the wetted particles (Pa); `None` without a fluid or when no
    /// particle is wetted.
    pub pore_pressure_pa: Option<f64>,
    /// Pore pressure carried by a closed grain, from the virial of the fluid's pressure forces
    /// (Pa); `None` for any other grain or without a fluid.
    pub virial_pressure_pa: Option<f64>,
    /// Which pressure `effective_stress_pa` subtracts; `None` when it is `None`.
    pub pressure_basis: Option<PressureBasis>,
    /// Effective mean stress σ' = σ_m − p (Pa, compression positive), p by `pressure_basis`.
    pub effective_stress_pa: Option<f64>,
}

/// The fluid side of the read-out, per solid particle (input order).
#[derive(Clone, Copy, Debug)]
pub struct FluidLoad<'a, const D: usize> {
    /// Force of the fluid on each particle (N).
    pub force: &'a [[f64; D]],
    /// Its pressure part (N): the pair terms without the viscous one.
    pub pressure_force: &'a [[f64; D]],
    /// Wall (Adami) pressure of each particle (Pa).
    pub pressure: &'a [f64],
    /// Whether the particle has fluid neighbours.
    pub wetted: &'a [bool],
}

struct Acc<const D: usize> {
    n: usize,
    clamped: usize,
    vol: f64,
    /// Σ v (current volume).
    cur_vol: f64,
    /// Σ v y (unwrapped current positions).
    vol_y: [f64; D],
    disp: [f64; D],
    max_disp: f64,
    force: [f64; D],
    /// Σ f_p and Σ f_p·y of the pressure forces.
    pforce: [f64; D],
    pforce_y: f64,
    /// Σ v σ.
    stress: SMatrix<f64, D, D>,
    p_sum: f64,
    wetted: usize,
}

/// The report of every grain of `solid`, in grain-id order.
pub fn grain_report<const D: usize>(solid: &ElasticSolid<D>, fluid: Option<FluidLoad<'_, D>>) -> Vec<GrainReport> {
    let (unwrapped, closed) = unwrap_grains(solid);
    let mut by: BTreeMap<u32, Acc<D>> = BTreeMap::new();
    for i in 0..solid.len() {
        let a = by.entry(solid.grains()[i]).or_insert_with(|| Acc {
            n: 0,
            clamped: 0,
            vol: 0.0,
            cur_vol: 0.0,
            vol_y: [0.0; D],
            disp: [0.0; D],
            max_disp: 0.0,
            force: [0.0; D],
            pforce: [0.0; D],
            pforce_y: 0.0,
            stress: SMatrix::zeros(),
            p_sum: 0.0,
            wetted: 0,
        });
        let v = solid.volumes()[i];
        let cur = v * determinant(&solid.deformation_gradients()[i]);
        let u = solid.displacement(i);
        let y: [f64; D] = std::array::from_fn(|k| unwrapped[i][k] + u[k]);
        a.n += 1;
        a.clamped += solid.clamped()[i] as usize;
        a.vol += v;
        a.cur_vol += cur;
        a.max_disp = a.max_disp.max(u.iter().map(|x| x * x).sum::<f64>().sqrt());
        for k in 0..D {
            a.disp[k] += v * u[k];
            a.vol_y[k] += cur * y[k];
        }
        a.stress += solid.cauchy_stress(i) * cur;
        if let Some(f) = &fluid {
            for k in 0..D {
                a.force[k] += f.force[i][k];
                a.pforce[k] += f.pressure_force[i][k];
                a.pforce_y += f.pressure_force[i][k] * y[k];
            }
            if f.wetted[i] {
                a.p_sum += f.pressure[i];
                a.wetted += 1;
            }
        }
    }
    by.into_iter()
        .map(|(grain, a)| {
            let mean_stress = -(a.stress / a.cur_vol).trace() / D as f64;
            let pore = (fluid.is_some() && a.wetted > 0).then(|| a.p_sum / a.wetted as f64);
            let virial = (fluid.is_some() && closed.get(&grain).copied().unwrap_or(false)).then(|| {
                let about_centroid = a.pforce_y - (0..D).map(|k| a.pforce[k] * a.vol_y[k] / a.cur_vol).sum::<f64>();
                -about_centroid / (D as f64 * a.cur_vol)
            });
            let (basis, p) = match (virial, pore) {
                (Some(p), _) => (Some(PressureBasis::Virial), Some(p)),
                (None, Some(p)) => (Some(PressureBasis::WettedMean), Some(p)),
                (None, None) => (None, None),
            };
            GrainReport {
                grain,
                particles: a.n,
                clamped_particles: a.clamped,
                volume_m3: a.vol,
                mean_displacement_m: a.disp.iter().map(|d| d / a.vol).collect(),
                max_displacement_m: a.max_disp,
                fluid_force_n: fluid.is_some().then(|| a.force.to_vec()),
                mean_stress_pa: mean_stress,
                pore_pressure_pa: pore,
                virial_pressure_pa: virial,
                pressure_basis: basis,
                effective_stress_pa: p.map(|p| mean_stress - p),
            }
        })
        .collect()
}

/// Reference positions unwrapped across periodic faces, grain by grain (walking the bonds from
/// each grain's first particle: X_j = X_i − X_ij), and which grains are closed: one connected
/// body, held nowhere (no clamp, no symmetry plane), bonded to no other grain, and whose bonds agree with the unwrapped
/// positions (a grain through a periodic face back onto itself does not).
fn unwrap_grains<const D: usize>(solid: &ElasticSolid<D>) -> (Vec<[f64; D]>, BTreeMap<u32, bool>) {
    let (x0, grain, reference) = (solid.reference_positions(), solid.grains(), solid.reference());
    let tol = 1e-9 * solid.config().dx;
    let mut y: Vec<Option<[f64; D]>> = vec![None; solid.len()];
    let mut closed: BTreeMap<u32, bool> = BTreeMap::new();
    let mut stack = Vec::new();
    for start in 0..solid.len() {
        if y[start].is_some() {
            continue;
        }
        // A second component of a grain already seen: not one body.
        let first_visit = !closed.contains_key(&grain[start]);
        let ok = closed.entry(grain[start]).or_insert(true);
        *ok &= first_visit;
        y[start] = Some(x0[start]);
        stack.push(start);
        while let Some(i) = stack.pop() {
            let yi = y[i].unwrap_or(x0[i]);
            *ok &= !solid.held()[i].iter().any(|&h| h);
            for b in reference.of(i) {
                let j = b.j as usize;
                *ok &= grain[j] == grain[i];
                let yj: [f64; D] = std::array::from_fn(|k| yi[k] - b.x0[k]);
                match y[j] {
                    Some(seen) => *ok &= (0..D).all(|k| (seen[k] - yj[k]).abs() <= tol),
                    None => {
                        y[j] = Some(yj);
                        stack.push(j);
                    }
                }
            }
        }
    }
    (y.into_iter().zip(x0).map(|(y, x)| y.unwrap_or(*x)).collect(), closed)
}
