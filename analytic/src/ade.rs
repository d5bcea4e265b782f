//! Exact solutions of solute transport: the 1-D advection–diffusion equation (ADE), its
//! discrete analogue on a chain of pores, the residence-time moments of a closed vessel and
//! of tanks in series, and Taylor–Aris dispersion. Formulas and values:
//! `../shared/reference/ground-truth.md` §5 and §10 (`truth/ade_*.csv`,
//! `truth/taylor_aris_dispersion.csv`), with the original sources named on each function.
//!
//! Units are the caller's (any consistent set: metres and seconds give m²/s); every function
//! here is a pure formula.

/// Scaled complementary error function erfcx(x) = exp(x²) erfc(x), finite for every x ≥ −26
/// (above that exp(x²) overflows; x < −26 returns +∞).
///
/// For x < 26 it is exp(x²) · `libm::erfc(x)`: libm's erfc is accurate to about an ulp
/// wherever it does not underflow (x < 26.5), and exp(x²) then adds a relative error of
/// about x² · 1e-16 ≤ 7e-14. For x ≥ 26 the asymptotic series
/// (1/(x√π)) Σ_k (−1)^k (2k−1)!!/(2x²)^k (Abramowitz & Stegun 7.1.23), truncated after six
/// terms, whose remainder is below (11!!)/(2·26²)⁶ ≈ 2e-15 relative.
pub fn erfcx(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    if x < 26.0 {
        if x < -26.0 {
            return f64::INFINITY;
        }
        return (x * x).exp() * libm::erfc(x);
    }
    let u = 1.0 / (2.0 * x * x);
    let (mut term, mut sum) = (1.0, 1.0);
    for k in 1..6 {
        term *= -((2 * k - 1) as f64) * u;
        sum += term;
    }
    sum / (x * std::f64::consts::PI.sqrt())
}

/// The arguments z₁ = (x − v t)/(2√(D t)) and z₂ = (x + v t)/(2√(D t)) of the 1-D ADE
/// solutions.
fn z12(x: f64, t: f64, v: f64, d: f64) -> (f64, f64) {
    let s = 2.0 * (d * t).sqrt();
    ((x - v * t) / s, (x + v * t) / s)
}

/// Plug flow where there is no diffusion: the front x = v t, ½ on it.
fn front(x: f64, t: f64, v: f64) -> f64 {
    let f = v * t;
    if x < f {
        1.0
    } else if x > f {
        0.0
    } else {
        0.5
    }
}

/// Ogata & Banks (1961, USGS Prof. Paper 411-A): C/C₀ of ∂C/∂t + v ∂C/∂x = D ∂²C/∂x² on
/// x > 0 with C(x, 0) = 0, C(0, t) = C₀ (a fixed inlet concentration, a "first-type" inlet)
/// and C(∞, t) = 0:
///
///   C/C₀ = ½ [erfc(z₁) + exp(v x/D) erfc(z₂)].
///
/// The second term is evaluated as exp(−z₁²) erfcx(z₂) (since v x/D − z₂² = −z₁²), so it
/// neither overflows nor loses digits at high Péclet number. `v` is the pore (interstitial)
/// velocity. t ≤ 0 gives 0 for x > 0; D = 0 gives the plug front.
pub fn ogata_banks(x: f64, t: f64, v: f64, d: f64) -> f64 {
    if t <= 0.0 {
        return if x <= 0.0 { 1.0 } else { 0.0 };
    }
    if d == 0.0 {
        return front(x, t, v);
    }
    let (z1, z2) = z12(x, t, v, d);
    0.5 * (libm::erfc(z1) + (-z1 * z1).exp() * erfcx(z2))
}

/// Lindstrom et al. (1967) / van Genuchten & Alves (1982, USDA Tech. Bull. 1661): the same
/// problem as [`ogata_banks`] with a flux ("third-type") inlet, v C − D ∂C/∂x = v C₀ at
/// x = 0, the inlet a pore network or a column fed by a reservoir through advection only
/// has:
///
///   C/C₀ = ½ erfc(z₁) + √(v² t/(π D)) exp(−z₁²) − ½ (1 + v x/D + v² t/D) exp(v x/D) erfc(z₂),
///
/// with exp(v x/D) erfc(z₂) = exp(−z₁²) erfcx(z₂) as in [`ogata_banks`].
pub fn flux_inlet(x: f64, t: f64, v: f64, d: f64) -> f64 {
    if t <= 0.0 {
        return if x <= 0.0 { 1.0 } else { 0.0 };
    }
    if d == 0.0 {
        return front(x, t, v);
    }
    let (z1, z2) = z12(x, t, v, d);
    let g = (-z1 * z1).exp();
    0.5 * libm::erfc(z1) + (v * v * t / (std::f64::consts::PI * d)).sqrt() * g
        - 0.5 * (1.0 + v * x / d + v * v * t / d) * g * erfcx(z2)
}

