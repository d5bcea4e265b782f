//! The pore network's entry in a comparison: k along the axis and its wall time (extraction
//! and solve).

use crate::hybrid::network_flow::NetworkFlow;
use crate::report::compare::{Level, ModelResult, SizeUnit};
use poresph_network::conductance::ConductanceModel;
use poresph_network::error::NetworkError;
use poresph_network::grid::{Axis, Grid};

/// The network of `pore` (voxel edge `h`, m; viscosity `mu`, Pa·s) along `axis`, and the flow
/// the other models' throat checks compare with.
pub fn network_run(
    pore: &Grid<bool>,
    h: f64,
    axis: Axis,
    mu: f64,
    model: ConductanceModel,
) -> Result<(ModelResult, NetworkFlow), NetworkError> {
    let flow = NetworkFlow::solve(pore, h, axis, mu, model)?;
    let level = Level::new(1, flow.k_m2(), flow.time_s, None, flow.network.pores.len() as u64, 0, true);
    Ok((ModelResult::from_levels(SizeUnit::Pores, vec![level]), flow))
}
