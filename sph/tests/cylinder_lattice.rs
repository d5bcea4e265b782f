//! Creeping flow through a periodic square array of cylinders (2-D), solid fraction 0.2,
//! against Sangani & Acrivos 1982 Table 1 (k/L² = 0.0194073, two-route verified,
//! ground-truth §2.2) — and the failure the issue warns about: a sound speed of 10·U_max at
//! low Re must be flagged, not silently wrong.

mod common;

use poresph_sph::{Domain, KernelKind, Quantity, SimConfig, Simulation, SoundSpeed, SphError, StopRule, WallParticles};

const N: usize = 20;
const LC: f64 = 1e-3;
const NU: f64 = 1e-4;
const F: f64 = 1e-2;

fn cylinder_cell(sound: SoundSpeed) -> Simulation<2> {
    let dx = LC / N as f64;
    let a = LC * (0.2 / std::f64::consts::PI).sqrt();
    let kernel = KernelKind::QuinticSpline;
    let support = kernel.support_radius(dx);
    let (mut fluid, mut walls) = (Vec::new(), Vec::new());
    for j in 0..N {
        for i in 0..N {
            let p = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let r = ((p[0] - 0.5 * LC).powi(2) + (p[1] - 0.5 * LC).powi(2)).sqrt();
            if r >= a {
                fluid.push(p);
            } else if r > a - support {
                walls.push(p);
            }
        }
    }
    let cfg = SimConfig {
        density: 1000.0,
        viscosity: NU * 1000.0,
        dx,
        kernel,
        h_over_dx: 1.0,
        body_force: Some(vec![F, 0.0]),
        domain: Some(Domain { min: vec![0.0, 0.0], max: vec![LC, LC], periodic: vec![true, true] }),
        sound_speed: sound,
        ..Default::default()
    };
    Simulation::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap()
}

/// At 20 particles per cell the cylinder (radius 5 Δx) is a staircase of lattice sites whose
/// surface is defined only to ±Δx/2 (±10 % in a, ±20 % in solid fraction), and k/L² changes
/// by about −2.5 % per +1 % in c near c = 0.2 (Table 1 slope); the 10 % band is that
/// resolution limit, not an accuracy claim (measured +2.6 %). Convergence with resolution is the scene
/// engineer's sweep (`poresph sph bench`).
#[test]
fn cylinder_array_permeability_and_density_with_auto_sound_speed() {
    let mut sim = cylinder_cell(SoundSpeed::Auto { reference_length: Some(LC), reference_velocity: None });
    let s =
        sim.run(StopRule { end_time: Some(5.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    let k = s.permeability.unwrap() / (LC * LC);
    eprintln!(
        "cylinders c = 0.2, 20/cell: k/L² = {k:.6} vs 0.0194073 ({:+.2} %), steady {} after {} steps, c_s = {:.3e} m/s, max Δρ/ρ0 {:.2e}",
        (k / 0.0194073 - 1.0) * 100.0,
        s.steady,
        s.steps,
        s.sound_speed.m_per_s,
        s.max_density_deviation
    );
    assert!(s.steady);
    assert!((k / 0.0194073 - 1.0).abs() < 0.10, "{k}");
    assert!(s.max_density_deviation < 0.01, "auto sound speed must keep Δρ/ρ0 < 1 %");
}

/// c = 10·U_max (the usual recipe; here U_max from the converged run) is far below Morris's
/// force bound √(fL/δ) at this Re ≈ 2e-4: the run must raise the density warning (and show a
/// deviation > 1 %) or stop on the density limit — never finish quietly.
#[test]
fn ten_times_umax_sound_speed_is_flagged_not_silent() {
    // The peak velocity taken as 2× the Darcy velocity k f/ν of Sangani & Acrivos's k.
    let u_max = 2.0 * 0.0194073 * F * LC * LC / NU;
    let mut sim = cylinder_cell(SoundSpeed::Fixed(10.0 * u_max));
    match sim.run(StopRule { end_time: Some(1.0), max_steps: Some(20_000), steady: None }, |_| {}) {
        Ok(s) => {
            eprintln!(
                "c = 10 U: max Δρ/ρ0 {:.3}, warning steps {} of {}",
                s.max_density_deviation, s.density_warning_steps, s.steps
            );
            assert!(s.density_warning_steps > 0 && s.max_density_deviation > 0.01);
        }
        Err(SphError::BlowUp { quantity, step, value, .. }) => {
            eprintln!("c = 10 U: stopped at step {step} on {quantity} = {value:.3}");
            assert_eq!(quantity, Quantity::DensityDeviation);
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}
