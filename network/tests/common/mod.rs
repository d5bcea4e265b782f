//! Shared helpers of the network end-to-end tests: build a mask and run the whole pipeline.
#![allow(dead_code)]

use poresph_network::conductance::ConductanceModel;
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_network::permeability::{permeability, AxisResult, FlowParams};
use poresph_network::pipeline::{extract_network, LayerResistances};
use poresph_network::solve::SolveParams;
use poresph_network::watershed::WatershedParams;

/// k along `axis` (in voxel² units: voxel size 1 m) with `model`.
/// The layer models get their layer resistances as `poresph network` does.
pub fn k_voxel(mask: &Grid<bool>, axis: Axis, model: ConductanceModel) -> AxisResult {
    let ex = extract_network(mask, &WatershedParams::default(), LayerResistances::needed_by(&model))
        .expect("pore space present");
    let p = FlowParams { voxel_size_m: 1.0, viscosity_pa_s: 1.0, model, solve: SolveParams::default() };
    permeability(&ex.network, axis, &p).expect("solve succeeds")
}

/// Dims from (nz, ny, nx).
pub fn dims(nz: usize, ny: usize, nx: usize) -> Dims {
    Dims::new(nz, ny, nx).unwrap()
}
