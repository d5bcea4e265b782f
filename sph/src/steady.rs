//! Steady-state detection on the mean fluid velocity ū(t), two tests:
//!
//! - the relative change per window ([`crate::SteadyRule::tolerance`]): ū now against ū one
//!   window ago, optionally with the change still to come. It suits quiet runs (Re ≪ 1, the
//!   particles barely leave their lattice sites), where ū settles to round-off;
//! - the drift against the flow's own scatter ([`StatisticalRule`]): when the particles travel
//!   through the pores (Re ≈ 1) ū keeps a noise of its own (±1–2 % on rock crops, correlated over
//!   hundreds of steps), which no per-window tolerance of 1e-3 ever passes. This test asks
//!   whether the mean of the run's second half still moves, measured against that noise.
//!
//! The run is steady when either passes ([`SteadyCriterion`] says which).

use serde::{Deserialize, Serialize};

use crate::problem::{require, ConfigError, Requirement};

/// Which test ended a run at steady state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SteadyCriterion {
    /// ū changed by less than the tolerance over one window ([`crate::SteadyRule::tolerance`]).
    RelativeChange,
    /// The drift of the window means was within [`StatisticalRule::tolerance`] at its
    /// confidence bound ([`Scatter`]).
    Drift,
}

impl SteadyCriterion {
    /// How a run ended, in words: "steady: <criterion>", or the step limit for `None`.
    pub fn ending(by: Option<SteadyCriterion>) -> String {
        by.map_or_else(|| "not steady: step limit reached".into(), |c| format!("steady: {c}"))
    }
}

impl std::fmt::Display for SteadyCriterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SteadyCriterion::RelativeChange => "ū's change per window",
            SteadyCriterion::Drift => "ū's drift within its scatter",
        })
    }
}

/// The drift test. The signal is x(t) = ū·ê, the mean fluid velocity (m/s) along the body force
/// ê (|ū| without a body force), integrated in time over every step (trapezoidal rule).
///
/// At the end of each window of the relative test, the span S = [t − T, t] with T = (t − t0)/2,
/// the second half of the run so far (the first half is the start-up, discarded), is cut into
/// `blocks` = M equal blocks of length T_b = T/M with time means m_1 … m_M. Then
///
/// - the standard error of one block mean is estimated from successive differences,
///   s_b² = Σ_{i<M} (m_{i+1} − m_i)² / (2(M − 1)) (von Neumann): the block average accounts for
///   the samples' autocorrelation (a block mean's variance is σ²·2τ/T_b for blocks longer than
///   the integrated autocorrelation time τ), and a smooth trend enters s_b only through its
///   change per block (a linear trend b adds b T_b/√2 to s_b while it moves the halves apart by
///   b T/2, M^{3/2}/√8 ≈ 11 times as much at M = 10);
/// - the drift is d = m̄_second half − m̄_first half, with standard error SE_d = 2 s_b/√M;
/// - the test passes when (|d| + z·SE_d) ≤ `tolerance`·|x̄_S|: at confidence z the mean moved
///   by less than the tolerance between the third and the fourth quarter of the run. A noise too
///   large for the tolerance never passes (SE_d alone exceeds it), nor does a start-up from
///   rest (it rises from 0, so its relative drift is large however slow it is).
///
/// A run seeded close to its limit with a mode slower than the run so far changes little per
/// half span while far from its limit; `min_duration` is the start-up the test may not judge.
/// Its default is the longer of
/// - L²/ν (L the sound speed's reference length): π² ≈ 10 decay times of the slowest viscous
///   mode of a channel L wide, L²/(π²ν);
/// - one transit of the mean flow through the periodic box along ê, L_box/|x̄|: the particles
///   start on a lattice, and the arrangement the flow gives them, with the ū it sets, develops
///   as they travel. On a 10³ Leopard crop at Re 1 (network seed, one transit 5 350 steps) the
///   means of the second halves of 1 250, 2 500, 5 000 and 10 000 steps were 4.70, 4.42, 4.33
///   and 4.30e-2 m/s, while each half span drifted by −3.0, −0.3, −0.9 and −0.4 %: the drift
///   within 1 250 steps did not show the fall still to come.
///
/// Invariants: `tolerance` > 0 and `z` ≥ 0 finite, `blocks` even and ≥ 4, `min_duration` ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StatisticalRule {
    /// Largest drift of the mean between the halves of the span, relative to |x̄| at confidence
    /// z (default 1e-2).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Confidence factor on the drift's standard error (default 2: ≈ 95 % for a normal drift).
    #[serde(default = "default_z")]
    pub z: f64,
    /// Blocks the span is cut into (default 10).
    #[serde(default = "default_blocks")]
    pub blocks: usize,
    /// Run time before the test may pass (s); `None`: the longer of L²/ν and one transit
    /// L_box/|x̄| (without a periodic box along ê: L²/ν).
    #[serde(default)]
    pub min_duration: Option<f64>,
}

