//! Body-force driven plane Poiseuille flow between Adami walls against Morris, Fox & Zhu 1997
//! (their case: L = 1 mm, ν = 1e-6 m²/s, f = 1e-4 m/s², Re = U_max L/ν = 0.0125), 20
//! particles across, steady profile, the transient series (Morris eq. 21) and the slit
//! permeability k = L²/12.

mod common;

use common::*;
use poresph_sph::{
    Kernel, KernelKind, SimConfig, Simulation, StatisticalRule, SteadyCriterion, SteadyRule, StopRule, WallParticles,
};

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const F: f64 = 1e-4;
const N: usize = 20;

struct Outcome {
    /// Max error over the fluid at t = 0.02, 0.05, 0.1 s (fraction of the steady peak).
    transient: Vec<f64>,
    /// Max error of the steady profile (fraction of the peak).
    steady: f64,
    /// Mean SPH velocity over exact mean velocity at steady state.
    mean_ratio: f64,
    /// k / (L²/12).
    k_ratio: f64,
    max_density_deviation: f64,
}

/// The 2-D or 3-D channel of Morris's case at rest, 20 particles across.
fn channel<const D: usize>(kernel: KernelKind, h_over_dx: f64) -> Simulation<D> {
    // Periodic lengths of 6 Δx: the minimum for the quintic's 3 Δx support (two supports).
    let (nx, nz) = if D == 2 { (8, 1) } else { (6, 6) };
    let mut f = vec![0.0; D];
    f[0] = F;
    let cfg = SimConfig { body_force: Some(f), kernel, h_over_dx, ..morris_config(D, N, nx, nz) };
    let layers = (kernel.support_radius(h_over_dx)).ceil() as usize;
    let (fluid, walls): (Vec<[f64; D]>, Vec<[f64; D]>) = if D == 2 {
        let (f, w, _) = plates_2d(N, nx, layers, cfg.dx);
        (
            f.iter().map(|p| std::array::from_fn(|k| p[k])).collect(),
            w.iter().map(|p| std::array::from_fn(|k| p[k])).collect(),
        )
    } else {
        let (f, w, _) = plates_3d(N, nx, nz, layers, cfg.dx);
        (
            f.iter().map(|p| std::array::from_fn(|k| p[k])).collect(),
            w.iter().map(|p| std::array::from_fn(|k| p[k])).collect(),
        )
    };
    Simulation::<D>::new(cfg, fluid, Some(WallParticles { positions: walls, velocities: None, mirror: None })).unwrap()
}

fn poiseuille<const D: usize>(kernel: KernelKind, h_over_dx: f64) -> Outcome {
    let mut sim = channel::<D>(kernel, h_over_dx);
    let peak = F * L * L / (8.0 * NU);
    let mut transient = Vec::new();
    for t in [0.02, 0.05, 0.1] {
        sim.run(StopRule { end_time: Some(t), max_steps: None, steady: None }, |_| {}).unwrap();
        transient.push(max_profile_error(
            sim.fluid_positions(),
            sim.fluid_velocities(),
            |y| poiseuille_transient(y, t, F, NU, L),
            peak,
        ));
    }
    let s =
        sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(Default::default()) }, |_| {}).unwrap();
    assert!(s.steady, "no steady state by t = {}", s.time);
    let steady =
        max_profile_error(sim.fluid_positions(), sim.fluid_velocities(), |y| F / (2.0 * NU) * y * (L - y), peak);
    let k_ratio = s.permeability.unwrap() / (L * L / 12.0);
    let mean_ratio = s.mean_velocity[0] / (F * L * L / (12.0 * NU));
    eprintln!(
        "{D}-D Poiseuille {kernel:?} h/dx={h_over_dx}: transient errors {:?} %, steady {:.3} % (t = {:.3} s, {} steps), \
         k/k_exact = {k_ratio:.5}, max Δρ/ρ0 = {:.2e}",
        transient.iter().map(|e| (e * 1e5).round() / 1e3).collect::<Vec<_>>(),
        steady * 100.0,
        s.time,
        sim.steps(),
        s.max_density_deviation
    );
    Outcome { transient, steady, mean_ratio, k_ratio, max_density_deviation: s.max_density_deviation }
}

/// The requirement: ≤ 1 % max error (of the peak velocity) at 20 particles across,
/// transient and steady, with Morris's own kernel (quintic spline, h = Δx). The slit
/// permeability gets the same 1 % (the mean velocity is bounded by the profile error). The
/// automatic sound speed must hold density within its 1 % target.
fn assert_accurate(o: &Outcome) {
    for (t, e) in [0.02, 0.05, 0.1].iter().zip(&o.transient) {
        assert!(*e < 0.01, "transient error at t = {t} s: {e}");
    }
    assert!(o.steady < 0.01, "steady error {}", o.steady);
    assert!((o.k_ratio - 1.0).abs() < 0.01, "k ratio {}", o.k_ratio);
    assert!(o.max_density_deviation < 0.01, "density deviation {}", o.max_density_deviation);
}

