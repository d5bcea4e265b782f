//! Simple-cubic sphere arrays against Zick & Homsy (1982) via the Sangani–Acrivos series
//! (ground-truth.md §1.2, V2 for c ≤ 0.216), and lattice symmetry.
//!
//! Geometry: spheres at the corners of cubic cells of side L voxels, n × n × n cells; the box
//! faces cut through sphere centres, which are symmetry planes of the periodic flow, and the
//! windows between four spheres lie on the cell faces. The solid fraction is the *voxelised*
//! one and the reference K is evaluated at it, so voxelisation of the sphere volume is not
//! counted as network error.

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

fn check(c_nominal: f64, l: usize, tol: f64) {
    let a = (3.0 * c_nominal / (4.0 * std::f64::consts::PI)).cbrt() * l as f64;
    let mask = sc_array(l, 2, a);
    let c = 1.0 - mask.fraction_true();
    // k/L² = 1/(6π (a/L) K) with a from the voxelised c (equal-volume sphere).
    let k_exact = (l * l) as f64 * analytic::sc_k_over_l2_from_drag(c, analytic::sc_spheres_drag_series(c));
    let r = k_voxel(&mask, Axis::X, ConductanceModel::default());
    let err = r.m2 / k_exact - 1.0;
    eprintln!(
        "SC c = {c_nominal} (voxelised {c:.4}), L = {l}: k/L² = {:.5}, Zick–Homsy {:.5}, error {:+.2} %",
        r.m2 / (l * l) as f64,
        k_exact / (l * l) as f64,
        100.0 * err
    );
    for m in [
        ConductanceModel::VoxelStokesFloor,
        ConductanceModel::VoxelStokes,
        ConductanceModel::HagenPoiseuille,
        ConductanceModel::ShapeFactor,
    ] {
        let k = k_voxel(&mask, Axis::X, m.clone()).m2;
        eprintln!("    {}: error {:+.2} %", m.name(), 100.0 * (k / k_exact - 1.0));
    }
    assert!(err.abs() < tol, "c = {c_nominal}: error {err}");
}

#[test]
fn sc_array_c0125_within_10_percent_of_zick_homsy() {
    // Issue tolerance 10 % for a network model of a periodic array (one pore per cell). The
    // extraction is ideal here (8 pores, 12 window throats); the error is the conduit model.
    // Every window conduit is open (its sides do not narrow, ρ = 0.89), so the default charges
    // it by its pores' own layers (each capped at the pore's mean section) times the exact
    // penalty of a hyperboloidal neck matched to the window's radius and the spheres'
    // curvature (conductance.rs, `VoxelStokesLayers`). Measured +0.01 %
    // (bench/archive/2026-12-18-wide-open-conduits.md); the series model of sections charged the pores as ducts with
    // walls where they have none: −18.0 % (`voxel-stokes-floor`, printed below).
    check(0.125, 24, 0.10);
}

#[test]
fn sc_array_c0216_within_10_percent_of_zick_homsy() {
    check(0.216, 24, 0.10);
}

#[test]
fn sc_arrays_within_10_percent_wherever_the_image_box_cuts_the_lattice() {
    // The lattices at both solid fractions of the issue (L = 24, 3³ cells) with the image
    // faces through sphere centres or, shifted by L/2, through pore bodies and windows. Issue
    // tolerance 10 % for both placements: a boundary convention must not change k. Measured
    // +0.7 / +5.4 % at c = 0.125 and +0.8 / +4.0 % at c = 0.216 (sphere centres / pore
    // bodies); the series model of sections gave −18.8 / −24.9 % and −6.1 / −2.8 %, and
    // before the open-edge bound treated image faces as mirror planes (section.rs) the
    // second placement of c = 0.216 gave −25 %.
    let l = 24;
    for c_nominal in [0.125, 0.216] {
        let a = analytic::sphere_radius_over_cell(c_nominal, 1) * l as f64;
        for shift in [0.0, l as f64 / 2.0] {
            let mask = sc_array_shifted(l, 3, a, shift);
            let c = 1.0 - mask.fraction_true();
            let k_exact = (l * l) as f64 * analytic::sc_k_over_l2_from_drag(c, analytic::sc_spheres_drag_series(c));
            let k = k_voxel(&mask, Axis::X, ConductanceModel::default()).m2;
            eprintln!(
                "SC c = {c_nominal} (voxelised {c:.4}), 3³ cells, shift {shift}: error {:+.2} %",
                100.0 * (k / k_exact - 1.0)
            );
            assert!((k / k_exact - 1.0).abs() < 0.10, "c = {c_nominal}, shift {shift}: {k} vs {k_exact}");
        }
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
