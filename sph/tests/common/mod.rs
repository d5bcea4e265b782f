//! Shared set-ups for the SPH validation tests: lattices between plates, exact solutions.
#![allow(dead_code)]

use std::f64::consts::PI;

use poresph_sph::{Domain, SimConfig, WallParticles};

/// Fluid on a square lattice between plates at y = 0 and y = L = n_across·dx (particles at
/// (i + ½)dx), periodic along x with `n_along` columns; `layers` wall rows outside each plate.
/// Returns (fluid, wall positions, wall is-top flags).
pub fn plates_2d(n_across: usize, n_along: usize, layers: usize, dx: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>, Vec<bool>) {
    let mut fluid = Vec::new();
    let mut walls = Vec::new();
    let mut top = Vec::new();
    for i in 0..n_along {
        let x = (i as f64 + 0.5) * dx;
        for j in 0..n_across {
            fluid.push([x, (j as f64 + 0.5) * dx]);
        }
        for l in 0..layers {
            walls.push([x, -(l as f64 + 0.5) * dx]);
            top.push(false);
            walls.push([x, (n_across + l) as f64 * dx + 0.5 * dx]);
            top.push(true);
        }
    }
    (fluid, walls, top)
}

/// The 3-D version: channel across y, periodic along x and z.
pub fn plates_3d(
    n_across: usize,
    n_along: usize,
    n_depth: usize,
    layers: usize,
    dx: f64,
) -> (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<bool>) {
    let (f2, w2, t2) = plates_2d(n_across, n_along, layers, dx);
    let lift = |p: &[[f64; 2]]| -> Vec<[f64; 3]> {
        (0..n_depth).flat_map(|k| p.iter().map(move |q| [q[0], q[1], (k as f64 + 0.5) * dx])).collect()
    };
    let top = (0..n_depth).flat_map(|_| t2.iter().copied()).collect();
    (lift(&f2), lift(&w2), top)
}

/// Domain of the plate channel: periodic along x (and z), y spans the gap [0, L] only, so the
/// superficial velocity is that of the slit.
pub fn plates_domain(dim: usize, n_across: usize, n_along: usize, n_depth: usize, dx: f64) -> Domain {
    let mut max = vec![n_along as f64 * dx, n_across as f64 * dx];
    let mut periodic = vec![true, false];
    if dim == 3 {
        max.push(n_depth as f64 * dx);
        periodic.push(true);
    }
    Domain { min: vec![0.0; dim], max, periodic }
}

/// Walls with a velocity for the plates flagged `moving`.
pub fn moving_walls<const D: usize>(pos: Vec<[f64; D]>, moving: &[bool], u: [f64; D]) -> WallParticles<D> {
    let velocities = Some(moving.iter().map(|&m| if m { u } else { [0.0; D] }).collect());
    WallParticles { positions: pos, velocities, mirror: None }
}

/// Morris, Fox & Zhu 1997 eq. 21: body-force driven flow between plates at y = 0 and y = L,
/// starting from rest: u(y,t) = f/(2ν) y(L−y) − Σ_n 4fL²/(νπ³(2n+1)³) sin(π y(2n+1)/L)
/// exp(−(2n+1)²π²νt/L²). 200 terms: the tail is below 1e-9 of the peak.
pub fn poiseuille_transient(y: f64, t: f64, f: f64, nu: f64, l: f64) -> f64 {
    let mut u = f / (2.0 * nu) * y * (l - y);
    for n in 0..200 {
        let m = (2 * n + 1) as f64;
        u -= 4.0 * f * l * l / (nu * PI.powi(3) * m.powi(3))
            * (PI * y * m / l).sin()
            * (-m * m * PI * PI * nu * t / (l * l)).exp();
    }
    u
}

/// Morris 1997 eq. 22: Couette flow, bottom plate at rest, top plate at y = L moving at U from
/// t = 0 ([`poresph_analytic::couette_velocity`]).
pub fn couette_transient(y: f64, t: f64, u0: f64, nu: f64, l: f64) -> f64 {
    poresph_analytic::couette_velocity(y, t, u0, nu, l)
}

/// Morris 1997 Poiseuille/Couette fluid: ρ0 = 1000 kg/m³, ν = 1e-6 m²/s, L = 1e-3 m.
pub fn morris_config(dim: usize, n_across: usize, n_along: usize, n_depth: usize) -> SimConfig {
    let l = 1e-3;
    let dx = l / n_across as f64;
    SimConfig {
        density: 1000.0,
        viscosity: 1e-3,
        dx,
        domain: Some(plates_domain(dim, n_across, n_along, n_depth, dx)),
        sound_speed: poresph_sph::SoundSpeed::Auto { reference_length: Some(l), reference_velocity: None },
        ..Default::default()
    }
}

/// Largest |u_x − exact(y)| over the fluid, divided by `scale`.
pub fn max_profile_error<const D: usize>(
    pos: &[[f64; D]],
    vel: &[[f64; D]],
    exact: impl Fn(f64) -> f64,
    scale: f64,
) -> f64 {
    poresph_sph::scene::cases::profile_linf_error(pos, vel, exact, scale)
}
