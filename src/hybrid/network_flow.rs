//! The pore network of the image a particle run is made of: its permeability along the axis
//! (the run's check), and the throat flows, sections and pore sizes that choose the run's
//! driving, sound speed, time step and resolution before the first step.
//!
//! The network runs on the same crop between isobaric inlet and outlet faces with no-flux
//! lateral faces: exactly the boundary conditions of the mirror-periodic particle box
//! ([`super::scene`]).

use poresph_network::conductance::{contact_conductance, throat_conductances, ConductanceModel, Transport};
use poresph_network::error::NetworkError;
use poresph_network::extract::Network;
use poresph_network::grid::{Axis, Grid};
use poresph_network::permeability::{permeability, AxisResult, FlowParams};
use poresph_network::pipeline::{extract_network_and_regions, LayerResistances};
use poresph_network::solve::SolveParams;
use poresph_network::watershed::{Regions, WatershedParams};

/// The network's flow along one axis, in SI.
pub struct NetworkFlow {
    /// The network.
    pub network: Network,
    /// Its watershed regions (pore p is region p + 1).
    pub regions: Regions,
    /// The conductance model.
    pub model: ConductanceModel,
    /// The Darcy solve along the axis (pore pressures for its `dp_pa`).
    pub result: AxisResult,
    /// Per throat, the flow (m³/s, from its first pore to its second) for a mean pressure
    /// gradient of 1 Pa/m along the axis; 0 for throats of trimmed pores.
    pub throat_flow_per_gradient: Vec<f64>,
    /// Per face contact (as `network.contacts`), the flow (m³/s, from the face into its pore)
    /// for a mean pressure gradient of 1 Pa/m along the axis; 0 for contacts with the faces of
    /// the other axes and for trimmed pores.
    pub contact_flow_per_gradient: Vec<f64>,
    /// Wall time of extraction and solve (s).
    pub time_s: f64,
}

impl NetworkFlow {
    /// Extracts the network of `pore` (voxel edge `h`, m) and solves along `axis` with
    /// viscosity `mu` (Pa·s) and conductance `model`.
    pub fn solve(
        pore: &Grid<bool>,
        h: f64,
        axis: Axis,
        mu: f64,
        model: ConductanceModel,
    ) -> Result<Self, NetworkError> {
        let clock = std::time::Instant::now();
        let (ex, regions) =
            extract_network_and_regions(pore, &WatershedParams::default(), LayerResistances::needed_by(&model))?;
        let params =
            FlowParams { voxel_size_m: h, viscosity_pa_s: mu, model: model.clone(), solve: SolveParams::default() };
        let result = permeability(&ex.network, axis, &params)?;
        let network = ex.network;
        let g = throat_conductances(&network, &model, Transport::Hydraulic);
        // Pore pressures are for a drop dp_pa over the length: per unit gradient divide by
        // dp/L. Conductances are voxel³ for μ = 1: SI is g h³ / μ.
        let per_gradient = result.length_m / result.dp_pa.max(f64::MIN_POSITIVE);
        let throat_flow_per_gradient = network
            .throats
            .conns
            .iter()
            .zip(&g)
            .map(|(&[a, b], &g)| {
                let pa = result.pore_pressure_pa.get(a as usize).copied().flatten();
                let pb = result.pore_pressure_pa.get(b as usize).copied().flatten();
                match (pa, pb) {
                    (Some(pa), Some(pb)) => g * h * h * h / mu * (pa - pb) * per_gradient,
                    _ => 0.0,
                }
            })
            .collect();
        let contact_flow_per_gradient = network
            .contacts
            .iter()
            .map(|c| {
                let pore = result.pore_pressure_pa.get(c.pore as usize).copied().flatten();
                match pore.filter(|_| c.face.axis == axis) {
                    Some(pp) => {
                        let face = if c.face.high { 0.0 } else { result.dp_pa };
                        let g = contact_conductance(&network, c, &model, Transport::Hydraulic);
                        g * h * h * h / mu * (face - pp) * per_gradient
                    }
                    None => 0.0,
                }
            })
            .collect();
        Ok(NetworkFlow {
            network,
            regions,
            model,
            result,
            throat_flow_per_gradient,
            contact_flow_per_gradient,
            time_s: clock.elapsed().as_secs_f64(),
        })
    }

    /// Network permeability along the axis (m²); 0 when it does not percolate.
    pub fn k_m2(&self) -> f64 {
        self.result.m2
    }

    /// The largest mean velocity in any conduit for a mean gradient of 1 Pa/m (m/s per Pa/m):
    /// |Q| / A over the throats (A the throat section) and over the face contacts of the axis
    /// (A the pore section in the face layer), voxel edge `h`. The face sections count: in the
    /// mirror-periodic box a face joins its own mirror image, so a crop whose face cuts the pore
    /// space in a few voxels passes all its flow through them (the Leopard 20³ crop along y: 4
    /// pore voxels in its first layer).
    pub fn max_conduit_velocity_per_gradient(&self, h: f64) -> f64 {
        let net = &self.network;
        let throats = self.throat_flow_per_gradient.iter().zip(&net.throats.area);
        let contacts = self.contact_flow_per_gradient.iter().zip(net.contacts.iter().map(|c| &c.area));
        throats.chain(contacts).filter(|(_, &a)| a > 0.0).map(|(q, a)| q.abs() / (a * h * h)).fold(0.0, f64::max)
    }

    /// Conduits that carry flow, throats and the face contacts of the axis: (radius in voxels,
    /// share of Σ|Q| over them). A throat's radius is its inscribed radius; a face contact's
    /// the smaller of its pore's inscribed radius and √(A/π) + ½ of its face section A (the
    /// distance map's value at the centre of a disc of that area).
    pub fn flowing_conduits(&self) -> Vec<(f64, f64)> {
        let net = &self.network;
        let mut conduits: Vec<(f64, f64)> = self
            .throat_flow_per_gradient
            .iter()
            .zip(&net.throats.inscribed_radius)
            .map(|(q, &r)| (r, q.abs()))
            .collect();
        for (c, q) in net.contacts.iter().zip(&self.contact_flow_per_gradient).filter(|(_, q)| **q != 0.0) {
            let r = net.pores.inscribed_radius[c.pore as usize].min((c.area / std::f64::consts::PI).sqrt() + 0.5);
            conduits.push((r, q.abs()));
        }
        let total: f64 = conduits.iter().map(|c| c.1).sum();
        if total <= 0.0 {
            return Vec::new();
        }
        conduits.into_iter().filter(|c| c.1 > 0.0).map(|(r, q)| (r, q / total)).collect()
    }

    /// The largest inscribed pore radius among the pores kept on this axis (voxels).
    pub fn largest_pore_radius(&self) -> f64 {
        self.network
            .pores
            .inscribed_radius
            .iter()
            .zip(&self.result.pore_pressure_pa)
            .filter(|(_, p)| p.is_some())
            .map(|(&r, _)| r)
            .fold(0.0, f64::max)
    }
}
