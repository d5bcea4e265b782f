//! Simple-cubic sphere arrays, judged against the converged truth of the image the network is
//! given (issue 22), and lattice symmetry.
//!
//! Geometry: spheres at the corners of cubic cells of side L voxels, n × n × n cells; the box
//! faces cut through sphere centres, which are symmetry planes of the periodic flow, and the
//! windows between four spheres lie on the cell faces (or, shifted by L/2, through pore bodies).
//!
//! Two anchors, each where it is the truth of these voxels
//! (bench/archive/2026-12-24-network-shared-sections.md):
//! - At L = 24 (sphere radius 9.0 / 11.4 voxels at c = 0.216 / 0.45; at 0.45 the gap between
//!   neighbouring spheres is 1.2 voxels) the voxel staircase changes the flow: the direct
//!   solve of these voxels converges (lattice Boltzmann at 1, 2, 3 nodes per voxel, observed
//!   order 1.01 / 1.10, GCI 4.6 / 5.7 %) 12.8 / 16.8 % below Zick & Homsy's smooth array at the
//!   voxelised c. There the reference is that converged solve, recorded below.
//! - At L = 48 the staircase's share has about halved (first order in 1/L): at c = 0.45
//!   (voxelised 0.4497, gap 2.4 voxels) the same voxels' direct solve at 1 / 2 nodes per
//!   voxel is 2.9 / 6.3 % below Zick & Homsy and, extrapolated at the order observed at
//!   L = 24, 9.2 % below (7.4 … 9.7 % at orders 2 … 1). That is not yet the smooth value,
//!   but Zick & Homsy is the one exact anchor at fine resolution, and the 6 % floor
//!   is kept against it there (at the voxelised c, so voxelising the sphere volume is not
//!   counted as network error) so that the floor still can fail. Within it the network may
//!   lie up to ~15 % above its own voxels' converged flow at c = 0.45, the sign it has on
//!   the rock crops.

mod common;
use common::*;
use poresph_analytic as analytic;
use poresph_network::conductance::ConductanceModel;
use poresph_network::grid::{Axis, Grid};

/// Mask of `cells`³ SC cells of side `l` with sphere radius `a` (voxels) at the cell corners.
fn sc_array(l: usize, cells: usize, a: f64) -> Grid<bool> {
    sc_array_shifted(l, cells, a, 0.0)
}

/// The same lattice shifted by `shift` voxels along every axis (l/2: spheres at cell centres,
/// the image faces then cut through pore bodies and windows instead of sphere centres).
fn sc_array_shifted(l: usize, cells: usize, a: f64, shift: f64) -> Grid<bool> {
    let n = l * cells;
    Grid::from_fn(dims(n, n, n), |z, y, x| {
        // Voxel centres at i + 0.5 in cell coordinates so corners fall between voxels.
        let f = |i: usize| {
            let p = (i as f64 + 0.5 + shift).rem_euclid(l as f64);
            p.min(l as f64 - p)
        };
        let (dz, dy, dx) = (f(z), f(y), f(x));
        dz * dz + dy * dy + dx * dx >= a * a
    })
}

/// k/L² of the SC cells of side 24 at the nominal c = 0.216 and 0.45 (voxelised 0.2182 /
/// 0.4450): the direct solve of exactly these voxels (`poresph lbm`, one cell, mirror faces,
/// `--inlet mirror --refine 1,2,3 --stop aitken --tolerance 1e-5`) at 1 / 2 / 3 nodes per
/// voxel, 0.018302 / 0.017357 / 0.017043 and 0.0039523 / 0.0036616 / 0.0035700, extrapolated
/// at the observed order 1.01 / 1.10 (GCI 4.6 / 5.7 %)
/// (bench/archive/2026-12-24-network-through-section.md): 12.8 / 16.8 % below Zick & Homsy
/// at the voxelised c (0.018840 / 0.0040965).
const CONVERGED_24: [(f64, f64); 2] = [(0.216, 0.016421912), (0.45, 0.0034068347)];

#[test]
fn sc_arrays_at_24_voxels_per_cell_within_10_percent_of_their_voxels_converged_flow() {
    // Tolerance 10 %: the goal for the network against the converged direct solve of
    // an image's voxels, which is what this reference is (the rock crops are judged the same
    // way); the reference itself is uncertain by its GCI, 4.6 / 5.7 %. Both placements of the
    // image box (through sphere centres, through pore bodies) are the same periodic voxels,
    // so they share the reference: a boundary convention must not change k. Measured
    // (3³ cells, faces through sphere centres / pore bodies) +3.5 / +6.8 % at c = 0.216,
    // +6.0 / +7.2 % at 0.45. Charging the open conduits' layers at their whole sections (no
    // closed step faces), as the network did before, it is +23.8 / +18.2 % (one cell).
    let l = 24;
    for (c_nominal, k_over_l2) in CONVERGED_24 {
        let a = analytic::sphere_radius_over_cell(c_nominal, 1) * l as f64;
        for shift in [0.0, l as f64 / 2.0] {
            let mask = sc_array_shifted(l, 3, a, shift);
            let k = k_voxel(&mask, Axis::X, ConductanceModel::default()).m2 / (l * l) as f64;
            let err = k / k_over_l2 - 1.0;
            eprintln!(
                "SC c = {c_nominal} (voxelised {:.4}), L = {l}, 3³ cells, shift {shift}: k/L² = {k:.6}, \
                 converged direct solve {k_over_l2:.6}, error {:+.2} %",
                1.0 - mask.fraction_true(),
                100.0 * err
            );
            assert!(err.abs() < 0.10, "c = {c_nominal}, shift {shift}: error {err:+.4}");
        }
    }
}

