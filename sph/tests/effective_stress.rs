//! Issue 24: the effective stress σ' = σ_m − p of a grain at rest in a fluid at uniform
//! pressure p is exactly 0 (σ = −p I) whatever E: the grain report's virial pore pressure makes
//! it so at any resolution, while the wetted-mean wall pressure leaves a surface-layer bias
//! that converges at first order in Δx / L.
//!
//! The scene: a square grain of L × L lattice sites (E = 1e4 or 1e5 Pa, ν = 0.3,
//! ρ_s = 2000 kg/m³, free, damped at γ = π c_p / L) in the middle of a periodic box of fluid
//! three times as wide. Every particle sits on a lattice 0.5 % finer than the fluid's Δx, so
//! the summation density is 1 % above ρ0 and, with c = 1 m/s, the fluid starts at p ≈ 10 Pa
//! everywhere; the unstressed grain is squeezed until its mean stress carries p.

use poresph_sph::solid::grains::GrainReport;
use poresph_sph::solid::{ElasticMaterial, PressureBasis, SolidConfig, SolidParticles, SolidSetup};
use poresph_sph::{Domain, SimConfig, Simulation, SoundSpeed};

/// The grain's report after `steps` fluid steps for a grain of `side` sites and modulus `e`.
fn squeezed_grain(side: usize, e: f64, steps: usize) -> GrainReport {
    let (dx, n) = (1e-4, 3 * side);
    let a = 0.995 * dx;
    let (mut fluid, mut solid) = (Vec::new(), Vec::new());
    for j in 0..n {
        for i in 0..n {
            let x = [(i as f64 + 0.5) * a, (j as f64 + 0.5) * a];
            let inside = |k: usize| (side..2 * side).contains(&k);
            if inside(i) && inside(j) {
                solid.push(x);
            } else {
                fluid.push(x);
            }
        }
    }
    // A viscous fluid (0.5 Pa·s) damps the box's sound waves within a few crossings.
    let config = SimConfig {
        dx,
        viscosity: 0.5,
        sound_speed: SoundSpeed::Fixed(1.0),
        domain: Some(Domain { min: vec![0.0; 2], max: vec![n as f64 * a; 2], periodic: vec![true, true] }),
        ..Default::default()
    };
    let material = ElasticMaterial::new(e, 0.3).unwrap();
    let damping = std::f64::consts::PI * material.p_wave_speed(2000.0) / (side as f64 * a);
    let setup = SolidSetup {
        particles: SolidParticles::uniform(solid, a, 2000.0),
        material,
        config: SolidConfig { dx: a, damping, ..Default::default() },
        load: None,
    };
    let at_rest = vec![[0.0; 2]; fluid.len()];
    let mut sim = Simulation::<2>::with_solid(config, fluid, at_rest, None, setup).unwrap();
    for _ in 0..steps {
        sim.step().unwrap();
    }
    sim.grain_report().unwrap().remove(0)
}

#[test]
fn a_grain_at_rest_in_uniform_pressure_carries_no_effective_stress() {
    let steps = 2000;
    let runs = [(8, 1e4), (8, 1e5), (12, 1e5)].map(|(side, e)| (side, e, squeezed_grain(side, e, steps)));
    let mut bias = Vec::new();
    for (side, e, g) in &runs {
        let p = g.pore_pressure_pa.unwrap();
        assert!((p - 10.0).abs() < 0.5, "L = {side}, E = {e:e} Pa: p = {p} Pa");
        assert_eq!(g.pressure_basis, Some(PressureBasis::Virial), "a free grain is closed");
        // Exact answer 0. Measured after 2000 steps: -1.5e-3 p (E = 1e4 Pa), -1.3e-4 and -1.5e-4 p
        // (1e5 Pa, L = 8 and 12). What is left is the fluid's viscous creep about the squeezed
        // grain (the box's Stokes time (3L)²/ν is 4600 steps at L = 8 at the viscous step
        // limit), which the softer grain, squeezed ten times as far, feels ten times as much.
        let rel = g.effective_stress_pa.unwrap() / p;
        assert!(rel.abs() < 3e-3, "L = {side}, E = {e:e} Pa: σ'/p = {rel:e}");
        // Against the fluid's pressure the grain's mean stress is low by the surface layer the
        // fluid pushes on (forces up to the kernel support deep): first order, -c Δx / L.
        bias.push((g.mean_stress_pa - p) / p * *side as f64);
    }
    // c = 1.55: the same at L = 8 and 12 within 3 % (measured 1.546, 1.562, 1.566), and for both E.
    for c in &bias {
        assert!((c / -1.55 - 1.0).abs() < 0.03, "(σ_m − p)/p · L/Δx = {c}, all {bias:?}");
    }
}
