//! Square arrays of parallel cylinders: flow along them against Sparrow & Loeffler
//! (ground-truth.md §2.3) and, across them, the rigorous lubrication bound of the same voxels
//! (bench/archive/2026-12-17-cylinder-arrays.md).
//!
//! Geometry: 2 × 2 square cells of L = 32 voxels, one cylinder of radius a = L √(c/π) at each
//! cell centre, along z, 16 voxels long. The image faces are mirror planes of the periodic
//! flow in both directions, so the infinite array's k applies; the reference is evaluated at
//! the *voxelised* solid fraction, so voxelising the discs is not counted as network error.

mod common;
use common::*;
use poresph_analytic as analytic;
use poresph_network::conductance::ConductanceModel;
use poresph_network::grid::{Axis, Grid};

const L: usize = 32;
const LENGTH: usize = 16;

/// The array at nominal solid fraction `c` (`true` = pore).
fn cylinders(c: f64) -> Grid<bool> {
    let a = L as f64 * (c / std::f64::consts::PI).sqrt();
    let from_axis = |i: usize| (i % L) as f64 + 0.5 - L as f64 / 2.0;
    Grid::from_fn(dims(LENGTH, 2 * L, 2 * L), |_, y, x| from_axis(y).powi(2) + from_axis(x).powi(2) >= a * a)
}

/// Upper bound on k across the cylinders (along x, voxel²): every slice normal to x carries
/// the whole flux, so the dissipation is at least Σ Q² / S(x) with S(x) the slice's exact
/// parallel-flow conductance. The geometry is z-invariant between mirror faces, so a slice is
/// a set of slits between cylinder voxels in y, h³/12 per unit depth each (a slit cut by an
/// image face is half of one twice as wide); a slice with no solid bounds nothing.
fn lubrication_bound_across(mask: &Grid<bool>) -> f64 {
    let d = mask.dims();
    let pore = |y: usize, x: usize| mask.as_slice()[y * d.nx + x];
    let mut resistance = 0.0;
    for x in 0..d.nx {
        let (mut s, mut y, mut unbounded) = (0.0, 0, false);
        while y < d.ny {
            if !pore(y, x) {
                y += 1;
                continue;
            }
            let y0 = y;
            while y < d.ny && pore(y, x) {
                y += 1;
            }
            let h = (y - y0) as f64;
            match (y0 == 0, y == d.ny) {
                (true, true) => unbounded = true,
                (true, false) | (false, true) => s += (2.0 * h).powi(3) / 12.0 / 2.0,
                (false, false) => s += h.powi(3) / 12.0,
            }
        }
        if !unbounded {
            resistance += 1.0 / s;
        }
    }
    d.nx as f64 / (resistance * d.ny as f64)
}

/// Asserts the network's k along `axis` of the array at each nominal fraction in `fractions`
/// within `tolerance` (relative) of `table` (k / L² of the solid fraction) at the voxelised
/// fraction, printing each error.
fn within_of_table(fractions: &[f64], axis: Axis, table: fn(f64) -> Option<f64>, source: &str, tolerance: f64) {
    for &c in fractions {
        let mask = cylinders(c);
        let cv = 1.0 - mask.fraction_true();
        let exact = (L * L) as f64 * table(cv).expect("in the table");
        let k = k_voxel(&mask, axis, ConductanceModel::default()).m2;
        let error = k / exact - 1.0;
        eprintln!(
            "cylinders, {axis:?}, c = {c} (voxelised {cv:.4}): k = {k:.4} voxel², {source} {exact:.4}, error {:+.1} %",
            100.0 * error
        );
        assert!(error.abs() < tolerance, "c = {c}: {k} vs {exact}");
    }
}

