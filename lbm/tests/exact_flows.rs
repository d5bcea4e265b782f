//! The lattice Boltzmann reference against exact Stokes solutions and published tables.

use poresph_analytic as exact;
use poresph_lbm::{permeability, Lateral, LbmError, LbmParams, LbmResult};
use poresph_network::grid::{Axis, Dims, Grid};

fn run(mask: &Grid<bool>, axis: Axis, params: &LbmParams) -> LbmResult {
    let r = permeability(mask, axis, params, &mut |_| {}).expect("run");
    assert!(r.converged, "not converged after {} steps (change {:e})", r.steps, r.change);
    r
}

fn periodic(tolerance: f64) -> LbmParams {
    LbmParams { buffer: 0, tolerance, ..LbmParams::default() }
}

fn grid(nz: usize, ny: usize, nx: usize, pore: impl FnMut(usize, usize, usize) -> bool) -> Grid<bool> {
    Grid::from_fn(Dims::new(nz, ny, nx).unwrap(), pore)
}

/// k of plane Poiseuille flow in a gap of `h` voxels, period `p`, as the lattice measures
/// it: the exact parabola u ∝ y(H − y) sampled at the node centres y = ½, 3/2, … and averaged
/// (the midpoint rule), which is (H³/12 + H/24)/P instead of the integral's H³/(12 P):
/// +1/(2H²) relative, the quadrature error of a voxel average, not a flow error.
fn slit_on_nodes(h: usize, p: usize) -> f64 {
    let h = h as f64;
    let k = exact::parallel_plates(h, p as f64) * (1.0 + 0.5 / (h * h));
    assert!((k - (h.powi(3) / 12.0 + h / 24.0) / p as f64).abs() < 1e-12);
    k
}

/// Plane Poiseuille flow between solid rows: with Λ = 3/16 the TRT bounce-back wall sits
/// exactly halfway and the parabola is exact at the nodes, so the only error left is the
/// convergence stop (relative change 1e-10 per 100 steps): 1e-7 is a wide margin over that and
/// ten thousand times tighter than any wall-placement error (a wall off by 0.01 voxel would
/// move k by 0.4 % at H = 8).
#[test]
fn slit_between_plates_is_exact() {
    let h = 8;
    let mask = grid(1, h + 2, 4, |_, y, _| y > 0 && y <= h);
    let r = run(&mask, Axis::X, &periodic(1e-10));
    let k = slit_on_nodes(h, h + 2);
    assert!((r.k_voxel2 / k - 1.0).abs() < 1e-7, "k = {} against {k}", r.k_voxel2);
}

/// The in-place (AA) streaming holds the populations in one arrangement after even steps and
/// in another after odd ones: checks every 51 steps read both in turn, and the slit must still
/// converge to its exact k (a misread arrangement would never settle, or settle elsewhere).
#[test]
fn checks_after_odd_and_even_steps_agree() {
    let h = 8;
    let mask = grid(1, h + 2, 4, |_, y, _| y > 0 && y <= h);
    let r = run(&mask, Axis::X, &LbmParams { check_every: 51, ..periodic(1e-10) });
    let k = slit_on_nodes(h, h + 2);
    assert!((r.k_voxel2 / k - 1.0).abs() < 1e-7, "k = {} against {k}", r.k_voxel2);
}

/// Mirror planes: half a slit (one plate, fluid up to the mirrored face) is the whole slit
/// with its plates two rows thick, period H + 2, exact at the nodes (as above).
#[test]
fn lateral_mirror_faces_reflect_the_sample() {
    let h = 8;
    let half = grid(1, h / 2 + 1, 4, |_, y, _| y > 0);
    let r = run(&half, Axis::X, &periodic(1e-10));
    let k = slit_on_nodes(h, h + 2);
    assert!((r.k_voxel2 / k - 1.0).abs() < 1e-7, "k = {} against {k}", r.k_voxel2);
}

/// No-slip lateral faces sit half a voxel outside the image: an all-pore s × s box with walls
/// carries the same flux as an s × s duct cut into a solid ring, so k · A_box agrees to the
/// convergence stop.
#[test]
fn lateral_walls_sit_half_a_voxel_outside_the_image() {
    let s = 6;
    let open = grid(s, s, 4, |_, _, _| true);
    let walls = run(&open, Axis::X, &LbmParams { lateral: Lateral::Wall, ..periodic(1e-10) });
    let ring = grid(s + 2, s + 2, 4, |z, y, _| (1..=s).contains(&y) && (1..=s).contains(&z));
    let duct = run(&ring, Axis::X, &periodic(1e-10));
    let (qa, qb) = (walls.k_voxel2 * (s * s) as f64, duct.k_voxel2 * ((s + 2) * (s + 2)) as f64);
    assert!((qa / qb - 1.0).abs() < 1e-7, "open box with walls {qa}, duct in a ring {qb}");
}

