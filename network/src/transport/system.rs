//! The transport system of a pore network along one axis: pore volumes, and per conduit the
//! steady flow of the Darcy solve and the diffusive conductance, assembled from the same
//! conduits as [`permeability`](crate::permeability::permeability) (the kept pores of the
//! same trimming, the same hydraulic conductances and face contacts).
//!
//! Diffusive conductance: G = D_m · g_e · h (m³/s), with g_e the conduit's electrical
//! conductance in voxel units ([`Transport::Electrical`]: Σ L/A over its segments in series,
//! pore body, neck cone, throat, neck, pore body; the formation factor's conduits), so the
//! network's effective diffusivity at Pe → 0 is D_m / (F φ) with F its own formation factor.
//! Flows: q = g_h (p_i − p_j) from the pore pressures, scaled from the unit pressure drop
//! of the solve to the one applied. A throat whose pressure difference is below 1e-12 of the
//! drop (the Cholesky solve's round-off; a dead end's exact flow is 0) carries no flow, so a
//! dead end is reached by diffusion only and not by a round-off current.

use crate::conductance::{contact_conductance, throat_conductances, Transport};
use crate::error::{NetworkError, NoFlowPath};
use crate::extract::Network;
use crate::grid::Axis;
use crate::permeability::{AxisResult, FlowParams};

/// Pressure differences below this fraction of the drop are round-off (module docs).
const ROUND_OFF_DP: f64 = 1e-12;

/// A conduit between two pores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Conduit {
    /// Pore indices (into [`TransportSystem::volume_m3`]).
    pub pores: [u32; 2],
    /// Flow from `pores[0]` to `pores[1]` (m³/s; negative the other way).
    pub flow_m3_s: f64,
    /// Diffusive conductance G (m³/s), ≥ 0.
    pub diffusive_m3_s: f64,
}

/// A conduit between a pore and an image face (a reservoir).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaceConduit {
    /// Pore index.
    pub pore: u32,
    /// Flow through the face (m³/s): into the pore at the inlet, out of it at the outlet.
    pub flow_m3_s: f64,
    /// Diffusive conductance G (m³/s), ≥ 0 (read only where a face is a reservoir,
    /// [`Boundary::Reservoir`](super::Boundary::Reservoir)).
    pub diffusive_m3_s: f64,
}

/// What a transport solve needs of a network: built from a Darcy solve by
/// [`TransportSystem::from_flow`], or directly (a chain of pores in the checks).
#[derive(Clone, Debug, Default)]
pub struct TransportSystem {
    /// Pore volumes (m³), > 0.
    pub volume_m3: Vec<f64>,
    /// Pore–pore conduits.
    pub conduits: Vec<Conduit>,
    /// Conduits from the inlet face.
    pub inlet: Vec<FaceConduit>,
    /// Conduits to the outlet face.
    pub outlet: Vec<FaceConduit>,
}

/// The transport system of a network and what it came from.
#[derive(Clone, Debug)]
pub struct NetworkSystem {
    /// The system (kept pores in network order).
    pub system: TransportSystem,
    /// Network pore id of each system pore.
    pub pore_ids: Vec<u32>,
    /// Sample length L along the axis (m).
    pub length_m: f64,
    /// Mean distance between the centroids of the kept pores joined by a throat (m); the
    /// sample length when the kept network is one pore.
    pub throat_spacing_m: f64,
    /// Pressure drop applied (Pa).
    pub dp_pa: f64,
}

impl TransportSystem {
    /// Number of pores.
    pub fn pores(&self) -> usize {
        self.volume_m3.len()
    }

    /// Flow into the network through the inlet face (m³/s).
    pub fn inflow_m3_s(&self) -> f64 {
        self.inlet.iter().map(|c| c.flow_m3_s.max(0.0)).sum()
    }

    /// Flow out through the outlet face (m³/s).
    pub fn outflow_m3_s(&self) -> f64 {
        self.outlet.iter().map(|c| c.flow_m3_s.max(0.0)).sum()
    }

