//! One straight channel must come out right: permeability of a voxelised tube (off-centre,
//! non-cubic box, each axis) and of a square duct against the exact Stokes flow through the
//! *voxelised* cross-section. Issue tolerance: 3 %.

mod common;
use common::*;
use poresph_analytic::voxel_section::{disc, section_flux_fd as fd_section};
use poresph_network::conductance::{series_conductances, throat_conductances, ConductanceModel, Transport};
use poresph_network::distance_transform::distance_transform;
use poresph_network::extract::{add_layer_resistances, extract, Network, SectionWorkspaces, SolidDistance};
use poresph_network::grid::{Axis, Grid};
use poresph_network::permeability::{permeability, FlowParams};
use poresph_network::solve::SolveParams;
use poresph_network::watershed::Regions;

const R: f64 = 6.0;

/// Disc section (crop) with its offset in the box; the centre is off the voxel lattice and
/// off the box centre.
fn tube_section() -> (Vec<Vec<bool>>, usize, usize) {
    let n = 2 * R as usize + 4;
    (disc(n, R + 1.3, R + 1.8, R), 3, 7)
}

/// Exact Stokes Q of the staircase disc: fine FD at 4, 8 and 16 cells per voxel and
/// Richardson extrapolation with the observed order (re-entrant staircase corners make it
/// less than 2). The 16-cell level is within 0.5 % of the limit and the extrapolation removes
/// most of that, so the reference is good to ~0.1 %, far inside the 3 % being tested.
fn exact_tube_q(sec: &[Vec<bool>]) -> f64 {
    let (q4, q8, q16) = (fd_section(sec, 4), fd_section(sec, 8), fd_section(sec, 16));
    let order = ((q4 - q8) / (q8 - q16)).log2();
    assert!((1.0..=2.5).contains(&order), "FD not in its asymptotic range: {q4} {q8} {q16}");
    let q = q16 + (q16 - q8) / (2f64.powf(order) - 1.0);
    eprintln!(
        "staircase disc: Q(4) = {q4:.4}, Q(8) = {q8:.4}, Q(16) = {q16:.4}, order {order:.2}, extrapolated {q:.4}"
    );
    assert!((q16 / q - 1.0).abs() < 5e-3);
    q
}

/// Pore mask of the tube along `axis` in a box with extents (along, side1, side2) by axis.
fn tube_mask(axis: Axis, sec: &[Vec<bool>], off: (usize, usize)) -> Grid<bool> {
    let (len, a, b) = (37, 21, 26);
    let d = match axis {
        Axis::X => dims(a, b, len),
        Axis::Y => dims(a, len, b),
        Axis::Z => dims(len, a, b),
    };
    Grid::from_fn(d, |z, y, x| {
        let (u, v) = match axis {
            Axis::X => (z, y),
            Axis::Y => (z, x),
            Axis::Z => (y, x),
        };
        let (u, v) = (u as i64 - off.0 as i64, v as i64 - off.1 as i64);
        u >= 0 && v >= 0 && (u as usize) < sec.len() && (v as usize) < sec.len() && sec[u as usize][v as usize]
    })
}

fn box_area(mask: &Grid<bool>, axis: Axis) -> f64 {
    let d = mask.dims();
    (d.len() / d.extent(axis)) as f64
}

#[test]
fn staircase_tube_along_each_axis_within_3_percent_of_exact_stokes() {
    let (sec, o1, o2) = tube_section();
    let q = exact_tube_q(&sec);
    let area: usize = sec.iter().flatten().filter(|&&b| b).count();
    // The staircase disc carries less than πR⁴/8 with its voxel area would suggest (issue: 5–10 %).
    let hp_voxel_area = (area as f64).powi(2) / (8.0 * std::f64::consts::PI);
    assert!(q < 0.97 * hp_voxel_area && q > 0.85 * hp_voxel_area, "{q} vs {hp_voxel_area}");
    for axis in Axis::ALL {
        let mask = tube_mask(axis, &sec, (o1, o2));
        let exact = q / box_area(&mask, axis);
        let r = k_voxel(&mask, axis, ConductanceModel::default());
        let err = r.m2 / exact - 1.0;
        eprintln!("tube R={R} along {axis}: k = {:.6e}, exact {:.6e}, error {:+.3} %", r.m2, exact, 100.0 * err);
        assert!(r.percolating);
        assert!(err.abs() < 0.03, "axis {axis}: error {err}");
        assert!(r.flux_balance < 1e-9);
    }
}