/// Square duct of side s in a box with a one-voxel solid ring: k = 0.0351443 s⁴ / A_box.
/// The node average and the corners (where the wall is not plane) leave a second-order
/// error: measured +2.41 % at s = 6 and +0.65 % at s = 12 (the slit's node-average term alone
/// is +1/(2s²)·2 ≈ +2.8 % / +0.7 %). The error must fall by at least 3× when s doubles (4× for
/// clean second order) and be under 1 % at s = 12.
#[test]
fn square_duct_converges_to_the_series_solution() {
    let err = |s: usize| {
        let n = s + 2;
        let mask = grid(4, n, n, |_, y, x| (1..=s).contains(&y) && (1..=s).contains(&x));
        let r = run(&mask, Axis::Z, &periodic(1e-9));
        let k = exact::square_duct(s as f64, (n * n) as f64);
        let e = r.k_voxel2 / k - 1.0;
        println!("square duct s = {s}: k = {:.6e} voxel², exact {k:.6e}, error {:+.4} %", r.k_voxel2, 100.0 * e);
        e
    };
    let (e6, e12) = (err(6), err(12));
    assert!(e12.abs() < 0.01, "error at s = 12: {e12:e}");
    assert!(e12.abs() * 3.0 < e6.abs(), "no second-order convergence: {e6:e} → {e12:e}");
}

/// One periodic cell of 24³ voxels holding a staircase sphere, against Sangani & Acrivos /
/// Zick & Homsy at the voxelised solid fraction (so the staircase's volume error is not
/// charged to the solver). A staircase sphere of radius 7–9 voxels is within a few per cent
/// with halfway bounce-back (waLBerla and Palabos report 1–3 % at this radius); 5 % leaves
/// room for the lattice's effective-radius shift without hiding a wrong wall or force term
/// (those are off by tens of per cent).
#[test]
fn simple_cubic_sphere_arrays_match_zick_and_homsy() {
    let n = 24usize;
    for c in [0.125, 0.216] {
        let r = exact::sphere_radius_over_cell(c, 1) * n as f64;
        let centre = n as f64 / 2.0;
        let mask = grid(n, n, n, |z, y, x| {
            let d2: f64 = [x, y, z].iter().map(|&v| (v as f64 + 0.5 - centre).powi(2)).sum();
            d2 >= r * r
        });
        let c_vox = 1.0 - mask.fraction_true();
        let k_ref = exact::sc_k_over_l2_from_drag(c_vox, exact::sc_spheres_drag_series(c_vox)) * (n * n) as f64;
        let res = run(&mask, Axis::X, &periodic(1e-7));
        let e = res.k_voxel2 / k_ref - 1.0;
        println!(
            "SC c = {c} (voxelised {c_vox:.4}): k = {:.5e} voxel², reference {k_ref:.5e}, error {:+.3} %, {} steps",
            res.k_voxel2,
            100.0 * e,
            res.steps
        );
        assert!(e.abs() < 0.05, "c = {c}: error {e:e}");
    }
}

/// TRT's defining property: with Λ fixed, the steady flow and hence k do not depend on the
/// viscosity. BGK on this sphere would move k by several per cent between these τ; TRT
/// agrees to the convergence stop (1e-9 per check).
#[test]
fn permeability_does_not_depend_on_the_relaxation_time() {
    let n = 16usize;
    let mask = grid(n, n, n, |z, y, x| {
        let d2: f64 = [x, y, z].iter().map(|&v| (v as f64 + 0.5 - 8.0).powi(2)).sum();
        d2 >= 5.5 * 5.5
    });
    let k = |tau: f64| run(&mask, Axis::Y, &LbmParams { tau, ..periodic(1e-9) }).k_voxel2;
    let (k1, k2) = (k(0.8), k(2.5));
    assert!((k1 / k2 - 1.0).abs() < 1e-5, "k(τ = 0.8) = {k1}, k(τ = 2.5) = {k2}");
}

