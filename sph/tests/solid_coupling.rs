//! The elastic solid coupled to the fluid: momentum exchanged pair by pair (fluid + solid total
//! conserved), the solid moving with the fluid as its walls, and the stiff cases stable or
//! refused by name.

use poresph_sph::solid::{ElasticMaterial, SolidConfig, SolidError, SolidParticles, SolidSetup};
use poresph_sph::{Domain, SimConfig, Simulation, SphError, StopRule};

/// A periodic square box of `n` × `n` lattice sites at spacing `dx`; sites within `radius` of
/// the centre are a solid disk (one grain), the rest fluid.
fn disk_in_box(n: usize, dx: f64, radius: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let c = 0.5 * n as f64 * dx;
    let (mut fluid, mut solid) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            if (x[0] - c).powi(2) + (x[1] - c).powi(2) < radius * radius {
                solid.push(x);
            } else {
                fluid.push(x);
            }
        }
    }
    (fluid, solid)
}

fn config(n: usize, dx: f64) -> SimConfig {
    SimConfig {
        dx,
        domain: Some(Domain { min: vec![0.0; 2], max: vec![n as f64 * dx; 2], periodic: vec![true, true] }),
        ..Default::default()
    }
}

/// A free disk (ρ_s = 2000 kg/m³, E = 10 kPa) in water that streams past it at 1 mm/s plus a
/// shear wave: the fluid drags the grain, and since the solid's force is the reaction of every
/// fluid–wall pair term and both sides are kicked with the same half-step forces, the total
/// momentum Σ m v of fluid and solid stays constant to round-off while a finite momentum moves
/// from fluid to solid.
#[test]
fn fluid_and_free_grain_conserve_total_momentum() {
    let (n, dx) = (20, 1e-4);
    let (fluid, solid) = disk_in_box(n, dx, 5.0 * dx);
    let l = n as f64 * dx;
    let vel: Vec<[f64; 2]> =
        fluid.iter().map(|x| [1e-3 + 5e-4 * (2.0 * std::f64::consts::PI * x[1] / l).sin(), 0.0]).collect();
    let setup = SolidSetup {
        particles: SolidParticles::uniform(solid, dx, 2000.0),
        material: ElasticMaterial::new(1e4, 0.3).unwrap(),
        config: SolidConfig { dx, ..Default::default() },
        load: None,
    };
    let mut sim = Simulation::<2>::with_solid(config(n, dx), fluid, vel, None, setup).unwrap();
    let p0 = sim.total_momentum();
    let s0 = sim.solid().unwrap().momentum();
    sim.run(StopRule { max_steps: Some(40), end_time: None, steady: None }, |_| {}).unwrap();
    let p1 = sim.total_momentum();
    let s1 = sim.solid().unwrap().momentum();
    assert!(sim.solid_substeps_last_step().unwrap() > 1, "the solid is sub-cycled");
    // The grain has picked up momentum along the stream ...
    let exchanged = s1[0] - s0[0];
    assert!(exchanged > 1e-3 * p0[0].abs(), "exchanged {exchanged:e} of {:e}", p0[0]);
    // ... and the total has not moved beyond round-off (summation order: ~1e-16 per term).
    for k in 0..2 {
        assert!((p1[k] - p0[k]).abs() < 1e-12 * p0[0].abs(), "axis {k}: {:e} → {:e}", p0[k], p1[k]);
    }
    // The grain moved downstream as one body: every particle displaced along +x.
    let s = sim.solid().unwrap();
    assert!((0..s.len()).all(|i| s.displacement(i)[0] > 0.0));
    let report = sim.grain_report().unwrap();
    assert_eq!(report.len(), 1);
    assert!(report[0].fluid_force_n.as_ref().unwrap()[0].is_finite());
}

/// Darcy flow (body force 1e-2 m/s²) past a grain held at its core (r < 2Δx clamped): a soft
/// grain (E = 10 kPa), the stiff cases E × 1e4 and ν = 0.499, and quartz. Each is sub-cycled
/// stably, its largest displacement bounded by the strain estimate p/E (times a safety factor
/// for stress concentration), or refused by the sub-step budget with the named error.
#[test]
fn stiff_grains_are_stable_or_refused_by_name() {
    let (n, dx) = (20, 1e-4);
    let (fluid, solid) = disk_in_box(n, dx, 5.0 * dx);
    let c = 0.5 * n as f64 * dx;
    let clamped: Vec<bool> = solid.iter().map(|x| (x[0] - c).powi(2) + (x[1] - c).powi(2) < 4.0 * dx * dx).collect();
    let vel = vec![[0.0; 2]; fluid.len()];
    let mut cfg = config(n, dx);
    cfg.body_force = Some(vec![1e-2, 0.0]);
    // Pressure scale on the grain: ρ0 f L over the box (Pa).
    let p = cfg.density * 1e-2 * n as f64 * dx;
    for (e, nu, rho, budget) in [
        (1e4, 0.3, 2000.0, 10_000),
        (1e8, 0.3, 2000.0, 10_000),
        (1e4, 0.499, 2000.0, 10_000),
        (95e9, 0.08, 2650.0, 1000),
    ] {
        let mut particles = SolidParticles::uniform(solid.clone(), dx, rho);
        particles.clamped = clamped.clone();
        let setup = SolidSetup {
            particles,
            material: ElasticMaterial::new(e, nu).unwrap(),
            config: SolidConfig { dx, max_substeps: budget, ..Default::default() },
            load: None,
        };
        let mut sim = Simulation::<2>::with_solid(cfg.clone(), fluid.clone(), vel.clone(), None, setup).unwrap();
        match sim.run(StopRule { max_steps: Some(3), end_time: None, steady: None }, |_| {}) {
            Ok(_) => {
                let s = sim.solid().unwrap();
                let umax = (0..s.len())
                    .map(|i| s.displacement(i).iter().map(|u| u * u).sum::<f64>().sqrt())
                    .fold(0.0, f64::max);
                // Strain p/E over the grain's radius, ×100 for concentration and dynamics.
                let bound = 100.0 * p / e * 5.0 * dx;
                assert!(umax.is_finite() && umax < bound, "E = {e} Pa, ν = {nu}: |u| = {umax:e} m > {bound:e} m");
            }
            Err(SphError::Solid(SolidError::TooManySubsteps { needed, limit, .. })) => {
                assert!(needed > limit && e > 1e9, "E = {e} Pa refused: {needed} > {limit}")
            }
            Err(other) => panic!("E = {e} Pa, ν = {nu}: {other}"),
        }
    }
}