#[test]
fn poiseuille_2d_quintic_within_1_percent_of_morris() {
    assert_accurate(&poiseuille::<2>(KernelKind::QuinticSpline, 1.0));
}

#[test]
fn poiseuille_3d_quintic_within_1_percent_of_morris() {
    assert_accurate(&poiseuille::<3>(KernelKind::QuinticSpline, 1.0));
}

/// Wendland C2 at h = 1.3 Δx (the performance setting) is not 1 %-accurate at 20 across, and
/// this test pins down why, so a regression shows. Two first-order errors add up:
/// - the lattice factor S of the Morris operator (`Kernel::lattice_viscous_factor`, 0.974 in
///   2-D): the Laplacian is 2.6 % weak, the flow 1/S too fast;
/// - a remainder from the wall region (Adami extrapolation with the Shepard-averaged fluid
///   velocity on a short stencil; not isolated further): measured +1.8 % at h = 1.3 Δx, +1.35 %
///   at 1.5 Δx, +0.9 % at 2 Δx (mean velocity over the lattice prediction, 01:40 UTC).
///
/// Bound: mean velocity within 1/S·(1 + 2.5 %), profile error below 5 % of the peak.
#[test]
fn poiseuille_2d_wendland_error_is_lattice_factor_plus_wall_extrapolation() {
    let o = poiseuille::<2>(KernelKind::WendlandC2, 1.3);
    let s = Kernel::new(KernelKind::WendlandC2, 1.3, 2).unwrap().lattice_viscous_factor(1.0);
    eprintln!("Wendland 1.3: mean velocity ratio {:.5}, lattice prediction 1/S = {:.5}", o.mean_ratio, 1.0 / s);
    let wall_part = o.mean_ratio * s - 1.0;
    assert!(wall_part > 0.0 && wall_part < 0.025, "mean ratio {} vs 1/S = {}", o.mean_ratio, 1.0 / s);
    assert!(o.steady < 0.05, "steady error {}", o.steady);
    assert!(o.max_density_deviation < 0.01);
}

/// The drift test alone (relative tolerance 1e-12, no minimum duration) on the channel started
/// from rest, whose mean velocity approaches its limit as ū(t)/ū∞ = 1 − (96/π⁴) Σ_{n odd} n⁻⁴
/// e^{−n²π²νt/L²} (the profile series above averaged over the gap): the slowest mode decays in
/// τ = L²/(π²ν) = 0.101 s, and the transient is down to the drift tolerance 1e-2 from
/// t = τ ln(0.9855/1e-2) = 0.465 s. The test must not stop before that, and at its stop the
/// particles' ū must be within 1e-2 of their own limit (the run continued to t = 3 s, 30 τ).
#[test]
fn drift_test_stops_a_channel_started_from_rest_only_after_its_transient() {
    let mut sim = channel::<2>(KernelKind::QuinticSpline, 1.0);
    let rule = StatisticalRule { min_duration: Some(0.0), ..StatisticalRule::default() };
    let steady = SteadyRule { tolerance: 1e-12, statistical: Some(rule), ..SteadyRule::default() };
    let s = sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: Some(steady) }, |_| {}).unwrap();
    assert_eq!(s.steady_by, Some(SteadyCriterion::Drift), "{s:?}");
    let tau = L * L / (std::f64::consts::PI.powi(2) * NU);
    let left = |t: f64| {
        (0..200).map(|n| (2 * n + 1) as f64).map(|m| m.powi(-4) * (-m * m * t / tau).exp()).sum::<f64>() * 96.0
            / std::f64::consts::PI.powi(4)
    };
    let u_stop = s.mean_velocity[0];
    let u_limit =
        sim.run(StopRule { end_time: Some(3.0), max_steps: None, steady: None }, |_| {}).unwrap().mean_velocity[0];
    let scatter = s.scatter.unwrap();
    eprintln!(
        "drift test stopped at t = {:.3} s ({} steps), exact transient left {:.2e}, SPH ū/ū(3 s) − 1 = {:.2e}, {scatter:?}",
        s.time,
        s.steps,
        left(s.time),
        u_stop / u_limit - 1.0
    );
    assert!(
        left(s.time) <= rule.tolerance,
        "stopped at t = {} s with {:.2e} of the transient left",
        s.time,
        left(s.time)
    );
    assert!((u_stop / u_limit - 1.0).abs() <= rule.tolerance, "ū at the stop {u_stop}, at 3 s {u_limit}");
}
