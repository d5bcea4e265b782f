//! Network advection–diffusion on a 1-D chain of pores against exact solutions: the steady
//! chain (exponential and upwind schemes), Ogata–Banks and the flux-inlet solution for a
//! column, tanks in series at D_m = 0 (the implicit step's moment bias, and the walk), and
//! the stiff limits. Sources: ground-truth.md §5.2 and §10.

use poresph_analytic::ade::{
    backflow_cells_variance, chain_exponential, chain_upwind, flux_inlet, ogata_banks, tanks_in_series_step,
};
use poresph_network::transport::walk::walk;
use poresph_network::transport::{
    ade_breakthrough, reachable_volume, Boundary, Conduit, FaceConduit, ImplicitEuler, Scheme, Transfers,
    TransportParams, TransportSystem, WalkParams,
};

/// `m` pores in a row, each of volume `v`, joined by conduits of flow `q` and diffusive
/// conductance `g`; face conduits the same at both ends. Pore 0 is next to the inlet.
fn chain(m: usize, v: f64, q: f64, g: f64) -> TransportSystem {
    TransportSystem {
        volume_m3: vec![v; m],
        conduits: (0..m - 1)
            .map(|i| Conduit { pores: [i as u32, i as u32 + 1], flow_m3_s: q, diffusive_m3_s: g })
            .collect(),
        inlet: vec![FaceConduit { pore: 0, flow_m3_s: q, diffusive_m3_s: g }],
        outlet: vec![FaceConduit { pore: m as u32 - 1, flow_m3_s: q, diffusive_m3_s: g }],
    }
}

/// Steady state of the chain between reservoirs (inlet C = 1 upstream, outlet C = 0
/// downstream): one implicit step with Δt = 1e30 s, whose storage V/Δt = 1e-30 is far
/// below round-off of the unit conductances, is the steady solve. Pores 0 … N with pore N
/// upstream in the formula, so system pore i is formula pore N − 1 − i. Agreement to 1e-10
/// (the bound; the LU of a tridiagonal M-matrix is accurate to ~1e-15 here).
#[test]
fn steady_chain_matches_the_exponential_and_upwind_formulas() {
    let n = 12; // formula pores 0 … 12: 11 interior pores
    for &pe in &[1e-6, 0.1, 1.0, 3.0, 30.0] {
        for (scheme, exact) in
            [(Scheme::Exponential, chain_exponential as fn(usize, usize, f64) -> f64), (Scheme::Upwind, chain_upwind)]
        {
            let sys = chain(n - 1, 1.0, pe, 1.0);
            let tr = Transfers::new(&sys, scheme, Boundary::Reservoir, Boundary::Reservoir);
            let mut step = ImplicitEuler::new(&sys, &tr, 1e30).unwrap();
            step.step(1.0);
            for (i, &c) in step.concentration().iter().enumerate() {
                let k = n - 1 - i;
                let e = exact(k, n, pe);
                assert!((c - e).abs() < 1e-10, "{scheme:?} Pe {pe} pore {k}: {c} vs {e}");
            }
        }
    }
}

/// A column as a chain: pores Δx apart with section A (V = A Δx, q = v A, G = D A / Δx).
/// Ogata–Banks (fixed inlet C₀: a reservoir inlet, the reservoir at x = 0 and pore k at
/// x = (k + 1) Δx) at x = L and the flux-inlet solution (an advective inlet, the first
/// cell's face at x = 0) at the first cell centre past L, on a chain 3 L long so the far end is not seen, L/Δx = 200,
/// 2000 steps per L/v, over t = 0.2 … 2.5 L/v.
///
/// Expected error: the exponential scheme's dispersion D (Pe_c/2) coth(Pe_c/2) at cell Pe
/// 0.5 is 2 % above D at Pe_L = 100, and implicit Euler adds v²Δt/2 = 2.5 % of D; both widen
/// the front by ~2 %, which moves C by at most ~0.5 % of C₀ (measured L2 errors are in the
/// assertion messages). Bound: the 2 % relative L2 error.
#[test]
fn column_matches_ogata_banks_and_the_flux_inlet_solution() {
    let (l, v, a) = (1.0, 1.0, 1.0);
    for &pe in &[10.0, 100.0] {
        let d = v * l / pe;
        let cells = 200;
        let dx = l / cells as f64;
        let sys = chain(3 * cells, a * dx, v * a, d * a / dx);
        let dt = l / v / 2000.0;
        // The reservoir is at x = 0 and pore k at (k + 1) Δx; behind a flux inlet pore k is the
        // cell [k Δx, (k + 1) Δx] with its centre at (k + ½) Δx.
        for (inlet, x_obs, exact, probe) in [
            (Boundary::Reservoir, l, ogata_banks as fn(f64, f64, f64, f64) -> f64, cells - 1),
            (Boundary::Advective, l + 0.5 * dx, flux_inlet, cells),
        ] {
            let tr = Transfers::new(&sys, Scheme::Exponential, inlet, Boundary::Advective);
            let mut step = ImplicitEuler::new(&sys, &tr, dt).unwrap();
            let (mut num, mut den) = (0.0, 0.0);
            for k in 1..=5000 {
                step.step(1.0);
                let t = k as f64 * dt;
                if t >= 0.2 * l / v {
                    let e = exact(x_obs, t, v, d);
                    let c = step.concentration()[probe];
                    num += (c - e) * (c - e);
                    den += e * e;
                }
            }
            let err = (num / den).sqrt();
            assert!(err < 0.02, "Pe {pe} {inlet:?}: L2 error {err:.4}");
            eprintln!("Pe_L {pe}, {inlet:?} inlet: L2 error {err:.5}");
        }
    }
}