#[test]
fn square_duct_within_3_percent_of_series_solution() {
    // Q = 0.0351442537 s⁴ (ground-truth.md §3, V2); k = Q / A_box.
    let s = 8;
    let d = dims(20, 31, 18);
    let mask = Grid::from_fn(d, |z, _, x| (5..5 + s).contains(&z) && (3..3 + s).contains(&x));
    let exact = 0.0351442537 * (s as f64).powi(4) / (20.0 * 18.0);
    let r = k_voxel(&mask, Axis::Y, ConductanceModel::default());
    let err = r.m2 / exact - 1.0;
    eprintln!("square duct s={s}: k = {:.6e}, exact {:.6e}, error {:+.4} %", r.m2, exact, 100.0 * err);
    assert!(err.abs() < 0.03, "error {err}");
    // Across the duct nothing percolates: k = 0 with a reason, no NaN.
    let x = k_voxel(&mask, Axis::X, ConductanceModel::default());
    assert!(!x.percolating && x.m2 == 0.0 && x.reason.is_some());
}

#[test]
fn tube_cut_into_many_regions_adds_resistances_exactly() {
    // Force the watershed's worst case: the tube split into 5 regions of unequal length.
    // Conduit lengths along the centroid chain must sum to the box length and every segment
    // must carry the section's own conductance, so k is the same as for one region.
    let (sec, o1, o2) = tube_section();
    let mask = tube_mask(Axis::Z, &sec, (o1, o2));
    let cuts = [0usize, 4, 11, 19, 30, 37];
    let regions = Regions {
        grid: Grid::from_fn(mask.dims(), |z, y, x| {
            if *mask.get(z, y, x) {
                cuts.windows(2).position(|w| (w[0]..w[1]).contains(&z)).unwrap() as u32 + 1
            } else {
                0
            }
        }),
        count: 5,
    };
    let dt = distance_transform(&mask);
    let net = extract(&mask, &dt, &regions);
    assert_eq!(net.throats.len(), 4);
    let split = permeability(&net, Axis::Z, &unit_params(ConductanceModel::VoxelStokes)).unwrap();
    let whole = k_voxel(&mask, Axis::Z, ConductanceModel::VoxelStokes);
    // Same section solves on planar sections → agreement to round-off.
    assert!((split.m2 / whole.m2 - 1.0).abs() < 1e-9, "{} vs {}", split.m2, whole.m2);
    // A uniform channel has no neck: no side narrows below the pore's mean section, so the
    // layer-floor model leaves every conduit as it is.
    let mut net = net;
    let series = series_conductances(&net);
    add_layer_resistances(&mut net, &mask, &regions, &SolidDistance::of(&mask), &series, &SectionWorkspaces::new());
    assert!(net.throats.layer_resistance.iter().all(|&r| r == 0.0));
    assert_eq!(permeability(&net, Axis::Z, &unit_params(ConductanceModel::VoxelStokesFloor)).unwrap().m2, split.m2);
}

/// Voxel size 1 m, viscosity 1 Pa·s, `model`.
fn unit_params(model: ConductanceModel) -> FlowParams {
    FlowParams { voxel_size_m: 1.0, viscosity_pa_s: 1.0, model, solve: SolveParams::default() }
}

/// `mask` cut into two regions at x = 10: the network with its layer floors, and its k along
/// x without them (`voxel-stokes`, voxel²).
fn split_at_x10_with_floors(mask: &Grid<bool>) -> (Network, f64) {
    let regions = Regions {
        grid: Grid::from_fn(mask.dims(), |z, y, x| if *mask.get(z, y, x) { 1 + (x >= 10) as u32 } else { 0 }),
        count: 2,
    };
    let dt = distance_transform(mask);
    let mut net = extract(mask, &dt, &regions);
    let series = permeability(&net, Axis::X, &unit_params(ConductanceModel::VoxelStokes)).unwrap().m2;
    let conduits = series_conductances(&net);
    add_layer_resistances(&mut net, mask, &regions, &SolidDistance::of(mask), &conduits, &SectionWorkspaces::new());
    (net, series)
}

