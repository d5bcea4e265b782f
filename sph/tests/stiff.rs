//! Stiff and extreme cases. Each either runs stably (finite fields, density deviation bounded
//! by its 1 % target, the physics still right) or stops with the clear error; none may run on
//! silently with wrong numbers. Base case: Morris 1997 Poiseuille (L = 1 mm, ν = 1e-6 m²/s,
//! f = 1e-4 m/s²), quintic kernel at h = Δx.

mod common;

use common::*;
use poresph_sph::{
    Domain, KernelKind, SimConfig, Simulation, SoundSpeed, SphError, StatisticalRule, SteadyRule, StopRule,
    WallParticles,
};

const L: f64 = 1e-3;

fn channel(n: usize, nu_scale: f64, f: f64, sound: Option<f64>) -> Simulation<2> {
    let nx = 8;
    let mut cfg = SimConfig {
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        body_force: Some(vec![f, 0.0]),
        ..morris_config(2, n, nx, 1)
    };
    cfg.viscosity *= nu_scale;
    if let Some(c) = sound {
        cfg.sound_speed = SoundSpeed::Fixed(c);
    }
    let (fluid, walls, _) = plates_2d(n, nx, 3, cfg.dx);
    Simulation::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap()
}

fn assert_finite(sim: &Simulation<2>) {
    assert!(sim.fluid_velocities().iter().flatten().all(|v| v.is_finite()));
    assert!(sim.fluid_densities().iter().all(|v| v.is_finite()));
}

