//! Couette flow between Adami walls (top plate sliding at U, Morris 1997 eq. 22 case: L = 1 mm,
//! ν = 1e-6 m²/s, U = 1.25e-5 m/s, Re = 0.0125), 20 particles across.

mod common;

use common::*;
use poresph_sph::{KernelKind, SimConfig, Simulation, StopRule};

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const U: f64 = 1.25e-5;

/// 1 % of U, as for Poiseuille; the check points start at t = 0.05 s, after the start-up
/// discontinuity at the moving wall has diffused over several particles (√(νt) = 4.5 Δx).
#[test]
fn couette_2d_matches_morris_transient_and_linear_steady_profile() {
    let (n, nx) = (20, 8);
    let cfg = SimConfig { kernel: KernelKind::QuinticSpline, h_over_dx: 1.0, ..morris_config(2, n, nx, 1) };
    let (fluid, walls, top) = plates_2d(n, nx, 3, cfg.dx);
    let mut sim = Simulation::<2>::new(cfg, fluid, Some(moving_walls(walls, &top, [U, 0.0]))).unwrap();
    for t in [0.05, 0.1, 0.2] {
        sim.run(StopRule { end_time: Some(t), max_steps: None, steady: None }, |_| {}).unwrap();
        let e = max_profile_error(sim.fluid_positions(), sim.fluid_velocities(), |y| couette_transient(y, t, U, NU, L), U);
        eprintln!("Couette t = {t} s: max error {:.3} % of U", e * 100.0);
        assert!(e < 0.01, "t = {t}: {e}");
    }
    let s = sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    assert!(s.steady);
    let e = max_profile_error(sim.fluid_positions(), sim.fluid_velocities(), |y| U * y / L, U);
    eprintln!("Couette steady (t = {:.3} s): max error {:.3} % of U, max Δρ/ρ0 {:.1e}", s.time, e * 100.0, s.max_density_deviation);
    assert!(e < 0.01, "steady: {e}");
    assert!(s.max_density_deviation < 0.01);
    // No body force: no permeability to report.
    assert!(s.permeability.is_none());
}