#[test]
fn short_neck_below_its_series_resistance_is_not_capped() {
    // A slit between walls in y, 4 voxels deep in z (image faces, free-slip), 8 voxels wide
    // except a 4-wide neck at x = 9, 10; two regions split at x = 10. Its sides narrow
    // (ρ = 0.73 < 0.75), but every layer is a plane Poiseuille slab, S = 4 g³/12, and the
    // exact floor 2 (4.237/S₈ + 1/S₄) = 0.14 is below the series resistance 1/g = 0.19 (the series
    // model charges the wide part at the 4-gap section magnified, far less conductive than
    // the 8-gap slab). Without the neck penalty the solve-free layer bounds settle it (R = 0);
    // with it (the notch's corners turn the flow) the floor is solved, and must come out at
    // that sum: the one-level layer solve lies above S by 2/n² on a slab of n fine cells,
    // ≥ 8 here, so R within 3 % below it. Either way the floor model must not cap it.
    let (nx, ny, nz) = (20, 12, 4);
    let gap = |x: usize| if x == 9 || x == 10 { 4 } else { 8 };
    let mask = Grid::from_fn(dims(nz, ny, nx), |_, y, x| {
        let lo = (ny - gap(x)) / 2;
        (lo..lo + gap(x)).contains(&y)
    });
    let (net, series) = split_at_x10_with_floors(&mask);
    let slab = |g: f64| 4.0 * g.powi(3) / 12.0;
    let exact = 2.0 * (4.237 / slab(8.0) + 1.0 / slab(4.0));
    let r = net.throats.layer_resistance[0];
    assert!(r == 0.0 || (r <= exact && r > 0.97 * exact), "floor {r} vs the layer sum {exact}");
    assert_eq!(permeability(&net, Axis::X, &unit_params(ConductanceModel::VoxelStokesFloor)).unwrap().m2, series);
}

#[test]
fn long_neck_gets_the_lubrication_sum_of_its_layers() {
    // A slot 4 voxels wide in y (walls), 12 deep in z between the image faces (free-slip),
    // narrowed to a 4 × 4 duct over x = 6 … 13; two regions split at x = 10. Every wide layer
    // is a plane Poiseuille slab, S = 12 · 4³/12 = 64, every neck layer the square duct,
    // S = 0.0351443 · 4⁴, so the floor is Σ Δx/S from each centroid (x = 3.409 and 15.591)
    // to the interface (9.5): 2 ((5.5 − 3.409)/64 + 4/S_duct), computed exactly here.
    // The one-level layer solve lies above S by < 6 % on a square and 2/n² on a slab of n
    // fine cells (the section tests), so the exact sum may exceed the floor by up to 6 % but
    // never fall below it (measured 0.903 against 0.955: the neck's duct 5.7 % above).
    let (nx, ny, nz) = (20, 6, 12);
    let neck = |x: usize| (6..=13).contains(&x);
    let mask = Grid::from_fn(dims(nz, ny, nx), |z, y, x| (1..=4).contains(&y) && (!neck(x) || (4..8).contains(&z)));
    let (net, series) = split_at_x10_with_floors(&mask);
    let c = net.pores.centroid[0][0];
    assert!((c - 1200.0 / 352.0).abs() < 1e-12, "centroid {c}");
    let exact = 2.0 * ((5.5 - c) / 64.0 + 4.0 / (0.0351442537 * 256.0));
    let floor = net.throats.layer_resistance[0];
    eprintln!("neck floor {floor:.6} against the exact layer sum {exact:.6}");
    assert!(floor <= exact && 1.06 * floor > exact, "{floor} vs {exact}");
    // The series model follows the neck through its approach cuts (16 faces for its four
    // layers on each side, then the slot) and so charges the conduit at least the exact
    // layer sum, which its lubrication bounds from below (measured 1.120 against 0.955: the
    // slot's part charged at the neck's square magnified); the floor leaves it as it is.
    let g = throat_conductances(&net, &ConductanceModel::VoxelStokes, Transport::Hydraulic)[0];
    assert!(1.0 / g >= exact && 1.0 / g < 1.25 * exact, "series resistance {} vs the layer sum {exact}", 1.0 / g);
    let floored = permeability(&net, Axis::X, &unit_params(ConductanceModel::VoxelStokesFloor)).unwrap().m2;
    assert_eq!(floored, series, "no cap where the series model charges the neck");
}
