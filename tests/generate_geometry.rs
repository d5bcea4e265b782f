//! Generators against their analytic porosity, and the sidecar they write.
//!
//! Staircase tolerance for curved walls (tubes, cylinders, spheres): a voxel is pore or solid
//! by its centre. Every counted centre's voxel lies inside the shape grown by the voxel
//! half-diagonal h (√2/2 in a cross-section, √3/2 in 3-D), and every point of the shape shrunk
//! by h lies in a counted voxel, so the count N obeys V(R − h) ≤ N ≤ V(R + h) exactly. That
//! rigorous sandwich is the hard bound. It is loose (≈ 2h/R relative in 2-D); the typical error
//! is far smaller (lattice-point discrepancy of a disc ≈ R, of a ball ≈ R^{3/2} at these sizes),
//! so each curved case also checks a tighter band, stated where it is used.

use poresph::generate::{blobs, ducts, lattices, measured, packs, GenerateError, Range};
use poresph_network::classify::classify;
use poresph_network::grid::Axis;
use poresph_network::labeling::{label, Connectivity};
use std::f64::consts::PI;

fn disc(r: f64) -> f64 {
    PI * r * r
}
fn ball(r: f64) -> f64 {
    4.0 / 3.0 * PI * r.powi(3)
}

#[test]
fn tube_porosity_within_the_staircase_sandwich() {
    let h = 0.5f64.sqrt();
    for (r, n, offset) in [(8.0, 32usize, [0.0, 0.0]), (12.5, 40, [3.0, -2.25]), (16.0, 48, [0.0, 0.0])] {
        for axis in Axis::ALL {
            let mut zyx = [n; 3];
            zyx[axis.dims_index()] = 6;
            let s = ducts::tube(&ducts::Tube { dims: zyx, radius: r, axis, offset }).unwrap();
            let per_slice = s.pore.count_true() as f64 / 6.0;
            assert_eq!(per_slice.fract(), 0.0, "every slice along the axis is identical");
            assert!(disc(r - h) <= per_slice && per_slice <= disc(r + h), "R = {r}: {per_slice} voxels");
            // Gauss circle problem: |N − πR²| is O(R^{1/2}) on average, O(R^{2/3}) at worst, with
            // constants that keep it near R at these radii (7 voxels at R = 8): band 2R.
            assert!((per_slice - disc(r)).abs() < 2.0 * r, "R = {r}: {per_slice} vs {}", disc(r));
            // One component, spanning only the tube axis: the wall is closed all round.
            let c = classify(&label(&s.pore, Connectivity::TwentySix), Connectivity::TwentySix);
            assert_eq!(c.components.len(), 1);
            for a in Axis::ALL {
                assert_eq!(c.percolating_along(a).components, (a == axis) as u64, "R = {r} axis {axis}: spans {a}?");
            }
            let k = s.analytic.unwrap();
            assert_eq!(k.axis, axis);
            assert!((k.permeability_voxel2 - PI * r.powi(4) / (8.0 * (n * n) as f64)).abs() < 1e-12);
        }
    }
}

#[test]
fn tube_that_does_not_fit_is_rejected() {
    let e = ducts::tube(&ducts::Tube { dims: [4, 20, 20], radius: 8.0, axis: Axis::Z, offset: [3.0, 0.0] }).err();
    // A radius-8 tube offset by 3 leaves no wall in a 20 x 20 section.
    assert_eq!(e, Some(GenerateError::TubeDoesNotFit { radius: 8.0, centre: [13.0, 10.0], section: [20, 20] }));
}

