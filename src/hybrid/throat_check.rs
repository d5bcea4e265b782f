//! The network checks the particle run throat by throat: the particles' time-averaged volume
//! flux through each throat's interface against the network's throat flow under the same
//! driving, and the mass balance of every pore in the particle flow.
//!
//! Both flows are per unit driving ([`poresph_network::direct_check`] units). The summaries are
//! those `poresph compare` gives for the lattice Boltzmann solve: per class of the size ratio,
//! the flow-weighted geometric mean of network / particle conductance and of network / particle
//! flow.

use super::network_flow::NetworkFlow;
use poresph_network::direct_check::{
    check_face_contacts, check_throats, summarise, summarise_by, Conduit, ConduitCheck, NetworkPressures, ResolvedFlow,
    SizeClass,
};
use poresph_network::grid::Axis;
use poresph_network::weak_flux::PairFluxes;
use serde::Serialize;

/// The throat-by-throat check of one run.
#[derive(Clone, Debug, Serialize)]
pub struct ThroatCheck {
    /// Throats compared (both pores kept on the axis).
    pub compared: usize,
    /// Face contacts compared.
    pub face_contacts: usize,
    /// Conduits whose particle flow is zero or runs against the particle pressure difference.
    pub without_resolved_conductance: usize,
    /// Network / particle conductance per size-ratio class, then all throats (last).
    pub conductance_classes: Vec<SizeClass>,
    /// The face contacts together.
    pub face_class: Option<SizeClass>,
    /// Network / particle throat flow per size-ratio class, then all throats (last); the
    /// `conductance_ratio` field holds the flow ratio.
    pub flow_classes: Vec<SizeClass>,
    /// The pores' mass balance in the particle field.
    pub mass_balance: MassBalance,
    /// Every conduit (throats, then face contacts); not part of the JSON (the CSV has it).
    #[serde(skip)]
    pub conduits: Vec<ConduitCheck>,
}

/// |Σ Q| over each pore's conduits, relative to the pore's throughput ½ Σ |Q|, and the part
/// of it the fluid's compression accounts for.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MassBalance {
    /// Pores with at least one compared conduit.
    pub pores: usize,
    /// Largest |Σ Q| / throughput.
    pub max_imbalance: f64,
    /// Throughput-weighted mean of |Σ Q| / throughput.
    pub mean_imbalance: f64,
    /// Pores whose imbalance is at or above 1 %.
    pub pores_above_1_percent: usize,
    /// Largest |storage| / throughput over the same pores: the rate of the pore's compression
    /// excess ([`super::particle_flux::SpanFlows::storage`]), the ∂ρ/∂t term a weakly
    /// compressible flow's balance has. None when it was not measured.
    pub max_storage: Option<f64>,
    /// Throughput-weighted mean of |storage| / throughput.
    pub mean_storage: Option<f64>,
}

/// Checks a resolved flow against the network's along `axis`: its flows between regions
/// (`fluxes`, voxel³: the particles' [`super::particle_flux`], or a voxel field's
/// [`poresph_network::weak_flux::pair_fluxes`]), the pores' storage in the same units (per
/// network pore; None: not measured) and its pressure field (voxel per voxel of the image,
/// [`super::voxel_field`] for particles).
pub fn check(
    network: &NetworkFlow,
    axis: Axis,
    fluxes: PairFluxes,
    storage: Option<Vec<f64>>,
    pressure: &[f32],
) -> ThroatCheck {
    let net = &network.network;
    let result = &network.result;
    let n = net.dims.extent(axis) as f64;
    let scale = n / result.dp_pa;
    let pores: Vec<Option<f64>> = result.pore_pressure_pa.iter().map(|p| p.map(|p| p * scale)).collect();
    let network_p = NetworkPressures { pores: &pores, faces: [result.dp_pa * scale, 0.0] };
    let resolved = ResolvedFlow::with_fluxes(fluxes, pressure, &network.regions, net.pores.len());
    let inner = check_throats(net, &resolved, &network_p, &network.model);
    let faces = check_face_contacts(net, &network.regions, &resolved, &network_p, axis, &network.model);
    let flow_classes = summarise_by(&inner, |c| (c.direct_q != 0.0).then(|| c.network_q / c.direct_q));
    let all: Vec<ConduitCheck> = inner.iter().cloned().chain(faces.iter().cloned()).collect();
    ThroatCheck {
        compared: inner.len(),
        face_contacts: faces.len(),
        without_resolved_conductance: all.iter().filter(|c| c.direct_g.is_none()).count(),
        conductance_classes: summarise(&inner),
        face_class: summarise(&faces).pop(),
        flow_classes,
        mass_balance: mass_balance(net.pores.len(), &all, storage.as_deref()),
        conduits: all,
    }
}

/// Per pore: out-flows positive through its throats and its outlet contacts, in-flows through
/// its inlet contacts; `storage` per pore beside it.
fn mass_balance(pores: usize, conduits: &[ConduitCheck], storage: Option<&[f64]>) -> MassBalance {
    let mut net = vec![0.0f64; pores];
    let mut through = vec![0.0f64; pores];
    for c in conduits {
        match c.conduit {
            Conduit::Throat { pores: [a, b], .. } => {
                // direct_q counts from a to b.
                net[a as usize] += c.direct_q;
                net[b as usize] -= c.direct_q;
                through[a as usize] += c.direct_q.abs();
                through[b as usize] += c.direct_q.abs();
            }
            // Face flows count along the mean flow: in at the inlet, out at the outlet.
            Conduit::Face { pore, outlet } => {
                net[pore as usize] += if outlet { c.direct_q } else { -c.direct_q };
                through[pore as usize] += c.direct_q.abs();
            }
        }
    }
    let mut b = MassBalance {
        pores: 0,
        max_imbalance: 0.0,
        mean_imbalance: 0.0,
        pores_above_1_percent: 0,
        max_storage: storage.map(|_| 0.0),
        mean_storage: None,
    };
    let (mut sum_w, mut sum, mut sum_s) = (0.0, 0.0, 0.0);
    for (p, (q, t)) in net.iter().zip(&through).enumerate() {
        if *t <= 0.0 {
            continue;
        }
        let throughput = 0.5 * t;
        let r = q.abs() / throughput;
        b.pores += 1;
        b.max_imbalance = b.max_imbalance.max(r);
        b.pores_above_1_percent += (r >= 0.01) as usize;
        sum += throughput * r;
        sum_w += throughput;
        if let (Some(s), Some(max)) = (storage, b.max_storage.as_mut()) {
            *max = max.max(s[p].abs() / throughput);
            sum_s += s[p].abs();
        }
    }
    let mean = |s: f64| if sum_w > 0.0 { s / sum_w } else { 0.0 };
    b.mean_imbalance = mean(sum);
    b.mean_storage = storage.map(|_| mean(sum_s));
    b
}
