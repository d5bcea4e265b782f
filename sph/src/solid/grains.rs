//! Per-grain read-out: displacement, the fluid's force, mean stress, pore pressure and the
//! effective stress (Terzaghi).
//!
//! Sign convention of soil mechanics here: stresses compression-positive. The grain's mean
//! stress is σ_m = −tr(σ̄)/D with σ̄ = Σ V σ / Σ V the volume average of the particles' Cauchy
//! stress (tension positive) over the grain; in 2-D (plane strain) the in-plane mean. The
//! pore pressure p is the mean Adami wall pressure over the grain's wetted particles (those with
//! fluid neighbours). The effective stress σ' = σ_m − p is what the skeleton carries beyond the
//! pore pressure: 0 for a grain in a fluid at rest (σ = −p I), the drag's share under flow.

use std::collections::BTreeMap;

use nalgebra::SMatrix;
use serde::Serialize;

use super::body::ElasticSolid;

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
    /// Mean stress σ_m = −tr(σ̄)/D (Pa, compression positive).
    pub mean_stress_pa: f64,
    /// Mean pore pressure on the wetted particles (Pa); `None` without a fluid or when no
    /// particle is wetted.
    pub pore_pressure_pa: Option<f64>,
    /// Effective mean stress σ' = σ_m − p (Pa, compression positive).
    pub effective_stress_pa: Option<f64>,
}

/// The fluid side of the read-out, per solid particle (input order).
#[derive(Clone, Copy, Debug)]
pub struct FluidLoad<'a, const D: usize> {
    /// Force of the fluid on each particle (N).
    pub force: &'a [[f64; D]],
    /// Wall (Adami) pressure of each particle (Pa).
    pub pressure: &'a [f64],
    /// Whether the particle has fluid neighbours.
    pub wetted: &'a [bool],
}

struct Acc<const D: usize> {
    n: usize,
    clamped: usize,
    vol: f64,
    disp: [f64; D],
    max_disp: f64,
    force: [f64; D],
    stress: SMatrix<f64, D, D>,
    p_sum: f64,
    wetted: usize,
}

/// The report of every grain of `solid`, in grain-id order.
pub fn grain_report<const D: usize>(solid: &ElasticSolid<D>, fluid: Option<FluidLoad<'_, D>>) -> Vec<GrainReport> {
    let mut by: BTreeMap<u32, Acc<D>> = BTreeMap::new();
    for i in 0..solid.len() {
        let a = by.entry(solid.grains()[i]).or_insert_with(|| Acc {
            n: 0,
            clamped: 0,
            vol: 0.0,
            disp: [0.0; D],
            max_disp: 0.0,
            force: [0.0; D],
            stress: SMatrix::zeros(),
            p_sum: 0.0,
            wetted: 0,
        });
        let v = solid.volumes()[i];
        let u = solid.displacement(i);
        a.n += 1;
        a.clamped += solid.clamped()[i] as usize;
        a.vol += v;
        a.max_disp = a.max_disp.max(u.iter().map(|x| x * x).sum::<f64>().sqrt());
        for k in 0..D {
            a.disp[k] += v * u[k];
        }
        a.stress += solid.cauchy_stress(i) * v;
        if let Some(f) = &fluid {
            for k in 0..D {
                a.force[k] += f.force[i][k];
            }
            if f.wetted[i] {
                a.p_sum += f.pressure[i];
                a.wetted += 1;
            }
        }
    }
    by.into_iter()
        .map(|(grain, a)| {
            let mean_stress = -(a.stress / a.vol).trace() / D as f64;
            let pore = (fluid.is_some() && a.wetted > 0).then(|| a.p_sum / a.wetted as f64);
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
                effective_stress_pa: pore.map(|p| mean_stress - p),
            }
        })
        .collect()
}
