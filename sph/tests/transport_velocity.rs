//! The Adami 2013 transport-velocity option: it must keep a disordered start evenly spaced
//! (its purpose) and leave a creeping flow's answer unchanged.

mod common;

use common::*;
use poresph_sph::{Domain, KernelKind, SimConfig, Simulation, SoundSpeed, StopRule, WallParticles};

/// Spread of nearest-neighbour distances (std/mean) — a measure of particle disorder.
fn disorder(pos: &[[f64; 2]], l: f64) -> f64 {
    let nn: Vec<f64> = pos
        .iter()
        .enumerate()
        .map(|(i, a)| {
            pos.iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, b)| {
                    let mut d2 = 0.0;
                    for k in 0..2 {
                        let mut d = a[k] - b[k];
                        d -= l * (d / l).round();
                        d2 += d * d;
                    }
                    d2.sqrt()
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let m = nn.iter().sum::<f64>() / nn.len() as f64;
    (nn.iter().map(|d| (d - m).powi(2)).sum::<f64>() / nn.len() as f64).sqrt() / m
}

/// A jittered (±0.2 Δx) periodic lattice at rest: with the transport velocity the
/// nearest-neighbour spread must fall below its value without (the background pressure
/// pushes particles apart where they crowd). 400 steps.
#[test]
fn transport_velocity_regularises_a_disordered_start() {
    let (n, dx) = (16usize, 1e-4);
    let l = n as f64 * dx;
    let mut seed: u64 = 3;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let pos: Vec<[f64; 2]> = (0..n * n)
        .map(|i| [((i % n) as f64 + 0.5 + 0.4 * rnd()) * dx, ((i / n) as f64 + 0.5 + 0.4 * rnd()) * dx])
        .collect();
    let d0 = disorder(&pos, l);
    let run = |tv: bool| {
        let cfg = SimConfig {
            density: 1000.0,
            viscosity: 1e-3,
            dx,
            transport_velocity: tv,
            kernel: KernelKind::WendlandC2,
            h_over_dx: 1.3,
            domain: Some(Domain { min: vec![0.0, 0.0], max: vec![l, l], periodic: vec![true, true] }),
            sound_speed: SoundSpeed::Auto { reference_length: Some(l), reference_velocity: Some(1e-4) },
            ..Default::default()
        };
        let mut sim = Simulation::new(cfg, pos.clone(), None).unwrap();
        sim.run(StopRule { end_time: None, max_steps: Some(400), steady: None }, |_| {}).unwrap();
        disorder(sim.fluid_positions(), l)
    };
    let (plain, tv) = (run(false), run(true));
    eprintln!("nearest-neighbour spread: start {d0:.3}, plain {plain:.3}, transport velocity {tv:.3}");
    // The background pressure of the transport velocity evens the particle spacing out well
    // beyond what plain SPH does on its own (measured 0.010 against 0.063 plain, from 0.113):
    // asserted at half the plain spread.
    assert!(tv < 0.5 * plain, "{tv} vs {plain}");
}

/// Plane Poiseuille (Morris case, quintic, 20 across) with the transport velocity on: the
/// steady profile must stay within the same 1 % as without.
#[test]
fn transport_velocity_keeps_poiseuille_within_1_percent() {
    let (n, nx) = (20, 8);
    let cfg = SimConfig {
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        transport_velocity: true,
        body_force: Some(vec![1e-4, 0.0]),
        ..morris_config(2, n, nx, 1)
    };
    let (fluid, walls, _) = plates_2d(n, nx, 3, cfg.dx);
    let mut sim =
        Simulation::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap();
    let s =
        sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    let (f, nu, l) = (1e-4, 1e-6, 1e-3);
    let e = max_profile_error(
        sim.fluid_positions(),
        sim.fluid_velocities(),
        |y| f / (2.0 * nu) * y * (l - y),
        f * l * l / (8.0 * nu),
    );
    eprintln!(
        "Poiseuille with transport velocity: steady {} at t = {:.3} s, error {:.3} %",
        s.steady,
        s.time,
        e * 100.0
    );
    assert!(s.steady);
    assert!(e < 0.01, "{e}");
}
