//! How far the pore network is from a resolved Stokes solve on a converging–diverging
//! channel, the geometry a network lumps most: two conical pores meeting at a narrow throat.

use poresph_lbm::LbmParams;
use poresph_network::conductance::ConductanceModel;
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_network::permeability::{permeability, FlowParams};
use poresph_network::pipeline::{extract_network, LayerResistances};
use poresph_network::solve::SolveParams;
use poresph_network::watershed::WatershedParams;

/// An hourglass along x: a 48-voxel channel in a 20 × 20 box whose radius falls linearly from
/// 8 voxels at the faces to 3 at the middle. The watershed makes it two pores and one throat.
///
/// Lattice Boltzmann (reservoir buffers on the faces, mirror lateral faces like the network):
/// 365.0 mD at 1 µm voxels (366.8 with no-slip-faced buffers; its scheme
/// is within ~1–3 % of exact on resolved staircase geometry, see `lbm/tests/exact_flows.rs`).
/// The series model alone (`voxel-stokes`: each pore's body within its inscribed radius at
/// the pore's mean section and a conical neck beyond) gives +29.9 % (+173 % with the whole
/// pore side at the mean section). The default caps each conduit at
/// the lubrication sum of its pores' voxel layers, which for one channel is the lubrication
/// approximation itself: above the exact k by O(ε²), ε = 5/24 the wall's slope, a few per
/// cent. Measured −1.5 %: below, not above, within the direct solve's own 1–3 %, so this test
/// cannot resolve the sign. The bound of ±10 % covers the O(ε²), the direct solve's 1–3 % and
/// the one-level layer solve's few per cent; the series model's lumping error fails it.
#[test]
fn hourglass_channel_within_10_percent_of_the_direct_solve() {
    let (nx, ny, nz) = (48usize, 20usize, 20usize);
    let mask = Grid::from_fn(Dims::new(nz, ny, nx).unwrap(), |z, y, x| {
        let t = ((x as f64 + 0.5) - nx as f64 / 2.0).abs() / (nx as f64 / 2.0);
        let r = 3.0 + 5.0 * t;
        (y as f64 + 0.5 - ny as f64 / 2.0).powi(2) + (z as f64 + 0.5 - nz as f64 / 2.0).powi(2) < r * r
    });
    let lbm =
        poresph_lbm::permeability(&mask, Axis::X, &LbmParams { tolerance: 1e-6, ..LbmParams::default() }, &mut |_| {})
            .unwrap();
    assert!(lbm.converged);
    let ex = extract_network(&mask, &WatershedParams::default(), LayerResistances::Add).unwrap();
    assert_eq!(
        (ex.network.pores.len(), ex.network.throats.len()),
        (2, 1),
        "the hourglass should be two pores and one throat"
    );
    let p = FlowParams {
        voxel_size_m: 1.0,
        viscosity_pa_s: 1.0,
        model: ConductanceModel::default(),
        solve: SolveParams::default(),
    };
    let net = permeability(&ex.network, Axis::X, &p).unwrap();
    let series = permeability(&ex.network, Axis::X, &FlowParams { model: ConductanceModel::VoxelStokes, ..p }).unwrap();
    let e = net.m2 / lbm.k_voxel2 - 1.0;
    println!(
        "hourglass: lattice Boltzmann k = {:.5e} voxel², network {:.5e} voxel², error {:+.1} % (voxel-stokes {:+.1} %)",
        lbm.k_voxel2,
        net.m2,
        100.0 * e,
        100.0 * (series.m2 / lbm.k_voxel2 - 1.0)
    );
    assert!(e.abs() < 0.10, "network error against the direct solve {e:+.3}");
}
