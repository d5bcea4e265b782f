//! Solute transport through a pore network along one axis: the steady Darcy flow of
//! [`permeability`](crate::permeability::permeability), then the transient
//! advection–diffusion of a passive tracer between pores, and the breakthrough curve at the
//! outlet face.
//!
//! Stages, in order ([`transport`]): the [`TransportSystem`] of the solved network (pore
//! volumes, conduit flows, diffusive conductances D_m A/L in series, [`system`]); the
//! transfers of the chosen [`Scheme`] (exponential by default: exact for a 1-D conduit,
//! [`scheme`], [`transfers`]); the pores the tracer can reach (a search of the transfer
//! graph: at D_m = 0 the dead ends, which no flow enters, are not); then one or both of
//! - the ADE by implicit Euler with a sparse LU factorised once ([`ade`]);
//! - a random walk of particles on the same transfers, exact in time ([`walk`]).
//!
//! Boundaries: the image's low face along the axis is the inlet, the high face the outlet,
//! the others closed, as for the permeability. By default both faces pass only what the
//! flow carries ([`Boundary::Advective`]): the tracer enters at Q C_in (a flux inlet) and
//! leaves at the flow out times the outlet pores' concentration, with no diffusion across
//! either face (Danckwerts' closed vessel). For any steady flow the flux-weighted mean
//! arrival time is then exactly V/Q, V the pore volume the tracer reaches
//! (ground-truth.md §10). A [`Boundary::Reservoir`] face diffuses as well (an inlet held at
//! C_in, the Ogata–Banks problem; an outlet held at 0).
//!
//! Units: SI (m³, m³/s, s); concentrations as C/C₀.

pub mod ade;
pub mod scheme;
pub mod system;
pub mod transfers;
pub mod walk;

pub use ade::{ade_breakthrough, AdeCurve, ImplicitEuler};
pub use scheme::Scheme;
pub use system::{Conduit, FaceConduit, NetworkSystem, TransportSystem};
pub use transfers::Transfers;
pub use walk::{Walk, WalkParams};

use crate::error::NetworkError;
use crate::extract::Network;
use crate::grid::Axis;
use crate::permeability::{AxisResult, FlowParams};
use petgraph::visit::Dfs;
use std::time::Instant;

/// What an image face does to the tracer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Boundary {
    /// Only advection crosses it (flux inlet; free outflow, no diffusion out).
    #[default]
    Advective,
    /// A reservoir at the inlet's C/C₀ (inlet) or at 0 (outlet), with diffusion across the
    /// face through each face conduit's conductance.
    Reservoir,
}

/// How the flow is driven.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// This pressure drop (Pa).
    PressureDrop(f64),
    /// The pressure drop that gives this Péclet number U ℓ / D_m, with U = Q L / V the mean
    /// pore velocity and ℓ [`NetworkSystem::throat_spacing_m`] (needs D_m > 0).
    Peclet(f64),
}

/// Settings of a transport run.
#[derive(Clone, Debug)]
pub struct TransportParams {
    /// Molecular diffusivity D_m (m²/s), ≥ 0.
    pub diffusivity_m2_s: f64,
    /// Conduit flux scheme. Default exponential.
    pub scheme: Scheme,
    /// Inlet face. Default advective (flux inlet).
    pub inlet: Boundary,
    /// Outlet face. Default advective (free outflow).
    pub outlet: Boundary,
    /// Time grid: Δt = (V/Q) / this, for the ADE's steps and the walk's curve. Default 400
    /// (the ADE's mean is then Δt/2 = 0.125 % late before the analysis removes it).
    pub steps_per_pore_volume: usize,
    /// Longest run, in pore volumes V/Q. Default 1e4 (the tail's steps grow, [`ade`]).
    pub max_pore_volumes: f64,
    /// The ADE stops once the tracer still to enter (step) or still inside (pulse) is below
    /// this fraction of what a full sample (step) or the pulse (pulse) holds. Default 1e-5.
    pub completion: f64,
    /// `None`: a step injection at t = 0; `Some(τ)`: a pulse of τ s.
    pub pulse_s: Option<f64>,
    /// Run the ADE. Default true.
    pub ade: bool,
    /// Run the walk with these settings. Default none.
    pub walk: Option<WalkParams>,
}

impl Default for TransportParams {
    fn default() -> Self {
        TransportParams {
            diffusivity_m2_s: 1e-9,
            scheme: Scheme::Exponential,
            inlet: Boundary::Advective,
            outlet: Boundary::Advective,
            steps_per_pore_volume: 400,
            max_pore_volumes: 1e4,
            completion: 1e-5,
            pulse_s: None,
            ade: true,
            walk: None,
        }
    }
}

/// The pores the tracer can reach and their volume.
#[derive(Clone, Debug)]
pub struct Reach {
    /// Reached pores.
    pub pores: Vec<u32>,
    /// Their volume (m³).
    pub volume_m3: f64,
}

/// The pores reachable from the inlet along transfers (a depth-first search of the walk's
/// rate graph from every pore the inlet feeds).
pub fn reachable_volume(sys: &TransportSystem, transfers: &Transfers) -> Result<Reach, NetworkError> {
    let g = walk::rate_graph(transfers, &sys.volume_m3);
    let n = sys.pores() as u32;
    let mut seen = vec![false; sys.pores()];
    let mut dfs = Dfs::empty(&g);
    for &(start, _) in &transfers.entry {
        if seen[start as usize] {
            continue;
        }
        dfs.move_to(start);
        while let Some(p) = dfs.next(&g) {
            if p < n {
                seen[p as usize] = true;
            }
        }
    }
    let pores: Vec<u32> = (0..n).filter(|&p| seen[p as usize]).collect();
    let volume_m3 = pores.iter().map(|&p| sys.volume_m3[p as usize]).sum();
    Ok(Reach { pores, volume_m3 })
}

