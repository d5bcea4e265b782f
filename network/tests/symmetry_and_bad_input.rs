//! Rotating a sample swaps its axes' permeabilities; bad input gets clear results or errors.

mod common;
use common::*;
use poresph_network::conductance::ConductanceModel;
use poresph_network::error::{NetworkError, NoFlowPath};
use poresph_network::grid::{Axis, Grid};
use poresph_network::permeability::{permeability, FlowParams};
use poresph_network::pipeline::{extract_network, LayerResistances};
use poresph_network::solve::SolveParams;

/// Overlapping pore spheres at pseudo-random centres in solid: an anisotropic, irregular sample.
fn blobs(nz: usize, ny: usize, nx: usize) -> Grid<bool> {
    let mut s = 0x9e3779b97f4a7c15u64;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let spheres: Vec<[f64; 4]> =
        (0..60).map(|_| [rnd() * nz as f64, rnd() * ny as f64, rnd() * nx as f64, 2.5 + 3.0 * rnd()]).collect();
    Grid::from_fn(dims(nz, ny, nx), |z, y, x| {
        spheres
            .iter()
            .any(|c| (z as f64 - c[0]).powi(2) + (y as f64 - c[1]).powi(2) + (x as f64 - c[2]).powi(2) < c[3] * c[3])
    })
}

#[test]
fn rotation_by_90_degrees_swaps_x_and_y() {
    let m = blobs(20, 24, 28);
    let d = m.dims();
    // Rotate about z: new (y, x) = (x, ny − 1 − y); new dims (nz, nx, ny).
    let r = Grid::from_fn(dims(d.nz, d.nx, d.ny), |z, y, x| *m.get(z, d.ny - 1 - x, y));
    let k = |g: &Grid<bool>, a| k_voxel(g, a, ConductanceModel::default());
    let (kx, ky, kz) = (k(&m, Axis::X), k(&m, Axis::Y), k(&m, Axis::Z));
    let (rx, ry, rz) = (k(&r, Axis::X), k(&r, Axis::Y), k(&r, Axis::Z));
    eprintln!("original {:e} {:e} {:e}; rotated {:e} {:e} {:e}", kx.m2, ky.m2, kz.m2, rx.m2, ry.m2, rz.m2);
    assert!(kx.percolating && ky.percolating && kz.percolating);
    // Same geometry → same network up to relabelling → same k to solver round-off.
    let close = |a: f64, b: f64| (a / b - 1.0).abs() < 1e-9;
    assert!(close(kx.m2, ry.m2) && close(ky.m2, rx.m2) && close(kz.m2, rz.m2));
}

#[test]
fn all_solid_image_is_an_error() {
    let m = Grid::filled(dims(4, 5, 6), false);
    assert!(matches!(extract_network(&m, &Default::default(), LayerResistances::Skip), Err(NetworkError::AllSolid)));
}

#[test]
fn missing_or_bad_voxel_size_and_viscosity_are_refused() {
    let m = Grid::from_fn(dims(6, 6, 10), |z, y, _| (2..4).contains(&z) && (2..4).contains(&y));
    let net = extract_network(&m, &Default::default(), LayerResistances::Skip).unwrap().network;
    for h in [0.0, -1.0, f64::NAN] {
        let p = FlowParams {
            voxel_size_m: h,
            viscosity_pa_s: 1e-3,
            model: ConductanceModel::default(),
            solve: SolveParams::default(),
        };
        assert!(matches!(permeability(&net, Axis::X, &p), Err(NetworkError::InvalidVoxelSize(_))));
    }
    let p = FlowParams {
        voxel_size_m: 1e-6,
        viscosity_pa_s: f64::INFINITY,
        model: ConductanceModel::default(),
        solve: SolveParams::default(),
    };
    assert!(matches!(permeability(&net, Axis::X, &p), Err(NetworkError::InvalidViscosity(_))));
}