fn default_tolerance() -> f64 {
    1e-2
}

fn default_z() -> f64 {
    2.0
}

fn default_blocks() -> usize {
    10
}

impl Default for StatisticalRule {
    fn default() -> Self {
        StatisticalRule { tolerance: default_tolerance(), z: default_z(), blocks: default_blocks(), min_duration: None }
    }
}

impl StatisticalRule {
    /// Checks the invariants above.
    pub(crate) fn validate(&self) -> Result<(), ConfigError> {
        require("stop.steady.statistical.tolerance", self.tolerance, Requirement::Positive)?;
        require("stop.steady.statistical.z", self.z, Requirement::NonNegative)?;
        require("stop.steady.statistical.blocks", self.blocks as f64, Requirement::EvenAtLeastFour)?;
        if let Some(m) = self.min_duration {
            require("stop.steady.statistical.min_duration", m, Requirement::NonNegative)?;
        }
        Ok(())
    }
}

/// The drift test's last evaluation (SI; relative figures are fractions of |x̄|).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scatter {
    /// The span judged, [t − T, t] (s).
    pub span_s: [f64; 2],
    /// Blocks M.
    pub blocks: usize,
    /// Mean x̄ over the span (m/s).
    pub mean_m_per_s: f64,
    /// Standard deviation of the per-step signal over the span, relative.
    pub sample_scatter: f64,
    /// Standard error of one block mean, s_b, relative.
    pub block_standard_error: f64,
    /// Standard error of the span's mean, s_b/√M, relative.
    pub mean_standard_error: f64,
    /// Integrated autocorrelation time of the signal, τ = T_b s_b² / (2σ²) (s): blocks much
    /// longer than τ are independent and s_b is their standard error.
    pub correlation_time_s: f64,
    /// Drift d between the span's halves, relative (signed).
    pub drift: f64,
    /// Its bound |d| + z·SE_d, relative; the test passes when it is ≤ the tolerance.
    pub drift_bound: f64,
    /// Whether the bound was within the tolerance (and the run past its minimum duration).
    pub passed: bool,
}

/// The relative change test: ū now against ū one window ago (and, when extrapolating, the
/// change to come, see [`crate::SteadyRule::extrapolate`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RelativeChange<const D: usize> {
    tolerance: f64,
    window: f64,
    extrapolate: bool,
    t_ref: f64,
    u_ref: Option<[f64; D]>,
    /// |ū − ū_ref| of the last completed window.
    last_change: Option<f64>,
    /// Whether the last window already passed the extrapolated test.
    passed: bool,
}

impl<const D: usize> RelativeChange<D> {
    pub fn new(tolerance: f64, window: f64, extrapolate: bool, t0: f64) -> Self {
        RelativeChange { tolerance, window, extrapolate, t_ref: t0, u_ref: None, last_change: None, passed: false }
    }

    /// Feeds the mean velocity at time t: `None` inside a window, at its end whether
    /// |ū − ū_ref| ≤ tol·|ū| (steady).
    pub fn update(&mut self, t: f64, u: &[f64; D]) -> Option<bool> {
        let Some(u_ref) = self.u_ref else {
            self.u_ref = Some(*u);
            self.t_ref = t;
            return None;
        };
        if t - self.t_ref < self.window {
            return None;
        }
        let du: f64 = (0..D).map(|k| (u[k] - u_ref[k]).powi(2)).sum::<f64>().sqrt();
        let un: f64 = u.iter().map(|x| x * x).sum::<f64>().sqrt();
        self.u_ref = Some(*u);
        self.t_ref = t;
        let previous = self.last_change.replace(du);
        if !self.extrapolate {
            return Some(du <= self.tolerance * un);
        }
        let to_come = match previous {
            Some(prev) if du < prev => du * (du / prev) / (1.0 - du / prev),
            _ => f64::INFINITY,
        };
        // Two windows in a row, so a lull between two modes of the start-up does not pass.
        let pass = du + to_come <= self.tolerance * un;
        let steady = pass && self.passed;
        self.passed = pass;
        Some(steady)
    }
}