#[test]
fn duct_and_plates_porosity_exact() {
    let s = ducts::square_duct(&ducts::SquareDuct { dims: [5, 32, 30], side: 16, axis: Axis::Z }).unwrap();
    assert_eq!(s.pore.count_true(), 5 * 16 * 16);
    let s = ducts::square_duct(&ducts::SquareDuct { dims: [21, 9, 4], side: 7, axis: Axis::X }).unwrap();
    assert_eq!(s.pore.count_true(), 4 * 7 * 7);
    let e = ducts::square_duct(&ducts::SquareDuct { dims: [5, 8, 8], side: 7, axis: Axis::Z }).err();
    assert_eq!(e, Some(GenerateError::DuctDoesNotFit { side: 7, section: [8, 8] }));
    assert!(e.unwrap().to_string().contains("at least 9×9 voxels, got 8×8"));

    let s = ducts::plates(&ducts::Plates { dims: [7, 30, 11], gap: 3, period: 10, normal: Axis::Y }).unwrap();
    assert_eq!(s.pore.fraction_true(), 0.3);
    let k = s.analytic.unwrap();
    assert_eq!(k.per_axis_voxel2, [Some(27.0 / 120.0), Some(0.0), Some(27.0 / 120.0)]);
    let e = ducts::plates(&ducts::Plates { dims: [7, 31, 11], gap: 3, period: 10, normal: Axis::Y }).err();
    assert_eq!(e, Some(GenerateError::PlatesDoNotTile { normal: Axis::Y, extent: 31, gap: 3, period: 10 }));
}

#[test]
fn sphere_arrays_porosity_near_one_minus_c() {
    let h = 0.75f64.sqrt();
    for (lattice, n_per_cell) in
        [(lattices::SphereLattice::Sc, 1.0), (lattices::SphereLattice::Bcc, 2.0), (lattices::SphereLattice::Fcc, 4.0)]
    {
        for (c, l) in [(0.1, 24usize), (0.3, 32)] {
            let s =
                lattices::sphere_array(&lattices::SphereArray { lattice, solid_fraction: c, cells: 2, cell_voxels: l })
                    .unwrap();
            let a = s.parameters["sphere_radius_voxels"].as_f64().unwrap();
            let spheres = 8.0 * n_per_cell;
            let solid = (s.pore.dims().len() - s.pore.count_true()) as f64;
            assert!(spheres * ball(a - h) <= solid && solid <= spheres * ball(a + h), "{lattice:?} c = {c}");
            // Lattice points in a ball: |N − V| = O(a^{3/2}) ≈ 0.4 % of V at a ≈ 8–12; band 5 % of c.
            let phi = s.pore.fraction_true();
            assert!((phi - (1.0 - c)).abs() < 0.05 * c, "{lattice:?} c = {c}: φ = {phi}");
            assert_eq!(s.analytic.is_some(), lattice == lattices::SphereLattice::Sc);
        }
    }
    let touching = lattices::SphereLattice::Sc.touching_fraction();
    let e = lattices::sphere_array(&lattices::SphereArray {
        lattice: lattices::SphereLattice::Sc,
        solid_fraction: touching + 0.01,
        cells: 1,
        cell_voxels: 8,
    })
    .err();
    assert!(
        matches!(e, Some(GenerateError::OutOfRange { parameter: "solid fraction", range: Range::Interval { high, .. }, .. }) if high == touching),
        "{e:?}"
    );
}

/// The voxel masks are those of the sphere centres the generator used before the lattice basis
/// moved to poresph-analytic: SC at the cell centre, BCC corner + centre, FCC corner + face
/// centres; checked voxel by voxel (odd cell side, where an origin shift would show).
#[test]
fn sphere_array_centres_are_unchanged() {
    let old: [(lattices::SphereLattice, &[[f64; 3]]); 3] = [
        (lattices::SphereLattice::Sc, &[[0.5, 0.5, 0.5]]),
        (lattices::SphereLattice::Bcc, &[[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]]),
        (lattices::SphereLattice::Fcc, &[[0.0, 0.0, 0.0], [0.0, 0.5, 0.5], [0.5, 0.0, 0.5], [0.5, 0.5, 0.0]]),
    ];
    let l = 15usize;
    for (lattice, centres) in old {
        let s =
            lattices::sphere_array(&lattices::SphereArray { lattice, solid_fraction: 0.3, cells: 1, cell_voxels: l })
                .unwrap();
        let a = s.parameters["sphere_radius_voxels"].as_f64().unwrap();
        for z in 0..l {
            for y in 0..l {
                for x in 0..l {
                    let q = [z, y, x].map(|i| i as f64 + 0.5);
                    let solid = centres.iter().any(|c| {
                        let d2: f64 = (0..3)
                            .map(|i| {
                                let d = (q[i] - c[i] * l as f64).rem_euclid(l as f64);
                                d.min(l as f64 - d).powi(2)
                            })
                            .sum();
                        d2 <= a * a
                    });
                    assert_eq!(*s.pore.get(z, y, x), !solid, "{lattice:?} at ({z}, {y}, {x})");
                }
            }
        }
    }
}

