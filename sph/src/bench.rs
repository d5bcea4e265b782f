//! Throughput scene for benchmarks (never used by tests): a fully periodic 3-D box of fluid on
//! a cubic lattice with the caller's kernel (the benchmark runs Wendland C2 at h = 1.3 Δx, 74
//! neighbours), a small body force and a deterministic velocity perturbation so every stage
//! of the step does real work. Only `examples/throughput.rs` calls it
//! (`cargo run --release -p poresph-sph --example throughput -- N STEPS`); the CLI's
//! `poresph sph bench` runs the accuracy cases of [`crate::scene::bench`] instead.

use std::time::Instant;

use crate::config::{SimConfig, SoundSpeed};
use crate::error::SphError;
use crate::kernel::KernelKind;
use crate::simulation::Simulation;
use crate::Domain;

/// What a throughput measurement found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Throughput {
    /// Fluid particles.
    pub particles: usize,
    /// Steps timed (after one warm-up step).
    pub steps: u64,
    /// Wall-clock seconds for the timed steps.
    pub seconds: f64,
    /// particles × steps / seconds.
    pub particle_steps_per_second: f64,
    /// Mean neighbours per particle (excluding itself).
    pub neighbours: f64,
    /// Threads in the rayon pool that ran it.
    pub threads: usize,
}

/// The periodic box of `n`³ particles (Δx = 1e-5 m, water) with the given kernel and h/Δx.
pub fn periodic_box(n: usize, kernel: KernelKind, h_over_dx: f64) -> Result<Simulation<3>, SphError> {
    let dx = 1e-5;
    let l = n as f64 * dx;
    let mut pos = Vec::with_capacity(n * n * n);
    let mut vel = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let p = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx];
                let w = 2.0 * std::f64::consts::PI / l;
                vel.push([1e-4 * (w * p[1]).sin(), 1e-4 * (w * p[2]).sin(), 1e-4 * (w * p[0]).sin()]);
                pos.push(p);
            }
        }
    }
    let cfg = SimConfig {
        dx,
        kernel,
        h_over_dx,
        body_force: Some(vec![1e-2, 0.0, 0.0]),
        domain: Some(Domain { min: vec![0.0; 3], max: vec![l; 3], periodic: vec![true; 3] }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(l), reference_velocity: None },
        ..Default::default()
    };
    Simulation::with_velocities(cfg, pos, vel, None)
}

/// Times `steps` steps of `sim` in the current rayon pool.
pub fn measure<const D: usize>(sim: &mut Simulation<D>, steps: u64) -> Result<Throughput, SphError> {
    sim.step()?;
    let t0 = Instant::now();
    for _ in 0..steps {
        sim.step()?;
    }
    let seconds = t0.elapsed().as_secs_f64();
    let particles = sim.fluid_len();
    Ok(Throughput {
        particles,
        steps,
        seconds,
        particle_steps_per_second: particles as f64 * steps as f64 / seconds,
        neighbours: sim.fluid_fluid_pairs() as f64 / particles as f64,
        threads: rayon::current_num_threads(),
    })
}
