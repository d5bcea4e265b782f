//! SPH on voxel images, through the library path `poresph sph image` takes
//! ([`poresph::hybrid::run_image`]): voxelised channels against the exact Stokes flow of the
//! *voxelised* section, the network's seeding against a start from rest, and the stiff image
//! cases (one-voxel paths and throats, dead ends only, no path).
//!
//! Boundary conditions (mirror-periodic along the flow, symmetry planes laterally) are those
//! of a straight channel in an infinite medium, so a channel's k is its exact Stokes flow over
//! the box section. Tolerance: 3 % at K = 2 (the floor); the SPH core is within 1 % at
//! 20 particles across a slit (sph/tests/poiseuille.rs); the duct is 16 particles across, the
//! staircase tube 32.

use poresph::hybrid::driving::{COMPRESSIBILITY_EXCESS, LINEAR_PRESSURE};
use poresph::hybrid::fluid::DeadEnds;
use poresph::hybrid::{run_image, ImageRunError, ImageRunParams, Seed};
use poresph::io::{read_volume, ReadOptions};
use poresph_analytic::voxel_section::{disc, section_flux};
use poresph_analytic::SQUARE_DUCT_Q_COEFF;
use poresph_network::grid::{Axis, Dims, Grid};
use poresph_sph::sound_speed::Limit;
use std::path::Path;

const H: f64 = 1e-6;

fn run(pore: &Grid<bool>, axis: Axis, k: usize, seed: Seed) -> Result<poresph::hybrid::ImageRun, ImageRunError> {
    let params = ImageRunParams { axis, per_voxel: k, seed, ..ImageRunParams::default() };
    run_image(pore, H, &params, &mut |_| {}).map(|o| o.report)
}

/// A channel of `section` (u, v) running along `axis` for `len` voxels.
fn channel(section: &[Vec<bool>], axis: Axis, len: usize) -> Grid<bool> {
    let (a, b) = (section.len(), section[0].len());
    let dims = match axis {
        Axis::X => Dims::new(a, b, len),
        Axis::Y => Dims::new(a, len, b),
        Axis::Z => Dims::new(len, a, b),
    }
    .unwrap();
    Grid::from_fn(dims, |z, y, x| {
        let (u, v) = match axis {
            Axis::X => (z, y),
            Axis::Y => (z, x),
            Axis::Z => (y, x),
        };
        section[u][v]
    })
}

fn square(n: usize, side: usize) -> Vec<Vec<bool>> {
    let lo = (n - side) / 2;
    (0..n).map(|u| (0..n).map(|v| (lo..lo + side).contains(&u) && (lo..lo + side).contains(&v)).collect()).collect()
}

#[test]
fn square_duct_image_within_3_percent_of_exact_stokes_at_k2() {
    // 8 x 8 voxel duct in a 10 x 10 section, along y: 16 particles across at K = 2.
    let section = square(10, 8);
    let pore = channel(&section, Axis::Y, 2);
    let exact = SQUARE_DUCT_Q_COEFF * (8.0 * H).powi(4) / (100.0 * H * H);
    let r = run(&pore, Axis::Y, 2, Seed::Network).unwrap();
    let err = r.permeability.m2 / exact - 1.0;
    eprintln!(
        "duct 8x8 along y, K = 2: k = {:.5e} m², exact {exact:.5e} m², error {:+.2} %, {} steps, network {:+.2} %",
        r.permeability.m2,
        err * 100.0,
        r.steps,
        (r.network.m2 / exact - 1.0) * 100.0
    );
    assert!(r.steady);
    assert!(err.abs() < 0.03, "error {err}");
}

#[test]
fn staircase_tube_image_within_3_percent_of_exact_stokes_at_k2() {
    // Staircase disc R = 8 voxels, centre off the lattice; exact Q from the refined FD solve of
    // the same voxel section (good to ~0.1 %, analytic::voxel_section). 32 particles across at
    // K = 2. The kernel smooths the staircase's corners, a first-order error in the step size
    // against the radius: measured at K = 2 +5.6 / +3.4 / +2.3 % at R = 4 / 6 / 8 (error × R
    // ≈ 20 % voxel), so 3 % holds from R = 8 on.
    let r0 = 8.0;
    let n = 20;
    let section = disc(n, r0 + 1.3, r0 + 1.8, r0);
    let flux = section_flux(&section);
    assert!((flux.levels[2] / flux.extrapolated - 1.0).abs() < 5e-3, "{flux:?}");
    let pore = channel(&section, Axis::X, 2);
    let exact = flux.extrapolated * H.powi(4) / ((n * n) as f64 * H * H);
    let r = run(&pore, Axis::X, 2, Seed::Network).unwrap();
    let err = r.permeability.m2 / exact - 1.0;
    eprintln!(
        "staircase tube R = {r0} along x, K = 2: k = {:.5e} m², exact {exact:.5e} m², error {:+.2} %, {} steps",
        r.permeability.m2,
        err * 100.0,
        r.steps
    );
    assert!(r.steady);
    assert!(err.abs() < 0.03, "error {err}");
}