/// A sealed image (a solid slab across the flow) reports no percolation and k = 0 without
/// running; a dead-end pore stays in the lattice but carries no flux, and an isolated pore
/// is dropped.
#[test]
fn sealed_images_and_isolated_pores() {
    let sealed = grid(6, 6, 6, |_, _, x| x != 3);
    let r = permeability(&sealed, Axis::X, &LbmParams::default(), &mut |_| {}).unwrap();
    assert!(!r.percolating);
    assert_eq!(r.k_voxel2, 0.0);
    assert_eq!(r.steps, 0);

    // A channel along x at y = z = 2, plus one pore voxel at (4, 4, 4) touching nothing.
    let mask = grid(6, 6, 6, |z, y, _x| (y == 2 && z == 2) || (z == 4 && y == 4 && _x == 4));
    let r = permeability(&mask, Axis::X, &LbmParams { max_steps: 200, ..LbmParams::default() }, &mut |_| {}).unwrap();
    assert!(r.percolating);
    assert_eq!(r.dropped_pore_voxels, 1);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let mask = grid(10, 12, 14, |z, y, x| (x * 7 + y * 3 + z * 5) % 11 > 2);
    let k = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            permeability(&mask, Axis::Z, &LbmParams { max_steps: 500, ..LbmParams::default() }, &mut |_| {}).unwrap()
        })
    };
    let (a, b) = (k(1), k(2));
    assert_eq!(a.k_voxel2.to_bits(), b.k_voxel2.to_bits());
    assert_eq!(a.steps, b.steps);
}

#[test]
fn bad_parameters_and_all_solid_images_are_refused() {
    let solid = grid(3, 3, 3, |_, _, _| false);
    assert!(permeability(&solid, Axis::X, &LbmParams::default(), &mut |_| {}).is_err());
    let open = grid(3, 3, 3, |_, _, _| true);
    for p in [
        LbmParams { tau: 0.5, ..LbmParams::default() },
        LbmParams { force: f64::NAN, ..LbmParams::default() },
        LbmParams { check_every: 0, ..LbmParams::default() },
    ] {
        let e = permeability(&open, Axis::X, &p, &mut |_| {}).unwrap_err();
        assert!(e.to_string().contains("invalid"), "{e}");
        assert!(
            matches!(e, LbmError::InvalidParameter { .. } | LbmError::InvalidCheckInterval { check_every: 0, .. }),
            "{e}"
        );
    }
}

/// The flow field is Darcy's law resolved in space: its flow-axis component averaged over the
/// image is k (to f32 rounding), with buffers as well as without, and it vanishes in solid.
#[test]
fn flow_field_averages_to_the_permeability() {
    let mask = grid(8, 10, 12, |z, y, x| (x * 5 + y * 3 + z * 7) % 9 > 2);
    for buffer in [0, 3] {
        let p = LbmParams { buffer, field: true, max_steps: 3000, ..LbmParams::default() };
        let r = permeability(&mask, Axis::Y, &p, &mut |_| {}).unwrap();
        let field = r.field.as_ref().expect("field requested");
        assert_eq!(field.len(), mask.dims().len());
        let mean = field.iter().map(|v| v[1] as f64).sum::<f64>() / field.len() as f64;
        assert!((mean / r.k_voxel2 - 1.0).abs() < 1e-5, "buffer {buffer}: mean {mean}, k {}", r.k_voxel2);
        assert!(mask.as_slice().iter().zip(field).all(|(&pore, v)| pore || *v == [0.0; 3]));
    }
}

/// Regressions: an all-pore image between mirror faces (nothing resists the flow) ran all
/// 200 000 steps and reported a k that grew with the step count; τ⁺ = 1e300 ran for minutes
/// with τ⁻ rounded to ½ and nothing driven; a buffer of 10¹¹ layers aborted the process
/// allocating its box. All three are now refused before any step.
#[test]
fn unbounded_flow_degenerate_tau_and_huge_buffers_are_refused() {
    let open = grid(1, 4, 4, |_, _, _| true);
    let e = permeability(&open, Axis::X, &LbmParams::default(), &mut |_| {}).unwrap_err();
    assert!(matches!(e, LbmError::NoSolid), "{e}");
    let channel = grid(3, 3, 4, |z, y, _| z == 1 && y == 1);
    let e =
        permeability(&channel, Axis::X, &LbmParams { tau: 1e300, ..LbmParams::default() }, &mut |_| {}).unwrap_err();
    assert!(e.to_string().contains("tau must be in (0.5, 1000]"), "{e}");
    assert!(matches!(e, LbmError::InvalidParameter { name: "tau", value: 1e300, .. }), "{e}");
    let e =
        permeability(&channel, Axis::X, &LbmParams { buffer: 100_000_000_000, ..LbmParams::default() }, &mut |_| {})
            .unwrap_err();
    assert!(matches!(e, LbmError::TooLarge { .. }) && e.to_string().contains("buffer layers"), "{e}");
}