#[test]
fn sc_arrays_at_48_voxels_per_cell_within_6_percent_of_zick_homsy() {
    // The floor, 6 %, over c = 0.125 … 0.45, at the resolution where the staircase's
    // share of the voxels' own converged flow has halved (module docs). Zick & Homsy
    // at the voxelised c (table interpolation ≤ 0.4 % up to c = 0.3, 1.8 % at 0.45).
    // Measured −2.7 / −4.5 / −5.0 / +5.1 % at c = 0.125 / 0.216 / 0.343 / 0.45; with the
    // image faces through pore bodies +3.1 / −0.4 / −1.8 / +4.8 %, and at L = 64 −0.4 % (0.343)
    // and +4.9 % (0.45).
    let l = 48;
    for c_nominal in [0.125, 0.216, 0.343, 0.45] {
        let a = analytic::sphere_radius_over_cell(c_nominal, 1) * l as f64;
        let mask = sc_array(l, 2, a);
        let c = 1.0 - mask.fraction_true();
        let k_zh = analytic::sc_spheres_k_over_l2(c).expect("c within the table");
        let k = k_voxel(&mask, Axis::X, ConductanceModel::default()).m2 / (l * l) as f64;
        let err = k / k_zh - 1.0;
        eprintln!(
            "SC c = {c_nominal} (voxelised {c:.4}), L = {l}: k/L² = {k:.6}, Zick–Homsy {k_zh:.6}, error {:+.2} %",
            100.0 * err
        );
        assert!(err.abs() < 0.06, "c = {c_nominal}: error {err:+.4}");
    }
}

#[test]
fn cubic_lattice_is_isotropic_to_solver_precision() {
    let mask = sc_array(16, 3, 6.0);
    let k: Vec<f64> = Axis::ALL.iter().map(|&ax| k_voxel(&mask, ax, ConductanceModel::default()).m2).collect();
    // The mask is invariant under axis permutations; the extraction treats axes alike, so the
    // three values agree up to round-off of the solve.
    for v in &k {
        assert!((v / k[0] - 1.0).abs() < 1e-9, "{k:?}");
    }
}

/// The series-of-sections bracket quoted in the c = 0.125 test. Slice a 24³ SC cell (sphere
/// at the cell corners) normal to x; S(x) is each slice's exact parallel-flow conductance ∫w dA
/// (open cell edges are symmetry planes of the lattice). The lubrication integral
/// R = Σ 1/S(x), k = 1/(R L) is an upper bound on the Stokes k: the Stokes field's axial
/// component is an admissible slice-wise field with the same flux, and dropping its axial
/// derivative and the transverse components only lowers the dissipation. Measured: +40 % at
/// c = 0.125, +25 % at 0.216 (against Zick & Homsy at the voxelised c). Capping the open-edged
/// slices by the equal-area circle (as the network's window sections are) gives −28 % / −1 %
/// instead: no choice of sections pins the lattice. The test fails if the section solve underrates Q by more than the bound's margin.
#[test]
fn lubrication_over_the_exact_slices_bounds_k_from_above() {
    use poresph_network::extract::section::Section;
    let l = 24i32;
    for c in [0.125, 0.216] {
        let a = analytic::sphere_radius_over_cell(c, 1) * l as f64;
        let centre = |i: i32| {
            let p = i as f64 + 0.5;
            p.min(l as f64 - p)
        };
        let (mut r_exact, mut r_capped, mut solid) = (0.0, 0.0, 0usize);
        for x in 0..l {
            let d = centre(x);
            let solid_at = |u: i32, v: i32| {
                (0..l).contains(&u) && (0..l).contains(&v) && d * d + centre(u).powi(2) + centre(v).powi(2) < a * a
            };
            // Spanning the image between opposite faces lifts the open-edge bound.
            let mut sec = Section { image_sides: 1 | 2 | 4 | 8, ..Section::default() };
            for u in 0..l {
                for v in 0..l {
                    if solid_at(u, v) {
                        solid += 1;
                    } else {
                        sec.cells.push((u, v));
                        sec.walls.push([
                            solid_at(u - 1, v),
                            solid_at(u + 1, v),
                            solid_at(u, v - 1),
                            solid_at(u, v + 1),
                        ]);
                    }
                }
            }
            let capped = Section { image_sides: 0, ..sec.clone() }.stokes_conductance();
            r_capped += 1.0 / capped;
            if sec.walls.iter().any(|w| w.iter().any(|&b| b)) {
                // A slice without any solid offers no resistance to parallel flow.
                r_exact += 1.0 / sec.stokes_conductance();
            }
        }
        let cv = solid as f64 / (l * l * l) as f64;
        let k_zh = analytic::sc_k_over_l2_from_drag(cv, analytic::sc_spheres_drag_series(cv));
        let k = |r: f64| 1.0 / (r * (l as f64).powi(3));
        let (upper, capped) = (k(r_exact) / k_zh - 1.0, k(r_capped) / k_zh - 1.0);
        eprintln!(
            "SC c = {c} (voxelised {cv:.4}): lubrication over exact slices {:+.1} %, over capped slices {:+.1} %",
            100.0 * upper,
            100.0 * capped
        );
        assert!(upper > 0.0, "c = {c}: the lubrication bound {upper:+.3} lies below Zick & Homsy");
    }
}
