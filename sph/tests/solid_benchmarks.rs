//! The elastic solid's validation cases at affordable resolutions (the full-resolution runs are
//! `poresph sph bench` cases, recorded in bench/archive/). Tolerances: the floors where
//! the resolution here reaches them (Hooke 1 %, Lamé 2 %); for the bending cases, which reach
//! their 5 % floors only at 16+ particles across, the measured errors at 4–8 across with a
//! margin, and the convergence between two resolutions (the error must fall at least as fast
//! as first order; it falls at order ≈ 1.6).

use poresph_sph::solid::bench::compression::Compression;
use poresph_sph::solid::bench::csm3::Csm3;
use poresph_sph::solid::bench::lame::Lame;
use poresph_sph::solid::bench::plate::Plate;
use poresph_sph::solid::bench::CaseResult;

/// Cantilever plate, first mode (theory T = 0.2540 s): the SPH period is too long at coarse
/// resolution (first-order surface error of the deformation gradient, which softens bending)
/// and converges: +17.7 % at 4 particles across, +5.9 % at 8 (measured).
#[test]
fn oscillating_plate_period_converges_to_plate_theory() {
    let run = |n: usize| Plate { periods: 2.1, ..Plate::new(n) }.run().unwrap();
    let (r4, r8) = (run(4), run(8));
    for r in [&r4, &r8] {
        let CaseResult::Plate(p) = &r.result else { panic!() };
        assert!(p.periods_measured >= 1, "{p:?}");
        assert!((p.reference_period_s - 0.25403).abs() < 1e-5);
    }
    assert!(r4.rel_error > 0.12 && r4.rel_error < 0.24, "n = 4: {:+.4}", r4.rel_error);
    assert!(r8.rel_error > 0.0 && r8.rel_error < 0.08, "n = 8: {:+.4}", r8.rel_error);
    // First order would halve the error; it falls by 3.0.
    assert!(r4.rel_error / r8.rel_error > 2.4, "{:+.4} → {:+.4}", r4.rel_error, r8.rel_error);
}

/// Turek & Hron CSM3 (tip y −63.607 ± 65.160 mm at 1.0995 Hz): too soft at 4 and 6 particles
/// across the flag (mean +27.9 %, +14.2 %; frequency −12 %, −6.6 %, measured), converging.
#[test]
fn turek_hron_csm3_converges_to_the_published_tip_motion() {
    let run = |n: usize| Csm3 { periods: 1.8, ..Csm3::new(n) }.run().unwrap();
    let (r4, r6) = (run(4), run(6));
    let parts = |r: &poresph_sph::solid::bench::SolidBenchRun| match &r.result {
        CaseResult::Csm3(c) => (r.rel_error, c.amplitude_rel_error, c.frequency_rel_error),
        _ => panic!(),
    };
    let (m4, a4, f4) = parts(&r4);
    let (m6, a6, f6) = parts(&r6);
    assert!(m4 > 0.2 && m4 < 0.36, "n = 4 mean {m4:+.4}");
    assert!(m6 > 0.08 && m6 < 0.19, "n = 6 mean {m6:+.4}");
    assert!(m4 / m6 > 1.5, "mean {m4:+.4} → {m6:+.4}");
    // Released from rest, the undamped flag swings about its static deflection: amplitude ≈ |mean|.
    assert!((a4 - m4).abs() < 0.03 && (a6 - m6).abs() < 0.03, "amplitude {a4:+.4}, {a6:+.4}");
    assert!(f4 < f6 && f6 < 0.0 && f4 > -0.2, "frequency {f4:+.4}, {f6:+.4}");
}

/// Uniaxial stress (3-D bar under end loads, relaxed): σ/ε = E within the 1 % at 4
/// particles across (measured −0.23 %), and Poisson's ratio within 1 % of ν.
#[test]
fn compression_follows_hooke() {
    let r = Compression::new(4).run().unwrap();
    assert!(r.rel_error.abs() < 0.01, "σ/ε / E − 1 = {:+.4}", r.rel_error);
    let CaseResult::Compression(c) = &r.result else { panic!() };
    assert!((c.poisson_ratio / c.reference_poisson_ratio - 1.0).abs() < 0.01, "ν = {}", c.poisson_ratio);
    assert!(c.strain < 0.0, "compressed: ε = {}", c.strain);
}

/// Lamé cylinder under internal pressure: every ring's radial displacement within the issue's
/// 2 % of the plane-strain solution at 5 and 10 rings across (measured worst −1.2 %, −1.7 %,
/// at the loaded inner ring).
#[test]
fn lame_cylinder_matches_the_exact_displacement() {
    for n in [5, 10] {
        let r = Lame::new(n).run().unwrap();
        assert!(r.rel_error.abs() < 0.02, "n = {n}: worst ring {:+.4}", r.rel_error);
    }
}
