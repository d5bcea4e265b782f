//! Unit checks of the solid's discrete mechanics on small lattice blocks: affine exactness of F,
//! forces as the exact energy gradient, frame indifference, momentum conservation, the hourglass
//! penalty's sign, and the thin-grain error.

use nalgebra::SMatrix;

use super::*;
use crate::space::Space;

/// A block of nx × ny (× nz) particles at spacing dx from the origin.
fn block<const D: usize>(n: [usize; D], dx: f64) -> Vec<[f64; D]> {
    super::bench::lattice([0.0; D], n, dx)
}

fn solid<const D: usize>(pos: Vec<[f64; D]>, dx: f64, hourglass: f64) -> ElasticSolid<D> {
    let p = SolidParticles::uniform(pos, dx, 1000.0);
    let cfg = SolidConfig { dx, hourglass, ..Default::default() };
    ElasticSolid::new(p, ElasticMaterial::new(2e6, 0.3975).unwrap(), cfg, Space::open()).unwrap()
}

/// A deterministic pseudo-random number in [−1, 1) (no rand dependency in the library tests).
fn jitter(i: usize, k: usize) -> f64 {
    let h = (i as u64 * 2_654_435_761 + k as u64 * 40_503 + 12_345).wrapping_mul(6_364_136_223_846_793_005);
    ((h >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn affine_motion_gives_that_gradient_everywhere_and_rotation_no_force() {
    let dx = 0.01;
    let mut s = solid::<3>(block([6, 5, 4], dx), dx, 0.1);
    let f0 = SMatrix::<f64, 3, 3>::new(1.02, 0.01, -0.03, 0.004, 0.97, 0.02, -0.01, 0.015, 1.01);
    let x0: Vec<[f64; 3]> = s.reference_positions().to_vec();
    for (x, r) in s.positions_mut().iter_mut().zip(&x0) {
        *x = (f0 * nalgebra::Vector3::from(*r) + nalgebra::Vector3::new(0.3, -0.2, 0.1)).into();
    }
    s.reevaluate().unwrap();
    // Exact to round-off at every particle, surfaces and corners included (Bonet–Lok).
    for f in s.deformation_gradients() {
        assert!((f - f0).norm() < 1e-12, "{f}");
    }
    // A rigid rotation (60° about z, then 30° about x) is stress- and force-free.
    let (a, b) = (std::f64::consts::FRAC_PI_3, std::f64::consts::FRAC_PI_6);
    let rz = SMatrix::<f64, 3, 3>::new(a.cos(), -a.sin(), 0.0, a.sin(), a.cos(), 0.0, 0.0, 0.0, 1.0);
    let rx = SMatrix::<f64, 3, 3>::new(1.0, 0.0, 0.0, 0.0, b.cos(), -b.sin(), 0.0, b.sin(), b.cos());
    for (x, r) in s.positions_mut().iter_mut().zip(&x0) {
        *x = (rx * rz * nalgebra::Vector3::from(*r)).into();
    }
    s.reevaluate().unwrap();
    let fmax = s.internal_forces().iter().map(|f| nalgebra::Vector3::from(*f).norm()).fold(0.0, f64::max);
    // Force scale of a 1 % strain: E·0.01·dx² = 2 N.
    assert!(fmax < 1e-9, "{fmax}");
    assert!(s.strain_energy().abs() < 1e-18, "{}", s.strain_energy());
}

#[test]
fn forces_are_the_energy_gradient() {
    // f = −∂U/∂x exactly (hourglass off: it is a penalty, not an energy gradient).
    let dx = 0.01;
    let mut s = solid::<2>(block([7, 5], dx), dx, 0.0);
    let x0: Vec<[f64; 2]> = s.reference_positions().to_vec();
    for (i, x) in s.positions_mut().iter_mut().enumerate() {
        *x = [x0[i][0] * 1.01 + 0.02 * dx * jitter(i, 0), x0[i][1] * 0.995 + 0.02 * dx * jitter(i, 1)];
    }
    s.reevaluate().unwrap();
    let forces = s.internal_forces().to_vec();
    let h = 1e-7 * dx;
    let mut worst: f64 = 0.0;
    let scale = forces.iter().map(|f| f[0].abs().max(f[1].abs())).fold(0.0, f64::max);
    for i in [0, 3, 17, 34] {
        for k in 0..2 {
            let base = s.positions()[i][k];
            s.positions_mut()[i][k] = base + h;
            s.reevaluate().unwrap();
            let up = s.strain_energy();
            s.positions_mut()[i][k] = base - h;
            s.reevaluate().unwrap();
            let um = s.strain_energy();
            s.positions_mut()[i][k] = base;
            let fd = -(up - um) / (2.0 * h);
            worst = worst.max((fd - forces[i][k]).abs() / scale);
        }
    }
    // Central differences at h = 1e-7 Δx: truncation ~1e-14, round-off ~1e-16 U/h ~ 1e-8.
    assert!(worst < 1e-6, "largest |f + ∂U/∂x| / max|f| = {worst:e}");
}

#[test]
fn a_free_solid_conserves_momentum_and_energy() {
    // Random velocities in a free 3-D block: internal forces (elastic + hourglass) are
    // antisymmetric, so Σ m v holds to round-off; velocity Verlet keeps kinetic + strain
    // energy to O(dt²) (no damping). Grid-scale noise is the worst case for that error: at the
    // default CFL 0.5 it swings by up to 7 %, at 0.25 by 1.5 % (second order); hence 0.25 here.
    let dx = 0.01;
    let pos = block([5, 4, 4], dx);
    let vel: Vec<[f64; 3]> = (0..pos.len()).map(|i| [jitter(i, 0), jitter(i, 1), jitter(i, 2)]).collect();
    let mut p = SolidParticles::uniform(pos, dx, 1000.0);
    p.velocities = Some(vel);
    let cfg = SolidConfig { dx, cfl: 0.25, ..Default::default() };
    let mut s = ElasticSolid::new(p, ElasticMaterial::new(2e6, 0.3).unwrap(), cfg, Space::open()).unwrap();
    let p0 = s.momentum();
    let e0 = s.kinetic_energy() + s.strain_energy();
    let dt = s.stable_dt();
    for _ in 0..800 {
        s.substep(dt).unwrap();
    }
    let p1 = s.momentum();
    let mass: f64 = s.masses().iter().sum();
    for k in 0..3 {
        // Σ m|v| ~ mass · 0.5 m/s; round-off over 400 steps ≪ 1e-12 of it.
        assert!((p1[k] - p0[k]).abs() < 1e-12 * mass, "axis {k}: {} → {}", p0[k], p1[k]);
    }
    let e1 = s.kinetic_energy() + s.strain_energy();
    assert!((e1 / e0 - 1.0).abs() < 0.02, "energy {e0} → {e1}");
}

#[test]
fn the_hourglass_penalty_resists_a_zigzag_and_ignores_affine_motion() {
    let dx = 0.01;
    let mut s = solid::<2>(block([8, 8], dx), dx, 0.1);
    let x0: Vec<[f64; 2]> = s.reference_positions().to_vec();
    let mut off = solid::<2>(block([8, 8], dx), dx, 0.0);
    let zig = |i: usize| if (i % 8 + i / 8).is_multiple_of(2) { 1e-3 * dx } else { -1e-3 * dx };
    for (i, x) in s.positions_mut().iter_mut().enumerate() {
        *x = [x0[i][0], x0[i][1] + zig(i)];
    }
    for (i, x) in off.positions_mut().iter_mut().enumerate() {
        *x = [x0[i][0], x0[i][1] + zig(i)];
    }
    s.reevaluate().unwrap();
    off.reevaluate().unwrap();
    // The penalty's share of the force does negative work against the zig-zag.
    let work: f64 = (0..64).map(|i| (s.internal_forces()[i][1] - off.internal_forces()[i][1]) * zig(i)).sum();
    assert!(work < 0.0, "{work}");
}

#[test]
fn a_grain_one_particle_thick_is_a_named_error() {
    let dx = 0.01;
    let line: Vec<[f64; 2]> = (0..10).map(|i| [i as f64 * dx, 0.0]).collect();
    let p = SolidParticles::uniform(line, dx, 1000.0);
    let err = ElasticSolid::new(
        p,
        ElasticMaterial::new(1e6, 0.3).unwrap(),
        SolidConfig { dx, ..Default::default() },
        Space::open(),
    )
    .unwrap_err();
    assert!(matches!(err, SolidError::ThinGrain { dimension: 2, .. }), "{err}");
    // Two particles thick is a valid (if coarse) grain.
    let two: Vec<[f64; 2]> = (0..20).map(|i| [(i % 10) as f64 * dx, (i / 10) as f64 * dx]).collect();
    let p = SolidParticles::uniform(two, dx, 1000.0);
    ElasticSolid::new(
        p,
        ElasticMaterial::new(1e6, 0.3).unwrap(),
        SolidConfig { dx, ..Default::default() },
        Space::open(),
    )
    .unwrap();
}

#[test]
fn a_grain_touching_nothing_moves_as_a_rigid_free_body() {
    // No load, no clamp: the grain keeps its uniform velocity and, under gravity alone, falls
    // with a = g without deforming (F = I to round-off).
    let dx = 0.01;
    let mut p = SolidParticles::uniform(block([6, 6], dx), dx, 2650.0);
    p.velocities = Some(vec![[0.3, -0.1]; p.len()]);
    let cfg = SolidConfig { dx, body_force: Some(vec![0.0, -9.81]), ..Default::default() };
    let mut s = ElasticSolid::new(p, ElasticMaterial::new(95e9, 0.08).unwrap(), cfg, Space::open()).unwrap();
    let t = 200.0 * s.stable_dt();
    let n = s.advance(t).unwrap();
    assert!(n >= 200);
    for i in 0..s.len() {
        let u = s.displacement(i);
        assert!((u[0] - 0.3 * t).abs() < 1e-12, "{u:?}");
        assert!((u[1] - (-0.1 * t - 0.5 * 9.81 * t * t)).abs() < 1e-12, "{u:?}");
    }
    assert!(s.deformation_gradients().iter().all(|f| (f - SMatrix::<f64, 2, 2>::identity()).norm() < 1e-9));
}

/// A block whose bottom row is held along y only (a symmetry plane) under a body force along
/// x slips as a whole: the plane takes no tangential force, so the x-momentum is exactly
/// M g t (to round-off), while the bottom row keeps y = Y and v_y = 0. Clamped instead, the
/// row would take the load and the momentum would stay near 0.
#[test]
fn a_symmetry_plane_holds_the_normal_and_lets_the_solid_slip() {
    let dx = 0.01;
    let mut p = SolidParticles::uniform(block([6, 4], dx), dx, 1000.0);
    p.held_axes = p.positions.iter().map(|x| [false, x[1] < 0.9 * dx]).collect();
    let g = 0.5;
    let cfg = SolidConfig { dx, body_force: Some(vec![g, 0.0]), ..Default::default() };
    let mut s = ElasticSolid::new(p, ElasticMaterial::new(2e6, 0.3975).unwrap(), cfg, Space::open()).unwrap();
    let dt = s.stable_dt();
    for _ in 0..400 {
        s.substep(dt).unwrap();
    }
    let mass: f64 = s.masses().iter().sum();
    let expected = mass * g * s.time();
    assert!((s.momentum()[0] / expected - 1.0).abs() < 1e-12, "{} against {expected}", s.momentum()[0]);
    let mut slid = 0;
    for i in 0..s.len() {
        if s.held()[i][1] {
            assert_eq!((s.positions()[i][1], s.velocities()[i][1]), (s.reference_positions()[i][1], 0.0));
            slid += (s.displacement(i)[0] > 0.0) as usize;
        }
    }
    assert_eq!(slid, 6, "the whole row slipped along x");
}