/// A network's transport run.
#[derive(Clone, Debug)]
pub struct NetworkTransport {
    /// The system at the applied pressure drop.
    pub system: NetworkSystem,
    /// Flow rate through the sample (m³/s).
    pub flow_rate_m3_s: f64,
    /// Pore volume of the kept (percolating) network (m³).
    pub kept_volume_m3: f64,
    /// Pore volume the tracer reaches (m³).
    pub reached_volume_m3: f64,
    /// Pores the tracer reaches, of the kept ones.
    pub reached_pores: usize,
    /// Time grid step Δt = (V/Q) / steps_per_pore_volume (s).
    pub time_step_s: f64,
    /// The ADE's outlet curve, if run.
    pub ade: Option<AdeCurve>,
    /// The walk and its outlet curve on the same time grid, if run.
    pub walk: Option<(Walk, Vec<[f64; 2]>)>,
    /// Wall time per stage (s): system, ade, walk.
    pub timing_s: Vec<(&'static str, f64)>,
}

/// Runs transport along `axis` of `net`, whose flow `flow` was solved by
/// [`permeability`](crate::permeability::permeability) with `flow_params`, driven by
/// `drive`.
pub fn transport(
    net: &Network,
    axis: Axis,
    flow_params: &FlowParams,
    flow: &AxisResult,
    drive: Drive,
    params: &TransportParams,
) -> Result<NetworkTransport, NetworkError> {
    let d_m = params.diffusivity_m2_s;
    let t = Instant::now();
    let dp_pa = match drive {
        Drive::PressureDrop(dp) => dp,
        Drive::Peclet(pe) => {
            if !(pe.is_finite() && pe > 0.0) {
                return Err(NetworkError::InvalidParameter { name: "Péclet number", must: "positive", value: pe });
            }
            if d_m.is_nan() || d_m <= 0.0 {
                return Err(NetworkError::InvalidParameter {
                    name: "molecular diffusivity (m²/s) with a Péclet number",
                    must: "positive (give a pressure drop for D_m = 0)",
                    value: d_m,
                });
            }
            // Q is linear in the drop: U at 1 Pa sets the drop for Pe.
            let unit = TransportSystem::from_flow(net, axis, flow_params, flow, 1.0, d_m)?;
            let u1 = unit.system.inflow_m3_s() * unit.length_m / unit.system.volume_m3.iter().sum::<f64>();
            pe * d_m / (unit.throat_spacing_m * u1)
        }
    };
    let system = TransportSystem::from_flow(net, axis, flow_params, flow, dp_pa, d_m)?;
    let sys = &system.system;
    let q = sys.inflow_m3_s();
    if !(q > 0.0 && sys.outflow_m3_s() > 0.0) {
        return Err(NetworkError::NoThroughFlow { axis, pressure_drop_pa: dp_pa });
    }
    let transfers = Transfers::new(sys, params.scheme, params.inlet, params.outlet);
    let reach = reachable_volume(sys, &transfers)?;
    let dt = reach.volume_m3 / q / params.steps_per_pore_volume.max(1) as f64;
    let mut timing_s = vec![("system", t.elapsed().as_secs_f64())];
    let ade = if params.ade {
        let t = Instant::now();
        let curve = ade_breakthrough(sys, &transfers, &reach, params)?;
        timing_s.push(("ade", t.elapsed().as_secs_f64()));
        Some(curve)
    } else {
        None
    };
    let walk = match &params.walk {
        Some(wp) => {
            let t = Instant::now();
            let w = walk::walk(&transfers, &sys.volume_m3, sys.outflow_m3_s(), wp)?;
            let last = w.arrival_s.last().copied().unwrap_or(0.0) + params.pulse_s.unwrap_or(0.0);
            let end = last.min(params.max_pore_volumes * reach.volume_m3 / q);
            // The ADE's times, or Δt up to two pore volumes; then a step doubling every 20 points.
            let mut times: Vec<f64> = match &ade {
                Some(a) => a.curve.iter().map(|p| p[0]).collect(),
                None => (0..=2 * params.steps_per_pore_volume.max(1)).map(|k| k as f64 * dt).collect(),
            };
            let mut step = times.windows(2).last().map_or(dt, |w| w[1] - w[0]);
            let mut k = 0;
            while times[times.len() - 1] < end {
                if k % 20 == 19 {
                    step *= 2.0;
                }
                times.push(times[times.len() - 1] + step);
                k += 1;
            }
            let curve = w.curve(&times, params.pulse_s);
            timing_s.push(("walk", t.elapsed().as_secs_f64()));
            Some((w, curve))
        }
        None => None,
    };
    Ok(NetworkTransport {
        flow_rate_m3_s: q,
        kept_volume_m3: sys.volume_m3.iter().sum(),
        reached_volume_m3: reach.volume_m3,
        reached_pores: reach.pores.len(),
        time_step_s: dt,
        system,
        ade,
        walk,
        timing_s,
    })
}