/// A tube of radius `r` voxels in the x–y plane at `deg`° to x, entering the image at x = 0 and
/// leaving at x = `nx`, 3 voxels clear of every lateral face: its inlet and outlet are
/// `nx · tan(deg)` voxels apart sideways.
fn oblique_tube(r: f64, deg: f64, nx: usize) -> Grid<bool> {
    let (c, s) = (deg.to_radians().cos(), deg.to_radians().sin());
    let y0 = r / c + 3.0;
    let ny = (nx as f64 * s / c + 2.0 * r / c + 6.0).ceil() as usize;
    let nz = (2.0 * r + 6.0) as usize;
    let zc = nz as f64 / 2.0;
    grid(nz, ny, nx, |z, y, x| {
        let (px, py, pz) = (x as f64 + 0.5, y as f64 + 0.5 - y0, z as f64 + 0.5 - zc);
        let along = px * c + py * s;
        (px - along * c).powi(2) + (py - along * s).powi(2) + pz * pz < r * r
    })
}

/// The buffers are reservoirs: flow that leaves the outlet face far to the side of where it
/// enters the inlet face crosses them freely. A tube at 45° (R = 6, 48 voxels along x, so
/// its inlet and outlet are 48 voxels apart sideways) against Hagen–Poiseuille along its
/// axis, k_x = π R⁴ / (8 √2 A_box): the lattice gives 0.951 × with 24 buffer layers, the
/// rest being the staircase wall (a straight staircase tube of this radius is 5–10 % below,
/// issue 3) and the losses where the tube meets the reservoirs. With the default buffer k
/// must lie within 10 % below; measured 0.943. Regression: with no-slip end faces and 3
/// layers the wrapped buffer is a slab 6 voxels thick between walls that all the flow crosses
/// sideways: 0.51 ×.
#[test]
fn buffers_are_reservoirs_for_flow_that_moves_sideways() {
    let (r, nx) = (6.0, 48);
    let tube = oblique_tube(r, 45.0, nx);
    let d = tube.dims();
    let k = run(&tube, Axis::X, &LbmParams::default()).k_voxel2;
    let hp = std::f64::consts::PI * r.powi(4) / 8.0 / (d.ny * d.nz) as f64 / 2f64.sqrt();
    eprintln!("tube at 45°, default buffer: k / Hagen–Poiseuille = {:.4}", k / hp);
    assert!(k / hp > 0.90 && k / hp < 1.0, "k / HP = {}", k / hp);
}

#[test]
fn pore_voxels_meeting_only_at_a_solid_edge_carry_no_flow() {
    // Bars of 2 × 2 × 4 voxels stepping one bar per 4 voxels along x, each joined to the next
    // only along an edge whose two flanking voxels are solid: D3Q19 has a link across that
    // edge, and before such links were made bounce-back the run reported k = 3.8 mD (1 µm
    // voxels) where the voxel image's Stokes flow is zero. Now nothing percolates.
    let mask = Grid::from_fn(Dims::new(4, 10, 20).unwrap(), |z, y, x| z < 2 && y / 2 == x / 4);
    let r = permeability(&mask, Axis::X, &LbmParams::default(), &mut |_| {}).unwrap();
    assert!(!r.percolating && r.k_voxel2 == 0.0, "{r:?}");
    // The same bars overlapping by one voxel along x (a face in common) do carry flow.
    let joined = Grid::from_fn(Dims::new(4, 10, 20).unwrap(), |z, y, x| {
        z < 2 && (y / 2 == x / 4 || (x % 4 == 0 && x > 0 && y / 2 == x / 4 - 1))
    });
    let r = permeability(&joined, Axis::X, &LbmParams::default(), &mut |_| {}).unwrap();
    assert!(r.percolating && r.k_voxel2 > 0.0, "{r:?}");
}