#[test]
fn flow_along_dense_arrays_within_10_percent_of_sparrow_loeffler() {
    // 10 %, the tolerance for a network on a periodic array. The pores are prisms
    // spanning the image and their exact sections carry the flow, less the open-edge cap of
    // section.rs. Measured −5.9 / −5.6 / −3.1 % at c = 0.4 / 0.5 / 0.6 (voxelised 0.391 / 0.512
    // / 0.602), and −3.0 … −3.2 % in the sparser arrays (porosity 0.70 … 0.89) that this test
    // leaves out (bench/archive/2026-12-25-network-open-geometries.md).
    within_of_table(&[0.4, 0.5, 0.6], Axis::Z, analytic::square_cylinders_parallel_k_over_l2, "Sparrow–Loeffler", 0.10);
}

#[test]
fn flow_across_stays_below_the_lubrication_bound_of_its_voxels() {
    // The bound is rigorous for the Stokes flow of these voxels, so a k above it is wrong by
    // more than any flow field could be. The default model caps each narrowing conduit at
    // the lubrication sum of its own pores' layers times the neck penalty of its walls, and
    // charges the open ones (here the face contacts) their layers' lubrication (per chain of
    // conduits, a tighter bound than the whole slices': a series of parallel channels
    // conducts at least as well as the parallel of their series). Measured 5.642 / 1.690 /
    // 0.5093 voxel² against bounds 6.585 / 1.842 / 0.5338 (the direct solve 5.18 / 1.57 /
    // 0.497: +8.9 / +7.6 / +2.5 %; without the neck penalty the open contacts put c = 0.4 at
    // 6.676, 1.4 % above its bound).
    // Without the cap (`voxel-stokes`) the network is above the bound at c = 0.6, 0.626: a
    // narrow gap opens parabolically over ≈ 0.59 √(a g) on each side, which the conduit's
    // approach cuts follow only in part (the cone neck alone, 0.824).
    for c in [0.4, 0.5, 0.6] {
        let mask = cylinders(c);
        let bound = lubrication_bound_across(&mask);
        let k = k_voxel(&mask, Axis::X, ConductanceModel::default()).m2;
        eprintln!(
            "cylinders across, c = {c}: k = {k:.4} voxel², lubrication bound {bound:.4} ({:+.1} %)",
            100.0 * (k / bound - 1.0)
        );
        assert!(k <= bound, "c = {c}: network {k} above the bound {bound}");
    }
}

#[test]
fn flow_across_open_arrays_within_25_percent_of_sangani_acrivos() {
    // Porosity 0.89 / 0.80: the image faces cut the pores between the cylinder columns, where
    // no layer from a pore's centroid to the face has a wall. The direct solve of these voxels
    // is within 0.6 / 0.3 % of Sangani & Acrivos at the voxelised fraction
    // (bench/archive/2026-12-25-network-open-geometries.md), so the table is their converged
    // flow. 25 %, the floor for any crop-axis. Measured +13.3 / +5.4 %; charged as a
    // duct walled round the face section, those face contacts took k to −43.8 / −33.0 %
    // (bench/archive/2026-12-25-network-wall-free-contacts.md).
    within_of_table(&[0.1, 0.2], Axis::X, analytic::square_cylinders_transverse_k_over_l2, "Sangani–Acrivos", 0.25);
}

#[test]
fn lubrication_bound_lies_above_the_table_where_the_gaps_are_resolved() {
    // The bound's own check: at c = 0.2 … 0.4 (gaps ≥ 9 voxels, where the direct solve of these
    // voxels is within 5 % of Sangani & Acrivos) it must exceed the table's k; measured
    // +59 / +33 / +30 %. A bound below the exact value would mean a wrong slice sum.
    for c in [0.2, 0.3, 0.4] {
        let mask = cylinders(c);
        let cv = 1.0 - mask.fraction_true();
        let exact = (L * L) as f64 * analytic::square_cylinders_transverse_k_over_l2(cv).expect("in the table");
        let bound = lubrication_bound_across(&mask);
        assert!(bound > 1.05 * exact, "c = {c}: bound {bound} vs Sangani–Acrivos {exact}");
    }
}