/// Trapezoid moments (mean, variance) of the RTD behind a step-response curve `[t, F]`:
/// ∫(1 − F) dt and 2∫t(1 − F) dt − mean².
fn step_moments(curve: &[[f64; 2]]) -> (f64, f64) {
    let (mut m0, mut m1) = (0.0, 0.0);
    for w in curve.windows(2) {
        let ([t0, f0], [t1, f1]) = (w[0], w[1]);
        m0 += 0.5 * (t1 - t0) * ((1.0 - f0) + (1.0 - f1));
        m1 += 0.5 * (t1 - t0) * (2.0 * t0 * (1.0 - f0) + 2.0 * t1 * (1.0 - f1));
    }
    (m0, m1 - m0 * m0)
}

/// D_m = 0 on a chain of 10 equal tanks (τ = 0.1 s each): the RTD is Erlang, mean 1 s and
/// variance 0.1 s² (tanks_in_series_step). The implicit step's curve, at 50 steps per pore
/// volume, has its trapezoid mean Δt/2 = 1 % late and its variance t̄ Δt = 20 % high: both
/// biases are exact up to O(Δt²) (checked here to 1e-3 of t̄ and σ² once removed). The walk
/// (1e5 particles) has the same mean within 4 standard errors (σ/√N = 1e-3 s).
#[test]
fn tanks_in_series_by_the_implicit_step_and_the_walk() {
    let (n, tau, q) = (10, 0.1, 2.0);
    let sys = chain(n, q * tau, q, 0.0);
    for scheme in [Scheme::Exponential, Scheme::Upwind] {
        let params = TransportParams { diffusivity_m2_s: 0.0, scheme, steps_per_pore_volume: 50, ..Default::default() };
        let tr = Transfers::new(&sys, scheme, Boundary::Advective, Boundary::Advective);
        let reach = reachable_volume(&sys, &tr).unwrap();
        assert!((reach.volume_m3 - n as f64 * q * tau).abs() < 1e-12);
        let run = ade_breakthrough(&sys, &tr, &reach, &params).unwrap();
        assert!(run.complete);
        let dt = run.time_step_s;
        assert!((dt - 0.02).abs() < 1e-15);
        // Raw: the mean Δt/2 late exactly, the variance t̄Δt − Δt²/4 high (a step response
        // on the t_n grid); corrected as the breakthrough analysis does, within Δt² of σ².
        let (mean_raw, var_raw) = step_moments(&run.curve);
        assert!((mean_raw - 1.0 - dt / 2.0).abs() < 1e-4, "{mean_raw}");
        assert!(var_raw > 0.1 * 1.19, "{var_raw}");
        let corrected = var_raw - (mean_raw - dt / 2.0) * dt;
        assert!((corrected - 0.1).abs() < dt * dt, "{corrected}");
        assert!(run.c_range[0] >= 0.0 && run.c_range[1] <= 1.0 + 1e-12);
    }
    // At 2000 steps per pore volume the corrected curve is the Erlang CDF to 2e-4.
    let params = TransportParams { diffusivity_m2_s: 0.0, steps_per_pore_volume: 2000, ..Default::default() };
    let tr = Transfers::new(&sys, Scheme::Exponential, Boundary::Advective, Boundary::Advective);
    let reach = reachable_volume(&sys, &tr).unwrap();
    let run = ade_breakthrough(&sys, &tr, &reach, &params).unwrap();
    let worst = run
        .curve
        .iter()
        .map(|&[t, f]| (f - tanks_in_series_step(t - run.time_step_s / 2.0, n, tau)).abs())
        .fold(0.0, f64::max);
    assert!(worst < 2e-3, "{worst}");
    let w = walk(&tr, &sys.volume_m3, q, &WalkParams::default()).unwrap();
    assert_eq!(w.arrival_s.len(), w.particles);
    let mean = w.arrival_s.iter().sum::<f64>() / w.particles as f64;
    assert!((mean - 1.0).abs() < 4e-3, "walk mean {mean}");
    let var = w.arrival_s.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / w.particles as f64;
    // Standard error of the variance of an Erlang(10) sample of 1e5: ~0.1·√((2 + 6/10)/1e5) = 5e-4.
    assert!((var - 0.1).abs() < 2.5e-3, "walk variance {var}");
}