#[test]
fn the_network_seed_halves_the_steps_on_a_voxelised_channel() {
    // The duct of the accuracy test (16 particles across at K = 2), same tolerance, from the
    // network's field and from rest: the floor is 2x fewer steps, with the same k (both
    // stop when the change still to come is below 1e-3, so 0.5 % bounds their difference).
    // The seed is the exact Stokes flow of the voxels; the particles settle on their own
    // discrete flow, +1.9 % from it here, so that is where the seeded run starts. On a duct
    // 12 particles across SPH is +2.7 % off and the gain is 1.9x (433 against 229 steps).
    let pore = channel(&square(10, 8), Axis::X, 2);
    let seeded = run(&pore, Axis::X, 2, Seed::Network).unwrap();
    let rest = run(&pore, Axis::X, 2, Seed::Rest).unwrap();
    eprintln!(
        "duct 8x8, K = 2: seeded {} steps (k {:.5e}), rest {} steps (k {:.5e}): {:.2}x",
        seeded.steps,
        seeded.permeability.m2,
        rest.steps,
        rest.permeability.m2,
        rest.steps as f64 / seeded.steps as f64
    );
    assert!(seeded.steady && rest.steady);
    assert!((seeded.permeability.m2 / rest.permeability.m2 - 1.0).abs() < 5e-3);
    assert!(rest.steps >= 2 * seeded.steps, "rest {} vs seeded {}", rest.steps, seeded.steps);
}

#[test]
fn the_ladder_seed_cuts_the_fine_steps_on_a_voxelised_channel() {
    // The duct of the seed test, K = 2 seeded from its own steady run at K = 1 (8 particles
    // across), beside the same K = 2 run from rest, same tolerance. Four voxels long: the
    // mirrored period must hold twice the kernel support at K = 1 (3 voxels).
    let pore = channel(&square(10, 8), Axis::X, 4);
    let params = ImageRunParams { per_voxel: 2, seed: Seed::Ladder, rest_baseline: true, ..ImageRunParams::default() };
    let r = run_image(&pore, H, &params, &mut |_| {}).unwrap().report;
    let c = &r.seed_cost;
    let (coarse, rest, flux) = (c.coarse.unwrap(), c.rest.unwrap(), c.ladder_flux.unwrap());
    eprintln!(
        "duct 8x8 ladder: coarse K = 1 {} steps (k {:.5e}), lattice ratio {:.4}, seed k {:.5e}; fine {} steps \
         (k {:.5e}); rest {} steps (k {:.5e}): {:.2}x steps, {:.2}x particle-steps",
        coarse.steps,
        coarse.permeability.m2,
        flux.lattice_ratio,
        flux.target_m2,
        r.steps,
        r.permeability.m2,
        rest.steps,
        rest.permeability.m2,
        c.step_gain.unwrap(),
        c.particle_step_gain.unwrap()
    );
    assert!(coarse.steady && r.steady && rest.steady);
    assert_eq!((coarse.per_voxel, coarse.seed, c.run.seed, rest.seed), (1, Seed::Network, Seed::Ladder, Seed::Rest));
    assert!(c.k_difference.unwrap().abs() < 5e-3, "{:?}", c.k_difference);
    assert!(rest.steps >= 2 * r.steps, "rest {} vs ladder fine stage {}", rest.steps, r.steps);
}

#[test]
fn the_sound_speed_floor_acts_where_the_flow_holds_pressure_differences() {
    // The floor c² = 2·7·G·L/(ρ0 ε) against the automatic c (viscous-free at Re 0.01): on the
    // Leopard 20³ crop (L = 20 voxels, G·L = 1.3 Pa, the voxel graph's pressure off a linear
    // fall by D = 0.32 of it) the floor is 4.8× the automatic c and sets it; in a straight duct
    // the graph's pressure falls linearly (D = 0 to round-off: nothing to compress) and the
    // automatic c stays; at Re 0.001 the c of Re 0.01; at Re 1 (the solute stage, ended by the
    // drift test after a transit) no floor. One step each: the choice is made before the first.
    let params = |reynolds| ImageRunParams { per_voxel: 1, max_steps: 1, reynolds, ..ImageRunParams::default() };
    let one_step = |pore: &Grid<bool>, h, reynolds| run_image(pore, h, &params(reynolds), &mut |_| {}).unwrap().report;
    let vol = read_volume(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("datasets/leopard_drp317/leopard_100.raw"),
        &ReadOptions::default(),
    )
    .unwrap();
    let (h, mask) = (vol.voxel_size_m.unwrap(), vol.pore_mask().unwrap());
    let crop = Grid::from_fn(Dims::new(20, 20, 20).unwrap(), |z, y, x| *mask.get(z + 40, y + 40, x + 60));
    let r = one_step(&crop, h, 0.01);
    let drop = r.driving.gradient_pa_per_m * 20.0 * h;
    let floor = (2.0 * COMPRESSIBILITY_EXCESS * drop / (r.density_kg_per_m3 * 1e-3)).sqrt();
    eprintln!(
        "crop x: D = {:.4}, G L = {drop:.4} Pa, floor {floor:.4} m/s, c {:?}",
        r.pressure_deviation, r.sound_speed
    );
    assert!(r.pressure_deviation > LINEAR_PRESSURE && r.pressure_deviation <= 1.0, "{}", r.pressure_deviation);
    assert_eq!(r.sound_speed.limit, Limit::PressureDrop);
    assert!((r.sound_speed.m_per_s / floor - 1.0).abs() < 1e-12, "{:?} against {floor}", r.sound_speed);
    // Creeping flow is linear in G: a weaker driving keeps the c of Re 0.01.
    let slow = one_step(&crop, h, 0.001);
    assert!((slow.sound_speed.m_per_s / floor - 1.0).abs() < 1e-12, "{:?} against {floor}", slow.sound_speed);
    let fast = one_step(&crop, h, 1.0);
    assert_eq!(fast.sound_speed.limit, Limit::Morris, "{:?}", fast.sound_speed);
    let duct = one_step(&channel(&square(10, 8), Axis::X, 4), H, 0.01);
    eprintln!("duct: D = {:.3e}, c {:?}", duct.pressure_deviation, duct.sound_speed);
    assert!(duct.pressure_deviation <= LINEAR_PRESSURE, "{}", duct.pressure_deviation);
    assert_eq!(duct.sound_speed.limit, Limit::ViscousFree);
}