/// Steady concentration of pore `i` of a chain of pores 0 … `n` with equal conductances,
/// c₀ = 0 and c_n = 1, and a throat Péclet number `pe` (advective over diffusive
/// conductance, flow from pore n towards pore 0), discretised by the exponential
/// (Scharfetter–Gummel) flux, which is exact for a 1-D conduit:
///
///   c_i = (1 − e^{−Pe·i}) / (1 − e^{−N·Pe})   (ground-truth.md §10; OpenPNM's
///   `AdvectionDiffusionTest.py`). `pe` = 0 gives the diffusive line i/N.
pub fn chain_exponential(i: usize, n: usize, pe: f64) -> f64 {
    if pe == 0.0 {
        return i as f64 / n as f64;
    }
    (-pe * i as f64).exp_m1() / (-pe * n as f64).exp_m1()
}

/// As [`chain_exponential`] for the upwind flux (diffusion plus the upstream pore's
/// concentration carried by the flow): c_i = (1 − λ^i)/(1 − λ^N) with λ = 1/(1 + Pe).
pub fn chain_upwind(i: usize, n: usize, pe: f64) -> f64 {
    if pe == 0.0 {
        return i as f64 / n as f64;
    }
    let ln_l = -pe.ln_1p();
    (ln_l * i as f64).exp_m1() / (ln_l * n as f64).exp_m1()
}

/// Normalised variance σ²/t̄² of the residence time through a closed vessel of length L:
/// the 1-D ADE with Danckwerts boundaries (flux inlet, zero gradient at the outlet), a pulse
/// injected flux-weighted and the outlet measured flux-weighted (van der Laan 1958, Chem.
/// Eng. Sci. 7:187; Levenspiel, *Chemical Reaction Engineering*, 3rd ed., ch. 13):
///
///   σ²/t̄² = 2/Pe − 2 (1 − e^{−Pe}) / Pe²,   Pe = U L / D_L,   t̄ = L / U exactly.
///
/// It falls from 1 (Pe → 0, one well-mixed tank) to 2/Pe (Pe ≫ 1). Evaluated as
/// 2 (Pe + expm1(−Pe))/Pe², by its series 1 − Pe/3 + Pe²/12 − Pe³/60 below Pe = 1e-3.
pub fn closed_vessel_variance(pe: f64) -> f64 {
    if pe < 1e-3 {
        return 1.0 - pe / 3.0 + pe * pe / 12.0 - pe.powi(3) / 60.0;
    }
    2.0 * (pe + (-pe).exp_m1()) / (pe * pe)
}

/// σ²/t̄² of the residence time through `n` equal well-mixed cells in series with backflow:
/// each cell passes (1 + α) Q forward and α Q back to its upstream neighbour, the ends closed
/// (nothing diffuses back out of the first cell nor in past the last). The backflow cell model
/// (Roemer & Durbin 1967, Ind. Eng. Chem. Fundam. 6:120; Levenspiel ch. 14):
///
///   σ²/t̄² = (1 + 2α)/n − 2α(1 + α)/n² · (1 − (α/(1 + α))ⁿ),   t̄ = n V/Q.
///
/// α = 0 is tanks in series, 1/n; for α → ∞ at fixed Pe = n/(α + ½) it tends to the closed
/// vessel's [`closed_vessel_variance`]. A pore chain under the exponential scheme is this
/// model with α = 1/(e^{Pe_c} − 1), Pe_c the conduit Péclet number q/G.
pub fn backflow_cells_variance(n: usize, alpha: f64) -> f64 {
    let n = n as f64;
    (1.0 + 2.0 * alpha) / n - 2.0 * alpha * (1.0 + alpha) / (n * n) * (1.0 - (alpha / (1.0 + alpha)).powf(n))
}

