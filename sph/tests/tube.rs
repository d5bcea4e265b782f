//! 3-D Hagen–Poiseuille flow in a circular tube of lattice particles inside Adami walls,
//! periodic along the axis, against ū = R²G/(8μ) [EX, ground-truth §3].

mod common;

use poresph_sph::{Domain, KernelKind, SimConfig, Simulation, SoundSpeed, StopRule, WallParticles};

/// Radius R = 6 Δx, body force driven. The wall is a staircase of lattice sites, so the
/// tube radius is only defined to ±Δx/2; we use the radius of the disc with the same area as
/// the fluid cross-section, R_eq = √(N_cross Δx²/π), which removes the first-order area
/// ambiguity. The remaining staircase roughness (amplitude ~Δx/2 = 8 % of R) perturbs the
/// no-slip surface; tolerance 3 % on ū.
#[test]
fn tube_3d_matches_hagen_poiseuille() {
    let (r_cells, nx, layers) = (6.0f64, 8usize, 3usize);
    let radius = 1e-3;
    let dx = radius / r_cells;
    let nu = 1e-6;
    let rho = 1000.0;
    let f = 1e-4;
    let half = (r_cells as usize + layers + 1) as i64;
    let (mut fluid, mut walls) = (Vec::new(), Vec::new());
    let mut n_cross = 0;
    for j in -half..half {
        for k in -half..half {
            let (y, z) = ((j as f64 + 0.5) * dx, (k as f64 + 0.5) * dx);
            let rr = (y * y + z * z).sqrt();
            let inside = rr < radius;
            let wall = !inside && rr < radius + layers as f64 * dx;
            n_cross += inside as usize;
            for i in 0..nx {
                let p = [(i as f64 + 0.5) * dx, y, z];
                if inside {
                    fluid.push(p);
                } else if wall {
                    walls.push(p);
                }
            }
        }
    }
    let box_len = 2.0 * half as f64 * dx;
    let cfg = SimConfig {
        density: rho,
        viscosity: nu * rho,
        dx,
        kernel: KernelKind::QuinticSpline,
        h_over_dx: 1.0,
        body_force: Some(vec![f, 0.0, 0.0]),
        domain: Some(Domain {
            min: vec![0.0, -0.5 * box_len, -0.5 * box_len],
            max: vec![nx as f64 * dx, 0.5 * box_len, 0.5 * box_len],
            periodic: vec![true, false, false],
        }),
        sound_speed: SoundSpeed::Auto { reference_length: Some(2.0 * radius), reference_velocity: None },
        ..Default::default()
    };
    let mut sim =
        Simulation::<3>::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None }))
            .unwrap();
    let s =
        sim.run(StopRule { end_time: Some(5.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    assert!(s.steady, "not steady by {} s", s.time);
    let r_eq = (n_cross as f64 * dx * dx / std::f64::consts::PI).sqrt();
    let u_exact = r_eq * r_eq * f / (8.0 * nu);
    let ratio = s.mean_velocity[0] / u_exact;
    eprintln!(
        "tube R_eq = {:.3} Δx: ū_SPH/ū_HP = {ratio:.4} ({} steps, t = {:.3} s), max Δρ/ρ0 = {:.1e}",
        r_eq / dx,
        sim.steps(),
        s.time,
        s.max_density_deviation
    );
    assert!((ratio - 1.0).abs() < 0.03, "ratio {ratio}");
    // Permeability of the tube embedded in its box: k = φ ū μ/G = π R⁴/(8 A_box) with the
    // same R_eq, same tolerance.
    let k_exact = std::f64::consts::PI * r_eq.powi(4) / (8.0 * box_len * box_len);
    let k = s.permeability.unwrap();
    assert!((k / k_exact - 1.0).abs() < 0.03, "k {k} vs {k_exact}");
}