#[test]
fn square_cylinder_array_porosity_and_analytic() {
    let h = 0.5f64.sqrt();
    for (c, axis) in [(0.2, Axis::Z), (0.5, Axis::X)] {
        let s = lattices::cylinder_array(&lattices::CylinderArray {
            lattice: lattices::CylinderLattice::Square,
            solid_fraction: c,
            axis,
            cells: 3,
            cell_voxels: 30,
            length: 4,
        })
        .unwrap();
        let a = s.parameters["cylinder_radius_voxels"].as_f64().unwrap();
        let solid_per_slice = (s.pore.dims().len() - s.pore.count_true()) as f64 / 4.0;
        assert!(9.0 * disc(a - h) <= solid_per_slice && solid_per_slice <= 9.0 * disc(a + h), "c = {c}");
        // Gauss circle error O(a^{2/3}) ≈ 4 voxels per disc at a ≈ 10–17: band 2 % of c.
        assert!((s.pore.fraction_true() - (1.0 - c)).abs() < 0.02 * c, "c = {c}");
        let k = s.analytic.unwrap();
        assert_eq!(k.axis, axis);
        // Parallel flow is easier than transverse (k∥/k⊥ → 2 as c → 0, ground-truth.md §2.3).
        let perp = k.per_axis_voxel2[Axis::ALL.iter().position(|&a| a != axis).unwrap()].unwrap();
        assert!(k.permeability_voxel2 > perp);
    }
}

#[test]
fn hexagonal_cylinder_array_porosity() {
    let s = lattices::cylinder_array(&lattices::CylinderArray {
        lattice: lattices::CylinderLattice::Hexagonal,
        solid_fraction: 0.4,
        axis: Axis::Y,
        cells: 2,
        cell_voxels: 30,
        length: 3,
    })
    .unwrap();
    assert!((s.pore.fraction_true() - 0.6).abs() < 0.02 * 0.4);
    assert!(s.analytic.is_none());
}