/// Step response F(t) of `n` equal well-mixed tanks in series, each with residence time
/// `tau` (the Erlang / gamma distribution, Levenspiel ch. 14):
///
///   F(t) = 1 − e^{−t/τ} Σ_{k<n} (t/τ)^k / k!,   mean n τ, variance n τ².
pub fn tanks_in_series_step(t: f64, n: usize, tau: f64) -> f64 {
    if t <= 0.0 {
        return 0.0;
    }
    let x = t / tau;
    let (mut term, mut sum) = (1.0, 0.0);
    for k in 0..n {
        if k > 0 {
            term *= x / k as f64;
        }
        sum += term;
    }
    1.0 - (-x).exp() * sum
}

/// Taylor (1953, Proc. R. Soc. A 219:186) and Aris (1956, Proc. R. Soc. A 235:67): the
/// dispersion coefficient over D_m of a circular tube, D_eff/D_m = 1 + Pe_a²/48 with
/// Pe_a = U a/D_m, a the radius and U the mean velocity (asymptotic in time).
pub fn taylor_aris_tube(pe_a: f64) -> f64 {
    1.0 + pe_a * pe_a / 48.0
}

/// Taylor–Aris between parallel plates: D_eff/D_m = 1 + (2/105) Pe_b², Pe_b = U b/D_m with
/// b the half-gap and U the mean velocity (Aris 1956; = 1 + Pe_h²/210 with the full gap h).
pub fn taylor_aris_plates(pe_b: f64) -> f64 {
    1.0 + 2.0 / 105.0 * pe_b * pe_b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// erfcx against exp(x²) erfc(x) where both are representable, and continuity at the
    /// switch to the asymptotic series (x = 26): the two forms agree there to 1e-13
    /// (bounded in the function docs by 7e-14 + 2e-15).
    #[test]
    fn erfcx_is_continuous_and_scaled() {
        for &x in &[-3.0, -0.5, 0.0, 0.3, 2.0, 10.0] {
            assert!(rel(erfcx(x), (x * x).exp() * libm::erfc(x)) < 1e-15);
        }
        assert_eq!(erfcx(0.0), 1.0);
        let below = (26.0f64 * 26.0).exp() * libm::erfc(26.0);
        assert!(rel(erfcx(26.0), below) < 1e-13, "{} vs {below}", erfcx(26.0));
        // Large x: erfcx(x) → 1/(x√π).
        assert!(rel(erfcx(1e8), 1.0 / (1e8 * std::f64::consts::PI.sqrt())) < 1e-15);
    }

    /// Values of `truth/ade_ogata_banks.csv` and `truth/ade_breakthrough_semiinfinite.csv`
    /// (closed forms checked there against a Talbot Laplace inversion to 2e-13, Pe = 1000
    /// at 120 digits). Agreement to 1e-8 relative, the CSV's 10 significant digits.
    #[test]
    fn ogata_banks_and_flux_inlet_match_the_tables() {
        // (v, D, x, t, Ogata–Banks, flux inlet)
        let rows = [
            (1.0, 0.1, 0.5, 0.25, 0.1908617552, 0.1070357597),
            (1.0, 0.1, 1.0, 1.0, 0.5852888592, 0.4930580737),
            (1.0, 0.1, 2.0, 3.0, 0.9279040333, 0.9055412487),
            (1.0, 0.1, 2.0, 0.25, 4.480208139e-15, 9.754747403e-16),
            (1.0, 0.01, 1.0, 1.0, 0.5280704964, 0.4997260647),
            (1.0, 0.01, 1.0, 0.8, 0.06491616422, 0.05596653647),
            (1.0, 0.001, 1.0, 0.8, 3.196734923e-07, 2.829535505e-07),
            (1.0, 0.001, 1.0, 0.9, 0.009764671393, 0.009181403709),
            (1.0, 0.001, 1.0, 1.0, 0.5089162, 0.4999911),
            (1.0, 0.001, 1.0, 0.5, 1.732729454e-56, 1.1533714e-56),
        ];
        for (v, d, x, t, ob, fi) in rows {
            let tol = if ob == 0.5089162 { 2e-7 } else { 1e-8 };
            assert!(rel(ogata_banks(x, t, v, d), ob) < tol, "OB at {v} {d} {x} {t}: {}", ogata_banks(x, t, v, d));
            assert!(rel(flux_inlet(x, t, v, d), fi) < tol, "flux at {v} {d} {x} {t}: {}", flux_inlet(x, t, v, d));
        }
        // Pe = 1e6: the scaled form stays finite and between 0 and 1 (the unscaled second term
        // would be e^{1e6} · 0).
        let c = ogata_banks(1.0, 1.0, 1.0, 1e-6);
        assert!(c.is_finite() && (0.49..0.51).contains(&c));
    }

    /// The chain formulas satisfy their own difference equations (exponential:
    /// B(−Pe) c_{i+1} − (B(Pe) + B(−Pe)) c_i + B(Pe) c_{i−1} = 0 with B(x) = x/(eˣ − 1);
    /// upwind: (1 + Pe) c_{i+1} − (2 + Pe) c_i + c_{i−1} = 0) and the end values, to round-off.
    #[test]
    fn chain_formulas_solve_their_schemes() {
        let b = |x: f64| x / x.exp_m1();
        for &pe in &[1e-3, 0.3, 2.0, 30.0] {
            let n = 12;
            let ce = |i| chain_exponential(i, n, pe);
            let cu = |i| chain_upwind(i, n, pe);
            assert!(ce(0).abs() < 1e-15 && (ce(n) - 1.0).abs() < 1e-15);
            assert!(cu(0).abs() < 1e-15 && (cu(n) - 1.0).abs() < 1e-15);
            for i in 1..n {
                let re = b(-pe) * ce(i + 1) - (b(pe) + b(-pe)) * ce(i) + b(pe) * ce(i - 1);
                let ru = (1.0 + pe) * cu(i + 1) - (2.0 + pe) * cu(i) + cu(i - 1);
                assert!(re.abs() < 1e-13 * (1.0 + pe) && ru.abs() < 1e-13 * (1.0 + pe), "Pe {pe} i {i}: {re} {ru}");
            }
        }
    }

    /// The closed-vessel variance: the series and the closed form meet at Pe = 1e-3 to 1e-12,
    /// and the large-Pe limit 2/Pe − 2/Pe² holds to e^{−Pe}.
    #[test]
    fn closed_vessel_variance_limits() {
        let p: f64 = 1e-3;
        let closed = 2.0 * (p + (-p).exp_m1()) / (p * p);
        assert!((closed_vessel_variance(p * 0.999_999) - closed).abs() < 1e-9);
        assert!((closed_vessel_variance(50.0) - (2.0 / 50.0 - 2.0 / 2500.0)).abs() < 1e-20);
        assert!((closed_vessel_variance(0.0) - 1.0).abs() < 1e-15);
    }

    /// Tanks in series: mean n τ and variance n τ² by quadrature of 1 − F (∫(1−F) dt and
    /// 2∫t(1−F) dt − mean²), to 1e-6 with 2e5 trapezoid steps over 60 τ.
    #[test]
    fn tanks_in_series_moments() {
        let (n, tau) = (5, 0.7);
        let (steps, end) = (200_000, 60.0 * tau);
        let dt = end / steps as f64;
        let (mut m1, mut m2) = (0.0, 0.0);
        for k in 0..=steps {
            let t = k as f64 * dt;
            let w = if k == 0 || k == steps { 0.5 } else { 1.0 } * dt;
            let s = 1.0 - tanks_in_series_step(t, n, tau);
            m1 += w * s;
            m2 += w * 2.0 * t * s;
        }
        assert!(rel(m1, n as f64 * tau) < 1e-6);
        assert!(rel(m2 - m1 * m1, n as f64 * tau * tau) < 1e-6);
    }

    /// Backflow cells: 1/n without backflow (tanks in series), 1 for one cell (well mixed
    /// whatever α), and the closed vessel's σ²/t̄² at Pe = n/(α + ½) for many cells with a
    /// large α (n = 2000, α = 200: Pe = 9.98, measured 6.9e-7 apart, falling as 1/n²; bound 1e-5).
    #[test]
    fn backflow_cells_limits() {
        assert!(rel(backflow_cells_variance(7, 0.0), 1.0 / 7.0) < 1e-15);
        assert!(rel(backflow_cells_variance(1, 3.7), 1.0) < 1e-14);
        let (n, alpha) = (2000, 200.0);
        let pe = n as f64 / (alpha + 0.5);
        assert!(rel(backflow_cells_variance(n, alpha), closed_vessel_variance(pe)) < 1e-5);
    }

    /// The rows of `truth/taylor_aris_dispersion.csv` at Pe = 10.
    #[test]
    fn taylor_aris_rows() {
        assert!(rel(taylor_aris_tube(10.0), 3.08333) < 1e-5);
        assert!(rel(taylor_aris_plates(10.0), 2.90476) < 1e-5);
    }
}