#[test]
fn disconnected_network_trims_and_reports_instead_of_going_singular() {
    // A spanning duct along x, a dead-end branch from the x- face, and an isolated blob.
    let m = Grid::from_fn(dims(16, 16, 20), |z, y, x| {
        let duct = (2..5).contains(&z) && (2..5).contains(&y);
        let blind = (9..12).contains(&z) && (2..5).contains(&y) && x < 12;
        let isolated = (9..13).contains(&z) && (9..13).contains(&y) && (6..10).contains(&x);
        duct || blind || isolated
    });
    let r = k_voxel(&m, Axis::X, ConductanceModel::default());
    assert!(r.percolating && r.m2 > 0.0);
    assert!(r.trimmed.blind_pores >= 1 && r.trimmed.isolated_pores >= 1, "{:?}", r.trimmed);
    // Across: nothing spans y or z → k = 0, percolating false, a reason, no NaN.
    for a in [Axis::Y, Axis::Z] {
        let r = k_voxel(&m, a, ConductanceModel::default());
        assert!(!r.percolating && r.m2 == 0.0 && r.md == 0.0 && r.reason.is_some());
    }
}

#[test]
fn pore_voxels_meeting_only_at_edges_or_corners_carry_no_flow() {
    use poresph_network::labeling::{label, Connectivity};
    // A checkerboard (pore voxels meet only at edges and corners) and a staircase of 2 × 2
    // bars that each step joins to the next along one edge: each is one 26-connected component
    // touching both x faces, but no face-connected path joins the faces, so the Stokes flow of
    // the voxelised image is zero. Before regions were split along their face-connected parts
    // (face_split.rs) the checkerboard was one pore spanning the box (23.5 mD at 1 µm) and the
    // staircase 3 pores joined across the edges inside their regions (26.2 mD).
    let checker = Grid::from_fn(dims(4, 4, 4), |z, y, x| (x + y + z) % 2 == 0);
    // Bar j: x in [4j, 4j + 4), y in [2j, 2j + 2), z in [0, 2); bars j and j + 1 share the
    // edge between voxels (4j + 3, 2j + 1) and (4j + 4, 2j + 2) and no face.
    let stairs = Grid::from_fn(dims(4, 10, 20), |z, y, x| z < 2 && y / 2 == x / 4);
    for (name, m) in [("checkerboard", checker), ("staircase", stairs)] {
        assert_eq!(label(&m, Connectivity::TwentySix).count, 1, "{name}: one 26-connected component");
        let r = k_voxel(&m, Axis::X, ConductanceModel::default());
        assert!(!r.percolating && r.m2 == 0.0, "{name}: {r:?}");
        assert!(
            matches!(r.reason, Some(NoFlowPath::NoSpanningCluster { axis: Axis::X, .. })),
            "{name}: {:?}",
            r.reason
        );
        assert!(r.reason.unwrap().to_string().contains("edge or a corner"), "{name}: {:?}", r.reason);
    }
}

#[test]
fn the_network_and_its_layer_resistances_do_not_depend_on_the_thread_count() {
    // The layer stage solves its pores' layers in parallel, the costliest pores first, and
    // the section solves remember leaves and sections per worker thread: neither the order
    // nor which thread solved what may change a value. The whole network (every field, by
    // its Debug text, which round-trips each f64 to the bit) of 1 and 3 threads.
    let m = blobs(20, 24, 28);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| extract_network(&m, &Default::default(), LayerResistances::Add).unwrap().network)
    };
    let (one, three) = (run(1), run(3));
    // The sample exercises the stage: some conduits open (their layers solved converged) and
    // some narrowing (their pore bodies charged by their layers).
    assert!(one.throats.open_lubrication.iter().any(|&o| o > 0.0), "no open conduit");
    assert!(one.throats.body_inverse_section.iter().flatten().any(|&b| b > 0.0), "no pore body");
    assert_eq!(format!("{one:?}"), format!("{three:?}"));
}