fn min_image_dist(a: [f64; 3], b: [f64; 3], box_len: [f64; 3]) -> f64 {
    (0..3)
        .map(|k| {
            let d = a[k] - b[k];
            let d = d - box_len[k] * (d / box_len[k]).round();
            d * d
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn nonoverlapping_pack_has_no_overlaps_and_the_ideal_volume() {
    let p = packs::random_pack(&packs::RandomPack {
        dims: [40, 48, 56],
        radius: 4.5,
        porosity: 0.75,
        overlapping: false,
        seed: 3,
    })
    .unwrap();
    let box_len = [40.0, 48.0, 56.0];
    for i in 0..p.centres.len() {
        for j in 0..i {
            assert!(min_image_dist(p.centres[i], p.centres[j], box_len) >= 9.0, "spheres {i} and {j} overlap");
        }
    }
    let n = p.centres.len() as f64;
    let solid = (p.sample.pore.dims().len() - p.sample.pore.count_true()) as f64;
    let h = 0.75f64.sqrt();
    assert!(n * ball(4.5 - h) <= solid && solid <= n * ball(4.5 + h));
    // Stops at the first sphere whose ideal volume reaches the target.
    let v = (40 * 48 * 56) as f64;
    assert!(n * ball(4.5) >= 0.25 * v && (n - 1.0) * ball(4.5) < 0.25 * v);
}

#[test]
fn overlapping_pack_stops_at_the_target_and_is_reproducible() {
    let spec = packs::RandomPack { dims: [32, 32, 32], radius: 3.0, porosity: 0.4, overlapping: true, seed: 11 };
    let p = packs::random_pack(&spec).unwrap();
    let phi = p.sample.pore.fraction_true();
    let one_sphere = ball(3.0 + 0.75f64.sqrt()) / (32.0f64).powi(3);
    assert!(phi <= 0.4 && phi > 0.4 - one_sphere, "φ = {phi}");
    let again = packs::random_pack(&spec).unwrap();
    assert!(again.sample.pore == p.sample.pore);
    let other = packs::random_pack(&packs::RandomPack { seed: 12, ..spec }).unwrap();
    assert!(other.sample.pore != p.sample.pore);
}

#[test]
fn blobs_hit_the_porosity_exactly_and_are_seed_deterministic() {
    let spec = blobs::Blobs { dims: [24, 30, 36], porosity: 0.3, blobiness: 0.5, seed: 5 };
    let n = 24 * 30 * 36;
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| blobs::blobs(&spec).unwrap());
    assert_eq!(one.pore.count_true(), (0.3 * n as f64).round() as usize);
    let two = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap().install(|| blobs::blobs(&spec).unwrap());
    assert!(one.pore == two.pore, "same seed, different thread count");
    let other = blobs::blobs(&blobs::Blobs { seed: 6, ..spec.clone() }).unwrap();
    assert!(other.pore != one.pore);
    // Filtered noise (σ = 2 voxels here) is spatially correlated: it forms far fewer, larger
    // components than uncorrelated noise at the same porosity (just below the 6-connected site
    // percolation threshold 0.3116, where white noise shatters into thousands of clusters).
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let white = poresph_network::grid::Grid::from_fn(one.pore.dims(), |_, _, _| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64) < 0.3
    });
    let count = |m| classify(&label(m, Connectivity::Six), Connectivity::Six).components.len();
    let (blob_count, white_count) = (count(&one.pore), count(&white));
    assert!(blob_count * 10 < white_count, "blobs {blob_count} components, white noise {white_count}");
    for phi in [0.0, 1.0] {
        let s = blobs::blobs(&blobs::Blobs { porosity: phi, ..spec.clone() }).unwrap();
        assert_eq!(s.pore.fraction_true(), phi);
    }
}

/// The shipped Finney crop is the generator's output from the shipped centres, byte for byte
/// (the sidecar's command), and its solid fraction is that of Finney's dense random packing,
/// 0.636 (ground-truth.md): the box [−4, 4)³ holds about 75 sphere volumes, so a few spheres
/// more or less cut by its faces move the fraction by about 0.01; 0.02 allows that and the
/// voxelisation's surface error at 5 voxels per radius (under 1 % of the volume), and is far
/// below a wrong radius or voxel edge (radius 0.9 or 1.1 units: 0.47 or 0.85).
#[test]
fn finney_crop_is_regenerated_and_has_the_packings_solid_fraction() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/finney_pack");
    let centres = poresph::io::centres::read_centres(&dir.join("finney_packing.csv")).unwrap();
    assert_eq!(centres.len(), 4021);
    let sample = measured::measured_pack(&measured::MeasuredPack {
        centres,
        source: "finney_packing.csv".into(),
        radius: 1.0,
        voxel: 0.2,
        origin: [-4.0; 3],
        dims: [40, 40, 40],
    })
    .unwrap();
    let shipped = std::fs::read(dir.join("finney_40.raw")).unwrap();
    assert!(sample.to_u8().as_slice() == shipped.as_slice(), "generator output differs from the shipped crop");
    let solid = 1.0 - sample.pore.fraction_true();
    assert!((solid - 0.636).abs() < 0.02, "solid fraction {solid}");
}
