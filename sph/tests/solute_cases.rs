//! The solute bench cases at test resolutions, scored against their exact answers (the
//! benches, `poresph sph bench diffusion-gaussian | ogata-banks | taylor-aris-plates |
//! taylor-aris-tube`, run the full resolutions).

use poresph_sph::solute::bench::run_solute_case;
use poresph_sph::solute::cases::{SoluteCase, SoluteRun};
use poresph_sph::InletBoundary;

/// 2-D Gaussian, σ0 = 4h, run until its variance doubles: D from σ² = σ0² + 2 D_m t within
/// 1 % of D_m (the tolerance; the box edge at ±4.5σ_end keeps the periodic images' share
/// of the variance near 1e-4), and pinned at the measured +0.067 % to ±0.01 % so a change in the
/// operator shows. Solute conserved to round-off (1e-12 relative).
#[test]
fn gaussian_spreads_at_the_molecular_diffusivity() {
    let run = SoluteRun { dimension: 2, resolution: 4, peclet: 0.0, inlet: None };
    let r = run_solute_case(SoluteCase::DiffusionGaussian, run).unwrap();
    eprintln!("Gaussian σ0 = 4h: D/D_m − 1 = {:+.4} %, balance {:.1e}", r.rel_error * 100.0, r.solute_balance_error);
    assert!(r.rel_error.abs() < 0.01, "{}", r.rel_error);
    assert!((r.rel_error - 6.70e-4).abs() < 1e-4, "{}", r.rel_error);
    assert!(r.solute_balance_error < 1e-12);
    // Pe = 0: every step but the last (shortened to the end time) is diffusion-limited.
    assert_eq!(r.diffusion_limited_steps, r.steps - 1);
    assert!(r.min_concentration >= 0.0 && r.max_concentration <= 1.0);
}

/// Ogata–Banks column at 100 particles along, Pe = 100, both inlets: relative L2 error against
/// the exact profile (first-type inlet: Ogata & Banks 1961; flux inlet: Lindstrom et al. 1967)
/// within the 2 %; no new extrema (the update is convex), solute conserved to round-off.
/// The bench at 200 particles gives the converged figures.
#[test]
fn column_matches_ogata_banks_and_the_flux_inlet_solution() {
    for inlet in [InletBoundary::Reservoir, InletBoundary::Flux] {
        let run = SoluteRun { dimension: 2, resolution: 100, peclet: 100.0, inlet: Some(inlet) };
        let r = run_solute_case(SoluteCase::OgataBanks, run).unwrap();
        eprintln!("{inlet:?}: L2 {:.3} %, balance {:.1e}", r.rel_error * 100.0, r.solute_balance_error);
        assert!(r.rel_error < 0.02, "{inlet:?}: {}", r.rel_error);
        assert!(r.solute_balance_error < 1e-12);
        assert!(r.min_concentration >= -1e-12 && r.max_concentration <= 1.0 + 1e-12);
    }
}

/// Taylor–Aris between plates at 10 particles across the gap, Pe_b = 10: D_eff from the late
/// growth of the plume variance within the 5 % of D_m (1 + (2/105) Pe_b²), Pe_b from the
/// run's own mean velocity (the bench at 20 across gives the converged figure).
#[test]
fn taylor_aris_plates_at_low_resolution() {
    let run = SoluteRun { dimension: 2, resolution: 10, peclet: 10.0, inlet: None };
    let r = run_solute_case(SoluteCase::TaylorArisPlates, run).unwrap();
    eprintln!("plates Pe_b {:.2}: D_eff/ref − 1 = {:+.2} %", r.peclet, r.rel_error * 100.0);
    assert!(r.rel_error.abs() < 0.05, "{}", r.rel_error);
    assert!(r.solute_balance_error < 1e-12);
}