/// The drift test's record: the time integrals of x and x² at every step.
#[derive(Clone, Debug)]
pub(crate) struct DriftTest<const D: usize> {
    rule: StatisticalRule,
    /// L²/ν (s), when the rule has no minimum duration.
    viscous_time: f64,
    /// The periodic box's length along ê (m), when the rule has no minimum duration.
    transit_length: Option<f64>,
    /// ê, unit; `None`: the signal is |ū|.
    direction: Option<[f64; D]>,
    times: Vec<f64>,
    /// ∫x dt and ∫x² dt from the first sample to `times[i]`.
    integrals: Vec<[f64; 2]>,
    last: f64,
}

impl<const D: usize> DriftTest<D> {
    /// The test of `rule` along `direction` (any length; zero or `None`: |ū|); for a rule
    /// without a minimum duration, the viscous time L²/ν (s) and the periodic box's length along
    /// the direction (m; `None`: no periodic box along it).
    pub fn new(
        rule: StatisticalRule,
        direction: Option<[f64; D]>,
        viscous_time: f64,
        transit_length: Option<f64>,
    ) -> Self {
        let direction = direction.and_then(|d| {
            let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
            (n > 0.0).then(|| d.map(|x| x / n))
        });
        DriftTest { rule, viscous_time, transit_length, direction, times: Vec::new(), integrals: Vec::new(), last: 0.0 }
    }

    /// The run time (s) before the test may pass, at the mean signal `mean` (m/s).
    fn min_duration(&self, mean: f64) -> f64 {
        self.rule
            .min_duration
            .unwrap_or_else(|| self.viscous_time.max(self.transit_length.map_or(0.0, |l| l / mean.abs())))
    }

    /// Records ū (m/s) at time t (s, increasing).
    pub fn sample(&mut self, t: f64, u: &[f64; D]) {
        let x = match &self.direction {
            Some(e) => (0..D).map(|k| u[k] * e[k]).sum(),
            None => u.iter().map(|v| v * v).sum::<f64>().sqrt(),
        };
        let next = match (self.times.last(), self.integrals.last()) {
            (Some(&t0), Some(&[a, b])) => {
                let dt = t - t0;
                [a + 0.5 * dt * (self.last + x), b + 0.5 * dt * (self.last * self.last + x * x)]
            }
            _ => [0.0; 2],
        };
        self.times.push(t);
        self.integrals.push(next);
        self.last = x;
    }

    /// ∫x dt and ∫x² dt from the first sample to t (linear between samples).
    fn integrals_at(&self, t: f64) -> [f64; 2] {
        let i = self.times.partition_point(|&s| s <= t).clamp(1, self.times.len() - 1);
        let (t0, t1) = (self.times[i - 1], self.times[i]);
        let w = if t1 > t0 { ((t - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 1.0 };
        let (a, b) = (self.integrals[i - 1], self.integrals[i]);
        [a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1])]
    }

    /// Judges the span; `None` while it holds fewer than two samples per block.
    pub fn evaluate(&self) -> Option<Scatter> {
        let m = self.rule.blocks;
        let (&t0, &t) = (self.times.first()?, self.times.last()?);
        let start = t0 + 0.5 * (t - t0);
        let samples = self.times.len() - self.times.partition_point(|&s| s < start);
        if samples < 2 * m || t <= start {
            return None;
        }
        let tb = (t - start) / m as f64;
        let edges: Vec<[f64; 2]> = (0..=m).map(|i| self.integrals_at(start + i as f64 * tb)).collect();
        let means: Vec<f64> = edges.windows(2).map(|w| (w[1][0] - w[0][0]) / tb).collect();
        let span = t - start;
        let mean = (edges[m][0] - edges[0][0]) / span;
        let variance = ((edges[m][1] - edges[0][1]) / span - mean * mean).max(0.0);
        let sb2 = means.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>() / (2.0 * (m - 1) as f64);
        let sb = sb2.sqrt();
        let half = m / 2;
        let drift = (means[half..].iter().sum::<f64>() - means[..half].iter().sum::<f64>()) / half as f64;
        let se_d = 2.0 * sb / (m as f64).sqrt();
        let scale = mean.abs();
        let bound = (drift.abs() + self.rule.z * se_d) / scale;
        Some(Scatter {
            span_s: [start, t],
            blocks: m,
            mean_m_per_s: mean,
            sample_scatter: variance.sqrt() / scale,
            block_standard_error: sb / scale,
            mean_standard_error: sb / (m as f64).sqrt() / scale,
            correlation_time_s: if variance > 0.0 { tb * sb2 / (2.0 * variance) } else { 0.0 },
            drift: drift / scale,
            drift_bound: bound,
            // NaN (x̄ = 0) compares false: a flow at rest is not judged by its drift.
            passed: t - t0 >= self.min_duration(mean) && bound <= self.rule.tolerance,
        })
    }
}