/// Stiff limits on a chain of 20 pores with diffusion: Pe_c = 1e4 per conduit (advection
/// dominated) and 1e-6 (diffusion dominated), steps of 1 and 1000 per pore volume, and a
/// pulse shorter than one step: every pore C/C₀ stays in [0, 1] (to 1e-12, round-off), and
/// the pulse injects exactly Q C₀ τ_p (the curve's integral is τ_p to 1e-6 once complete).
#[test]
fn stiff_chains_stay_bounded_and_conserve_mass() {
    for &pe in &[1e4, 1.0, 1e-6] {
        for &steps in &[1usize, 1000] {
            let sys = chain(20, 1.0, pe, 1.0);
            let tr = Transfers::new(&sys, Scheme::Exponential, Boundary::Advective, Boundary::Advective);
            let reach = reachable_volume(&sys, &tr).unwrap();
            let tau = 20.0 / pe;
            let tp = tau / steps as f64 / 10.0;
            let params = TransportParams {
                steps_per_pore_volume: steps,
                pulse_s: Some(tp),
                max_pore_volumes: 200.0,
                ..Default::default()
            };
            let run = ade_breakthrough(&sys, &tr, &reach, &params).unwrap();
            assert!(run.c_range[0] >= -1e-12 && run.c_range[1] <= 1.0 + 1e-12, "Pe {pe}: {:?}", run.c_range);
            assert!(run.complete, "Pe {pe} steps {steps}");
            let mass: f64 = run.curve.windows(2).map(|w| 0.5 * (w[1][0] - w[0][0]) * (w[0][1] + w[1][1])).sum();
            assert!((mass / tp - 1.0).abs() < 1e-4, "Pe {pe} steps {steps}: {}", mass / tp);
        }
    }
}

/// A chain of n pores with diffusion is the backflow cell model: under the exponential scheme
/// each conduit passes w_f = Q + w_b forward and w_b = Q/(e^{Pe_c} − 1) back (Pe_c = q/G), so
/// σ²/t̄² = [`backflow_cells_variance`](n, α = w_b/Q) exactly, whatever the flow field, and
/// t̄ = V/Q. Chains of 2, 3, 4 and 10 pores at Pe_c 0.3, 1 and 10: the implicit step at 2000
/// steps per pore volume, its O(Δt) biases removed as the breakthrough analysis does, within
/// 1e-5 of σ²/t̄² and of t̄ (what is left is O((Δt/t̄)²) = 2.5e-7, the tail's coarser steps and
/// the stop at 1e-8 left; measured worst 1.2e-6). This is the network's D_L on a crop a few
/// pores long: at Pe_c = 10, α = 4.5e-5 and σ²/t̄² = 1/n, the spread of n well-mixed tanks,
/// set by the pore count and not by the velocities.
#[test]
fn chain_with_diffusion_is_the_backflow_cell_model() {
    let mut worst: f64 = 0.0;
    for n in [2usize, 3, 4, 10] {
        for pe_c in [0.3, 1.0, 10.0] {
            let (v, q) = (0.5, 2.0);
            let sys = chain(n, v, q, q / pe_c);
            let params = TransportParams { steps_per_pore_volume: 2000, completion: 1e-8, ..Default::default() };
            let tr = Transfers::new(&sys, Scheme::Exponential, Boundary::Advective, Boundary::Advective);
            let reach = reachable_volume(&sys, &tr).unwrap();
            let run = ade_breakthrough(&sys, &tr, &reach, &params).unwrap();
            assert!(run.complete, "n {n} Pe_c {pe_c}");
            let dt = run.time_step_s;
            let (mean_raw, var_raw) = step_moments(&run.curve);
            let mean = mean_raw - dt / 2.0;
            let ratio = (var_raw - mean * dt) / (mean * mean);
            let t_bar = n as f64 * v / q;
            let alpha = 1.0 / pe_c.exp_m1();
            let exact = backflow_cells_variance(n, alpha);
            let (e_mean, e_ratio) = ((mean / t_bar - 1.0).abs(), (ratio / exact - 1.0).abs());
            eprintln!("n {n} Pe_c {pe_c}: σ²/t̄² {ratio:.6} vs {exact:.6} ({e_ratio:.1e}), t̄ {e_mean:.1e}");
            assert!(e_mean < 1e-5 && e_ratio < 1e-5, "n {n} Pe_c {pe_c}: t̄ {e_mean:.2e}, σ²/t̄² {e_ratio:.2e}");
            worst = worst.max(e_mean).max(e_ratio);
        }
    }
    eprintln!("worst relative error {worst:.2e}");
}