    /// The system of `net` along `axis` for the Darcy solution `flow` (from
    /// [`permeability`](crate::permeability::permeability) with `params`), scaled to the
    /// pressure drop `dp_pa`, with molecular diffusivity `diffusivity_m2_s`. Err when the
    /// axis does not percolate or an input is out of range.
    pub fn from_flow(
        net: &Network,
        axis: Axis,
        params: &FlowParams,
        flow: &AxisResult,
        dp_pa: f64,
        diffusivity_m2_s: f64,
    ) -> Result<NetworkSystem, NetworkError> {
        if !flow.percolating {
            return Err(NetworkError::NotPercolating {
                axis,
                reason: flow.reason.unwrap_or(NoFlowPath::NoSpanningCluster { axis, clusters: flow.trimmed.clusters }),
            });
        }
        if !(dp_pa.is_finite() && dp_pa > 0.0) {
            return Err(NetworkError::InvalidParameter { name: "pressure drop (Pa)", must: "positive", value: dp_pa });
        }
        if !(diffusivity_m2_s.is_finite() && diffusivity_m2_s >= 0.0) {
            return Err(NetworkError::InvalidParameter {
                name: "molecular diffusivity (m²/s)",
                must: "finite and ≥ 0",
                value: diffusivity_m2_s,
            });
        }
        let h = params.voxel_size_m;
        let hydraulic = h * h * h / params.viscosity_pa_s;
        let diffusive = diffusivity_m2_s * h;
        let scale = dp_pa / flow.dp_pa;
        // Kept pores, compacted in network order (as the flow solve numbers them).
        let mut id = vec![u32::MAX; net.pores.len()];
        let mut pore_ids = Vec::new();
        let mut pressure = Vec::new();
        for (p, pp) in flow.pore_pressure_pa.iter().enumerate() {
            if let Some(pp) = pp {
                id[p] = pore_ids.len() as u32;
                pore_ids.push(p as u32);
                pressure.push(pp * scale);
            }
        }
        let cut = ROUND_OFF_DP * dp_pa;
        let dp_flow = |g: f64, dp: f64| if dp.abs() <= cut { 0.0 } else { g * hydraulic * dp };
        let gh = throat_conductances(net, &params.model, Transport::Hydraulic);
        let ge = throat_conductances(net, &params.model, Transport::Electrical);
        let mut conduits = Vec::new();
        let (mut spacing, mut spaced) = (0.0, 0usize);
        for (t, c) in net.throats.conns.iter().enumerate() {
            let (a, b) = (id[c[0] as usize], id[c[1] as usize]);
            if a == u32::MAX || (gh[t] <= 0.0 && ge[t] <= 0.0) {
                continue;
            }
            spacing += net.throats.direct_length[t] * h;
            spaced += 1;
            conduits.push(Conduit {
                pores: [a, b],
                flow_m3_s: dp_flow(gh[t], pressure[a as usize] - pressure[b as usize]),
                diffusive_m3_s: ge[t] * diffusive,
            });
        }
        let (mut inlet, mut outlet) = (Vec::new(), Vec::new());
        for c in net.contacts.iter().filter(|c| c.face.axis == axis && id[c.pore as usize] != u32::MAX) {
            let i = id[c.pore as usize];
            let g = contact_conductance(net, c, &params.model, Transport::Hydraulic);
            let p = pressure[i as usize];
            let diffusive_m3_s = contact_conductance(net, c, &params.model, Transport::Electrical) * diffusive;
            if c.face.high {
                outlet.push(FaceConduit { pore: i, flow_m3_s: dp_flow(g, p), diffusive_m3_s });
            } else {
                inlet.push(FaceConduit { pore: i, flow_m3_s: dp_flow(g, dp_pa - p), diffusive_m3_s });
            }
        }
        let length_m = net.dims.extent(axis) as f64 * h;
        let volume_m3 = pore_ids.iter().map(|&p| net.pores.volume[p as usize] * h * h * h).collect();
        Ok(NetworkSystem {
            system: TransportSystem { volume_m3, conduits, inlet, outlet },
            pore_ids,
            length_m,
            throat_spacing_m: if spaced > 0 { spacing / spaced as f64 } else { length_m },
            dp_pa,
        })
    }
}