/// Both tests on one run: the relative change at the end of every window, the drift test (when
/// the rule has one) on the same cadence.
#[derive(Clone, Debug)]
pub(crate) struct SteadyDetector<const D: usize> {
    relative: RelativeChange<D>,
    drift: Option<DriftTest<D>>,
    scatter: Option<Scatter>,
}

impl<const D: usize> SteadyDetector<D> {
    pub fn new(relative: RelativeChange<D>, drift: Option<DriftTest<D>>) -> Self {
        SteadyDetector { relative, drift, scatter: None }
    }

    /// Feeds ū (m/s) after a step at time t (s); the criterion that passed, if one did.
    pub fn update(&mut self, t: f64, u: &[f64; D]) -> Option<SteadyCriterion> {
        if let Some(d) = self.drift.as_mut() {
            d.sample(t, u);
        }
        let window_end = self.relative.update(t, u)?;
        if let Some(s) = self.drift.as_ref().and_then(DriftTest::evaluate) {
            self.scatter = Some(s);
        }
        if window_end {
            Some(SteadyCriterion::RelativeChange)
        } else if self.scatter.is_some_and(|s| s.passed) {
            Some(SteadyCriterion::Drift)
        } else {
            None
        }
    }

    /// The drift test's last evaluation.
    pub fn scatter(&self) -> Option<Scatter> {
        self.scatter
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_detector_waits_a_window_and_compares() {
        let mut s = RelativeChange::<2>::new(1e-3, 1.0, false, 0.0);
        assert_eq!(s.update(0.0, &[1.0, 0.0]), None);
        assert_eq!(s.update(0.5, &[1.0, 0.0]), None, "inside the first window");
        assert_eq!(s.update(1.0, &[1.01, 0.0]), Some(false), "1 % change is not steady at tol 1e-3");
        assert_eq!(s.update(2.0, &[1.0105, 0.0]), Some(true));
    }

    #[test]
    fn extrapolating_detector_waits_for_the_tail_of_a_slow_approach() {
        // ū = 1 − e^{−t/τ} sampled once per window: with τ = 50 windows each window changes ū
        // by ~2 % of what is left, so the one-window test fires once e^{−t/τ}/τ < tol while
        // the change to come is 50 times larger.
        let tau = 50.0;
        let u = |t: f64| [1.0 - (-t / tau).exp(), 0.0];
        let fire = |extrapolate: bool| {
            let mut s = RelativeChange::<2>::new(1e-3, 1.0, extrapolate, 0.0);
            (0..2000).map(|n| n as f64).find(|&t| s.update(t, &u(t)) == Some(true)).unwrap()
        };
        let (one, extrapolated) = (fire(false), fire(true));
        // One window: e^{−t/τ}(e^{1/τ} − 1) ≤ 1e-3 (1 − e^{−t/τ}) from t = τ ln(21.2) = 152.7:
        // fires at 153 with e^{−t/τ} ≈ 4.7 % still to come.
        assert_eq!(one, 153.0);
        // Extrapolated: the last window's change plus its tail, e^{−(t−1)/τ}, ≤ 1e-3 (1 − e^{−t/τ})
        // from t = 1 + τ ln(1001) = 346.4, so t = 347 passes first and 348, the second, fires.
        assert_eq!(extrapolated, 348.0);
        // A run that starts at its limit plus a decaying wiggle is not stopped by the first
        // quiet window if the change then grows.
        let mut s = RelativeChange::<2>::new(1e-3, 1.0, true, 0.0);
        assert_eq!(s.update(0.0, &[1.0, 0.0]), None);
        assert_eq!(s.update(1.0, &[1.0001, 0.0]), Some(false), "no earlier window to extrapolate from");
        assert_eq!(s.update(2.0, &[1.0004, 0.0]), Some(false), "the change grew");
        assert_eq!(s.update(3.0, &[1.00041, 0.0]), Some(false), "first passing window");
        assert_eq!(s.update(4.0, &[1.000411, 0.0]), Some(true));
    }

    /// AR(1) noise of standard deviation `sigma` and correlation φ per sample (xorshift64* and
    /// Box–Muller: deterministic for a seed).
    struct Ar1 {
        state: u64,
        phi: f64,
        sigma: f64,
        x: f64,
    }

    impl Ar1 {
        fn new(seed: u64, phi: f64, sigma: f64) -> Self {
            let mut a = Ar1 { state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1, phi, sigma, x: 0.0 };
            a.x = sigma * a.normal();
            a
        }

        fn uniform(&mut self) -> f64 {
            self.state ^= self.state >> 12;
            self.state ^= self.state << 25;
            self.state ^= self.state >> 27;
            ((self.state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }

        fn normal(&mut self) -> f64 {
            (-2.0 * self.uniform().ln()).sqrt() * (std::f64::consts::TAU * self.uniform()).cos()
        }

        fn next(&mut self) -> f64 {
            self.x = self.phi * self.x + self.sigma * (1.0 - self.phi * self.phi).sqrt() * self.normal();
            self.x
        }
    }

    /// Runs the detector (relative tolerance 1e-12, so only the drift test can fire) on
    /// ū(t) = signal(t) + noise, one sample per unit time, windows of 10; the stop time and the
    /// last scatter.
    fn stop_time(
        rule: StatisticalRule,
        signal: impl Fn(f64) -> f64,
        noise: &mut Ar1,
        limit: usize,
    ) -> (Option<f64>, Scatter) {
        let drift = DriftTest::new(rule, Some([1.0, 0.0]), 0.0, None);
        let mut d = SteadyDetector::new(RelativeChange::<2>::new(1e-12, 10.0, false, 0.0), Some(drift));
        for n in 0..limit {
            let t = n as f64;
            if let Some(c) = d.update(t, &[signal(t) + noise.next(), 0.0]) {
                assert_eq!(c, SteadyCriterion::Drift);
                return (Some(t), d.scatter().unwrap());
            }
        }
        (None, d.scatter().unwrap())
    }

    #[test]
    fn drift_test_measures_the_standard_error_of_correlated_noise() {
        // Stationary AR(1) noise around 1: σ = 1.5 %, φ = 0.95 per sample, so the integrated
        // autocorrelation time is τ = (1 + φ)/(2(1 − φ)) = 19.5 samples and a block of T_b
        // samples has Var(mean) = σ²·2τ/T_b (2 % less at T_b = 1 000). Over 80 seeds of 20 000
        // samples (span 10 000, blocks of 1 000 ≫ τ) the mean of s_b²/σ² estimates 2τ/T_b within
        // its sampling error: each s_b² has ≈ 9 degrees of freedom (47 % scatter), the mean of 80
        // about 5 % (200 seeds gave 0.987); 15 % allowed.
        const SEEDS: u64 = 80;
        let (phi, sigma) = (0.95, 0.015);
        let tau = (1.0 + phi) / (2.0 * (1.0 - phi));
        let rule = StatisticalRule { tolerance: 1e-9, ..StatisticalRule::default() };
        let (mut ratio, mut tau_hat, mut scatter, mut pass) = (0.0, 0.0, 0.0, 0);
        for seed in 0..SEEDS {
            let (stop, s) = stop_time(rule, |_| 1.0, &mut Ar1::new(seed, phi, sigma), 20_000);
            assert_eq!(stop, None, "the tolerance 1e-9 is far below the noise");
            let tb = (s.span_s[1] - s.span_s[0]) / s.blocks as f64;
            ratio += (s.block_standard_error / sigma).powi(2) / (2.0 * tau / tb) / SEEDS as f64;
            tau_hat += s.correlation_time_s / tau / SEEDS as f64;
            pass += (s.drift.abs() <= 2.0 * 2.0 * s.block_standard_error / (s.blocks as f64).sqrt()) as usize;
            scatter += s.sample_scatter / sigma / SEEDS as f64;
        }
        // ≈ 256 independent samples per span: σ̂ scatters 4.4 % per seed, 0.5 % over 80.
        assert!((scatter - 1.0).abs() < 0.03, "sample scatter / σ: {scatter}");
        eprintln!("s_b²/(σ² 2τ/T_b) {ratio:.3}, τ̂/τ {tau_hat:.3}, σ̂/σ {scatter:.3}, {pass} of {SEEDS} within 2 SE");
        assert!((ratio - 1.0).abs() < 0.15, "s_b² against σ²·2τ/T_b: {ratio}");
        assert!((tau_hat - 1.0).abs() < 0.15, "τ estimate / τ: {tau_hat}");
        // The drift of pure noise lies within 2 SE_d in most seeds: 92 % for Student's t with 9
        // degrees of freedom, 74 of 80 expected (binomial SD 2.4).
        assert!(pass >= 66, "{pass} of {SEEDS} within 2 SE");
    }

    #[test]
    fn drift_test_from_rest_stops_only_after_the_transient_has_decayed_to_its_tolerance() {
        // ū = 1 − e^{−t/τ} plus the noise above (σ 1.5 %, τ_c 19.5 samples), decay times from a
        // tenth of the time the noise needs to be averaged down (≈ 3 000 samples) to ten times it,
        // no minimum duration: the test alone must not stop while e^{−t/τ} > tolerance (1e-2),
        // and it must stop.
        for tau in [300.0, 3_000.0, 30_000.0] {
            for seed in 0..4 {
                let signal = |t: f64| 1.0 - (-t / tau).exp();
                let rule = StatisticalRule { min_duration: Some(0.0), ..StatisticalRule::default() };
                let (stop, s) = stop_time(rule, signal, &mut Ar1::new(seed, 0.95, 0.015), 2_000_000);
                let t = stop.unwrap_or_else(|| panic!("τ = {tau}, seed {seed}: no stop, {s:?}"));
                let left = (-t / tau).exp();
                eprintln!(
                    "τ = {tau}, seed {seed}: stopped at t = {t} ({:.2} τ), {left:.2e} left, bound {:.2e}",
                    t / tau,
                    s.drift_bound
                );
                assert!(left <= rule.tolerance, "τ = {tau}, seed {seed}: stopped at t = {t} with {left:.2e} left");
                assert!(s.drift_bound <= rule.tolerance && s.mean_standard_error <= rule.tolerance / 4.0, "{s:?}");
            }
        }
        // A constant (with a noise of 1e-9, which the relative test at 1e-12 does not pass) passes
        // at the first check with two samples per block, and no sooner than the minimum duration.
        let (stop, _) = stop_time(StatisticalRule::default(), |_| 1.0, &mut Ar1::new(0, 0.0, 1e-9), 1_000);
        assert_eq!(stop, Some(40.0), "span 20: two samples per block");
        let rule = StatisticalRule { min_duration: Some(500.0), ..StatisticalRule::default() };
        assert_eq!(stop_time(rule, |_| 1.0, &mut Ar1::new(0, 0.0, 1e-9), 1_000).0, Some(500.0));
    }

    #[test]
    fn default_minimum_duration_is_the_longer_of_the_viscous_time_and_one_transit() {
        // ū = 2 (m/s) with a 1e-9 noise; L²/ν = 100 s, box 3 000 m along ê: one transit 1 500 s.
        let fire = |viscous_time: f64, transit: Option<f64>| {
            let drift = DriftTest::new(StatisticalRule::default(), Some([3.0, 0.0]), viscous_time, transit);
            let mut d = SteadyDetector::new(RelativeChange::<2>::new(1e-12, 10.0, false, 0.0), Some(drift));
            let mut noise = Ar1::new(1, 0.0, 1e-9);
            (0..5_000).map(|n| n as f64).find(|&t| d.update(t, &[2.0 + noise.next(), 0.0]).is_some())
        };
        // Checks come every window (10 s); the noise puts x̄ a hair either side of 2.
        let within = |t: Option<f64>, from: f64| t.is_some_and(|t| (from..=from + 10.0).contains(&t));
        assert!(within(fire(100.0, Some(3_000.0)), 1_500.0));
        assert!(within(fire(100.0, None), 100.0));
        assert!(within(fire(2_000.0, Some(3_000.0)), 2_000.0));
    }
}