#[test]
fn the_ladder_needs_a_coarser_stage() {
    let pore = channel(&square(10, 8), Axis::X, 2);
    let e = run(&pore, Axis::X, 1, Seed::Ladder).unwrap_err();
    assert!(matches!(e, ImageRunError::LadderPerVoxel(1)), "{e}");
}

#[test]
fn images_without_a_path_are_refused_before_any_step() {
    // A channel along x blocked by one solid layer; and a dead end from the x− face only.
    let blocked =
        Grid::from_fn(Dims::new(4, 4, 6).unwrap(), |z, y, x| (1..3).contains(&z) && (1..3).contains(&y) && x != 3);
    let e = run(&blocked, Axis::X, 2, Seed::Network).unwrap_err();
    assert!(matches!(e, ImageRunError::NoPath { axis: Axis::X, .. }), "{e}");
    assert!(e.to_string().contains("no pore path joins the two x faces"), "{e}");
    let dead_end =
        Grid::from_fn(Dims::new(4, 4, 6).unwrap(), |z, y, x| (1..3).contains(&z) && (1..3).contains(&y) && x < 3);
    let e = run(&dead_end, Axis::X, 2, Seed::Network).unwrap_err();
    assert!(matches!(e, ImageRunError::NoPath { .. }), "{e}");
    // Pores meeting only at an edge percolate 26-connected but carry no flow: refused too.
    let edge =
        Grid::from_fn(Dims::new(2, 2, 4).unwrap(), |z, y, x| if x < 2 { z == 0 && y == 0 } else { z == 1 && y == 1 });
    let e = run(&edge, Axis::X, 2, Seed::Network).unwrap_err();
    assert!(matches!(e, ImageRunError::NoPath { .. }), "{e}");
}

#[test]
fn one_voxel_paths_and_throats_run_stably_and_the_advisor_warns() {
    // Only path: a one-voxel-wide channel (2 particles across at K = 2).
    let thin = channel(&square(3, 1), Axis::X, 3);
    let r = run(&thin, Axis::X, 2, Seed::Network).unwrap();
    assert!(r.permeability.m2.is_finite() && r.permeability.m2 > 0.0);
    assert!(r.max_density_deviation < 0.01, "{}", r.max_density_deviation);
    assert!(r.advice.warn && r.advice.unresolved_flow_share > 0.99);
    assert_eq!(r.advice.suggested_per_voxel, Some(8));
    // Two 4 x 4 chambers joined by a one-voxel throat, with a dead end kept as stagnant fluid.
    let chambers = Grid::from_fn(Dims::new(6, 6, 9).unwrap(), |z, y, x| {
        let room = (1..5).contains(&z) && (1..5).contains(&y);
        let throat = z == 2 && y == 2;
        let stub = z == 4 && y == 5 && x == 0;
        (room && x != 4) || (throat && x == 4) || stub
    });
    // Steady at 1e-2, not the default 1e-3: this checks stability and the advisor, not k, and
    // the sound-speed floor at 1e-3 (8× the automatic c here, G L = 73 Pa) takes 4 921 steps.
    let params =
        ImageRunParams { per_voxel: 2, dead_ends: DeadEnds::Keep, steady_tolerance: 1e-2, ..ImageRunParams::default() };
    let out = run_image(&chambers, H, &params, &mut |_| {}).unwrap().report;
    assert!(out.steady && out.permeability.m2 > 0.0 && out.permeability.m2.is_finite());
    assert!(out.max_density_deviation < 0.01);
}