/// ν × 1000 (Re = 1.25e-8): dt is set by the viscous limit, 1000× smaller; the automatic
/// sound speed is unchanged (the force term dominates). Must reach the steady Poiseuille
/// profile within the same 1 % as the base case.
#[test]
fn viscosity_times_1000_still_reaches_the_exact_profile() {
    let nu = 1e-3;
    let f = 1e-4;
    let mut sim = channel(20, 1000.0, f, None);
    let s =
        sim.run(StopRule { end_time: Some(3e-3), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    assert!(s.steady, "t = {}", s.time);
    let peak = f * L * L / (8.0 * nu);
    let e = max_profile_error(sim.fluid_positions(), sim.fluid_velocities(), |y| f / (2.0 * nu) * y * (L - y), peak);
    eprintln!(
        "ν×1000: {} steps, steady error {:.3} %, max Δρ/ρ0 {:.1e}",
        sim.steps(),
        e * 100.0,
        s.max_density_deviation
    );
    assert!(e < 0.01, "{e}");
    assert!(s.max_density_deviation < 0.01);
    assert_finite(&sim);
}

/// c = 100 × Morris's minimum (8 × the automatic value, which is already raised to the
/// viscous-free c): dt is acoustic-limited (8× below the viscous limit) and the solution must
/// not change: transient profile at t = 0.02 s within 1 %.
#[test]
fn very_high_sound_speed_is_stable_and_accurate() {
    let morris = poresph_sph::sound_speed::morris_sound_speed(
        &poresph_sph::sound_speed::FlowScales { length: L, velocity: 1.25e-5, force: 1e-4, nu: 1e-6 },
        0.01,
    );
    let mut sim = channel(20, 1.0, 1e-4, Some(100.0 * morris));
    assert!(sim.sound_speed() > 5.0 * channel(20, 1.0, 1e-4, None).sound_speed());
    let t = 0.02;
    let s = sim.run(StopRule { end_time: Some(t), max_steps: None, steady: None }, |_| {}).unwrap();
    let peak = 1e-4 * L * L / (8.0 * 1e-6);
    let e = max_profile_error(
        sim.fluid_positions(),
        sim.fluid_velocities(),
        |y| poiseuille_transient(y, t, 1e-4, 1e-6, L),
        peak,
    );
    eprintln!("c×100: {} steps, error {:.3} %, max Δρ/ρ0 {:.1e}", s.steps, e * 100.0, s.max_density_deviation);
    assert!(e < 0.01);
    // Morris's c keeps Δρ/ρ0 within δ = 1 % and Δρ/ρ0 scales as 1/c², so 100× c allows at
    // most 1e-6 (measured 7e-12: the bound is conservative for this slow start-up).
    assert!(s.max_density_deviation < 1e-6, "stiffer fluid, smaller deviation: {:e}", s.max_density_deviation);
    assert_finite(&sim);
}

/// A channel only 3 particles wide (the kernel support spans the whole gap): must stay stable
/// and bounded. Accuracy is not expected: every particle is within one support of both walls,
/// so the wall-region error measured at 20 across (≈ 0.6 % there, growing like Δx/L) is now
/// first order in 1/3. Measured k/k_exact = 1.28 (01:25 UTC); the bound 1.5 only asks for the
/// right order of magnitude.
#[test]
fn three_particle_channel_is_stable() {
    let mut sim = channel(3, 1.0, 1e-4, None);
    let s =
        sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    let k = s.permeability.unwrap() / (L * L / 12.0);
    eprintln!(
        "3 across: steady {} after {} steps, k/k_exact = {k:.3}, max Δρ/ρ0 {:.1e}",
        s.steady, s.steps, s.max_density_deviation
    );
    assert!(s.steady);
    assert!(s.max_density_deviation < 0.01);
    assert!(k > 0.67 && k < 1.5, "{k}");
    assert_finite(&sim);
}

/// Body force × 1e6 (f = 100 m/s², Re ~ 1e4 if it ever developed): the automatic sound speed
/// follows (the U² term now dominates) and the early flow is plug-like acceleration u = f·t
/// in the core, which must hold to 1 % at t = 2e-4 s (viscous layers have grown only
/// √(νt) = 1.4e-5 m = 0.3 Δx, so the centre particle is untouched).
#[test]
fn body_force_times_1e6_is_stable() {
    let f = 100.0;
    let mut sim = channel(20, 1.0, f, None);
    let t = 2e-4;
    let s = sim.run(StopRule { end_time: Some(t), max_steps: None, steady: None }, |_| {}).unwrap();
    let centre = sim
        .fluid_positions()
        .iter()
        .zip(sim.fluid_velocities())
        .filter(|(x, _)| (x[1] - 0.5 * L).abs() < 0.6 * L / 20.0)
        .map(|(_, v)| v[0])
        .fold(f64::INFINITY, f64::min);
    eprintln!(
        "f×1e6: c = {:.3e} m/s, {} steps, centre u/(f t) = {:.5}, max Δρ/ρ0 {:.1e}",
        s.sound_speed.m_per_s,
        s.steps,
        centre / (f * t),
        s.max_density_deviation
    );
    assert!((centre / (f * t) - 1.0).abs() < 0.01);
    assert!(s.max_density_deviation < 0.01);
    assert_finite(&sim);
}

fn periodic_cfg(n: usize, dx: f64) -> SimConfig {
    let l = n as f64 * dx;
    SimConfig {
        density: 1000.0,
        viscosity: 1e-3,
        dx,
        body_force: Some(vec![1e-3, 0.0]),
        kernel: KernelKind::WendlandC2,
        h_over_dx: 1.3,
        domain: Some(Domain { min: vec![0.0, 0.0], max: vec![l, l], periodic: vec![true, true] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(l), reference_velocity: None },
        ..Default::default()
    }
}

fn lattice(n: usize, dx: f64, jitter: f64) -> Vec<[f64; 2]> {
    let mut seed: u64 = 7;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..n * n)
        .map(|i| [((i % n) as f64 + 0.5 + jitter * rnd()) * dx, ((i / n) as f64 + 0.5 + jitter * rnd()) * dx])
        .collect()
}

/// Particles starting overlapped: a lattice jittered by ±0.2 Δx (nearest pairs down to 0.6 Δx, initial density deviation ~15 %)
/// relaxes under pressure and stays bounded (density deviation below the 20 % stop limit, all
/// fields finite) over 500 steps.
#[test]
fn jittered_overlapping_start_relaxes() {
    let dx = 1e-4;
    let mut sim = Simulation::new(periodic_cfg(16, dx), lattice(16, dx, 0.4), None).unwrap();
    let mut first = None;
    let s = sim
        .run(StopRule { end_time: None, max_steps: Some(500), steady: None }, |st| {
            first.get_or_insert(st.max_density_deviation);
        })
        .unwrap();
    let last = sim.fluid_densities().iter().map(|r| (r / 1000.0 - 1.0).abs()).fold(0.0, f64::max);
    eprintln!(
        "jittered start: first-step Δρ/ρ0 {:.3}, after 500 steps {last:.3}, run max {:.3}",
        first.unwrap(),
        s.max_density_deviation
    );
    assert!(s.max_density_deviation < 0.2);
    assert!(last < first.unwrap(), "the overlap must relax");
    assert_finite(&sim);
}

/// Heavily overlapped particles (two at 0.02 Δx) are refused up front with an error naming the
/// particle, instead of starting a run whose first pressure kick is meaningless.
#[test]
fn coincident_particles_are_refused_with_the_particle_named() {
    let dx = 1e-4;
    let mut p = lattice(16, dx, 0.0);
    p[37] = [p[36][0] + 0.02 * dx, p[36][1]];
    match Simulation::new(periodic_cfg(16, dx), p, None) {
        Err(SphError::InitialDensity { particle, ratio, .. }) => {
            assert!(particle == 36 || particle == 37, "particle {particle}");
            assert!(ratio > 1.0, "{ratio}");
        }
        Err(e) => panic!("wrong error: {e}"),
        Ok(_) => panic!("overlapping start must be refused"),
    }
}

/// A run that must blow up (all CFL factors ≥ 10, forty to eighty times the stable ones, on the
/// jittered lattice) stops with `BlowUp` naming the step, the particle and the quantity,
/// instead of carrying NaN on.
#[test]
fn unstable_time_step_stops_with_a_named_blow_up() {
    let dx = 1e-4;
    let mut cfg = periodic_cfg(16, dx);
    cfg.cfl.acoustic = 20.0;
    cfg.cfl.viscous = 10.0;
    cfg.cfl.force = 20.0;
    let mut sim = Simulation::new(cfg, lattice(16, dx, 0.4), None).unwrap();
    match sim.run(StopRule { end_time: None, max_steps: Some(2000), steady: None }, |_| {}) {
        Err(e @ SphError::BlowUp { step, particle, .. }) => {
            eprintln!("{e}");
            assert!(step >= 1 && particle < 256);
            assert!(e.to_string().contains(&format!("step {step}")));
        }
        Err(e) => panic!("wrong error {e}"),
        Ok(s) => panic!("an unstable step must not finish quietly: max Δρ/ρ0 {}", s.max_density_deviation),
    }
}

/// A stop rule that can never fire (NaN end time, NaN steady tolerance) is refused before
/// the first step, naming the field; it used to loop for ever because NaN compares false.
#[test]
fn nan_stop_rule_is_refused_not_run_for_ever() {
    let dx = 1e-4;
    let mut sim = Simulation::new(periodic_cfg(16, dx), lattice(16, dx, 0.0), None).unwrap();
    let rules = [
        (StopRule { end_time: Some(f64::NAN), max_steps: None, steady: None }, "stop.end_time"),
        (
            StopRule {
                end_time: None,
                max_steps: None,
                steady: Some(SteadyRule { tolerance: f64::NAN, ..SteadyRule::default() }),
            },
            "stop.steady.tolerance",
        ),
    ];
    let statistical = |r: StatisticalRule| StopRule {
        end_time: None,
        max_steps: None,
        steady: Some(SteadyRule { statistical: Some(r), ..SteadyRule::default() }),
    };
    let rules = rules.into_iter().chain([
        (
            statistical(StatisticalRule { tolerance: f64::NAN, ..Default::default() }),
            "stop.steady.statistical.tolerance",
        ),
        (statistical(StatisticalRule { blocks: 5, ..Default::default() }), "stop.steady.statistical.blocks"),
        (statistical(StatisticalRule { min_duration: Some(-1.0), ..Default::default() }), "min_duration"),
    ]);
    for (rule, field) in rules {
        match sim.run(rule, |_| {}) {
            Err(e @ SphError::Config(_)) => assert!(e.to_string().contains(field), "{e}"),
            other => panic!("expected a config error naming {field}, got {:?}", other.map(|s| s.steps)),
        }
    }
}
